// Kinect v1 sensor model, camera mount and robot odometry of the synthetic world
// (docs/simulator-sensor.md, "Sensor model").
#pragma once

#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "rgbd_people/core/frame.h"
#include "rgbd_people/sim/options.h"
#include "rgbd_people/sim/render.h"
#include "rgbd_people/sim/scene.h"

namespace rgbd_people {
struct IoOptions;  // io/options.h: the disparity model and the VGA intrinsics of the readers
}  // namespace rgbd_people

namespace rgbd_people::sim {

/// SensorOptions lives in sim/options.h (section `sensor` of the parameter table).
using rgbd_people::SensorOptions;

/// The camera's pose on the robot: T_base_camera (base: x forward, y left, z up; camera optical frame).
Pose baseToCamera(const SensorOptions& options);
/// T_world_camera = T_world_base * T_base_camera.
Pose cameraPoseOnRobot(const Pose& T_world_base, const SensorOptions& options);
/// A planar robot pose T_world_base (x, y on the floor, heading yaw about z).
Pose planarPose(double x, double y, double yaw);

/// Expected std of the depth error at depth z (m): |a| z^2 sqrt(disparity_noise^2 + 1/12), i.e. thesis
/// eq. 2.3 sigma_z = z^2 sigma_d / (f B) with f B = 1 / (8 |a|) and sigma_d the noise + quantization std.
/// `io`: the disparity model (io.disparity_*); without it the defaults of IoOptions.
double depthErrorStd(double z, const SensorOptions& options);
double depthErrorStd(double z, const SensorOptions& options, const IoOptions& io);
/// The Kinect measurement of a true depth: disparity, noise `disparity_noise_raw` (raw units), 1/8 px
/// quantization, back to depth; NaN when outside [min_range, max_range] or an invalid raw value.
double measureDepth(double z, double disparity_noise_raw, const SensorOptions& options);
double measureDepth(double z, double disparity_noise_raw, const SensorOptions& options, const IoOptions& io);

/// One simulated frame with its exact ground-truth images.
struct SimulatedFrame {
  Frame frame;              ///< the sensor's output (noisy depth, colour, poses)
  cv::Mat true_depth;       ///< CV_32FC1 exact depth before the sensor model
  cv::Mat person;           ///< CV_16UC1 person ids (0 none)
  cv::Mat part;             ///< CV_8UC1 BodyPart labels
  std::vector<PersonPixels> people;  ///< visible / unoccluded pixel counts per person
};

/// The Kinect v1 model: renders the truth and corrupts it. Deterministic: the same options (seed) and
/// the same sequence of calls give the same frames.
class KinectSensor {
 public:
  /// `io`: the VGA intrinsics and the disparity model (io.kinect_*, io.disparity_*); without it the
  /// defaults of IoOptions.
  explicit KinectSensor(const SensorOptions& options = {});
  KinectSensor(const SensorOptions& options, const IoOptions& io);

  const Intrinsics& intrinsics() const { return intrinsics_; }
  const SensorOptions& options() const { return options_; }
  /// Current auto-exposure gain (1 = nominal).
  double gain() const { return gain_; }

  /// Renders `scene` + `people` at T_world_camera and applies the sensor model. The frame gets the next
  /// index, `stamp`, sensor_pose = T_world_camera and the given odometry (T_odom_base).
  SimulatedFrame capture(const Scene& scene, const std::vector<Primitive>& people, const Pose& T_world_camera,
                         double stamp, const std::optional<Pose>& odometry = std::nullopt);

  /// Applies the sensor model to a true render (depth and colour); advances the random state.
  void corrupt(const RenderOutput& truth, cv::Mat& depth, cv::Mat& color);

 private:
  SensorOptions options_;
  double disparity_a_ = 0, disparity_b_ = 0;  // io.disparity_a, io.disparity_b
  int disparity_invalid_ = 0;                // io.disparity_invalid
  Intrinsics intrinsics_;
  std::mt19937_64 rng_;
  std::mt19937_64 imu_rng_;  ///< the accelerometer's own stream: switching it on leaves the images unchanged
  double gain_ = 1.0;
  std::int64_t index_ = 0;
  RenderOutput render_;
  std::vector<float> depth_noise_;        // N(0, 1) samples; rows read at random offsets each frame
  std::vector<std::int16_t> color_noise_; // N(0, color_noise) samples, rounded
};

/// Wheel odometry with drift: integrates noisy copies of the robot's true planar motion increments.
class OdometrySimulator {
 public:
  /// Starts with odometry = identity at the robot's initial true pose T_world_base.
  OdometrySimulator(const SensorOptions& options, const Pose& T_world_base_start, std::uint64_t seed);

  /// Moves the robot to its new true pose; returns the new odometry T_odom_base.
  const Pose& update(const Pose& T_world_base);
  /// Drives with forward speed v (m/s) and turn rate omega (rad/s) for dt seconds (unicycle); returns T_odom_base.
  const Pose& step(double v, double omega, double dt);

  const Pose& odometry() const { return odom_; }
  const Pose& truePose() const { return true_; }

 private:
  SensorOptions options_;
  std::mt19937_64 rng_;
  Pose true_;
  Pose odom_ = Pose::Identity();
};

}  // namespace rgbd_people::sim
