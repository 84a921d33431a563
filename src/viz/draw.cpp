// Drawing detections and tracks, colouring depth, writing PNGs.
#include "rgbd_people/viz/draw.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <vector>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "rgbd_people/core/error.h"
#include "rgbd_people/core/atomic_file.h"

namespace rgbd_people {
namespace {

/// Rounds a finite coordinate to int, clamped far outside any image (casting NaN or a huge double
/// to int is undefined).
int px(double v) { return static_cast<int>(std::lround(std::clamp(v, -1.0e6, 1.0e6))); }

bool finiteBox(const cv::Rect2d& b) {
  return std::isfinite(b.x) && std::isfinite(b.y) && std::isfinite(b.width) && std::isfinite(b.height);
}

void prepare(cv::Mat& image, const char* what) {
  if (image.empty()) throw Error("draw", std::string(what) + ": empty image");
  if (image.type() == CV_8UC1) {
    cv::Mat bgr;
    cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
    image = bgr;
  }
  if (image.type() != CV_8UC3) throw Error("draw", std::string(what) + ": expected a CV_8UC3 (BGR) or CV_8UC1 image");
}

void dashedLine(cv::Mat& img, cv::Point a, cv::Point b, const cv::Scalar& c, int thickness) {
  const double len = std::hypot(b.x - a.x, b.y - a.y);
  const double dash = 8.0;
  const int n = std::max(1, static_cast<int>(std::min(len / dash, 4000.0)));
  for (int i = 0; i < n; i += 2) {
    const double t0 = static_cast<double>(i) / n;
    const double t1 = std::min(1.0, static_cast<double>(i + 1) / n);
    cv::line(img, cv::Point(px(a.x + t0 * (b.x - a.x)), px(a.y + t0 * (b.y - a.y))),
             cv::Point(px(a.x + t1 * (b.x - a.x)), px(a.y + t1 * (b.y - a.y))), c, thickness, cv::LINE_AA);
  }
}

void drawBox(cv::Mat& img, const cv::Rect2d& b, const cv::Scalar& c, int thickness, bool dashed) {
  const cv::Point tl(px(b.x), px(b.y));
  const cv::Point br(px(b.x + b.width), px(b.y + b.height));
  if (!dashed) {
    cv::rectangle(img, tl, br, c, thickness, cv::LINE_8);
    return;
  }
  const cv::Point tr(br.x, tl.y), bl(tl.x, br.y);
  dashedLine(img, tl, tr, c, thickness);
  dashedLine(img, tr, br, c, thickness);
  dashedLine(img, br, bl, c, thickness);
  dashedLine(img, bl, tl, c, thickness);
}

/// Places labels: above the box, else inside its top, else below it, moved down (then up) until it
/// overlaps no label placed before; always inside the image.
class LabelPlacer {
 public:
  explicit LabelPlacer(const cv::Mat& img) : cols_(img.cols), rows_(img.rows) {}
  /// `bottom`: prefer the inside of the box's bottom edge (candidate labels), else above the box.
  cv::Rect place(const cv::Rect2d& b, cv::Size size, bool bottom = false) {
    const int w = std::min(size.width, cols_), h = std::min(size.height, rows_);
    const int x = std::clamp(px(b.x), 0, std::max(0, cols_ - w));
    const int top = px(b.y), bottom_y = px(b.y + b.height);
    cv::Rect best;
    bool found = false;
    const std::vector<int> preferred =
        bottom ? std::vector<int>{bottom_y - h - 1, top + 1} : std::vector<int>{top - h - 1, top + 1, bottom_y + 1};
    for (int y0 : preferred) {
      const int y = std::clamp(y0, 0, std::max(0, rows_ - h));
      for (int step = 0; step < 2 * rows_ / std::max(1, h) + 2 && !found; ++step) {
        // 0, +h, -h, +2h, -2h, ...: the nearest free slot around the preferred one
        const int k = (step + 1) / 2, sign = step % 2 ? 1 : -1;
        const int yy = y + sign * k * h;
        if (yy < 0 || yy + h > rows_) continue;
        const cv::Rect r(x, yy, w, h);
        if (std::none_of(placed_.begin(), placed_.end(), [&r](const cv::Rect& q) { return (q & r).area() > 0; })) {
          best = r;
          found = true;
        }
      }
      if (found) break;
    }
    if (!found) best = cv::Rect(x, std::clamp(top - h - 1, 0, std::max(0, rows_ - h)), w, h);
    placed_.push_back(best);
    return best;
  }

 private:
  int cols_, rows_;
  std::vector<cv::Rect> placed_;
};

double labelScale(const cv::Mat& img) { return std::clamp(img.rows / 960.0, 0.4, 1.0); }

/// A label on a filled background near the box, inside the image, not over an earlier label.
void drawLabel(cv::Mat& img, LabelPlacer& placer, const cv::Rect2d& b, const std::string& text, const cv::Scalar& c) {
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  const double scale = labelScale(img);
  int base = 0;
  const cv::Size ts = cv::getTextSize(text, font, scale, 1, &base);
  const cv::Rect r = placer.place(b, cv::Size(ts.width + 4, ts.height + base + 4));
  cv::rectangle(img, r, c, cv::FILLED);
  const double luma = 0.114 * c[0] + 0.587 * c[1] + 0.299 * c[2];
  const cv::Scalar ink = luma > 140 ? cv::Scalar(0, 0, 0) : cv::Scalar(255, 255, 255);
  cv::putText(img, text, cv::Point(r.x + 2, r.y + 2 + ts.height), font, scale, ink, 1, cv::LINE_AA);
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), f, v);
  return buf;
}

}  // namespace

cv::Scalar colorForId(int id) {
  if (id < 0) return {128, 128, 128};
  // Golden-ratio hue steps: consecutive ids are far apart on the colour wheel.
  const double hue = std::fmod(static_cast<double>(id) * 0.618033988749895, 1.0) * 180.0;
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(hue, 230, 215)), bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  const cv::Vec3b p = bgr.at<cv::Vec3b>(0, 0);
  return {static_cast<double>(p[0]), static_cast<double>(p[1]), static_cast<double>(p[2])};
}

cv::Scalar detectionColor(const Detection& detection) {
  return detection.has_image_confidence ? cv::Scalar(0, 200, 0) : cv::Scalar(0, 140, 255);
}

void drawDetections(cv::Mat& image, const DetectionFrame& frame) {
  prepare(image, "drawDetections");
  const int thick = std::max(1, image.rows / 240);
  LabelPlacer placer(image);
  for (const Detection& d : frame.detections) {
    if (!finiteBox(d.box)) continue;
    const cv::Scalar c = detectionColor(d);
    drawBox(image, d.box, c, thick, d.occluded);
    std::string label = std::isfinite(d.confidence) ? fmt("%.2f", d.confidence) : std::string("?");
    const double dist = d.camera_xyz.norm();
    if (std::isfinite(dist)) label += " " + fmt("%.1fm", dist);
    drawLabel(image, placer, d.box, label, c);
  }
}

namespace {
const cv::Scalar kCandidateGrey(150, 150, 150);
}

void drawRejectedCandidates(cv::Mat& image, const std::vector<Detection>& rejected) {
  prepare(image, "drawRejectedCandidates");
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  const double scale = labelScale(image) * 0.8;
  LabelPlacer placer(image);
  for (const Detection& d : rejected) {
    if (!finiteBox(d.box)) continue;
    drawBox(image, d.box, kCandidateGrey, 1, true);
    const std::string text = std::isfinite(d.confidence) ? fmt("%.2f", d.confidence) : std::string("?");
    int base = 0;
    const cv::Size ts = cv::getTextSize(text, font, scale, 1, &base);
    const cv::Rect r = placer.place(d.box, cv::Size(ts.width + 4, ts.height + base + 4), true);
    cv::putText(image, text, cv::Point(r.x + 2, r.y + 2 + ts.height), font, scale, kCandidateGrey, 1, cv::LINE_AA);
  }
}

std::vector<KeyEntry> detectionKey(bool with_candidates) {
  std::vector<KeyEntry> k = {
      {cv::Scalar(0, 200, 0), KeyEntry::Style::Solid, "person (colour + depth): confidence, distance"},
      {cv::Scalar(0, 140, 255), KeyEntry::Style::Solid, "person (depth only): shape confidence, distance"},
      {cv::Scalar(220, 220, 220), KeyEntry::Style::Dashed, "dashed: partly hidden or cut by the image"}};
  if (with_candidates) k.push_back({kCandidateGrey, KeyEntry::Style::Thin, "grey dashed: candidate under the threshold"});
  return k;
}

std::vector<KeyEntry> trackKey(bool with_skeletons) {
  std::vector<KeyEntry> k = {{colorForId(1), KeyEntry::Style::Solid, "track (colour = id): id, distance"},
                             {colorForId(2), KeyEntry::Style::Thin, "thin: new, not yet validated"},
                             {colorForId(3), KeyEntry::Style::Dashed, "dashed: occluded / not seen this frame"}};
  if (with_skeletons) {
    k.push_back({jointStateColor(JointState::Tracked), KeyEntry::Style::Dot, "joint tracked"});
    k.push_back({jointStateColor(JointState::Inferred), KeyEntry::Style::Dot, "joint inferred (dashed bone)"});
  }
  return k;
}

std::vector<KeyEntry> skeletonKey() {
  std::vector<KeyEntry> k = detectionKey(false);
  k.resize(2);
  k.push_back({jointStateColor(JointState::Tracked), KeyEntry::Style::Dot, "joint tracked (bones: person's colour)"});
  k.push_back({jointStateColor(JointState::Inferred), KeyEntry::Style::Dot, "joint inferred (dashed bone)"});
  return k;
}

void drawKey(cv::Mat& image, const std::vector<KeyEntry>& entries) {
  prepare(image, "drawKey");
  if (entries.empty()) return;
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  const double scale = labelScale(image) * 0.85;
  int base = 0;
  const int line_h = cv::getTextSize("Ag", font, scale, 1, &base).height + base + 4;
  const int sample_w = 2 * line_h;
  int text_w = 0;
  for (const KeyEntry& e : entries) text_w = std::max(text_w, cv::getTextSize(e.text, font, scale, 1, &base).width);
  const int fit = std::max(0, (image.rows - 8) / line_h);
  const int n = std::min<int>(int(entries.size()), fit);
  if (n == 0) return;
  const int w = std::min(image.cols, sample_w + text_w + 14), h = n * line_h + 6;
  const cv::Rect panel(0, image.rows - h, w, h);
  cv::Mat roi = image(panel);
  cv::Mat dark(roi.size(), roi.type(), cv::Scalar(0, 0, 0));
  cv::addWeighted(roi, 0.35, dark, 0.65, 0.0, roi);
  for (int i = 0; i < n; ++i) {
    const KeyEntry& e = entries[std::size_t(i)];
    const int y = panel.y + 3 + i * line_h;
    const cv::Rect2d sample(4, y + 3, sample_w - 6, line_h - 6);
    switch (e.style) {
      case KeyEntry::Style::Solid: drawBox(image, sample, e.color, 2, false); break;
      case KeyEntry::Style::Thin: drawBox(image, sample, e.color, 1, e.color == kCandidateGrey); break;
      case KeyEntry::Style::Dashed: drawBox(image, sample, e.color, 2, true); break;
      case KeyEntry::Style::Dot:
        cv::circle(image, cv::Point(px(sample.x + sample.width / 2), px(sample.y + sample.height / 2)),
                   std::max(2, line_h / 4), e.color, cv::FILLED, cv::LINE_AA);
        break;
    }
    cv::putText(image, e.text, cv::Point(sample_w + 6, y + line_h - base - 2), font, scale, cv::Scalar(255, 255, 255), 1,
                cv::LINE_AA);
  }
}

void drawTracks(cv::Mat& image, const TrackFrame& frame) {
  prepare(image, "drawTracks");
  const int thick = std::max(2, image.rows / 160);
  LabelPlacer placer(image);
  for (const Track& t : frame.tracks) {
    if (t.state == TrackState::Deleted || !finiteBox(t.box)) continue;
    const cv::Scalar c = colorForId(t.id);
    const bool dashed = t.state == TrackState::Occluded || !t.visible;
    drawBox(image, t.box, c, t.state == TrackState::New ? 1 : thick, dashed);
    std::string label = "id " + std::to_string(t.id);
    if (std::isfinite(t.distance)) label += " " + fmt("%.1fm", t.distance);
    drawLabel(image, placer, t.box, label, c);
  }
}

cv::Scalar jointStateColor(JointState state) {
  switch (state) {
    case JointState::Tracked: return {0, 200, 0};
    case JointState::Inferred: return {0, 220, 255};
    case JointState::NotTracked: return {0, 0, 230};
  }
  return {128, 128, 128};
}

void drawSkeleton(cv::Mat& image, const Skeleton& skeleton, const Intrinsics& intrinsics, const cv::Scalar& bone_color) {
  prepare(image, "drawSkeleton");
  const int thick = std::max(1, image.rows / 240);
  std::vector<cv::Point> at(skeleton.size());
  std::vector<bool> ok(skeleton.size(), false);
  for (std::size_t i = 0; i < skeleton.size(); ++i) {
    const Eigen::Vector3d& p = skeleton[i].position;
    if (!p.allFinite() || !(p.z() > 1e-3)) continue;
    const Eigen::Vector2d uv = intrinsics.project(p);
    if (!uv.allFinite()) continue;
    at[i] = cv::Point(px(uv.x()), px(uv.y()));
    ok[i] = true;
  }
  for (const auto& [a, b] : Skeleton::bones(skeleton.jointSet())) {
    const auto ia = std::size_t(a), ib = std::size_t(b);
    if (!ok[ia] || !ok[ib]) continue;
    const JointState sa = skeleton[ia].state, sb = skeleton[ib].state;
    if (sa == JointState::NotTracked || sb == JointState::NotTracked) continue;
    const bool solid = sa == JointState::Tracked && sb == JointState::Tracked;
    // A black outline under every bone: visible on a colour picture and on a coloured depth one.
    if (solid) cv::line(image, at[ia], at[ib], cv::Scalar(0, 0, 0), thick + 3, cv::LINE_AA);
    else dashedLine(image, at[ia], at[ib], cv::Scalar(0, 0, 0), thick + 3);
    if (solid) cv::line(image, at[ia], at[ib], bone_color, thick + 1, cv::LINE_AA);
    else dashedLine(image, at[ia], at[ib], bone_color, thick + 1);
  }
  const int r = std::max(2, image.rows / 160);
  for (std::size_t i = 0; i < skeleton.size(); ++i) {
    if (!ok[i]) continue;
    cv::circle(image, at[i], r, jointStateColor(skeleton[i].state), cv::FILLED, cv::LINE_AA);
    cv::circle(image, at[i], r, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
}

cv::Mat depthToColor(const cv::Mat& depth, double min_depth, double max_depth) {
  if (depth.empty()) throw Error("depthToColor", "empty depth image");
  cv::Mat metres;
  if (depth.type() == CV_32FC1) {
    metres = depth;
  } else if (depth.type() == CV_16UC1) {
    depth.convertTo(metres, CV_32F, 0.001);
  } else {
    throw Error("depthToColor", "expected a CV_32FC1 (metres) or CV_16UC1 (millimetres) depth image");
  }
  auto valid = [](float z) { return std::isfinite(z) && z > 0.0f; };
  if (!(max_depth > min_depth) || !std::isfinite(min_depth) || !std::isfinite(max_depth)) {
    double lo = INFINITY, hi = -INFINITY;
    for (int r = 0; r < metres.rows; ++r) {
      const float* row = metres.ptr<float>(r);
      for (int c = 0; c < metres.cols; ++c)
        if (valid(row[c])) {
          lo = std::min(lo, static_cast<double>(row[c]));
          hi = std::max(hi, static_cast<double>(row[c]));
        }
    }
    min_depth = std::isfinite(lo) ? lo : 0.0;
    max_depth = hi > lo ? hi : min_depth + 1.0;
  }
  cv::Mat levels(metres.size(), CV_8UC1), mask(metres.size(), CV_8UC1);
  const double span = max_depth - min_depth;
  for (int r = 0; r < metres.rows; ++r) {
    const float* in = metres.ptr<float>(r);
    uchar* out = levels.ptr<uchar>(r);
    uchar* m = mask.ptr<uchar>(r);
    for (int c = 0; c < metres.cols; ++c) {
      if (!valid(in[c])) {
        out[c] = 0;
        m[c] = 0;
        continue;
      }
      const double t = std::clamp((in[c] - min_depth) / span, 0.0, 1.0);
      out[c] = static_cast<uchar>(std::lround(255.0 * (1.0 - t)));  // near = 255 = red in JET
      m[c] = 255;
    }
  }
  cv::Mat color;
  cv::applyColorMap(levels, color, cv::COLORMAP_JET);
  cv::Mat result(metres.size(), CV_8UC3, cv::Scalar(0, 0, 0));
  color.copyTo(result, mask);
  return result;
}

void writeAnnotatedPng(const std::string& path, const cv::Mat& image) {
  std::string ext = path.size() >= 4 ? path.substr(path.size() - 4) : "";
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  if (ext != ".png") throw Error(path, "expected a path ending in .png");
  if (image.empty()) throw Error(path, "empty image");
  if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3 && image.channels() != 4))
    throw Error(path, "expected an 8-bit image with 1, 3 or 4 channels");
  AtomicFile file(path);
  bool ok = false;
  try {
    ok = cv::imwrite(file.tempPath(), image);
  } catch (const cv::Exception& e) {
    std::string msg = e.what();
    std::replace(msg.begin(), msg.end(), '\n', ' ');
    throw Error(path, "PNG encoding failed: " + msg);
  }
  if (!ok) throw Error(path, "cannot write PNG to " + file.tempPath());
  file.commit();
}

}  // namespace rgbd_people
