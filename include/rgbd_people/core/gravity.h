// The up direction from an accelerometer (issue 27: "where the input has gravity, it gives the up
// direction"). At rest an accelerometer measures the reaction to gravity, +9.81 m/s^2 pointing up;
// a moving robot adds its own accelerations and vibration, which a short average removes. Shared by
// the bag reader (a sensor_msgs/Imu topic) and the ROS detector node (~ros/imu_topic).
#pragma once

#include <Eigen/Core>
#include <deque>
#include <optional>
#include <string>

namespace rgbd_people {

class GravityFilter {
 public:
  /// Averages the samples within `window` seconds before a frame's stamp; `source` names the input in
  /// errors. Throws Error(source, ...) for a window that is not positive.
  explicit GravityFilter(double window, std::string source = "imu");

  /// One accelerometer sample (m/s^2, in the frame the caller later rotates from). Samples may
  /// arrive out of order; non-finite ones are ignored.
  void add(double stamp, const Eigen::Vector3d& acceleration);

  /// Unit up direction at `stamp`: the mean of the samples in [stamp - window, stamp]. Empty when
  /// there is none, or when the mean's magnitude is not within 0.5-1.5 g (the robot is accelerating
  /// hard, or the data is not an accelerometer's).
  std::optional<Eigen::Vector3d> upAt(double stamp) const;

  /// Forgets samples older than `stamp - window` (a live stream calls it with each frame).
  void dropBefore(double stamp);

  std::size_t size() const { return samples_.size(); }

  static constexpr double kStandardGravity = 9.80665;

 private:
  struct Sample {
    double stamp;
    Eigen::Vector3d a;
  };
  double window_;
  std::string source_;
  std::deque<Sample> samples_;  ///< sorted by stamp
};

}  // namespace rgbd_people
