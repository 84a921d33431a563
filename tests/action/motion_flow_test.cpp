// 3D motion flow (thesis 5.2.1): coloured clouds, voxel grid, exact k-NN, matching, reciprocal
// correspondences, outlier rejection, bad input.
#include <gtest/gtest.h>

#include <random>

#include "rgbd_people/action/cloud.h"
#include "rgbd_people/action/motion_flow.h"
#include "rgbd_people/core/error.h"

namespace rgbd_people::action {
namespace {

constexpr double kDt = 1.0 / 30.0;

// A vertical sheet of points (x across, y down, z = 3 m) at `step` spacing, each with a random
// saturated colour (distinct in HSV).
ColoredCloud sheet(int nx, int ny, double step, unsigned seed, double stamp = 0.0) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> c(0, 255);
  ColoredCloud cl;
  cl.stamp = stamp;
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) {
      cl.xyz.emplace_back(float(x * step), float(y * step), 3.0f);
      cl.bgr.emplace_back(std::uint8_t(c(rng)), std::uint8_t(c(rng)), std::uint8_t(c(rng)));
    }
  return cl;
}

TEST(MotionFlow, HsvDistanceTreatsHueAsAnAngle) {
  const cv::Vec3b red_a(10, 0, 255), red_b(0, 10, 255), green(0, 255, 0);  // hue ~ -2.4 and +2.4 degrees
  EXPECT_LT(hsvDistance(red_a, red_b), 0.1f);
  EXPECT_GT(hsvDistance(red_a, green), 1.0f);
  EXPECT_FLOAT_EQ(hsvDistance(green, green), 0.0f);
  // Grey levels differ only by value: hue does not matter when there is no saturation.
  EXPECT_NEAR(hsvDistance(cv::Vec3b(100, 100, 100), cv::Vec3b(200, 200, 200)), 100.0f / 255.0f, 1e-5f);
}

TEST(MotionFlow, GridKnnIsExact) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  std::vector<Eigen::Vector3f> pts(700);
  for (auto& p : pts) p = Eigen::Vector3f(u(rng), 2 * u(rng), 0.3f * u(rng) + 3);
  const PointGrid grid(pts, 0.04f);
  std::vector<int> got;
  for (int q = 0; q < 40; ++q) {
    const Eigen::Vector3f x(1.4f * u(rng), 2.4f * u(rng), 3 + u(rng));  // some outside the box
    grid.knn(x, 50, got);
    std::vector<std::pair<float, int>> all;
    for (std::size_t i = 0; i < pts.size(); ++i) all.emplace_back((pts[i] - x).squaredNorm(), int(i));
    std::sort(all.begin(), all.end());
    ASSERT_EQ(got.size(), 50u);
    for (int k = 0; k < 50; ++k) EXPECT_EQ(got[std::size_t(k)], all[std::size_t(k)].second);
  }
  grid.knn(Eigen::Vector3f(0, 0, 3), 5000, got);
  EXPECT_EQ(got.size(), pts.size());
}

TEST(MotionFlow, RigidTranslationIsRecovered) {
  const ColoredCloud src = sheet(30, 40, 0.02, 1, 10.0);
  ColoredCloud dst = src;
  dst.stamp = 10.0 + kDt;
  const Eigen::Vector3f shift(0.03f, -0.01f, 0.02f);
  for (auto& p : dst.xyz) p += shift;
  const MotionFlow f = computeMotionFlow(src, dst, ActionOptions());
  EXPECT_NEAR(f.dt, kDt, 1e-12);
  ASSERT_GT(f.size(), src.size() * 95 / 100);
  const Eigen::Vector3f v = shift / float(kDt);
  std::size_t good = 0;
  for (std::size_t i = 0; i < f.size(); ++i) good += (f.velocity[i] - v).norm() < 1e-3f;
  EXPECT_EQ(good, f.size());
}

TEST(MotionFlow, ReciprocalCorrespondencesDropAPlantedDuplicateColour) {
  ColoredCloud src = sheet(20, 20, 0.02, 2, 0.0);
  const std::size_t a = 10 * 20 + 10, b = 10 * 20 + 13;  // b lies 0.06 m to the right of a
  src.bgr[a] = cv::Vec3b(0, 0, 255);
  ColoredCloud dst = src;
  dst.stamp = kDt;
  dst.bgr[b] = cv::Vec3b(0, 0, 255);  // a second red patch: its only HSV match is source a
  FlowSteps none{false, false, false};
  const MotionFlow all = computeMotionFlow(src, dst, ActionOptions(), none);
  bool wrong = false;
  for (std::size_t i = 0; i < all.size(); ++i)
    if (all.target_index[i] == int(b)) wrong = all.source_index[i] == int(a);
  ASSERT_TRUE(wrong) << "the planted point must match non-reciprocally";
  EXPECT_EQ(all.reciprocal, dst.size());

  FlowSteps recip{true, false, false};
  const MotionFlow kept = computeMotionFlow(src, dst, ActionOptions(), recip);
  for (std::size_t i = 0; i < kept.size(); ++i) EXPECT_NE(kept.target_index[i], int(b));
  EXPECT_EQ(kept.size(), dst.size() - 1);
  for (const auto& v : kept.velocity) EXPECT_LT(v.norm(), 1e-4f);  // everything else is static
}

TEST(MotionFlow, IsolatedFastPointIsDropped) {
  const ColoredCloud src = sheet(20, 20, 0.02, 4, 0.0);
  ColoredCloud dst = src;
  dst.stamp = kDt;
  dst.xyz[5 * 20 + 5].z() -= 0.05f;  // one point at 1.5 m/s
  for (int y = 12; y < 15; ++y)      // a 3 x 3 patch at 1.5 m/s
    for (int x = 12; x < 15; ++x) dst.xyz[std::size_t(y * 20 + x)].z() -= 0.05f;
  const FlowSteps no_isolated{true, true, false};
  const MotionFlow speed = computeMotionFlow(src, dst, ActionOptions(), no_isolated);
  EXPECT_EQ(speed.size(), 10u);
  const MotionFlow full = computeMotionFlow(src, dst, ActionOptions());
  EXPECT_EQ(full.moving, 10u);
  ASSERT_EQ(full.size(), 9u);
  for (int t : full.target_index) EXPECT_NE(t, 5 * 20 + 5);
  for (const auto& v : full.velocity) EXPECT_NEAR(v.z(), -1.5f, 1e-3f);
}

TEST(MotionFlow, BadInputThrows) {
  const ColoredCloud src = sheet(5, 5, 0.02, 5, 1.0);
  ColoredCloud dst = src;
  const ActionOptions o;
  EXPECT_THROW(computeMotionFlow(src, dst, o), Error);  // dt = 0
  dst.stamp = 0.5;
  EXPECT_THROW(computeMotionFlow(src, dst, o), Error);  // dt < 0
  dst.stamp = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(computeMotionFlow(src, dst, o), Error);
  dst.stamp = 2.0;
  dst.xyz[3].x() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(computeMotionFlow(src, dst, o), Error);
  dst.xyz[3].x() = 0;
  dst.bgr.pop_back();
  EXPECT_THROW(computeMotionFlow(src, dst, o), Error);
  dst.bgr.push_back(cv::Vec3b());
  ActionOptions bad;
  bad.flow_knn = 0;
  EXPECT_THROW(computeMotionFlow(src, dst, bad), Error);
  EXPECT_EQ(computeMotionFlow(ColoredCloud{{}, {}, 1.0}, dst, o).size(), 0u);
  EXPECT_THROW(voxelize(src, 0.0), Error);
  EXPECT_THROW(voxelize(src, std::numeric_limits<double>::infinity()), Error);
}

TEST(Cloud, VoxelGridKeepsCentroidsAndMeanColours) {
  ColoredCloud c;
  c.stamp = 2.0;
  c.xyz = {{0.001f, 0.001f, 1.001f}, {0.011f, 0.013f, 1.015f}, {0.05f, 0.0f, 1.0f}, {-0.001f, 0.0f, 1.0f}};
  c.bgr = {cv::Vec3b(10, 20, 30), cv::Vec3b(20, 40, 61), cv::Vec3b(1, 2, 3), cv::Vec3b(5, 5, 5)};
  const ColoredCloud v = voxelize(c, 0.02);
  ASSERT_EQ(v.size(), 3u);
  EXPECT_DOUBLE_EQ(v.stamp, 2.0);
  // Sorted by cell: (-1,0,50), (0,0,50), (2,0,50).
  EXPECT_NEAR(v.xyz[0].x(), -0.001f, 1e-6f);
  EXPECT_NEAR(v.xyz[1].x(), 0.006f, 1e-6f);
  EXPECT_NEAR(v.xyz[1].z(), 1.008f, 1e-6f);
  EXPECT_EQ(v.bgr[1], cv::Vec3b(15, 30, 46));  // 45.5 rounds up
  EXPECT_EQ(v.bgr[2], cv::Vec3b(1, 2, 3));
}

TEST(Cloud, PersonCloudLooksUpColourAtAnotherResolution) {
  Frame f;
  f.stamp = 4.0;
  f.depth_intrinsics = Intrinsics::kinectV1().scaled(0.25);  // 160 x 120
  f.color_intrinsics = Intrinsics::kinectV1();                 // 640 x 480
  f.depth = cv::Mat(120, 160, CV_32F, cv::Scalar(2.0f));
  f.depth.at<float>(60, 81) = std::numeric_limits<float>::quiet_NaN();
  f.color = cv::Mat(480, 640, CV_8UC3, cv::Scalar(0, 0, 0));
  f.color(cv::Rect(320, 0, 320, 480)).setTo(cv::Scalar(0, 255, 0));  // right half green
  cv::Mat mask = cv::Mat::zeros(120, 160, CV_8U);
  mask(cv::Rect(78, 60, 4, 1)).setTo(255);  // u = 78..81, one of them without depth
  const ColoredCloud c = personCloud(f, mask);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_DOUBLE_EQ(c.stamp, 4.0);
  EXPECT_EQ(c.bgr[0], cv::Vec3b(0, 0, 0));    // u = 78 -> colour u ~ 313.5
  EXPECT_EQ(c.bgr[2], cv::Vec3b(0, 255, 0));  // u = 80 -> colour u ~ 321.5
  EXPECT_NEAR(c.xyz[0].z(), 2.0f, 1e-6f);
  EXPECT_THROW(personCloud(f, cv::Mat::zeros(10, 10, CV_8U)), Error);
  EXPECT_THROW(personCloud(f, cv::Mat::zeros(120, 160, CV_16U)), Error);
}

}  // namespace
}  // namespace rgbd_people::action
