#include "rgbd_people/viz/topview.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "rgbd_people/core/error.h"
#include "rgbd_people/viz/draw.h"
#include "support/test_support.h"

namespace fs = std::filesystem;
using namespace rgbd_people;

namespace {

int countColor(const cv::Mat& img, const cv::Scalar& c) {
  int n = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      n += p[0] == c[0] && p[1] == c[1] && p[2] == c[2];
    }
  return n;
}

// Two people walking for 4 s at 10 Hz: id 1 along x from (0,0) to (4,0), id 2 on a circle arc.
std::vector<TrackFrame> walk() {
  std::vector<TrackFrame> frames;
  for (int i = 0; i <= 40; ++i) {
    TrackFrame f;
    f.frame = i;
    f.stamp = 0.1 * i;
    Track a;
    a.id = 1;
    a.state = TrackState::Validated;
    a.world_xyz = {0.1 * i, 0.0, 0.9};
    f.tracks.push_back(a);
    Track b = a;
    b.id = 2;
    b.world_xyz = {2.0 + 1.5 * std::cos(0.05 * i), 1.0 + 1.5 * std::sin(0.05 * i), 0.9};
    f.tracks.push_back(b);
    Track gone = a;
    gone.id = 3;
    gone.state = TrackState::Deleted;
    gone.world_xyz = {50, 50, 0};  // would blow the bounds up if drawn
    f.tracks.push_back(gone);
    frames.push_back(f);
  }
  return frames;
}

}  // namespace

TEST(TopView, PngSizeAndTrajectoryColours) {
  const std::string path = test::tempDir() + "/top.png";
  const std::vector<Eigen::Vector2d> robot = {{-0.5, -0.5}, {0.5, -0.5}, {1.5, -0.4}};
  OutputOptions opt;  // 80 px/m, 1 m margin
  plotTopView(path, walk(), robot, opt);
  const cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  // Data x in [-0.5, 4], y in [-0.5, 2.5 (arc top)] + 1 m margins -> 6.5 m x ~5 m at 80 px/m,
  // plus the fixed 100 px (x) and 95 px (y) of labels.
  const double y_top = 1.0 + 1.5 * std::sin(0.05 * 40 > M_PI / 2 ? M_PI / 2 : 0.05 * 40);
  EXPECT_EQ(img.cols, static_cast<int>(std::ceil(6.5 * 80)) + 100);
  EXPECT_EQ(img.rows, static_cast<int>(std::ceil((y_top + 0.5 + 2.0) * 80)) + 95);
  // Each trajectory is drawn in its id colour; the robot path in black.
  EXPECT_GT(countColor(img, colorForId(1)), 4 * 80);  // a 4 m long, 2 px thick line
  EXPECT_GT(countColor(img, colorForId(2)), 2 * 80);
  EXPECT_EQ(countColor(img, colorForId(3)), 0);
  EXPECT_GT(countColor(img, cv::Scalar(0, 0, 0)), 100);
  // Track 1's line passes through world (2, 0): pixel (70 + (2 - (-1.5)) * 80, 40 + (y1 - 0) * 80).
  const double y1 = y_top + 1.0;
  const cv::Vec3b p = img.at<cv::Vec3b>(static_cast<int>(std::lround(40 + y1 * 80)), 70 + 280);
  const cv::Scalar c1 = colorForId(1);
  EXPECT_EQ(p, cv::Vec3b(static_cast<uchar>(c1[0]), static_cast<uchar>(c1[1]), static_cast<uchar>(c1[2])));
}

TEST(TopView, EmptyInputGivesAGridAndScaleIsCapped) {
  const cv::Mat empty = renderTopView({}, {});
  EXPECT_EQ(empty.cols, static_cast<int>(std::ceil(2.0 * 80)) + 100);  // at least 2 m shown
  EXPECT_EQ(empty.rows, static_cast<int>(std::ceil(2.0 * 80)) + 95);
  // A 1 km long walk: the scale is reduced to stay within 4000 px.
  std::vector<TrackFrame> far(2);
  Track t;
  t.id = 4;
  t.world_xyz = {0, 0, 0};
  far[0].tracks.push_back(t);
  t.world_xyz = {1000, 1, 0};
  far[1].tracks.push_back(t);
  const cv::Mat big = renderTopView(far);
  EXPECT_LE(big.cols, 4000);
  EXPECT_GT(countColor(big, colorForId(4)), 1000);
  // NaN positions are left out; absurd coordinates throw instead of allocating.
  t.world_xyz = {NAN, 0, 0};
  far[1].tracks.push_back(t);
  EXPECT_NO_THROW(renderTopView(far));
  t.world_xyz = {1e308, -1e308, 0};
  far[1].tracks.push_back(t);
  far[0].tracks[0].world_xyz = {-1e308, 1e308, 0};
  EXPECT_THROW(renderTopView(far), Error);
  OutputOptions bad;
  bad.topview_pixels_per_metre = -1;
  EXPECT_THROW(renderTopView({}, {}, bad), Error);
}
