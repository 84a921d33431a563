// Top-view trajectory plot.
#include "rgbd_people/viz/topview.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <opencv2/imgproc.hpp>

#include "rgbd_people/core/error.h"
#include "rgbd_people/viz/draw.h"

namespace rgbd_people {
namespace {

constexpr int kLeft = 70;     // room for the y tick labels
constexpr int kRight = 30;
constexpr int kTop = 40;      // room for the y axis name
constexpr int kBottom = 55;   // room for the x tick labels and axis name
constexpr int kMaxSide = 4000;
constexpr double kMinExtent = 2.0;  // metres

/// A "nice" grid step (1, 2 or 5 x 10^k metres) giving lines at least `min_px` apart.
double gridStep(double ppm, double min_px) {
  const double raw = min_px / ppm;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10.0 * p;
}

std::string tickLabel(double v, double step) {
  char buf[32];
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, std::abs(v) < step * 1e-6 ? 0.0 : v);
  return buf;
}

}  // namespace

cv::Mat renderTopView(const std::vector<TrackFrame>& tracks, const std::vector<Eigen::Vector2d>& robot_path,
                      const OutputOptions& options) {
  if (!(std::isfinite(options.topview_pixels_per_metre) && options.topview_pixels_per_metre > 0))
    throw Error("top view", "output.topview_pixels_per_metre must be positive");
  if (!(std::isfinite(options.topview_margin) && options.topview_margin >= 0))
    throw Error("top view", "output.topview_margin must be >= 0");

  // Trajectories per id, in the order given.
  std::map<int, std::vector<Eigen::Vector2d>> paths;
  for (const TrackFrame& f : tracks)
    for (const Track& t : f.tracks) {
      if (t.state == TrackState::Deleted) continue;
      if (!std::isfinite(t.world_xyz.x()) || !std::isfinite(t.world_xyz.y())) continue;
      paths[t.id].push_back(t.world_xyz.head<2>());
    }
  std::vector<Eigen::Vector2d> robot;
  for (const auto& p : robot_path)
    if (p.allFinite()) robot.push_back(p);

  // Bounds of everything drawn.
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  auto extend = [&](const Eigen::Vector2d& p) {
    x0 = std::min(x0, p.x());
    x1 = std::max(x1, p.x());
    y0 = std::min(y0, p.y());
    y1 = std::max(y1, p.y());
  };
  for (const auto& kv : paths)
    for (const auto& p : kv.second) extend(p);
  for (const auto& p : robot) extend(p);
  if (!std::isfinite(x0)) x0 = x1 = y0 = y1 = 0.0;
  x0 -= options.topview_margin;
  x1 += options.topview_margin;
  y0 -= options.topview_margin;
  y1 += options.topview_margin;
  for (double* lo : {&x0, &y0}) {
    double* hi = lo == &x0 ? &x1 : &y1;
    if (*hi - *lo < kMinExtent) {
      const double mid = 0.5 * (*lo + *hi);
      *lo = mid - 0.5 * kMinExtent;
      *hi = mid + 0.5 * kMinExtent;
    }
  }
  const double max_extent = std::max(x1 - x0, y1 - y0);
  const double ppm = std::min(options.topview_pixels_per_metre, (kMaxSide - kLeft - kRight) / max_extent);
  if (!(ppm > 0) || !std::isfinite(ppm)) throw Error("top view", "trajectories too large to plot");

  const int plot_w = static_cast<int>(std::ceil((x1 - x0) * ppm));
  const int plot_h = static_cast<int>(std::ceil((y1 - y0) * ppm));
  cv::Mat img(plot_h + kTop + kBottom, plot_w + kLeft + kRight, CV_8UC3, cv::Scalar(255, 255, 255));
  auto toPx = [&](const Eigen::Vector2d& p) {
    return cv::Point2d(kLeft + (p.x() - x0) * ppm, kTop + (y1 - p.y()) * ppm);
  };
  auto ipt = [](const cv::Point2d& p) { return cv::Point(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))); };

  // Grid and ticks.
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  const double step = gridStep(ppm, 60.0);
  const cv::Scalar grid(225, 225, 225), axis(60, 60, 60), text(40, 40, 40);
  const cv::Rect plot(kLeft, kTop, plot_w, plot_h);
  // Integer tick counters (a double accumulator would stall at large coordinates).
  const double kx0 = std::ceil(x0 / step - 1e-9), kx1 = std::floor(x1 / step + 1e-9);
  for (int i = 0; i < 500 && kx0 + i <= kx1; ++i) {
    const double gx = (kx0 + i) * step;
    const int u = ipt(toPx({gx, y0})).x;
    const bool zero = std::abs(gx) < step * 1e-6;
    cv::line(img, {u, kTop}, {u, kTop + plot_h}, zero ? cv::Scalar(170, 170, 170) : grid, 1);
    const std::string s = tickLabel(gx, step);
    const cv::Size ts = cv::getTextSize(s, font, 0.45, 1, nullptr);
    cv::line(img, {u, kTop + plot_h}, {u, kTop + plot_h + 5}, axis, 1);
    cv::putText(img, s, {u - ts.width / 2, kTop + plot_h + 8 + ts.height}, font, 0.45, text, 1, cv::LINE_AA);
  }
  const double ky0 = std::ceil(y0 / step - 1e-9), ky1 = std::floor(y1 / step + 1e-9);
  for (int i = 0; i < 500 && ky0 + i <= ky1; ++i) {
    const double gy = (ky0 + i) * step;
    const int v = ipt(toPx({x0, gy})).y;
    const bool zero = std::abs(gy) < step * 1e-6;
    cv::line(img, {kLeft, v}, {kLeft + plot_w, v}, zero ? cv::Scalar(170, 170, 170) : grid, 1);
    const std::string s = tickLabel(gy, step);
    const cv::Size ts = cv::getTextSize(s, font, 0.45, 1, nullptr);
    cv::line(img, {kLeft - 5, v}, {kLeft, v}, axis, 1);
    cv::putText(img, s, {kLeft - 8 - ts.width, v + ts.height / 2}, font, 0.45, text, 1, cv::LINE_AA);
  }
  cv::rectangle(img, plot, axis, 1);
  {
    const std::string xs = "x [m]";
    const cv::Size ts = cv::getTextSize(xs, font, 0.55, 1, nullptr);
    cv::putText(img, xs, {kLeft + plot_w / 2 - ts.width / 2, img.rows - 10}, font, 0.55, text, 1, cv::LINE_AA);
    cv::putText(img, "y [m]", {8, kTop - 14}, font, 0.55, text, 1, cv::LINE_AA);
  }

  // Trajectories (clipped to the plot area).
  cv::Mat roi = img(plot);
  const cv::Point off(-kLeft, -kTop);
  for (const auto& kv : paths) {
    const cv::Scalar c = colorForId(kv.first);
    const auto& pts = kv.second;
    for (std::size_t i = 1; i < pts.size(); ++i)
      cv::line(roi, ipt(toPx(pts[i - 1])) + off, ipt(toPx(pts[i])) + off, c, 2, cv::LINE_AA);
    cv::circle(roi, ipt(toPx(pts.front())) + off, 4, c, 1, cv::LINE_AA);
    const cv::Point end = ipt(toPx(pts.back())) + off;
    cv::circle(roi, end, 4, c, cv::FILLED, cv::LINE_AA);
    const std::string id = std::to_string(kv.first);
    const cv::Size ts = cv::getTextSize(id, font, 0.6, 2, nullptr);
    const cv::Point at(std::clamp(end.x + 6, 0, std::max(0, plot_w - ts.width)),
                       std::clamp(end.y - 6, ts.height, std::max(ts.height, plot_h - 2)));
    cv::putText(roi, id, at, font, 0.6, c, 2, cv::LINE_AA);
  }
  if (!robot.empty()) {
    const cv::Scalar black(0, 0, 0);
    for (std::size_t i = 1; i < robot.size(); ++i)
      cv::line(roi, ipt(toPx(robot[i - 1])) + off, ipt(toPx(robot[i])) + off, black, 2, cv::LINE_AA);
    const cv::Point end = ipt(toPx(robot.back())) + off;
    cv::circle(roi, end, 5, black, cv::FILLED, cv::LINE_AA);
    cv::putText(roi, "robot", {std::clamp(end.x + 7, 0, std::max(0, plot_w - 50)), std::clamp(end.y + 16, 12, std::max(12, plot_h - 2))},
                font, 0.5, black, 1, cv::LINE_AA);
  }
  return img;
}

void plotTopView(const std::string& path, const std::vector<TrackFrame>& tracks,
                 const std::vector<Eigen::Vector2d>& robot_path, const OutputOptions& options) {
  cv::Mat img;
  try {
    img = renderTopView(tracks, robot_path, options);
  } catch (const Error& e) {
    throw Error(path, e.problem());
  }
  writeAnnotatedPng(path, img);
}

}  // namespace rgbd_people
