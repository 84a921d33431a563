// The Unscented Kalman Filter of one track (thesis 3.6): constant-velocity motion on the ground
// plane, state (x, y, vx, vy), measurement the detection's position and optionally the velocity the
// track would have if that detection were associated (eq. 3.3-3.4). docs/tracking.md.
#pragma once

#include <Eigen/Core>

namespace rgbd_people::track {

/// Chi-square quantile: the x with P(chi2_dof <= x) = probability (dof >= 1, probability in (0, 1)).
/// Throws Error("chi-square", ...) otherwise.
double chiSquareQuantile(int dof, double probability);

/// A measurement for the filter: position, and when `with_velocity` the implied velocity.
struct UkfMeasurement {
  Eigen::Vector4d z{0, 0, 0, 0};        ///< (x, y, vx, vy); only x, y used without velocity
  Eigen::Matrix4d R = Eigen::Matrix4d::Identity();  ///< its covariance (top-left 2x2 without velocity)
  bool with_velocity = false;
  int dim() const { return with_velocity ? 4 : 2; }
};

/// The measurement as predicted from the state, with its innovation covariance S. With dim 2 only
/// the position blocks are read (z_hat.head<2>, the top-left 2x2 of S, the left two columns of
/// Pxz), so a 4-dimensional prediction with dim set to 2 serves a position-only measurement.
struct UkfPrediction {
  Eigen::Vector4d z_hat{0, 0, 0, 0};
  Eigen::Matrix4d S = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d Pxz = Eigen::Matrix4d::Zero();  ///< state-measurement cross covariance
  int dim = 2;
};

/// Constant-velocity UKF (scaled unscented transform, Van der Merwe: alpha 1, beta 2, kappa 0; the
/// model is linear, so the filter equals the Kalman filter on it, which the tests check).
class ConstantVelocityUkf {
 public:
  ConstantVelocityUkf() = default;
  /// Starts at position (x, y) with zero velocity; covariance diag(pos_var, pos_var, vel_var, vel_var).
  ConstantVelocityUkf(const Eigen::Vector2d& position, double position_variance, double velocity_variance);

  /// Propagates the state by dt seconds (dt >= 0) with white-acceleration process noise of variance
  /// `acceleration_variance` ((m/s^2)^2, the discrete Q = q [dt^4/4 dt^3/2; dt^3/2 dt^2] per axis).
  void predict(double dt, double acceleration_variance);
  /// The predicted measurement and innovation covariance for a measurement of this form (R included).
  UkfPrediction predictMeasurement(const UkfMeasurement& m) const;
  /// Squared Mahalanobis distance of the measurement from the prediction (eq. 3.3).
  static double mahalanobis(const UkfMeasurement& m, const UkfPrediction& p);
  /// Corrects the state with the measurement.
  void update(const UkfMeasurement& m);
  void update(const UkfMeasurement& m, const UkfPrediction& p);

  const Eigen::Vector4d& state() const { return x_; }
  const Eigen::Matrix4d& covariance() const { return P_; }
  Eigen::Vector2d position() const { return x_.head<2>(); }
  Eigen::Vector2d velocity() const { return x_.tail<2>(); }

 private:
  Eigen::Vector4d x_{0, 0, 0, 0};
  Eigen::Matrix4d P_ = Eigen::Matrix4d::Identity();
};

}  // namespace rgbd_people::track
