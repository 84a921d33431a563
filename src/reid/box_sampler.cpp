#include "box_sampler.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "rgbd_people/core/error.h"

namespace rgbd_people::reid::detail {

BoxSampler::BoxSampler(const cv::Mat& grey) : width_(grey.cols), height_(grey.rows) {
  if (grey.empty() || grey.type() != CV_8UC1) throw Error("reid", "box sampler needs a non-empty 8-bit grey image");
  cv::integral(grey, sum_, CV_64F);
}

double BoxSampler::integralTo(double x, double y) const {
  // sum_(j, i) integrates the pixels of columns < i and rows < j, i.e. up to the continuous
  // coordinate i - 0.5: shift by half a pixel, clamp, interpolate between the four grid values.
  const double gx = std::clamp(x + 0.5, 0.0, double(width_));
  const double gy = std::clamp(y + 0.5, 0.0, double(height_));
  const int i0 = std::min(int(gx), width_ - 1);
  const int j0 = std::min(int(gy), height_ - 1);
  const double ax = gx - i0, ay = gy - j0;
  const double* r0 = sum_.ptr<double>(j0);
  const double* r1 = sum_.ptr<double>(j0 + 1);
  const double top = r0[i0] + ax * (r0[i0 + 1] - r0[i0]);
  const double bottom = r1[i0] + ax * (r1[i0 + 1] - r1[i0]);
  return top + ay * (bottom - top);
}

double BoxSampler::mean(double x, double y, double h) const {
  h = std::max(h, 0.5);
  const double x0 = std::clamp(x - h, -0.5, width_ - 0.5), x1 = std::clamp(x + h, -0.5, width_ - 0.5);
  const double y0 = std::clamp(y - h, -0.5, height_ - 0.5), y1 = std::clamp(y + h, -0.5, height_ - 0.5);
  const double area = (x1 - x0) * (y1 - y0);
  if (!(area > 1e-9)) return 0.0;
  const double s = integralTo(x1, y1) - integralTo(x0, y1) - integralTo(x1, y0) + integralTo(x0, y0);
  return s / area;
}

bool discInside(cv::Point2f p, double radius, int width, int height) {
  return p.x - radius >= -0.5 && p.y - radius >= -0.5 && p.x + radius <= width - 0.5 && p.y + radius <= height - 0.5;
}

}  // namespace rgbd_people::reid::detail
