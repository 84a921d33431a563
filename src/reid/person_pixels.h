// Private (helper B's methods: surf, the 3D descriptors, the baselines): how a PersonView's colour
// image, its mask (depth-image grid) and its depth relate, pixel by pixel.
#pragma once

#include <algorithm>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "rgbd_people/reid/signature.h"

namespace rgbd_people::reid::person_px {

/// Throws Error when the view cannot serve a colour-based method: colour missing or not CV_8UC3,
/// mask missing or not CV_8UC1, mask size different from the depth image's (or from the colour
/// image's when the view has no depth).
void checkColourView(const PersonView& view, const std::string& method);
/// Throws Error when the view cannot serve a depth-based method (mask and depth/points of one size,
/// depth intrinsics valid).
void checkDepthView(const PersonView& view, const std::string& method);

/// Pixel of grid b (width wb, height hb) under pixel p of grid a (wa x ha): both images cover the same
/// field of view (registered), pixel centres map as u_b = (u_a + 0.5) wb / wa - 0.5 (Intrinsics::resized),
/// rounded and clamped into the grid.
inline cv::Point mapPixel(cv::Point2f p, int wa, int ha, int wb, int hb) {
  const float u = (p.x + 0.5f) * float(wb) / float(wa) - 0.5f;
  const float v = (p.y + 0.5f) * float(hb) / float(ha) - 0.5f;
  return {std::min(wb - 1, std::max(0, cvRound(u))), std::min(hb - 1, std::max(0, cvRound(v)))};
}

/// True when a mask pixel lies within `tolerance` mask pixels (Chebyshev) of the mask pixel under
/// colour pixel `colour_px` (a joint on the person's silhouette edge still counts).
bool onMask(const PersonView& view, cv::Point2f colour_px, int tolerance = 2);

/// Calls f(u, v, p) for every mask pixel (u, v) whose 3D point p (Frame::pointAt: organized cloud or
/// depth + depth intrinsics, camera frame) is finite and in front of the camera.
template <class F>
void forEachPersonPoint(const PersonView& view, F&& f) {
  const cv::Mat& m = view.mask;
  const cv::Rect box = cv::boundingRect(m);
  for (int v = box.y; v < box.y + box.height; ++v) {
    const auto* mrow = m.ptr<std::uint8_t>(v);
    for (int u = box.x; u < box.x + box.width; ++u) {
      if (!mrow[u]) continue;
      const Eigen::Vector3f p = view.frame.pointAt(u, v);
      if (p.allFinite() && p.z() > 0) f(u, v, p);
    }
  }
}

/// A signature with the view's person/sequence/frame/stamp and the method's name and metric filled in.
Signature emptySignature(const PersonView& view, const std::string& method, Metric metric, bool per_joint);

}  // namespace rgbd_people::reid::person_px
