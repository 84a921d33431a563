#include "rgbd_people/core/ground_plane.h"

#include <algorithm>
#include <cmath>

#include "rgbd_people/core/error.h"

namespace rgbd_people {

GroundPlane::GroundPlane(double a, double b, double c, double d, const std::string& source) {
  if (!std::isfinite(a) || !std::isfinite(b) || !std::isfinite(c) || !std::isfinite(d))
    throw Error(source, "plane coefficients must be finite");
  Eigen::Vector3d n(a, b, c);
  const double norm = n.norm();
  if (!(norm > 1e-12)) throw Error(source, "plane normal (a, b, c) is zero");
  n /= norm;
  d /= norm;
  if (std::abs(d) < 1e-9) throw Error(source, "plane passes through the camera centre: no up side can be decided");
  if (d < 0) {  // make the camera side (origin) the positive side
    n = -n;
    d = -d;
  }
  normal_ = n;
  offset_ = d;
  valid_ = true;
}

GroundPlane GroundPlane::fromPoints(const Eigen::Vector3d& p1, const Eigen::Vector3d& p2, const Eigen::Vector3d& p3,
                                    const std::string& source) {
  const Eigen::Vector3d n = (p2 - p1).cross(p3 - p1);
  if (!(n.norm() > 1e-9) || !n.allFinite()) throw Error(source, "the three points are collinear or not finite");
  return GroundPlane(n.x(), n.y(), n.z(), -n.dot(p1), source);
}

Eigen::Isometry3d GroundPlane::groundFromCamera() const {
  if (!valid_) throw Error("ground plane", "no valid ground plane");
  const Eigen::Vector3d z = normal_;
  Eigen::Vector3d x = Eigen::Vector3d::UnitZ() - z * z.z();  // optical axis projected on the floor
  if (x.norm() < 1e-6) throw Error("ground plane", "the camera looks straight along the floor normal");
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d R_camera_ground;  // columns: ground axes in camera coordinates
  R_camera_ground.col(0) = x;
  R_camera_ground.col(1) = y;
  R_camera_ground.col(2) = z;
  Eigen::Isometry3d T_camera_ground = Eigen::Isometry3d::Identity();
  T_camera_ground.linear() = R_camera_ground;
  T_camera_ground.translation() = -offset_ * normal_;  // foot of the camera centre on the floor
  return T_camera_ground.inverse();
}

double GroundPlane::angleTo(const GroundPlane& other) const {
  return std::acos(std::clamp(normal_.dot(other.normal_), -1.0, 1.0));
}

}  // namespace rgbd_people
