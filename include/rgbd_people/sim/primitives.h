// The contract between the synthetic world's bodies/scenes and its renderer (docs/simulator.md).
// Everything is in the world frame (z up, floor at z = 0, metres).
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core/matx.hpp>
#include <array>
#include <cstdint>
#include <vector>

namespace rgbd_people::sim {

/// Surface appearance of a primitive.
struct Material {
  cv::Vec3b bgr{128, 128, 128};  ///< albedo, 8-bit BGR
  /// Simple texture: 0 none, 1 horizontal stripes, 2 checks, 3 noise; scale in metres; 4 a face on
  /// the front (+x) half of an ellipsoid (eyes, brows, nostrils, mouth at `face`; bgr2 the eyes' and
  /// brows' colour), for the face baseline of long-term re-identification (docs/simulator.md).
  int texture = 0;
  double texture_scale = 0.05;
  cv::Vec3b bgr2{64, 64, 64};    ///< second texture colour
  /// Near-infrared reflectivity in [0, 1]: below the sensor's threshold the Kinect returns no depth
  /// (very dark or shiny surfaces, thesis 2.4.1).
  double ir_reflectivity = 1.0;
  /// texture 4: the face's features in the ellipsoid's frame normalised by its radii (u = y / r_y
  /// across, v = z / r_z up): eye centre |u|, eye v, eye half width, brow v, mouth v, mouth half width.
  std::array<float, 6> face{0.36f, 0.02f, 0.16f, 0.2f, -0.55f, 0.3f};
};

/// Body part labels (for the part-label image and skeleton training), 0 = not a body.
enum class BodyPart : std::uint8_t {
  None = 0, Head, Neck, Torso, Pelvis,
  UpperArmLeft, ForearmLeft, HandLeft, UpperArmRight, ForearmRight, HandRight,
  ThighLeft, ShinLeft, FootLeft, ThighRight, ShinRight, FootRight,
  Count
};

/// A capsule: all points within `radius` of the segment a-b (a sphere when a == b).
struct Capsule {
  Eigen::Vector3d a{0, 0, 0}, b{0, 0, 0};
  double radius = 0.05;
};

/// An ellipsoid: centre + R * diag(radii) maps the unit sphere onto it.
struct Ellipsoid {
  Eigen::Vector3d centre{0, 0, 0};
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d radii{0.1, 0.1, 0.1};
};

/// An axis-aligned-in-its-own-frame box: centre + rotation, half sizes.
struct Box {
  Eigen::Vector3d centre{0, 0, 0};
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d half{0.5, 0.5, 0.5};
};

/// One renderable shape with what the ground truth needs to know of it.
struct Primitive {
  enum class Kind : std::uint8_t { Capsule, Ellipsoid, Box } kind = Kind::Capsule;
  Capsule capsule;
  Ellipsoid ellipsoid;
  Box box;
  Material material;
  int person = 0;                    ///< person id (> 0) or 0 for scenery
  BodyPart part = BodyPart::None;
};

}  // namespace rgbd_people::sim
