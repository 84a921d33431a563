// The ground plane (thesis 3.3) and the ground-plane coordinate frame.
#pragma once

#include <Eigen/Geometry>
#include <string>

namespace rgbd_people {

/// A plane n . p + d = 0 in the camera optical frame, with |n| = 1 and the normal pointing up
/// (away from the floor, towards the camera), so that `height(p)` is the signed height of p above
/// the floor and `d` is the camera's own height above it (d > 0 for a camera above the floor).
///
/// Construction normalises any (a, b, c, d) coefficients (PCL's convention included, whose normal
/// may point down) to this form.
class GroundPlane {
 public:
  GroundPlane() = default;
  /// Throws Error(source, ...) when the coefficients are not finite, the normal is zero, or the
  /// plane passes through the camera centre (d = 0: no up side can be decided).
  GroundPlane(double a, double b, double c, double d, const std::string& source = "ground plane");
  /// The plane through three points, normal towards the camera side. Throws on collinear points.
  static GroundPlane fromPoints(const Eigen::Vector3d& p1, const Eigen::Vector3d& p2, const Eigen::Vector3d& p3,
                                const std::string& source = "ground plane");

  const Eigen::Vector3d& normal() const { return normal_; }
  double offset() const { return offset_; }
  /// (a, b, c, d) of the normalised plane.
  Eigen::Vector4d coefficients() const { return {normal_.x(), normal_.y(), normal_.z(), offset_}; }
  bool valid() const { return valid_; }

  /// Signed height of camera-frame point p above the plane, metres.
  double height(const Eigen::Vector3d& p) const { return normal_.dot(p) + offset_; }
  /// p projected onto the plane.
  Eigen::Vector3d project(const Eigen::Vector3d& p) const { return p - height(p) * normal_; }

  /// T_ground_camera: maps camera-frame points into ground-plane coordinates, a frame with its
  /// origin on the floor below the camera, z up along the normal, x forward (the camera's optical
  /// axis projected onto the floor) and y to the left (REP-103). Throws if the camera looks
  /// straight down or up (optical axis parallel to the normal).
  Eigen::Isometry3d groundFromCamera() const;

  /// Angle between the two planes' normals, radians.
  double angleTo(const GroundPlane& other) const;

 private:
  Eigen::Vector3d normal_{0.0, -1.0, 0.0};
  double offset_ = 0.0;
  bool valid_ = false;
};

}  // namespace rgbd_people
