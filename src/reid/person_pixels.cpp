// Pixel relations of a PersonView (private, see person_pixels.h).
#include "person_pixels.h"

#include "rgbd_people/core/error.h"

namespace rgbd_people::reid::person_px {

namespace {
std::string sourceOf(const PersonView& view) { return view.frame.source.empty() ? "reid" : view.frame.source; }
}  // namespace

void checkColourView(const PersonView& view, const std::string& method) {
  const std::string src = sourceOf(view);
  if (view.frame.color.empty()) throw Error(src, "reid method " + method + " needs the colour image");
  if (view.frame.color.type() != CV_8UC3) throw Error(src, "reid method " + method + ": colour image is not CV_8UC3");
  if (view.mask.empty() || view.mask.type() != CV_8UC1)
    throw Error(src, "reid method " + method + ": person mask missing or not CV_8UC1");
  const cv::Size want = view.frame.depth.empty() ? view.frame.color.size() : view.frame.depth.size();
  if (view.mask.size() != want)
    throw Error(src, "reid method " + method + ": person mask is " + std::to_string(view.mask.cols) + "x" +
                         std::to_string(view.mask.rows) + " but the " +
                         (view.frame.depth.empty() ? "colour" : "depth") + " image is " +
                         std::to_string(want.width) + "x" + std::to_string(want.height));
}

void checkDepthView(const PersonView& view, const std::string& method) {
  const std::string src = sourceOf(view);
  if (view.frame.depth.empty() && view.frame.points.empty())
    throw Error(src, "reid method " + method + " needs the depth image");
  if (!view.frame.depth.empty() && view.frame.depth.type() != CV_32FC1)
    throw Error(src, "reid method " + method + ": depth image is not CV_32FC1");
  if (!view.frame.points.empty() && view.frame.points.type() != CV_32FC3)
    throw Error(src, "reid method " + method + ": organized cloud is not CV_32FC3");
  const cv::Size want = view.frame.points.empty() ? view.frame.depth.size() : view.frame.points.size();
  if (view.mask.empty() || view.mask.type() != CV_8UC1 || view.mask.size() != want)
    throw Error(src, "reid method " + method + ": person mask missing, not CV_8UC1 or not the depth image's size");
  if (view.frame.points.empty() && !view.frame.depth_intrinsics.valid())
    throw Error(src, "reid method " + method + ": depth intrinsics are invalid");
}

bool onMask(const PersonView& view, cv::Point2f colour_px, int tolerance) {
  const cv::Mat& m = view.mask;
  const cv::Size c = view.frame.color.empty() ? m.size() : view.frame.color.size();
  const cv::Point p = mapPixel(colour_px, c.width, c.height, m.cols, m.rows);
  for (int y = std::max(0, p.y - tolerance); y <= std::min(m.rows - 1, p.y + tolerance); ++y) {
    const auto* row = m.ptr<std::uint8_t>(y);
    for (int x = std::max(0, p.x - tolerance); x <= std::min(m.cols - 1, p.x + tolerance); ++x)
      if (row[x]) return true;
  }
  return false;
}

Signature emptySignature(const PersonView& view, const std::string& method, Metric metric, bool per_joint) {
  Signature s;
  s.method = method;
  s.metric = metric;
  s.per_joint = per_joint;
  s.set = view.skeleton.jointSet();
  s.person = view.person;
  s.sequence = view.sequence;
  s.frame = view.frame.index;
  s.stamp = view.frame.stamp;
  if (per_joint) {
    s.state.reserve(view.skeleton.size());
    for (const Joint& j : view.skeleton.joints()) s.state.push_back(j.state);
  }
  return s;
}

}  // namespace rgbd_people::reid::person_px
