// Internal: PCL's people HOG variant (pcl::people::HOG, after Dollar's toolbox) and the window
// extraction of pcl::people::PersonClassifier::evaluate, re-implemented without PCL so that the
// scores of a linear SVM in PCL's format are PCL's own (docs/detection-classifier.md).
#pragma once

#include <opencv2/core/mat.hpp>
#include <vector>

namespace rgbd_people::detect::pcl_hog {

/// Number of features of PCL's HOG on a `width` x `height` window (8-pixel cells, 9 orientations,
/// 4 normalisations per cell, border cells dropped): 36 * (width/8 - 2) * (height/8 - 2).
int featureCount(int width, int height);

/// The classification window in PCL's float layout: `width` x `height`, three planes (r, g, b),
/// each column-major (element (row, col) of plane c at c*width*height + col*height + row), values
/// in [0, 1] (uint8 / 255), as PersonClassifier::evaluate builds it for the box of person height
/// `height_person` (pixels) centred at (xc, yc) of `bgr` (CV_8UC3): the box is 1/0.75 the person
/// high, black outside the image, and resampled with PCL's own bilinear resize. Returns false (and
/// leaves `out` untouched) when the rounded box height is not positive (PCL's NaN score).
bool extractWindow(const cv::Mat& bgr, float height_person, float xc, float yc, int width, int height,
                   std::vector<float>& out);

/// PCL's HOG of one window. Reuses its buffers between calls: one per thread.
class Hog {
 public:
  /// `width` and `height`: multiples of 8, at least 24.
  Hog(int width = 64, int height = 128);
  int width() const { return w_; }
  int height() const { return h_; }
  int size() const { return featureCount(w_, h_); }
  /// `image` in the layout of extractWindow; `descriptor` receives size() floats.
  void compute(const float* image, float* descriptor);

 private:
  void gradMag(const float* image);
  void gradHist();
  void normalise();

  int w_, h_, hb_, wb_, nb_;
  std::vector<float> mag_, ori_;          // per pixel, column-major
  std::vector<float> hist_, norm_, blocks_;
  std::vector<float> gx_, gy_, m2_;       // one column, three channels
  std::vector<int> o0_, o1_;              // one column
  std::vector<float> m0_, m1_;
};

}  // namespace rgbd_people::detect::pcl_hog
