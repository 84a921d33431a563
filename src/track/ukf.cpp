// Constant-velocity Unscented Kalman Filter (thesis 3.6).
#include "rgbd_people/track/ukf.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <string>

#include "rgbd_people/core/error.h"

namespace rgbd_people::track {

namespace {

// Regularized lower incomplete gamma P(a, x) by series / continued fraction (Numerical Recipes form).
double gammaP(double a, double x) {
  if (x <= 0) return 0.0;
  const double gln = std::lgamma(a);
  if (x < a + 1.0) {
    double ap = a, sum = 1.0 / a, del = sum;
    for (int n = 0; n < 500; ++n) {
      ap += 1.0;
      del *= x / ap;
      sum += del;
      if (std::fabs(del) < std::fabs(sum) * 1e-15) break;
    }
    return sum * std::exp(-x + a * std::log(x) - gln);
  }
  double b = x + 1.0 - a, c = 1.0 / 1e-300, d = 1.0 / b, h = d;
  for (int i = 1; i < 500; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::fabs(d) < 1e-300) d = 1e-300;
    c = b + an / c;
    if (std::fabs(c) < 1e-300) c = 1e-300;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::fabs(del - 1.0) < 1e-15) break;
  }
  return 1.0 - std::exp(-x + a * std::log(x) - gln) * h;
}

constexpr int kN = 4;
constexpr double kAlpha = 1.0, kBeta = 2.0, kKappa = 0.0;
constexpr double kLambda = kAlpha * kAlpha * (kN + kKappa) - kN;

struct Sigma {
  Eigen::Matrix<double, 4, 2 * kN + 1> X;
  double wm0, wc0, wi;
};

Sigma sigmaPoints(const Eigen::Vector4d& x, const Eigen::Matrix4d& P) {
  Sigma s;
  Eigen::Matrix4d A = ((kN + kLambda) * P).llt().matrixL();
  if (!A.allFinite()) {  // not positive definite (numerically): fall back to the symmetric square root
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es((kN + kLambda) * P);
    A = es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  }
  s.X.col(0) = x;
  for (int i = 0; i < kN; ++i) {
    s.X.col(1 + i) = x + A.col(i);
    s.X.col(1 + kN + i) = x - A.col(i);
  }
  s.wm0 = kLambda / (kN + kLambda);
  s.wc0 = s.wm0 + (1 - kAlpha * kAlpha + kBeta);
  s.wi = 1.0 / (2.0 * (kN + kLambda));
  return s;
}

}  // namespace

double chiSquareQuantile(int dof, double probability) {
  if (dof < 1) throw Error("chi-square", "degrees of freedom must be >= 1 (got " + std::to_string(dof) + ")");
  if (!(probability > 0.0 && probability < 1.0))
    throw Error("chi-square", "probability must be in (0, 1) (got " + std::to_string(probability) + ")");
  if (dof == 2) return -2.0 * std::log(1.0 - probability);
  const double a = 0.5 * dof;
  double lo = 0.0, hi = std::max(1.0, double(dof));
  while (gammaP(a, 0.5 * hi) < probability) hi *= 2.0;
  for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (gammaP(a, 0.5 * mid) < probability ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

ConstantVelocityUkf::ConstantVelocityUkf(const Eigen::Vector2d& position, double position_variance,
                                         double velocity_variance) {
  x_ << position.x(), position.y(), 0.0, 0.0;
  P_.setZero();
  P_.diagonal() << position_variance, position_variance, velocity_variance, velocity_variance;
}

void ConstantVelocityUkf::predict(double dt, double acceleration_variance) {
  if (!(dt > 0.0)) return;
  const Sigma s = sigmaPoints(x_, P_);
  Eigen::Matrix<double, 4, 2 * kN + 1> Y;
  for (int i = 0; i < 2 * kN + 1; ++i) {
    const Eigen::Vector4d& p = s.X.col(i);
    Y.col(i) << p(0) + p(2) * dt, p(1) + p(3) * dt, p(2), p(3);
  }
  Eigen::Vector4d mean = s.wm0 * Y.col(0);
  for (int i = 1; i < 2 * kN + 1; ++i) mean += s.wi * Y.col(i);
  Eigen::Matrix4d cov = s.wc0 * (Y.col(0) - mean) * (Y.col(0) - mean).transpose();
  for (int i = 1; i < 2 * kN + 1; ++i) cov += s.wi * (Y.col(i) - mean) * (Y.col(i) - mean).transpose();
  const double q = acceleration_variance, dt2 = dt * dt, dt3 = dt2 * dt, dt4 = dt3 * dt;
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
  Q(0, 0) = Q(1, 1) = q * dt4 / 4.0;
  Q(0, 2) = Q(2, 0) = Q(1, 3) = Q(3, 1) = q * dt3 / 2.0;
  Q(2, 2) = Q(3, 3) = q * dt2;
  x_ = mean;
  P_ = 0.5 * (cov + cov.transpose()) + Q;
}

UkfPrediction ConstantVelocityUkf::predictMeasurement(const UkfMeasurement& m) const {
  // h(x) is the identity on the first dim() components: the unscented transform of the sigma points.
  const Sigma s = sigmaPoints(x_, P_);
  const int d = m.dim();
  UkfPrediction p;
  p.dim = d;
  Eigen::Vector4d zm = s.wm0 * s.X.col(0);
  for (int i = 1; i < 2 * kN + 1; ++i) zm += s.wi * s.X.col(i);
  if (d == 2) zm.tail<2>().setZero();
  Eigen::Matrix4d S = Eigen::Matrix4d::Zero(), Pxz = Eigen::Matrix4d::Zero();
  for (int i = 0; i < 2 * kN + 1; ++i) {
    const double wc = i == 0 ? s.wc0 : s.wi;
    Eigen::Vector4d dz = s.X.col(i) - zm;
    if (d == 2) dz.tail<2>().setZero();
    S += wc * dz * dz.transpose();
    Pxz += wc * (s.X.col(i) - x_) * dz.transpose();
  }
  S += m.R;
  if (d == 2) {
    S.bottomRightCorner<2, 2>().setIdentity();
    S.topRightCorner<2, 2>().setZero();
    S.bottomLeftCorner<2, 2>().setZero();
  }
  p.z_hat = zm;
  p.S = 0.5 * (S + S.transpose());
  p.Pxz = Pxz;
  return p;
}

double ConstantVelocityUkf::mahalanobis(const UkfMeasurement& m, const UkfPrediction& p) {
  if (p.dim == 2) {
    const Eigen::Vector2d r = m.z.head<2>() - p.z_hat.head<2>();
    return r.dot(p.S.topLeftCorner<2, 2>().ldlt().solve(r));
  }
  const Eigen::Vector4d r = m.z - p.z_hat;
  return r.dot(p.S.ldlt().solve(r));
}

void ConstantVelocityUkf::update(const UkfMeasurement& m) { update(m, predictMeasurement(m)); }

void ConstantVelocityUkf::update(const UkfMeasurement& m, const UkfPrediction& p) {
  if (p.dim == 2) {
    const Eigen::Matrix<double, 4, 2> Pxz = p.Pxz.leftCols<2>();
    const Eigen::Matrix2d S = p.S.topLeftCorner<2, 2>();
    const Eigen::Matrix<double, 4, 2> K = Pxz * S.inverse();
    x_ += K * (m.z.head<2>() - p.z_hat.head<2>());
    P_ -= K * S * K.transpose();
  } else {
    const Eigen::Matrix4d K = p.Pxz * p.S.inverse();
    x_ += K * (m.z - p.z_hat);
    P_ -= K * p.S * K.transpose();
  }
  P_ = 0.5 * (P_ + P_.transpose());
}

}  // namespace rgbd_people::track
