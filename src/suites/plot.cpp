// Line plots for the suite reports.
#include "plot.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "rgbd_people/core/error.h"
#include "rgbd_people/core/atomic_file.h"
#include "rgbd_people/viz/draw.h"

namespace rgbd_people::suites {

namespace {
std::string tick(double v) {
  char b[32];
  std::snprintf(b, sizeof b, std::abs(v) >= 100 || v == std::round(v) ? "%.0f" : "%.3g", v);
  return b;
}
}  // namespace

void writeTextFile(const std::string& path, const std::string& text) { writeFileAtomic(path, text); }

void plotLines(const std::string& path, const std::string& title, const std::string& x_label, const std::string& y_label,
               const std::vector<Series>& series, const std::string& y_right_label, int width, int height) {
  const int left = 70, right = 70, top = 40, bottom = 60;
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const double inf = std::numeric_limits<double>::infinity();
  double x0 = inf, x1 = -inf, y0[2] = {inf, inf}, y1[2] = {-inf, -inf};
  bool any_right = false;
  for (const Series& s : series) {
    const int a = s.right_axis ? 1 : 0;
    any_right |= s.right_axis;
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0[a] = std::min(y0[a], s.y[i]);
      y1[a] = std::max(y1[a], s.y[i]);
    }
  }
  if (!std::isfinite(x0)) {
    x0 = 0;
    x1 = 1;
  }
  if (x1 <= x0) x1 = x0 + 1;
  for (int a = 0; a < 2; ++a) {
    if (!std::isfinite(y0[a])) {
      y0[a] = 0;
      y1[a] = 1;
    }
    const double pad = std::max(1e-9, 0.08 * (y1[a] - y0[a]));
    y0[a] -= pad;
    y1[a] += pad;
    if (y1[a] <= y0[a]) y1[a] = y0[a] + 1;
  }
  const int W = width - left - right, H = height - top - bottom;
  auto px = [&](double x) { return left + int(std::lround((x - x0) / (x1 - x0) * W)); };
  auto py = [&](double y, int a) { return top + H - int(std::lround((y - y0[a]) / (y1[a] - y0[a]) * H)); };
  const cv::Scalar black(0, 0, 0), grey(215, 215, 215);
  for (int k = 0; k <= 5; ++k) {
    const double fx = x0 + (x1 - x0) * k / 5.0, fy = y0[0] + (y1[0] - y0[0]) * k / 5.0;
    cv::line(img, {px(fx), top}, {px(fx), top + H}, grey, 1);
    cv::line(img, {left, py(fy, 0)}, {left + W, py(fy, 0)}, grey, 1);
    cv::putText(img, tick(fx), {px(fx) - 12, top + H + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1, cv::LINE_AA);
    cv::putText(img, tick(fy), {8, py(fy, 0) + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1, cv::LINE_AA);
    if (any_right) {
      const double fr = y0[1] + (y1[1] - y0[1]) * k / 5.0;
      cv::putText(img, tick(fr), {left + W + 8, py(fr, 1) + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1, cv::LINE_AA);
    }
  }
  cv::rectangle(img, {left, top}, {left + W, top + H}, black, 1);
  cv::putText(img, title, {left, 25}, cv::FONT_HERSHEY_SIMPLEX, 0.6, black, 1, cv::LINE_AA);
  cv::putText(img, x_label, {left + W / 2 - 30, height - 15}, cv::FONT_HERSHEY_SIMPLEX, 0.5, black, 1, cv::LINE_AA);
  // The y axis titles above their axes (horizontal: readable, like the top view's "y [m]").
  cv::putText(img, y_label, {8, top - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1, cv::LINE_AA);
  if (any_right && !y_right_label.empty()) {
    int base = 0;
    const int w = cv::getTextSize(y_right_label, cv::FONT_HERSHEY_SIMPLEX, 0.45, 1, &base).width;
    cv::putText(img, y_right_label, {std::max(0, width - w - 8), top - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1,
                cv::LINE_AA);
  }
  int legend_y = top + 20;
  for (std::size_t k = 0; k < series.size(); ++k) {
    const Series& s = series[k];
    const cv::Scalar c = colorForId(int(k) + 1);
    const int a = s.right_axis ? 1 : 0;
    cv::Point prev(-1, -1);
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      const cv::Point p(px(s.x[i]), py(s.y[i], a));
      if (prev.x >= 0) cv::line(img, prev, p, c, 2, cv::LINE_AA);
      cv::circle(img, p, 4, c, cv::FILLED, cv::LINE_AA);
      prev = p;
    }
    cv::line(img, {left + W - 170, legend_y - 4}, {left + W - 145, legend_y - 4}, c, 2, cv::LINE_AA);
    cv::putText(img, s.label + (s.right_axis ? " (right)" : ""), {left + W - 140, legend_y}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
                black, 1, cv::LINE_AA);
    legend_y += 18;
  }
  writeAnnotatedPng(path, img);
}

}  // namespace rgbd_people::suites
