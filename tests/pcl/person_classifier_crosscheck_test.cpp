// PCL's HOG variant re-implemented in rgbd_people (detect/person_classifier.h) against PCL's own
// pcl::people::PersonClassifier<pcl::RGB>::evaluate and pcl::people::HOG::compute on PCL's real
// five-people Kinect frame, read with rgbd_people's PCD reader: the same windows, the same features,
// the same scores (issue 4 point 3).
#include <gtest/gtest.h>

#include <pcl/people/hog.h>
#include <pcl/people/person_classifier.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <vector>

#include "rgbd_people/detect/person_classifier.h"
#include "rgbd_people/io/pcd.h"
#include "pcl_image.h"
#include "support/test_support.h"

using namespace rgbd_people;

namespace {

const char* const kFrame = "pcl-five-people/five_people.pcd";

// PCL's people test: Kinect intrinsics and the given ground plane (camera frame).
constexpr double kFx = 525.0, kFy = 525.0, kCx = 319.5, kCy = 239.5;
const Eigen::Vector4d kGround(-0.0103586, 0.997011, 0.0765573, -1.26614);

// Head tops of the five people (camera frame, m): the highest cloud point of each person above the
// given ground plane, read once from five_people.pcd (left to right in the image).
const std::vector<Eigen::Vector3d>& heads() {
  static const std::vector<Eigen::Vector3d> h{
      {-0.93, -0.70, 2.14}, {-0.58, -0.64, 2.39}, {0.17, -0.73, 2.87}, {0.48, -0.65, 2.55}, {0.76, -0.66, 1.83}};
  return h;
}

cv::Point2d project(const Eigen::Vector3d& p) { return {kFx * p.x() / p.z() + kCx, kFy * p.y() / p.z() + kCy}; }

// The theoretical box of a head top: top = the head, bottom = its foot on the ground plane, width h/2.
cv::Rect2d headBox(const Eigen::Vector3d& head) {
  const Eigen::Vector3d n = kGround.head<3>();
  const double height = -(n.dot(head) + kGround[3]) / n.norm();
  const Eigen::Vector3d foot = head + height * n / n.norm();
  const cv::Point2d t = project(head), b = project(foot);
  const double h = b.y - t.y;
  return {t.x - h / 4, t.y, h / 2, h};
}


// The windows: each person's box, scaled and shifted; background pieces; boxes leaving the image.
std::vector<cv::Rect2d> windows() {
  std::vector<cv::Rect2d> w;
  for (const Eigen::Vector3d& h : heads()) {
    const cv::Rect2d b = headBox(h);
    w.push_back(b);
    w.push_back({b.x + 0.1 * b.width, b.y - 0.05 * b.height, b.width, b.height});
    const double s = 1.15;
    w.push_back({b.x + 0.5 * b.width * (1 - s), b.y + 0.5 * b.height * (1 - s), s * b.width, s * b.height});
  }
  // Background: the poster wall, the floor, the ceiling lights; a small far window; sizes that
  // enlarge (box < 128 px) and shrink.
  w.push_back({250, 80, 60, 120});
  w.push_back({230, 300, 90, 180});
  w.push_back({330, 0, 70, 140});
  w.push_back({600, 200, 30, 60});
  w.push_back({470, 330, 50, 100.5});
  // Partly outside the image (black padding on each side) and wholly outside.
  w.push_back({-60, 100, 150, 300});
  w.push_back({560, 150, 150, 300});
  w.push_back({200, -80, 120, 240});
  w.push_back({100, 350, 110, 220});
  w.push_back({700, 100, 60, 120});
  return w;
}

}  // namespace

TEST(PclClassifierCrossCheck, ScoresWindowsAndFeaturesEqualPclsOnTheFivePeopleFrame) {
  RGBDP_REQUIRE_SHARED(rgbd_people::test::kPclSvm);
  RGBDP_REQUIRE_SHARED(kFrame);
  const Frame frame = pcdToFrame(readPcdFile(test::sharedData(kFrame)));
  ASSERT_EQ(frame.color.type(), CV_8UC3);
  ASSERT_EQ(frame.color.cols, 640);
  pcl::PointCloud<pcl::RGB>::Ptr image = test::toPclImage(frame.color);

  pcl::people::PersonClassifier<pcl::RGB> theirs;
  ASSERT_TRUE(theirs.loadSVMFromFile(test::sharedData(rgbd_people::test::kPclSvm)));
  const detect::LinearSvm svm = detect::loadLinearSvm(test::sharedData(rgbd_people::test::kPclSvm));
  {
    int wh = 0, ww = 0;
    std::vector<float> weights;
    float offset = 0;
    theirs.getSVM(wh, ww, weights, offset);
    ASSERT_EQ(weights.size(), svm.weights.size());
    EXPECT_EQ(wh, svm.window_height);
    EXPECT_EQ(ww, svm.window_width);
    EXPECT_EQ(offset, static_cast<float>(svm.bias));
    for (std::size_t i = 0; i < weights.size(); ++i) ASSERT_EQ(weights[i], svm.weights[i]) << "weight " << i;
  }
  const std::unique_ptr<detect::PersonClassifier> ours = detect::makePclClassifier(svm);

  const std::vector<cv::Rect2d> boxes = windows();
  ASSERT_GE(boxes.size(), 20u);
  double max_rel = 0, max_abs = 0, max_feature = 0;
  int max_pixel = 0;
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    const cv::Rect2d& b = boxes[k];
    const float hp = static_cast<float>(b.height), xc = static_cast<float>(b.x + 0.5 * b.width),
                yc = static_cast<float>(b.y + 0.5 * b.height);
    const double pcl_score = theirs.evaluate(hp, xc, yc, image);
    const double our_score = ours->score(frame.color, b);
    ASSERT_TRUE(std::isfinite(pcl_score)) << k;
    const double abs_diff = std::abs(our_score - pcl_score);
    const double rel = abs_diff / std::max(1.0, std::abs(pcl_score));
    max_rel = std::max(max_rel, rel);
    max_abs = std::max(max_abs, abs_diff);
    EXPECT_LE(rel, 1e-4) << "window " << k << " [" << b.x << ", " << b.y << ", " << b.width << ", " << b.height
                         << "]: ours " << our_score << ", PCL " << pcl_score;

    // The window itself: PCL's copyMakeBorder + resize + its float conversion.
    const int height = static_cast<int>(std::floor((hp * 128) / (0.75 * 128) + 0.5));
    const int width = static_cast<int>(std::floor((hp * 64) / (0.75 * 128) + 0.5));
    const int xmin = static_cast<int>(std::floor(xc - width / 2 + 0.5));
    const int ymin = static_cast<int>(std::floor(yc - height / 2 + 0.5));
    pcl::PointCloud<pcl::RGB>::Ptr box(new pcl::PointCloud<pcl::RGB>), sample(new pcl::PointCloud<pcl::RGB>);
    theirs.copyMakeBorder(image, box, xmin, ymin, width, height);
    theirs.resize(box, sample, 64, 128);
    std::vector<float> pcl_window(3 * 64 * 128);
    for (int row = 0; row < 128; ++row)
      for (int col = 0; col < 64; ++col) {
        const pcl::RGB& p = (*sample)(col, row);
        pcl_window[row + 128 * col] = float(p.r) / 255;
        pcl_window[row + 128 * col + 8192] = float(p.g) / 255;
        pcl_window[row + 128 * col + 2 * 8192] = float(p.b) / 255;
      }
    const std::vector<float> our_window = detect::pclWindow(frame.color, b);
    ASSERT_EQ(our_window.size(), pcl_window.size());
    int differ = 0;
    for (std::size_t i = 0; i < our_window.size(); ++i) differ += our_window[i] != pcl_window[i];
    max_pixel = std::max(max_pixel, differ);
    EXPECT_EQ(differ, 0) << "window " << k << ": values differing from PCL's window";

    // The features of the same window.
    pcl::people::HOG hog;
    std::vector<float> pcl_features(svm.weights.size(), 0.0f);
    hog.compute(pcl_window.data(), pcl_features.data());
    const std::vector<float> our_features = detect::pclHog(pcl_window);
    ASSERT_EQ(our_features.size(), pcl_features.size());
    double worst = 0;
    for (std::size_t i = 0; i < our_features.size(); ++i)
      worst = std::max(worst, double(std::abs(our_features[i] - pcl_features[i])));
    max_feature = std::max(max_feature, worst);
    EXPECT_LE(worst, 1e-6) << "window " << k << ": HOG features differ from pcl::people::HOG";
    std::printf("window %2zu [%7.1f %7.1f %6.1f %6.1f]  PCL %+.6f  ours %+.6f\n", k, b.x, b.y, b.width, b.height,
                pcl_score, our_score);
  }
  std::printf("%zu windows: max score difference %.3g (relative %.3g), max feature difference %.3g, "
              "window values differing %d\n", boxes.size(), max_abs, max_rel, max_feature, max_pixel);

  // Time per window (thread CPU time, so other processes on a shared machine do not count), the same
  // box scored by PCL and by the library: printed for docs/detection-classifier.md.
  const auto cpu_us = [] {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return t.tv_sec * 1e6 + t.tv_nsec * 1e-3;
  };
  const cv::Rect2d& b0 = boxes[3];
  const int reps = 100;
  double sink = 0;
  double t0 = cpu_us();
  for (int i = 0; i < reps; ++i)
    sink += theirs.evaluate(static_cast<float>(b0.height), static_cast<float>(b0.x + 0.5 * b0.width + i % 3),
                            static_cast<float>(b0.y + 0.5 * b0.height), image);
  const double pcl_us = (cpu_us() - t0) / reps;
  t0 = cpu_us();
  for (int i = 0; i < reps; ++i) sink += ours->score(frame.color, {b0.x + i % 3, b0.y, b0.width, b0.height});
  const double our_us = (cpu_us() - t0) / reps;
  std::printf("time per %.0f px window: PCL's evaluate %.0f us, ours %.0f us (%.1fx) [%g]\n", b0.height, pcl_us,
              our_us, pcl_us / our_us, sink);

  // The five people are people for PCL's SVM at its test's confidence -1.5 (their own boxes).
  for (std::size_t i = 0; i < heads().size(); ++i)
    EXPECT_GT(ours->score(frame.color, boxes[3 * i]), -1.5) << "person " << i;
}
