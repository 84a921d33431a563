// The constant-velocity UKF against the analytic Kalman filter and the chi-square quantiles.
#include "rgbd_people/track/ukf.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <random>

#include "rgbd_people/core/error.h"

namespace rgbd_people::track {
namespace {

TEST(ChiSquare, KnownQuantiles) {
  EXPECT_NEAR(chiSquareQuantile(1, 0.95), 3.841459, 1e-5);
  EXPECT_NEAR(chiSquareQuantile(2, 0.99), 9.210340, 1e-5);
  EXPECT_NEAR(chiSquareQuantile(4, 0.99), 13.276704, 1e-5);
  EXPECT_NEAR(chiSquareQuantile(4, 0.5), 3.356694, 1e-5);
  EXPECT_THROW(chiSquareQuantile(0, 0.5), Error);
  EXPECT_THROW(chiSquareQuantile(2, 1.0), Error);
  EXPECT_THROW(chiSquareQuantile(2, std::nan("")), Error);
}

TEST(Ukf, FollowsAnExactConstantVelocityPath) {
  // A person walking at (0.8, -0.3) m/s measured exactly with irregular dt: the filter converges to
  // the true velocity, and its prediction matches x0 + v t.
  ConstantVelocityUkf f(Eigen::Vector2d(1.0, 2.0), 0.01, 1.0);
  const Eigen::Vector2d v(0.8, -0.3);
  double t = 0;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> dt(0.02, 0.08);
  for (int k = 0; k < 60; ++k) {
    const double step = dt(rng);
    t += step;
    f.predict(step, 1e-4);
    UkfMeasurement m;
    m.z.head<2>() = Eigen::Vector2d(1.0, 2.0) + v * t;
    m.R.setZero();
    m.R(0, 0) = m.R(1, 1) = 1e-6;
    f.update(m);
  }
  EXPECT_NEAR(f.velocity().x(), v.x(), 1e-3);
  EXPECT_NEAR(f.velocity().y(), v.y(), 1e-3);
  f.predict(1.0, 1e-4);
  EXPECT_NEAR(f.position().x(), 1.0 + v.x() * (t + 1.0), 2e-3);
  EXPECT_NEAR(f.position().y(), 2.0 + v.y() * (t + 1.0), 2e-3);
}

TEST(Ukf, EqualsTheLinearKalmanFilter) {
  // The model is linear, so the unscented transform is exact: compare with F P F' + Q and the KF gain.
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 0.2);
  ConstantVelocityUkf f(Eigen::Vector2d(0, 0), 0.04, 0.5);
  Eigen::Vector4d x(0, 0, 0, 0);
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P.diagonal() << 0.04, 0.04, 0.5, 0.5;
  const double q = 2.0;
  for (int k = 0; k < 30; ++k) {
    const double dt = 0.033 * (1 + k % 3);
    Eigen::Matrix4d F = Eigen::Matrix4d::Identity();
    F(0, 2) = F(1, 3) = dt;
    Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
    Q(0, 0) = Q(1, 1) = q * std::pow(dt, 4) / 4;
    Q(0, 2) = Q(2, 0) = Q(1, 3) = Q(3, 1) = q * std::pow(dt, 3) / 2;
    Q(2, 2) = Q(3, 3) = q * dt * dt;
    x = F * x;
    P = F * P * F.transpose() + Q;
    f.predict(dt, q);
    ASSERT_LT((f.state() - x).norm(), 1e-9);
    ASSERT_LT((f.covariance() - P).norm(), 1e-9);
    UkfMeasurement m;
    m.with_velocity = k % 2 == 0;
    m.z << 0.5 * k * 0.033 + n(rng), n(rng), 0.5 + n(rng), n(rng);
    m.R.setZero();
    m.R.diagonal() << 0.01, 0.01, 0.09, 0.09;
    const int d = m.dim();
    Eigen::MatrixXd H = Eigen::MatrixXd::Identity(d, 4);
    const Eigen::MatrixXd S = H * P * H.transpose() + m.R.topLeftCorner(d, d);
    const Eigen::VectorXd r = m.z.head(d) - H * x;
    const UkfPrediction p = f.predictMeasurement(m);
    EXPECT_NEAR(ConstantVelocityUkf::mahalanobis(m, p), r.dot(S.inverse() * r), 1e-8);
    const Eigen::MatrixXd K = P * H.transpose() * S.inverse();
    x += K * r;
    P = (Eigen::Matrix4d::Identity() - K * H) * P;
    f.update(m);
    ASSERT_LT((f.state() - x).norm(), 1e-8) << k;
    ASSERT_LT((f.covariance() - P).norm(), 1e-8) << k;
  }
}

TEST(Ukf, MahalanobisIsChiSquareDistributed) {
  // Innovations of a consistent filter: the fraction inside the 0.99 gate is about 0.99.
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  int inside = 0, total = 0;
  const double gate = chiSquareQuantile(2, 0.99);
  for (int trial = 0; trial < 4000; ++trial) {
    ConstantVelocityUkf f(Eigen::Vector2d(0, 0), 0.01, 0.01);
    UkfMeasurement m;
    m.R.setZero();
    m.R(0, 0) = m.R(1, 1) = 0.04;
    const double s = std::sqrt(0.01 + 0.04);
    m.z.head<2>() = Eigen::Vector2d(s * n(rng), s * n(rng));
    inside += ConstantVelocityUkf::mahalanobis(m, f.predictMeasurement(m)) <= gate;
    ++total;
  }
  EXPECT_NEAR(double(inside) / total, 0.99, 0.006);
}

}  // namespace
}  // namespace rgbd_people::track
