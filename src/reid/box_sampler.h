// Private (helper of the project's own BRIEF and FREAK): mean grey level of an axis-aligned square
// at a real-valued position and size, from the integral image of a grey patch.
#pragma once

#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

namespace rgbd_people::reid::detail {

/// Box means over a grey image (CV_8UC1). Pixel (u, v) covers [u - 0.5, u + 0.5] x [v - 0.5, v + 0.5]
/// (the project's pixel convention); the integral image is interpolated bilinearly, so a square of
/// any real position and half-side gives a mean that varies continuously with both (needed for the
/// descriptors to scale smoothly with the eq. 4.1 radius). Squares are clipped to the image.
class BoxSampler {
 public:
  explicit BoxSampler(const cv::Mat& grey);
  /// Mean over the square of centre (x, y) and half-side h (h is raised to 0.5: one pixel's area).
  double mean(double x, double y, double h) const;
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  /// Integral of the image over [-0.5, x] x [-0.5, y] (continuous coordinates, clamped).
  double integralTo(double x, double y) const;
  cv::Mat sum_;  ///< CV_64F, (height + 1) x (width + 1)
  int width_ = 0;
  int height_ = 0;
};

/// Whether the disc of centre p and radius `radius` lies inside a width x height image (pixel areas).
bool discInside(cv::Point2f p, double radius, int width, int height);

}  // namespace rgbd_people::reid::detail
