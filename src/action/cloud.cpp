// Person clouds and the voxel grid (thesis 5.2.1; docs/actions.md).
#include "rgbd_people/action/cloud.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>

#include "rgbd_people/core/error.h"

namespace rgbd_people::action {

void validateCloud(const ColoredCloud& cloud, const std::string& source) {
  require(cloud.xyz.size() == cloud.bgr.size(), source,
          "cloud has " + std::to_string(cloud.xyz.size()) + " points but " + std::to_string(cloud.bgr.size()) +
              " colours");
  require(std::isfinite(cloud.stamp), source, "cloud stamp is not finite");
  for (std::size_t i = 0; i < cloud.xyz.size(); ++i)
    require(cloud.xyz[i].allFinite(), source, "cloud point " + std::to_string(i) + " is not finite");
}

ColoredCloud personCloud(const Frame& frame, const cv::Mat& mask) {
  const std::string src = frame.source.empty() ? "person cloud" : frame.source;
  require(frame.hasDepth() || frame.hasPoints(), src, "frame has neither depth nor points");
  const cv::Size grid = frame.hasPoints() ? frame.points.size() : frame.depth.size();
  require(mask.type() == CV_8UC1, src, "person mask must be CV_8UC1");
  require(mask.size() == grid, src,
          "person mask is " + std::to_string(mask.cols) + "x" + std::to_string(mask.rows) + " but the depth is " +
              std::to_string(grid.width) + "x" + std::to_string(grid.height));
  require(std::isfinite(frame.stamp), src, "frame stamp is not finite");
  if (!frame.hasPoints()) {
    require(frame.depth.type() == CV_32FC1, src, "depth must be CV_32FC1");
    frame.depth_intrinsics.validate(src);
  } else {
    require(frame.points.type() == CV_32FC3, src, "points must be CV_32FC3");
  }
  const bool color = frame.hasColor();
  if (color) require(frame.color.type() == CV_8UC3, src, "colour must be CV_8UC3");
  const bool same = color && frame.color.size() == grid;
  const bool own_intrinsics = color && !same && frame.color_intrinsics.valid() &&
                              frame.color_intrinsics.width == frame.color.cols &&
                              frame.color_intrinsics.height == frame.color.rows;
  const double sx = color ? double(frame.color.cols) / grid.width : 1.0;
  const double sy = color ? double(frame.color.rows) / grid.height : 1.0;

  ColoredCloud out;
  out.stamp = frame.stamp;
  for (int v = 0; v < grid.height; ++v) {
    const std::uint8_t* m = mask.ptr<std::uint8_t>(v);
    for (int u = 0; u < grid.width; ++u) {
      if (!m[u]) continue;
      const Eigen::Vector3f p = frame.pointAt(u, v);
      if (!p.allFinite() || !(p.z() > 0)) continue;
      cv::Vec3b c(128, 128, 128);
      if (same) {
        c = frame.color.at<cv::Vec3b>(v, u);
      } else if (color) {
        int cu, cv_;
        if (own_intrinsics) {
          const Eigen::Vector2d px = frame.color_intrinsics.project(p.cast<double>());
          cu = int(std::lround(px.x()));
          cv_ = int(std::lround(px.y()));
        } else {
          cu = int(std::floor((u + 0.5) * sx));
          cv_ = int(std::floor((v + 0.5) * sy));
        }
        if (cu < 0 || cv_ < 0 || cu >= frame.color.cols || cv_ >= frame.color.rows) continue;
        c = frame.color.at<cv::Vec3b>(cv_, cu);
      }
      out.xyz.push_back(p);
      out.bgr.push_back(c);
    }
  }
  return out;
}

ColoredCloud voxelize(const ColoredCloud& cloud, double voxel_size) {
  require(std::isfinite(voxel_size) && voxel_size > 0, "voxelize", "voxel size must be > 0");
  validateCloud(cloud, "voxelize");
  const std::size_t n = cloud.size();
  struct Key {
    std::int32_t x, y, z;
  };
  std::vector<Key> keys(n);
  const double lim = double(std::numeric_limits<std::int32_t>::max()) - 1;
  for (std::size_t i = 0; i < n; ++i) {
    const double kx = std::floor(cloud.xyz[i].x() / voxel_size), ky = std::floor(cloud.xyz[i].y() / voxel_size),
                 kz = std::floor(cloud.xyz[i].z() / voxel_size);
    require(std::abs(kx) < lim && std::abs(ky) < lim && std::abs(kz) < lim, "voxelize",
            "point " + std::to_string(i) + " is too far for the voxel size");
    keys[i] = {std::int32_t(kx), std::int32_t(ky), std::int32_t(kz)};
  }
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  auto less = [&](std::uint32_t a, std::uint32_t b) {
    const Key &ka = keys[a], &kb = keys[b];
    if (ka.x != kb.x) return ka.x < kb.x;
    if (ka.y != kb.y) return ka.y < kb.y;
    if (ka.z != kb.z) return ka.z < kb.z;
    return a < b;
  };
  std::sort(order.begin(), order.end(), less);
  ColoredCloud out;
  out.stamp = cloud.stamp;
  for (std::size_t b = 0; b < n;) {
    std::size_t e = b + 1;
    const Key& k = keys[order[b]];
    while (e < n && keys[order[e]].x == k.x && keys[order[e]].y == k.y && keys[order[e]].z == k.z) ++e;
    Eigen::Vector3d s(0, 0, 0);
    double c[3] = {0, 0, 0};
    for (std::size_t j = b; j < e; ++j) {
      s += cloud.xyz[order[j]].cast<double>();
      for (int ch = 0; ch < 3; ++ch) c[ch] += cloud.bgr[order[j]][ch];
    }
    const double m = double(e - b);
    out.xyz.push_back((s / m).cast<float>());
    out.bgr.emplace_back(std::uint8_t(std::lround(c[0] / m)), std::uint8_t(std::lround(c[1] / m)),
                         std::uint8_t(std::lround(c[2] / m)));
    b = e;
  }
  return out;
}

Eigen::Vector3f cloudCentroid(const ColoredCloud& cloud) {
  require(!cloud.empty(), "cloud", "centroid of an empty cloud");
  Eigen::Vector3d s(0, 0, 0);
  for (const Eigen::Vector3f& p : cloud.xyz) s += p.cast<double>();
  return (s / double(cloud.size())).cast<float>();
}

}  // namespace rgbd_people::action
