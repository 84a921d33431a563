#include "demo_scene.h"

#include <array>
#include <cmath>
#include <limits>

namespace rgbd_people::cli {

namespace {

constexpr double kCameraHeight = 1.1;   // metres above the floor
constexpr double kCameraTilt = 0.12;    // radians, looking down
constexpr double kFramePeriod = 1.0 / 30.0;

struct Walker {
  int id;
  double x0, y0, vx, vy;  // world start position (m) and velocity (m/s)
  double height, radius;
  cv::Vec3b shirt, trousers;
};

const std::array<Walker, 3>& walkers() {
  static const std::array<Walker, 3> w = {{{1, 3.0, 1.6, 0.0, -0.6, 1.78, 0.19, {40, 40, 200}, {90, 60, 30}},
                                           {2, 4.5, -1.8, 0.1, 0.5, 1.64, 0.17, {200, 120, 40}, {40, 40, 40}},
                                           {3, 2.2, -0.4, 0.35, 0.05, 1.86, 0.2, {60, 170, 60}, {120, 120, 120}}}};
  return w;
}

Pose cameraPose() {  // T_world_camera: at (0, 0, h), looking along world +x, tilted down
  const double c = std::cos(kCameraTilt), s = std::sin(kCameraTilt);
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(0, -1, 0);  // optical x (right)
  R.col(2) = Eigen::Vector3d(c, 0, -s);  // optical z (forward)
  R.col(1) = R.col(2).cross(R.col(0));   // optical y (down)
  Pose T = Pose::Identity();
  T.linear() = R;
  T.translation() = Eigen::Vector3d(0, 0, kCameraHeight);
  return T;
}

// Nearest positive ray parameter for a vertical cylinder (axis through (cx, cy), z in [z0, z1]).
double hitCylinder(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double cx, double cy, double r, double z0,
                   double z1) {
  const double ox = o.x() - cx, oy = o.y() - cy;
  const double a = d.x() * d.x() + d.y() * d.y(), b = 2 * (ox * d.x() + oy * d.y()), c = ox * ox + oy * oy - r * r;
  const double disc = b * b - 4 * a * c;
  if (a < 1e-12 || disc < 0) return -1;
  const double t = (-b - std::sqrt(disc)) / (2 * a);
  if (t <= 0) return -1;
  const double z = o.z() + t * d.z();
  return z >= z0 && z <= z1 ? t : -1;
}

double hitSphere(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& c, double r) {
  const Eigen::Vector3d oc = o - c;
  const double a = d.squaredNorm(), b = 2 * oc.dot(d), cc = oc.squaredNorm() - r * r;
  const double disc = b * b - 4 * a * cc;
  if (disc < 0) return -1;
  const double t = (-b - std::sqrt(disc)) / (2 * a);
  return t > 0 ? t : -1;
}

}  // namespace

DemoFrame renderDemoFrame(std::int64_t index) {
  const Intrinsics k = Intrinsics::kinectV1();
  const Pose T_wc = cameraPose();
  const Eigen::Matrix3d R = T_wc.rotation();
  const Eigen::Vector3d o = T_wc.translation();
  const double t_now = index * kFramePeriod;

  DemoFrame out;
  Frame& f = out.frame;
  f.index = index;
  f.stamp = t_now;
  f.source = "demo scene frame " + std::to_string(index);
  f.depth_intrinsics = f.color_intrinsics = k;
  f.sensor_pose = T_wc;
  f.odometry = Pose::Identity();
  f.depth.create(k.height, k.width, CV_32FC1);
  f.color.create(k.height, k.width, CV_8UC3);
  out.person_mask = cv::Mat::zeros(k.height, k.width, CV_16UC1);

  struct Placed {
    const Walker* w;
    Eigen::Vector2d xy;
  };
  std::vector<Placed> people;
  for (const Walker& w : walkers()) people.push_back({&w, {w.x0 + w.vx * t_now, w.y0 + w.vy * t_now}});
  std::vector<std::size_t> visible(people.size(), 0), total(people.size(), 0);

  const Eigen::Vector3d light = Eigen::Vector3d(-0.4, 0.3, 1.0).normalized();
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const Eigen::Vector3d ray_c((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);  // z = 1: t is the depth
      const Eigen::Vector3d d = R * ray_c;
      double best = std::numeric_limits<double>::infinity();
      Eigen::Vector3d normal(0, 0, 1);
      cv::Vec3b colour(0, 0, 0);
      int who = 0;
      auto consider = [&](double t, const Eigen::Vector3d& n, const cv::Vec3b& c, int id) {
        if (t > 0 && t < best) best = t, normal = n, colour = c, who = id;
      };
      if (d.z() < -1e-9) {  // floor z = 0, a checker of 0.5 m tiles
        const double t = -o.z() / d.z();
        const Eigen::Vector3d p = o + t * d;
        const bool dark = (static_cast<int>(std::floor(p.x() * 2)) + static_cast<int>(std::floor(p.y() * 2))) & 1;
        consider(t, {0, 0, 1}, dark ? cv::Vec3b(90, 100, 110) : cv::Vec3b(150, 160, 170), 0);
      }
      if (d.x() > 1e-9) consider((7.0 - o.x()) / d.x(), {-1, 0, 0}, {170, 200, 215}, 0);   // back wall
      if (d.y() > 1e-9) consider((3.0 - o.y()) / d.y(), {0, -1, 0}, {150, 185, 200}, 0);   // left wall
      if (d.y() < -1e-9) consider((-3.0 - o.y()) / d.y(), {0, 1, 0}, {150, 185, 200}, 0);  // right wall
      for (std::size_t i = 0; i < people.size(); ++i) {
        const Walker& w = *people[i].w;
        const Eigen::Vector2d& c = people[i].xy;
        const double head_r = 0.11, neck = w.height - 2 * head_r;
        bool hit_any = false;
        const double tb = hitCylinder(o, d, c.x(), c.y(), w.radius, 0.0, neck);
        if (tb > 0) {
          const Eigen::Vector3d p = o + tb * d;
          const Eigen::Vector3d n = Eigen::Vector3d(p.x() - c.x(), p.y() - c.y(), 0).normalized();
          consider(tb, n, p.z() > 0.48 * w.height ? w.shirt : w.trousers, w.id);
          hit_any = true;
        }
        const Eigen::Vector3d hc(c.x(), c.y(), w.height - head_r);
        const double th = hitSphere(o, d, hc, head_r);
        if (th > 0) {
          const Eigen::Vector3d p = o + th * d;
          consider(th, (p - hc).normalized(), p.z() > w.height - 0.6 * head_r ? cv::Vec3b(30, 40, 60)
                                                                               : cv::Vec3b(120, 160, 210), w.id);
          hit_any = true;
        }
        total[i] += hit_any;
      }
      const bool in_range = std::isfinite(best) && best >= 0.5 && best <= 8.0;  // Kinect v1 working range
      f.depth.at<float>(v, u) = in_range ? static_cast<float>(best) : std::numeric_limits<float>::quiet_NaN();
      const double shade = 0.55 + 0.45 * std::max(0.0, normal.dot(light));
      f.color.at<cv::Vec3b>(v, u) = cv::Vec3b(cv::saturate_cast<uchar>(colour[0] * shade),
                                              cv::saturate_cast<uchar>(colour[1] * shade),
                                              cv::saturate_cast<uchar>(colour[2] * shade));
      if (who > 0 && in_range) {
        out.person_mask.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(who);
        for (std::size_t i = 0; i < people.size(); ++i) visible[i] += people[i].w->id == who;
      }
    }
  }

  // Ground truth in the KTP convention: box from the head top to the feet, half as wide as tall,
  // centred on the head, clipped to the image.
  const Pose T_cw = T_wc.inverse();
  out.truth.index = index;
  out.truth.stamp = t_now;
  out.truth.person_mask = "";  // set by the writer
  for (std::size_t i = 0; i < people.size(); ++i) {
    const Walker& w = *people[i].w;
    PersonTruth p;
    p.id = w.id;
    p.height = w.height;
    p.head_world = {people[i].xy.x(), people[i].xy.y(), w.height};
    p.centroid_world = {people[i].xy.x(), people[i].xy.y(), w.height / 2};
    p.head_camera = T_cw * p.head_world;
    p.centroid_camera = T_cw * p.centroid_world;
    const Eigen::Vector3d feet_camera = T_cw * Eigen::Vector3d(people[i].xy.x(), people[i].xy.y(), 0.0);
    if (p.head_camera.z() <= 0.1 || feet_camera.z() <= 0.1 || total[i] == 0) continue;  // not in view
    const Eigen::Vector2d top = k.project(p.head_camera), bottom = k.project(feet_camera);
    const double h = bottom.y() - top.y(), w_px = h / 2;
    cv::Rect2d box(top.x() - w_px / 2, top.y(), w_px, h);
    box &= cv::Rect2d(0, 0, k.width, k.height);
    if (box.area() <= 0) continue;
    p.box = box;
    p.visible_fraction = static_cast<double>(visible[i]) / total[i];
    p.occluded = p.visible_fraction < 0.95;
    out.truth.persons.push_back(p);
  }
  return out;
}

}  // namespace rgbd_people::cli
