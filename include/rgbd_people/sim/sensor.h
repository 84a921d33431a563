// Kinect v1 sensor model, camera mount and robot odometry of the synthetic world
// (docs/simulator-sensor.md, "Sensor model").
#pragma once

#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "rgbd_people/core/frame.h"
#include "rgbd_people/core/parameters.h"
#include "rgbd_people/sim/render.h"
#include "rgbd_people/sim/scene.h"

namespace rgbd_people::sim {

/// Every parameter of the simulated sensor, mount and odometry. The disparity model (z = 1 / (a raw + b))
/// and the VGA intrinsics are not repeated here: they come from IoOptions (io.disparity_*, io.kinect_*).
struct SensorOptions {
  /// Image size relative to the io.kinect_* VGA intrinsics: 1 VGA, 0.5 QVGA, 0.25 QQVGA (thesis 3.9).
  double resolution_scale = 1.0;
  /// Frame rate, Hz (thesis 2.4.1: 30 fps).
  double frame_rate = 30.0;
  /// Depth range, m: NaN outside. Kinect/OpenNI practical range 0.5-8 m (thesis 2.4.1 quotes 0.8-15 m
  /// for the device; beyond 8 m the 1/8-pixel quantization step exceeds 0.2 m).
  double min_range = 0.5;
  double max_range = 8.0;
  /// Sub-pixel disparity noise before quantization, std in raw units (1 raw = 1/8 px); 0.5 gives
  /// ~4 cm depth std at 5 m (Khoshelham & Elberink 2012, Kinect v1 accuracy study).
  double disparity_noise = 0.5;
  /// Projector-camera baseline used for the shadow band, m (Kinect v1 datasheet: 7.5 cm).
  double baseline = 0.075;
  /// Side of the projector: +1 to the camera's right, so shadows fall left of foreground objects (Kinect v1).
  int projector_side = 1;
  /// Depth jump between neighbours, relative to depth, counted as a discontinuity (project choice).
  double edge_jump = 0.05;
  /// Probability that a pixel next to a discontinuity loses its depth (project choice, Kinect edge dropouts).
  double edge_dropout = 0.5;
  /// Surfaces with Material::ir_reflectivity below this return no depth (thesis 2.4.1: black absorbs IR).
  double ir_threshold = 0.15;
  /// Colour noise std, 8-bit levels (project choice, mild sensor noise).
  double color_noise = 2.0;
  /// Probability per frame of a sudden auto-exposure brightness step (thesis 3.9.4: Kinect auto exposure); 0 = off.
  double exposure_step_probability = 0.0;
  /// Largest relative brightness change of a step (gain drawn in [1 - s, 1 + s]).
  double exposure_step_size = 0.35;
  /// Fraction of the gain error corrected per frame after a step (auto exposure re-converging).
  double exposure_recovery = 0.1;
  /// Camera mount on the robot base (base frame: x forward, y left, z up, origin on the floor).
  double mount_height = 1.1;      ///< m (thesis robots: Kinect at about 1.1 m)
  double mount_forward = 0.0;     ///< m along base x
  double mount_tilt_deg = 0.0;    ///< pitch, positive looking down, degrees
  /// Odometry drift as random walks whose variance grows linearly with the motion (independent of the
  /// frame rate): translation std odom_trans_noise * sqrt(distance), heading std
  /// sqrt(odom_rot_noise^2 |rotation| + odom_heading_noise^2 distance) (wheel odometry, project choice).
  double odom_trans_noise = 0.02;    ///< m/sqrt(m): 2 cm after 1 m
  double odom_rot_noise = 0.03;      ///< rad/sqrt(rad)
  double odom_heading_noise = 0.01;  ///< rad/sqrt(m)
  /// Seed of the sensor's random generator (determinism by seed).
  int seed = 1;

  template <class V>
  void visit(V& v) {
    v("resolution_scale", resolution_scale, "-", "image size relative to io.kinect_* VGA (1, 0.5 QVGA, 0.25 QQVGA)", "thesis 2.4.1 / 3.9 (QQVGA depth)");
    v("frame_rate", frame_rate, "Hz", "simulated frame rate", "thesis 2.4.1 (30 fps)");
    v("min_range", min_range, "m", "nearest measured depth (NaN below)", "Kinect/OpenNI practical range (thesis 2.4.1: 0.8 m)");
    v("max_range", max_range, "m", "farthest measured depth (NaN beyond)", "Kinect/OpenNI practical range (thesis 2.4.1: 15 m)");
    v("disparity_noise", disparity_noise, "raw (1/8 px)", "sub-pixel disparity noise std before 1/8 px quantization", "Khoshelham & Elberink 2012 (4 cm at 5 m)");
    v("baseline", baseline, "m", "projector-camera baseline for the shadow band", "Kinect v1 datasheet (7.5 cm)");
    v("projector_side", projector_side, "-", "+1 projector right of the camera (shadow left of objects), -1 left", "Kinect v1 layout");
    v("edge_jump", edge_jump, "-", "relative depth jump between neighbours treated as a discontinuity", "project choice");
    v("edge_dropout", edge_dropout, "-", "probability of losing depth next to a discontinuity", "project choice (Kinect edge dropouts)");
    v("ir_threshold", ir_threshold, "-", "IR reflectivity below which no depth is returned", "thesis 2.4.1 (dark surfaces)");
    v("color_noise", color_noise, "levels", "colour noise std", "project choice");
    v("exposure_step_probability", exposure_step_probability, "1/frame", "probability of a sudden auto-exposure step", "thesis 3.9.4 (auto exposure)");
    v("exposure_step_size", exposure_step_size, "-", "largest relative brightness step", "project choice");
    v("exposure_recovery", exposure_recovery, "1/frame", "fraction of the gain error corrected per frame", "project choice");
    v("mount_height", mount_height, "m", "camera height above the robot base (floor)", "thesis robots (about 1.1 m)");
    v("mount_forward", mount_forward, "m", "camera offset along the robot's forward axis", "project choice");
    v("mount_tilt_deg", mount_tilt_deg, "deg", "camera pitch, positive looking down", "project choice");
    v("odom_trans_noise", odom_trans_noise, "m/sqrt(m)", "odometry translation random walk", "project choice (wheel odometry)");
    v("odom_rot_noise", odom_rot_noise, "rad/sqrt(rad)", "odometry heading random walk per rotation", "project choice (wheel odometry)");
    v("odom_heading_noise", odom_heading_noise, "rad/sqrt(m)", "odometry heading random walk per distance", "project choice (wheel odometry)");
    v("seed", seed, "-", "seed of the sensor's random generator", "project choice");
  }

  /// Throws Error("sim.sensor", "<key>: ...") for an invalid value.
  void validate() const;
};

/// The camera's pose on the robot: T_base_camera (base: x forward, y left, z up; camera optical frame).
Pose baseToCamera(const SensorOptions& options);
/// T_world_camera = T_world_base * T_base_camera.
Pose cameraPoseOnRobot(const Pose& T_world_base, const SensorOptions& options);
/// A planar robot pose T_world_base (x, y on the floor, heading yaw about z).
Pose planarPose(double x, double y, double yaw);

/// Expected std of the depth error at depth z (m): |a| z^2 sqrt(disparity_noise^2 + 1/12), i.e. thesis
/// eq. 2.3 sigma_z = z^2 sigma_d / (f B) with f B = 1 / (8 |a|) and sigma_d the noise + quantization std.
double depthErrorStd(double z, const SensorOptions& options, const IoOptions& io = {});
/// The Kinect measurement of a true depth: disparity, noise `disparity_noise_raw` (raw units), 1/8 px
/// quantization, back to depth; NaN when outside [min_range, max_range] or an invalid raw value.
double measureDepth(double z, double disparity_noise_raw, const SensorOptions& options, const IoOptions& io = {});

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
  explicit KinectSensor(const SensorOptions& options = {}, const IoOptions& io = {});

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
  IoOptions io_;
  Intrinsics intrinsics_;
  std::mt19937_64 rng_;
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
