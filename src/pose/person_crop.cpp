// Person crops for the skeletal tracker (include/rgbd_people/pose/person_crop.h).
#include "rgbd_people/pose/person_crop.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <opencv2/imgproc.hpp>

#include "rgbd_people/core/error.h"

namespace rgbd_people::pose {

Eigen::Vector3f PersonCrop::pointAt(int x, int y) const {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  if (depth.empty() || x < 0 || y < 0 || x >= depth.cols || y >= depth.rows || !mask.at<std::uint8_t>(y, x))
    return {nan, nan, nan};
  const double z = depth.at<float>(y, x);
  return intrinsics.backproject(x, y, z).cast<float>();
}

namespace {

// Source pixel under crop pixel (x, y): pixel centres map through the scale (Intrinsics::resized).
inline int sourceIndex(int crop, int origin, double scale, int limit) {
  const int s = origin + static_cast<int>(std::lround((crop + 0.5) / scale - 0.5));
  return std::min(limit - 1, std::max(0, s));
}

}  // namespace

cv::Point PersonCrop::sourcePixel(int x, int y, const cv::Size& source_size) const {
  return {sourceIndex(x - margin, source_box.x, scale, source_size.width),
          sourceIndex(y - margin, source_box.y, scale, source_size.height)};
}

PersonCrop makePersonCrop(const cv::Mat& depth, const cv::Mat& mask, const Intrinsics& intrinsics,
                          const SkeletonOptions& options, const std::string& source, int margin_px) {
  if (depth.empty() || depth.type() != CV_32FC1)
    throw Error(source, "depth must be a non-empty CV_32FC1 image");
  if (mask.type() != CV_8UC1 || mask.size() != depth.size())
    throw Error(source, "person mask must be CV_8UC1 of the depth image's size (" + std::to_string(depth.cols) + "x" +
                            std::to_string(depth.rows) + ")");
  if (!(intrinsics.fx > 0) || !(intrinsics.fy > 0) || !std::isfinite(intrinsics.cx) || !std::isfinite(intrinsics.cy))
    throw Error(source, "depth intrinsics are zero or not finite");
  if (!(options.focal_px > 0) || !std::isfinite(options.focal_px))
    throw Error("skeleton", "focal_px: must be > 0");
  if (margin_px < 0) throw Error(source, "crop margin must be >= 0");

  PersonCrop crop;
  // Only pixels that are the person's and hold a valid depth count.
  cv::Mat valid(mask.size(), CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < mask.rows; ++v) {
    const auto* m = mask.ptr<std::uint8_t>(v);
    const auto* d = depth.ptr<float>(v);
    auto* o = valid.ptr<std::uint8_t>(v);
    for (int u = 0; u < mask.cols; ++u) o[u] = (m[u] && std::isfinite(d[u]) && d[u] > 0) ? 255 : 0;
  }
  const cv::Rect box = cv::boundingRect(valid);
  if (box.area() == 0) return crop;

  const double scale = options.focal_px / (0.5 * (intrinsics.fx + intrinsics.fy));
  crop.scale = scale;
  crop.source_box = box;
  crop.margin = margin_px;
  const int w = std::max(1, static_cast<int>(std::lround(box.width * scale))) + 2 * margin_px;
  const int h = std::max(1, static_cast<int>(std::lround(box.height * scale))) + 2 * margin_px;
  const float background = static_cast<float>(options.background_depth);
  crop.depth.create(h, w, CV_32FC1);
  crop.mask.create(h, w, CV_8UC1);
  const int inner_w = w - 2 * margin_px, inner_h = h - 2 * margin_px;
  for (int y = 0; y < h; ++y) {
    auto* cd = crop.depth.ptr<float>(y);
    auto* cm = crop.mask.ptr<std::uint8_t>(y);
    const int yy = y - margin_px;
    for (int x = 0; x < w; ++x) {
      const int xx = x - margin_px;
      cd[x] = background;
      cm[x] = 0;
      if (xx < 0 || yy < 0 || xx >= inner_w || yy >= inner_h) continue;
      const int su = sourceIndex(xx, box.x, scale, depth.cols);
      const int sv = sourceIndex(yy, box.y, scale, depth.rows);
      if (valid.at<std::uint8_t>(sv, su)) {
        cd[x] = depth.at<float>(sv, su);
        cm[x] = 255;
      }
    }
  }
  // Crop intrinsics: a source pixel centre u maps to x = (u - box.x + 0.5) scale - 0.5 + margin.
  crop.intrinsics = intrinsics;
  crop.intrinsics.width = w;
  crop.intrinsics.height = h;
  crop.intrinsics.fx = intrinsics.fx * scale;
  crop.intrinsics.fy = intrinsics.fy * scale;
  crop.intrinsics.cx = (intrinsics.cx - box.x + 0.5) * scale - 0.5 + margin_px;
  crop.intrinsics.cy = (intrinsics.cy - box.y + 0.5) * scale - 0.5 + margin_px;
  return crop;
}

cv::Mat cropLabels(const cv::Mat& labels, const PersonCrop& crop) {
  if (crop.depth.empty()) return {};
  if (labels.empty() || labels.type() != CV_8UC1) throw Error("person crop", "labels must be a CV_8UC1 image");
  cv::Mat out(crop.depth.size(), CV_8UC1, cv::Scalar(255));
  for (int y = 0; y < out.rows; ++y) {
    const auto* m = crop.mask.ptr<std::uint8_t>(y);
    auto* o = out.ptr<std::uint8_t>(y);
    for (int x = 0; x < out.cols; ++x) {
      if (!m[x]) continue;
      const cv::Point s = crop.sourcePixel(x, y, labels.size());
      o[x] = labels.at<std::uint8_t>(s.y, s.x);
    }
  }
  return out;
}

}  // namespace rgbd_people::pose
