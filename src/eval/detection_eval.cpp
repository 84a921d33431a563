// Detection evaluation: per-frame matching, DET curve, CSV and PNG (docs/evaluation.md).
#include "rgbd_people/eval/detection_eval.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <numeric>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "rgbd_people/core/error.h"
#include "rgbd_people/core/atomic_file.h"

namespace rgbd_people::eval {

namespace {

bool finite(const cv::Rect2d& r) {
  return std::isfinite(r.x) && std::isfinite(r.y) && std::isfinite(r.width) && std::isfinite(r.height);
}
bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

double iou(const cv::Rect2d& a, const cv::Rect2d& b) {
  const double ix = std::max(0.0, std::min(a.x + a.width, b.x + b.width) - std::max(a.x, b.x));
  const double iy = std::max(0.0, std::min(a.y + a.height, b.y + b.height) - std::max(a.y, b.y));
  const double inter = ix * iy;
  const double uni = a.width * a.height + b.width * b.height - inter;
  return uni > 0 ? inter / uni : 0.0;
}

std::string frameLabel(std::int64_t frame) { return "frame " + std::to_string(frame); }

std::string number(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);  // shortest form that reads back exactly
  return std::string(buf, res.ptr);
}

}  // namespace

const char* toString(MatchKind kind) {
  switch (kind) {
    case MatchKind::TruePositive: return "tp";
    case MatchKind::FalsePositive: return "fp";
    case MatchKind::DontCare: return "dont_care";
  }
  return "?";
}

const char* toString(MatchMethod method) { return method == MatchMethod::Box2D ? "2d" : "3d"; }

void validate(const MatchOptions& o) {
  const std::string src = "match options";
  require(std::isfinite(o.min_iou) && o.min_iou > 0 && o.min_iou <= 1, src, "min_iou must be in (0, 1], got " + number(o.min_iou));
  require(std::isfinite(o.max_distance) && o.max_distance > 0, src,
          "max_distance must be a positive number of metres, got " + number(o.max_distance));
  require(std::isfinite(o.min_visible) && o.min_visible >= 0 && o.min_visible <= 1, src,
          "min_visible must be in [0, 1], got " + number(o.min_visible));
}

FrameMatch matchFrame(const DetectionFrame& dets, const FrameTruth& truth, const MatchOptions& o,
                      const std::string& source) {
  validate(o);
  const bool box2d = o.method == MatchMethod::Box2D;
  const bool world = o.frame == PositionFrame::World;
  FrameMatch out;
  out.frame = dets.frame;
  const std::size_t np = truth.persons.size();
  std::vector<char> required(np, 0);
  for (std::size_t k = 0; k < np; ++k) {
    const PersonTruth& p = truth.persons[k];
    const std::string where = frameLabel(truth.index) + ", person " + std::to_string(k);
    require(std::isfinite(p.visible_fraction), source, where + ": visible_fraction is not a finite number");
    if (box2d) {
      require(finite(p.box) && p.box.width >= 0 && p.box.height >= 0, source, where + ": box is not finite and non-negative");
    } else {
      require(finite(world ? p.centroid_world : p.centroid_camera), source, where + ": centroid is not finite");
    }
    required[k] = p.visible_fraction >= o.min_visible;
    out.required += required[k];
  }
  out.dont_care = np - out.required;

  std::vector<std::size_t> order(dets.detections.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  for (std::size_t i : order) {
    const Detection& d = dets.detections[i];
    const std::string where = frameLabel(dets.frame) + ", detection " + std::to_string(i);
    require(std::isfinite(d.confidence), source, where + ": confidence is not a finite number");
    if (box2d)
      require(finite(d.box) && d.box.width >= 0 && d.box.height >= 0, source, where + ": box is not finite and non-negative");
    else
      require(finite(world ? d.world_xyz : d.camera_xyz), source,
              where + (world ? ": world_xyz" : ": camera_xyz") + " is not finite");
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return dets.detections[a].confidence > dets.detections[b].confidence;
  });

  // Matching quality of detection d with person k: larger is better; NaN when not a match.
  auto quality = [&](const Detection& d, const PersonTruth& p) {
    if (box2d) {
      const double v = iou(d.box, p.box);
      return v >= o.min_iou ? v : std::nan("");
    }
    const double dist = world ? std::hypot(d.world_xyz.x() - p.centroid_world.x(), d.world_xyz.y() - p.centroid_world.y())
                              : std::hypot(d.camera_xyz.x() - p.centroid_camera.x(), d.camera_xyz.z() - p.centroid_camera.z());
    return dist <= o.max_distance ? -dist : std::nan("");
  };

  out.truth_match.assign(np, -1);
  for (std::size_t i : order) {
    const Detection& d = dets.detections[i];
    DetectionMatch m;
    m.detection = i;
    m.confidence = d.confidence;
    // Required persons first, then don't-care ones (a detection on a visible person is never lost to
    // a hidden one next to it).
    for (int pass = 0; pass < 2 && m.truth < 0; ++pass) {
      double best = -std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < np; ++k) {
        if (out.truth_match[k] >= 0 || required[k] != (pass == 0)) continue;
        const double q = quality(d, truth.persons[k]);
        if (std::isnan(q) || q <= best) continue;
        best = q;
        m.truth = static_cast<int>(k);
      }
      if (m.truth >= 0) {
        m.kind = pass == 0 ? MatchKind::TruePositive : MatchKind::DontCare;
        m.score = box2d ? best : -best;
      }
    }
    if (m.truth >= 0) out.truth_match[static_cast<std::size_t>(m.truth)] = static_cast<int>(out.detections.size());
    out.detections.push_back(m);
  }
  return out;
}

DetCurve detCurve(const std::vector<FrameMatch>& frames, const MatchOptions& options) {
  DetCurve c;
  c.options = options;
  c.frames = frames.size();
  std::vector<std::pair<double, MatchKind>> all;
  for (const FrameMatch& f : frames) {
    c.required += f.required;
    c.dont_care += f.dont_care;
    for (const DetectionMatch& m : f.detections) all.emplace_back(m.confidence, m.kind);
  }
  c.detections = all.size();
  std::stable_sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  auto point = [&](double threshold, std::size_t tp, std::size_t fp) {
    DetPoint p;
    p.threshold = threshold;
    p.tp = tp;
    p.fp = fp;
    p.fn = c.required - tp;
    p.fppf = c.frames ? static_cast<double>(fp) / static_cast<double>(c.frames) : 0.0;
    p.frr = c.required ? static_cast<double>(p.fn) / static_cast<double>(c.required) : 0.0;
    return p;
  };
  std::size_t tp = 0, fp = 0;
  c.points.push_back(point(std::numeric_limits<double>::infinity(), 0, 0));
  for (std::size_t i = 0; i < all.size();) {
    const double t = all[i].first;
    for (; i < all.size() && all[i].first == t; ++i) {
      tp += all[i].second == MatchKind::TruePositive;
      fp += all[i].second == MatchKind::FalsePositive;
    }
    c.points.push_back(point(t, tp, fp));
  }
  return c;
}

DetPoint DetCurve::at(double threshold) const {
  if (points.empty()) return DetPoint{};
  DetPoint p = points.front();
  for (const DetPoint& q : points) {
    if (q.threshold < threshold) break;
    p = q;
  }
  p.threshold = threshold;
  return p;
}

double DetCurve::frrAtFppf(double fppf) const {
  if (points.empty()) return 0.0;
  double frr = points.front().frr;
  for (const DetPoint& q : points) {
    if (q.fppf > fppf) break;
    frr = q.frr;
  }
  return frr;
}

DetCurve evaluateDetections(const std::vector<DetectionFrame>& detections, const std::vector<FrameTruth>& truth,
                            const MatchOptions& options, const std::string& source, const std::string& truth_source,
                            std::vector<FrameMatch>* matches) {
  validate(options);
  std::map<std::int64_t, const FrameTruth*> by_index;
  for (const FrameTruth& t : truth) {
    require(by_index.emplace(t.index, &t).second, truth_source, frameLabel(t.index) + " appears twice in the ground truth");
  }
  std::set<std::int64_t> seen;
  std::vector<FrameMatch> frames;
  frames.reserve(detections.size());
  for (const DetectionFrame& d : detections) {
    require(d.frame >= 0, source, "detection frame index " + std::to_string(d.frame) + " is negative");
    require(seen.insert(d.frame).second, source, frameLabel(d.frame) + " appears twice");
    const auto it = by_index.find(d.frame);
    require(it != by_index.end(), source, frameLabel(d.frame) + " has no ground truth in " + truth_source);
    frames.push_back(matchFrame(d, *it->second, options, source));
  }
  DetCurve c = detCurve(frames, options);
  if (matches) *matches = std::move(frames);
  return c;
}

std::string detCsv(const DetCurve& curve) {
  std::string s = "threshold,fppf,frr,tp,fp,fn\n";
  for (const DetPoint& p : curve.points)
    s += number(p.threshold) + "," + number(p.fppf) + "," + number(p.frr) + "," + std::to_string(p.tp) + "," +
         std::to_string(p.fp) + "," + std::to_string(p.fn) + "\n";
  return s;
}

void writeDetCsv(const std::string& path, const DetCurve& curve) { writeFileAtomic(path, detCsv(curve)); }

// ---- plot ---------------------------------------------------------------------------------------

namespace {

const cv::Scalar kPalette[] = {{180, 119, 31}, {14, 127, 255}, {44, 160, 44},  {40, 39, 214},
                               {189, 103, 148}, {75, 86, 140}, {194, 119, 227}, {127, 127, 127}};
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

void dashedPolyline(cv::Mat& img, const std::vector<cv::Point2d>& pts, const cv::Scalar& color, int thickness) {
  const double on = 8, off = 5;
  double phase = 0;  // distance travelled along the pattern
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const cv::Point2d a = pts[i - 1], b = pts[i];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    double s = 0;
    while (s < len) {
      const double pos = std::fmod(phase, on + off);
      const bool drawing = pos < on;
      const double step = std::min(len - s, drawing ? on - pos : on + off - pos);
      if (drawing) {
        const cv::Point2d p = a + (b - a) * (s / len), q = a + (b - a) * ((s + step) / len);
        cv::line(img, cv::Point(cvRound(p.x), cvRound(p.y)), cv::Point(cvRound(q.x), cvRound(q.y)), color, thickness,
                 cv::LINE_AA);
      }
      s += step;
      phase += step;
    }
  }
}

std::string decadeLabel(int e) {
  if (e >= 0) return std::to_string(static_cast<long long>(std::llround(std::pow(10.0, e))));
  if (e >= -3) {
    std::string s = "0.";
    for (int i = -1; i > e; --i) s += '0';
    return s + "1";
  }
  return "1e" + std::to_string(e);
}

}  // namespace

cv::Mat plotDet(const std::vector<PlotCurve>& curves, const PlotOptions& options) {
  require(options.width >= 200 && options.height >= 150 && options.width <= 8000 && options.height <= 8000, "plot",
          "image size must be within 200x150 .. 8000x8000");
  cv::Mat img(options.height, options.width, CV_8UC3, cv::Scalar(255, 255, 255));
  const int left = 70, right = 20, top = 40, bottom = 55;
  const cv::Rect area(left, top, options.width - left - right, options.height - top - bottom);

  // x range in decades: from the smallest positive FPPF (at most 1e-3, at least 1e-5) to the largest.
  double min_pos = std::numeric_limits<double>::infinity(), max_f = 0;
  for (const PlotCurve& pc : curves) {
    require(pc.curve != nullptr, "plot", "a curve is missing");
    for (const DetPoint& p : pc.curve->points) {
      if (p.fppf > 0) min_pos = std::min(min_pos, p.fppf);
      max_f = std::max(max_f, p.fppf);
    }
  }
  int lo = -3, hi = 1;
  if (std::isfinite(min_pos)) lo = std::clamp(static_cast<int>(std::floor(std::log10(min_pos))), -5, -3);
  if (max_f > 0) hi = std::clamp(static_cast<int>(std::ceil(std::log10(max_f))), 0, 4);
  auto xOf = [&](double fppf) {
    const double l = fppf > 0 ? std::clamp(std::log10(fppf), double(lo), double(hi)) : double(lo);
    return area.x + (l - lo) / (hi - lo) * area.width;
  };
  auto yOf = [&](double frr) { return area.y + (1.0 - std::clamp(frr, 0.0, 1.0)) * area.height; };

  // Grid, ticks and labels.
  const cv::Scalar grid(225, 225, 225), axis(0, 0, 0), text(40, 40, 40);
  for (int e = lo; e <= hi; ++e) {
    const int x = cvRound(xOf(std::pow(10.0, e)));
    cv::line(img, {x, area.y}, {x, area.y + area.height}, grid, 1);
    const std::string l = decadeLabel(e);
    int base = 0;
    const cv::Size ts = cv::getTextSize(l, kFont, 0.4, 1, &base);
    cv::putText(img, l, {x - ts.width / 2, area.y + area.height + 16}, kFont, 0.4, text, 1, cv::LINE_AA);
    for (int m = 2; m <= 9 && e < hi; ++m) {
      const int xm = cvRound(xOf(m * std::pow(10.0, e)));
      cv::line(img, {xm, area.y + area.height}, {xm, area.y + area.height - 4}, axis, 1);
    }
  }
  for (int k = 0; k <= 10; ++k) {
    const int y = cvRound(yOf(k / 10.0));
    cv::line(img, {area.x, y}, {area.x + area.width, y}, grid, 1);
    const std::string l = std::to_string(k * 10) + "%";
    int base = 0;
    const cv::Size ts = cv::getTextSize(l, kFont, 0.4, 1, &base);
    cv::putText(img, l, {area.x - ts.width - 6, y + 4}, kFont, 0.4, text, 1, cv::LINE_AA);
  }
  if (options.reference_fppf > 0 && std::isfinite(options.reference_fppf)) {
    const int x = cvRound(xOf(options.reference_fppf));
    cv::line(img, {x, area.y}, {x, area.y + area.height}, cv::Scalar(150, 150, 150), 1);
  }
  cv::rectangle(img, area, axis, 1);
  cv::putText(img, "false positives per frame (FPPF)", {area.x + area.width / 2 - 120, options.height - 14}, kFont, 0.5,
              axis, 1, cv::LINE_AA);
  {
    cv::Mat ylabel(22, 220, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::putText(ylabel, "false rejection rate (FRR)", {2, 16}, kFont, 0.5, axis, 1, cv::LINE_AA);
    cv::Mat rotated;
    cv::rotate(ylabel, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int y0 = std::max(0, area.y + area.height / 2 - rotated.rows / 2);
    const cv::Rect dst(2, y0, rotated.cols, std::min(rotated.rows, img.rows - y0));
    rotated(cv::Rect(0, 0, dst.width, dst.height)).copyTo(img(dst));
  }
  cv::putText(img, options.title, {area.x, 26}, kFont, 0.6, axis, 1, cv::LINE_AA);

  // Curves and operating points, then the legend over them (top right, as wide as its longest entry).
  auto colorOf = [&](std::size_t i) {
    const std::size_t ci = curves[i].color_index >= 0 ? static_cast<std::size_t>(curves[i].color_index) : i;
    return kPalette[ci % (sizeof kPalette / sizeof kPalette[0])];
  };
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const PlotCurve& pc = curves[i];
    std::vector<cv::Point2d> pts;
    for (const DetPoint& p : pc.curve->points) pts.emplace_back(xOf(p.fppf), yOf(p.frr));
    if (pc.dashed) {
      dashedPolyline(img, pts, colorOf(i), 2);
    } else {
      std::vector<cv::Point> ip;
      for (const cv::Point2d& p : pts) ip.emplace_back(cvRound(p.x), cvRound(p.y));
      cv::polylines(img, ip, false, colorOf(i), 2, cv::LINE_AA);
    }
    const DetPoint op = pc.curve->at(pc.threshold);
    cv::circle(img, {cvRound(xOf(op.fppf)), cvRound(yOf(op.frr))}, 5, colorOf(i), 2, cv::LINE_AA);
  }
  std::vector<std::string> labels;
  int legend_w = 0;
  for (const PlotCurve& pc : curves) {
    char buf[64];
    std::snprintf(buf, sizeof buf, ": FRR %.1f%% at FPPF %g", 100.0 * pc.curve->frrAtFppf(options.reference_fppf),
                  options.reference_fppf);
    labels.push_back((pc.label.empty() ? pc.curve->label : pc.label) + buf);
    int base = 0;
    legend_w = std::max(legend_w, cv::getTextSize(labels.back(), kFont, 0.4, 1, &base).width);
  }
  const int lx = std::max(area.x + 8, area.x + area.width - legend_w - 36 - 8);
  if (!curves.empty()) {
    const cv::Rect box(lx - 4, area.y + 4, legend_w + 36 + 8, 16 * static_cast<int>(curves.size()) + 6);
    cv::rectangle(img, box, cv::Scalar(255, 255, 255), cv::FILLED);
    cv::rectangle(img, box, grid, 1);
  }
  int legend_y = area.y + 18;
  for (std::size_t i = 0; i < curves.size(); ++i) {
    if (curves[i].dashed)
      dashedPolyline(img, {cv::Point2d(lx, legend_y - 4), cv::Point2d(lx + 30, legend_y - 4)}, colorOf(i), 2);
    else
      cv::line(img, {lx, legend_y - 4}, {lx + 30, legend_y - 4}, colorOf(i), 2, cv::LINE_AA);
    cv::putText(img, labels[i], {lx + 36, legend_y}, kFont, 0.4, text, 1, cv::LINE_AA);
    legend_y += 16;
  }
  return img;
}

void writeDetPlot(const std::string& path, const std::vector<PlotCurve>& curves, const PlotOptions& options) {
  const cv::Mat img = plotDet(curves, options);
  AtomicFile file(path);
  bool ok = false;
  try {
    ok = cv::imwrite(file.tempPath(), img);
  } catch (const cv::Exception& e) {
    throw Error(path, std::string("cannot write the plot: ") + e.what());
  }
  require(ok, path, "cannot write the plot (OpenCV imwrite failed)");
  file.commit();
}

}  // namespace rgbd_people::eval
