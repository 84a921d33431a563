#include "rgbd_people/core/frame.h"

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>

#include "rgbd_people/core/error.h"

namespace rgbd_people {

namespace {
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
std::string sizeText(const cv::Mat& m) { return std::to_string(m.cols) + "x" + std::to_string(m.rows); }
}  // namespace

std::size_t Frame::validDepthCount() const {
  if (depth.empty()) return 0;
  std::size_t n = 0;
  for (int v = 0; v < depth.rows; ++v) {
    const float* row = depth.ptr<float>(v);
    for (int u = 0; u < depth.cols; ++u)
      if (std::isfinite(row[u]) && row[u] > 0.f) ++n;
  }
  return n;
}

void Frame::validate() const {
  const std::string& src = source.empty() ? std::string("frame ") + std::to_string(index) : source;
  if (color.empty() && depth.empty() && points.empty()) throw Error(src, "frame holds no colour, depth or points");
  if (!color.empty()) {
    if (color.type() != CV_8UC3) throw Error(src, "colour image must be 8-bit 3-channel BGR");
    color_intrinsics.validate(src + " (colour intrinsics)");
    if (color_intrinsics.width != color.cols || color_intrinsics.height != color.rows)
      throw Error(src, "colour intrinsics are for " + std::to_string(color_intrinsics.width) + "x" +
                           std::to_string(color_intrinsics.height) + " but the image is " + sizeText(color));
  }
  if (!depth.empty()) {
    if (depth.type() != CV_32FC1) throw Error(src, "depth image must be 32-bit float metres");
    depth_intrinsics.validate(src + " (depth intrinsics)");
    if (depth_intrinsics.width != depth.cols || depth_intrinsics.height != depth.rows)
      throw Error(src, "depth intrinsics are for " + std::to_string(depth_intrinsics.width) + "x" +
                           std::to_string(depth_intrinsics.height) + " but the depth image is " + sizeText(depth));
  }
  if (!points.empty()) {
    if (points.type() != CV_32FC3) throw Error(src, "organized cloud must be CV_32FC3");
    if (!depth.empty() && points.size() != depth.size())
      throw Error(src, "organized cloud " + sizeText(points) + " and depth " + sizeText(depth) + " differ in size");
  }
  if (!std::isfinite(stamp)) throw Error(src, "time stamp is not finite");
}

Eigen::Vector3f Frame::pointAt(int u, int v) const {
  if (!points.empty()) {
    if (u < 0 || v < 0 || u >= points.cols || v >= points.rows) return Eigen::Vector3f::Constant(kNaN);
    const cv::Vec3f& p = points.at<cv::Vec3f>(v, u);
    return {p[0], p[1], p[2]};
  }
  if (depth.empty() || u < 0 || v < 0 || u >= depth.cols || v >= depth.rows) return Eigen::Vector3f::Constant(kNaN);
  const float z = depth.at<float>(v, u);
  if (!std::isfinite(z) || z <= 0.f) return Eigen::Vector3f::Constant(kNaN);
  return depth_intrinsics.backproject(u, v, z).cast<float>();
}

cv::Mat depthToPoints(const cv::Mat& depth, const Intrinsics& k) {
  if (depth.type() != CV_32FC1) throw Error("depthToPoints", "depth image must be CV_32FC1 metres");
  cv::Mat points(depth.size(), CV_32FC3);
  for (int v = 0; v < depth.rows; ++v) {
    const float* d = depth.ptr<float>(v);
    cv::Vec3f* p = points.ptr<cv::Vec3f>(v);
    for (int u = 0; u < depth.cols; ++u) {
      const float z = d[u];
      if (std::isfinite(z) && z > 0.f)
        p[u] = cv::Vec3f(static_cast<float>((u - k.cx) * z / k.fx), static_cast<float>((v - k.cy) * z / k.fy), z);
      else
        p[u] = cv::Vec3f(kNaN, kNaN, kNaN);
    }
  }
  return points;
}

Intrinsics estimateIntrinsicsFromPoints(const cv::Mat& points, const std::string& source) {
  if (points.type() != CV_32FC3) throw Error(source, "organized cloud must be CV_32FC3");
  // Two independent 1D least-squares fits: u = fx * (x/z) + cx and v = fy * (y/z) + cy.
  Eigen::Matrix2d Au = Eigen::Matrix2d::Zero(), Av = Eigen::Matrix2d::Zero();
  Eigen::Vector2d bu = Eigen::Vector2d::Zero(), bv = Eigen::Vector2d::Zero();
  std::size_t n = 0;
  for (int v = 0; v < points.rows; ++v) {
    const cv::Vec3f* row = points.ptr<cv::Vec3f>(v);
    for (int u = 0; u < points.cols; ++u) {
      const cv::Vec3f& p = row[u];
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]) || p[2] <= 0.f) continue;
      const double a = p[0] / p[2], b = p[1] / p[2];
      Au(0, 0) += a * a; Au(0, 1) += a; Au(1, 1) += 1; bu(0) += a * u; bu(1) += u;
      Av(0, 0) += b * b; Av(0, 1) += b; Av(1, 1) += 1; bv(0) += b * v; bv(1) += v;
      ++n;
    }
  }
  if (n < 100) throw Error(source, "too few valid points (" + std::to_string(n) + ") to estimate intrinsics");
  Au(1, 0) = Au(0, 1);
  Av(1, 0) = Av(0, 1);
  const Eigen::Vector2d su = Au.ldlt().solve(bu), sv = Av.ldlt().solve(bv);
  Intrinsics k{su(0), sv(0), su(1), sv(1), points.cols, points.rows};
  if (!k.valid()) throw Error(source, "the organized cloud is not a pinhole projection (no valid intrinsics fit)");
  return k;
}

}  // namespace rgbd_people
