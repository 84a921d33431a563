#include "rgbd_people/sim/truth.h"

#include <algorithm>
#include <cmath>

namespace rgbd_people::sim {

using Eigen::Vector3d;

Vector3d headTop(const BodyShape& shape, const BodyFrames& frames) {
  const auto neck = static_cast<std::size_t>(BodyJoint::Neck);
  return frames.head + frames.rotation[neck].col(2) * (0.5 * shape.head_height);
}

Vector3d bodyCentroid(const std::vector<Primitive>& primitives, int id) {
  constexpr double kPi = 3.14159265358979323846;
  Vector3d sum = Vector3d::Zero();
  double total = 0.0;
  for (const Primitive& p : primitives) {
    if (p.person != id) continue;
    double volume = 0.0;
    Vector3d centre = Vector3d::Zero();
    switch (p.kind) {
      case Primitive::Kind::Capsule: {
        const double r = p.capsule.radius;
        volume = kPi * r * r * ((p.capsule.b - p.capsule.a).norm() + 4.0 / 3.0 * r);
        centre = 0.5 * (p.capsule.a + p.capsule.b);
        break;
      }
      case Primitive::Kind::Ellipsoid:
        volume = 4.0 / 3.0 * kPi * p.ellipsoid.radii.prod();
        centre = p.ellipsoid.centre;
        break;
      case Primitive::Kind::Box:
        volume = 8.0 * p.box.half.prod();
        centre = p.box.centre;
        break;
    }
    sum += volume * centre;
    total += volume;
  }
  return total > 0.0 ? Vector3d(sum / total) : Vector3d::Zero();
}

cv::Rect2d ktpBox(const Vector3d& top, const Vector3d& bottom, const Intrinsics& in, bool clip) {
  constexpr double kMinDepth = 1e-3;
  if (!(top.z() > kMinDepth) || !(bottom.z() > kMinDepth)) return {};
  const Eigen::Vector2d t = in.project(top);
  const Eigen::Vector2d b = in.project(bottom);
  const double height = b.y() - t.y();
  if (!(height > 0.0) || !std::isfinite(height)) return {};
  double x0 = t.x() - 0.25 * height, x1 = t.x() + 0.25 * height;
  double y0 = t.y(), y1 = b.y();
  if (clip) {
    x0 = std::clamp(x0, 0.0, double(in.width));
    x1 = std::clamp(x1, 0.0, double(in.width));
    y0 = std::clamp(y0, 0.0, double(in.height));
    y1 = std::clamp(y1, 0.0, double(in.height));
    if (x1 <= x0 || y1 <= y0) return {};
  }
  return {x0, y0, x1 - x0, y1 - y0};
}

cv::Rect2d ktpBoxWorld(const Vector3d& head_top_world, const Vector3d& floor_normal, double floor_height,
                       const Pose& T_world_camera, const Intrinsics& in, bool clip) {
  // The floor point below the head along the normal: the plane through (x, y, floor_height).
  const Vector3d on_floor(head_top_world.x(), head_top_world.y(), floor_height);
  const Vector3d n = floor_normal.normalized();
  const Vector3d below = head_top_world - n * n.dot(head_top_world - on_floor);
  const Pose T_camera_world = T_world_camera.inverse();
  return ktpBox(T_camera_world * head_top_world, T_camera_world * below, in, clip);
}

}  // namespace rgbd_people::sim
