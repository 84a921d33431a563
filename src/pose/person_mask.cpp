// The depth pixels of one detected person (include/rgbd_people/pose/person_mask.h,
// docs/skeleton.md "Person masks").
#include "rgbd_people/pose/person_mask.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "rgbd_people/core/error.h"

namespace rgbd_people::pose {
namespace {

// The person's head may be up to this much above the detector's height estimate (hair, a raised
// head; the detector's height is the top of the voxelized cluster), m.
constexpr double kHeadMargin = 0.15;
// The box is grown by this fraction of its width / height on each side (arms, feet in front of the
// floor point below the head).
constexpr double kBoxGrowth = 0.10;
// Neighbouring person pixels are connected when their depths differ by less than this at 2 m; the
// threshold grows with the square of the depth like the Kinect's depth step (thesis eq. 2.3).
constexpr double kDepthStep = 0.10;
constexpr double kDepthStepReference = 2.0;

inline double depthStep(double z) {
  const double r = std::max(1.0, z / kDepthStepReference);
  return kDepthStep * r * r;
}

}  // namespace

cv::Mat personMask(const Frame& frame, const Detection& detection, const GroundPlane& ground,
                   const SkeletonOptions& options) {
  const std::string& src = frame.source.empty() ? std::string("frame") : frame.source;
  const cv::Mat& grid = frame.hasPoints() ? frame.points : frame.depth;
  if (grid.empty()) throw Error(src, "person mask: the frame has no depth");
  if (frame.hasDepth() && frame.depth.type() != CV_32FC1) throw Error(src, "person mask: depth must be CV_32FC1 metres");
  if (frame.hasPoints() && frame.points.type() != CV_32FC3) throw Error(src, "person mask: points must be CV_32FC3");
  if (frame.hasPoints() && frame.hasDepth() && frame.points.size() != frame.depth.size())
    throw Error(src, "person mask: points and depth differ in size");
  if (!frame.hasPoints() && !frame.depth_intrinsics.valid())
    throw Error(src, "person mask: depth intrinsics are zero or not finite");
  if (frame.hasColor() && frame.color.empty()) throw Error(src, "person mask: empty colour image");
  if (!ground.valid()) throw Error(src, "person mask: no valid ground plane");
  if (!(options.mask_radius_m > 0) || !std::isfinite(options.mask_radius_m))
    throw Error("skeleton", "mask_radius_m: must be > 0");
  if (!std::isfinite(options.mask_floor_band_m) || options.mask_floor_band_m < 0)
    throw Error("skeleton", "mask_floor_band_m: must be >= 0");
  const cv::Rect2d& b = detection.box;
  if (!std::isfinite(b.x) || !std::isfinite(b.y) || !std::isfinite(b.width) || !std::isfinite(b.height))
    throw Error(src, "person mask: the detection's box is not finite");
  if (!detection.camera_xyz.allFinite()) throw Error(src, "person mask: the detection's position is not finite");
  if (!std::isfinite(detection.height) || detection.height <= 0)
    throw Error(src, "person mask: the detection's height must be > 0");

  const int W = grid.cols, H = grid.rows;
  cv::Mat mask(H, W, CV_8UC1, cv::Scalar(0));
  if (b.width <= 0 || b.height <= 0) return mask;

  // Box in depth pixels: colour and depth are registered (same field of view), so the box edges
  // scale with the resolutions. Without colour the detector's box is in depth pixels already.
  double sx = 1.0, sy = 1.0;
  if (frame.hasColor()) {
    sx = double(W) / frame.color.cols;
    sy = double(H) / frame.color.rows;
  }
  const double gx = kBoxGrowth * b.width, gy = kBoxGrowth * b.height;
  const double x0 = (b.x - gx) * sx, x1 = (b.x + b.width + gx) * sx;
  const double y0 = (b.y - gy) * sy, y1 = (b.y + b.height + gy) * sy;
  // Pixels whose centre (u, v) lies in [x0, x1) x [y0, y1) (pixel u covers [u - 0.5, u + 0.5)).
  const int u0 = std::max(0, int(std::ceil(x0 - 0.5))), u1 = std::min(W - 1, int(std::ceil(x1 - 0.5)) - 1);
  const int v0 = std::max(0, int(std::ceil(y0 - 0.5))), v1 = std::min(H - 1, int(std::ceil(y1 - 0.5)) - 1);
  if (u0 > u1 || v0 > v1) return mask;

  // Candidates: inside the box, within the radius on the floor, between the floor band and the head.
  const Eigen::Vector3d& n = ground.normal();
  const Eigen::Vector3d c = detection.camera_xyz;
  const double r2 = options.mask_radius_m * options.mask_radius_m;
  const double top = detection.height + kHeadMargin;
  const int bw = u1 - u0 + 1, bh = v1 - v0 + 1;
  std::vector<float> z(std::size_t(bw) * std::size_t(bh), 0.f);  // 0 = not a candidate
  for (int v = v0; v <= v1; ++v)
    for (int u = u0; u <= u1; ++u) {
      const Eigen::Vector3f pf = frame.pointAt(u, v);
      if (!pf.allFinite() || !(pf.z() > 0)) continue;
      const Eigen::Vector3d p = pf.cast<double>();
      const double h = ground.height(p);
      if (!(h > options.mask_floor_band_m) || !(h < top)) continue;
      const Eigen::Vector3d d = p - c;
      const Eigen::Vector3d horizontal = d - d.dot(n) * n;
      if (horizontal.squaredNorm() >= r2) continue;
      z[std::size_t(v - v0) * bw + std::size_t(u - u0)] = pf.z();
    }

  // Largest 8-connected component, neighbours connected when their depths are close.
  std::vector<int> label(z.size(), -1);
  std::vector<int> stack;
  int best_label = -1;
  std::size_t best_size = 0;
  int next_label = 0;
  for (std::size_t start = 0; start < z.size(); ++start) {
    if (z[start] <= 0.f || label[start] >= 0) continue;
    const int l = next_label++;
    std::size_t size = 0;
    label[start] = l;
    stack.assign(1, int(start));
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      ++size;
      const int x = i % bw, y = i / bw;
      const double step = depthStep(z[std::size_t(i)]);
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if ((dx == 0 && dy == 0) || nx < 0 || ny < 0 || nx >= bw || ny >= bh) continue;
          const std::size_t j = std::size_t(ny) * bw + std::size_t(nx);
          if (z[j] <= 0.f || label[j] >= 0 || std::abs(double(z[j]) - z[std::size_t(i)]) >= step) continue;
          label[j] = l;
          stack.push_back(int(j));
        }
    }
    if (size > best_size) {
      best_size = size;
      best_label = l;
    }
  }
  if (best_label < 0) return mask;
  for (int y = 0; y < bh; ++y) {
    auto* row = mask.ptr<std::uint8_t>(v0 + y);
    for (int x = 0; x < bw; ++x)
      if (label[std::size_t(y) * bw + std::size_t(x)] == best_label) row[u0 + x] = 255;
  }
  return mask;
}

}  // namespace rgbd_people::pose
