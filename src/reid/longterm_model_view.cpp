// Long-term re-identification: the colours of the body links and pictures of body models (thesis
// 4.2.3, Figs. 4.10-4.11: "models can be saved, loaded and viewed"; the files: pipeline/body_model_files.h).
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "rgbd_people/core/error.h"
#include "rgbd_people/reid/longterm.h"

namespace rgbd_people::reid {

cv::Vec3b bodyLinkColor(JointSet set, int link) {
  const int n = int(bodyLinks(set).size());
  if (link < 0 || link >= n) return {128, 128, 128};
  // Hues spread by the golden ratio: neighbouring links get distinct colours.
  const double h = std::fmod(0.07 + 0.61803398875 * link, 1.0) * 180.0;
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(h, 200, 240)), bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  return bgr.at<cv::Vec3b>(0, 0);
}

cv::Mat renderBodyModel(const BodyModel& model, int size) {
  if (model.points.empty()) throw Error("reid::renderBodyModel", "the model has no point");
  if (model.labels.size() != model.points.size()) throw Error("reid::renderBodyModel", "points and labels differ in number");
  if (size < 32 || size > 8192) throw Error("reid::renderBodyModel", "the view size must be in [32, 8192] pixels");
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max()), hi = -lo;
  for (const Eigen::Vector3f& p : model.points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const Eigen::Vector3f centre = 0.5f * (lo + hi);
  const float extent = std::max({hi.x() - lo.x(), hi.y() - lo.y(), hi.z() - lo.z(), 0.05f});
  const double scale = 0.88 * size / extent;  // pixels per metre, the same in every view
  const int radius = std::max(1, int(std::lround(0.006 * scale)));
  // Views of the standard frame (x the person's left, y up, z forward): image right and depth
  // (larger = nearer the viewer) per view.
  struct View {
    const char* name;
    Eigen::Vector3f right, towards;
  };
  const View views[3] = {{"front", {1, 0, 0}, {0, 0, 1}}, {"left side", {0, 0, -1}, {1, 0, 0}}, {"back", {-1, 0, 0}, {0, 0, -1}}};
  cv::Mat out(size, 3 * size, CV_8UC3, cv::Scalar(40, 40, 40));
  for (int v = 0; v < 3; ++v) {
    cv::Mat panel = out(cv::Rect(v * size, 0, size, size));
    cv::Mat depth(size, size, CV_32F, cv::Scalar(-std::numeric_limits<float>::infinity()));
    const float dmin = -0.5f * extent, dmax = 0.5f * extent;
    for (std::size_t i = 0; i < model.points.size(); ++i) {
      const Eigen::Vector3f q = model.points[i] - centre;
      if (!q.allFinite()) continue;
      const int u = int(std::lround(0.5 * size + scale * views[v].right.dot(q)));
      const int r = int(std::lround(0.5 * size - scale * q.y()));
      const float d = views[v].towards.dot(q);
      const double shade = 0.35 + 0.65 * std::clamp((d - dmin) / (dmax - dmin), 0.0f, 1.0f);
      const cv::Vec3b c = bodyLinkColor(model.set, model.labels[i]);
      const cv::Vec3b shaded(std::uint8_t(c[0] * shade), std::uint8_t(c[1] * shade), std::uint8_t(c[2] * shade));
      for (int y = std::max(0, r - radius); y <= std::min(size - 1, r + radius); ++y)
        for (int x = std::max(0, u - radius); x <= std::min(size - 1, u + radius); ++x) {
          if ((x - u) * (x - u) + (y - r) * (y - r) > radius * radius || depth.at<float>(y, x) >= d) continue;
          depth.at<float>(y, x) = d;
          panel.at<cv::Vec3b>(y, x) = shaded;
        }
    }
    cv::putText(panel, views[v].name, {8, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(230, 230, 230), 1, cv::LINE_AA);
  }
  cv::putText(out, std::string(toString(model.set)) + ", " + std::to_string(model.points.size()) + " points",
              {8, size - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(200, 200, 200), 1, cv::LINE_AA);
  return out;
}

}  // namespace rgbd_people::reid
