#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/core.hpp>

#include "rgbd_people/core/error.h"
#include "rgbd_people/pose/person_crop.h"

namespace rgbd_people::pose {
namespace {

Intrinsics vga() {
  Intrinsics k;
  k.width = 640;
  k.height = 480;
  k.fx = k.fy = 525.0;
  k.cx = 319.5;
  k.cy = 239.5;
  return k;
}

TEST(PersonCrop, ResamplesToTheForestFocalAndKeepsGeometry) {
  cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(std::nanf("")));
  cv::Mat mask(480, 640, CV_8UC1, cv::Scalar(0));
  cv::Rect body(300, 100, 40, 200);
  depth(body).setTo(2.0f);
  mask(body).setTo(255);
  depth.at<float>(151, 311) = std::nanf("");  // a sampled hole inside the person stays background
  SkeletonOptions o;
  const PersonCrop c = makePersonCrop(depth, mask, vga(), o, "test", 4);
  ASSERT_FALSE(c.depth.empty());
  EXPECT_DOUBLE_EQ(c.scale, 0.5);
  EXPECT_EQ(c.depth.cols, 20 + 8);
  EXPECT_EQ(c.depth.rows, 100 + 8);
  EXPECT_EQ(c.source_box, body);
  EXPECT_EQ(c.depth.at<float>(0, 0), 10.0f);
  EXPECT_EQ(c.mask.at<std::uint8_t>(0, 0), 0);
  EXPECT_EQ(c.depth.at<float>(50, 10), 2.0f);
  EXPECT_EQ(cv::countNonZero(c.mask), 20 * 100 - 1);
  // A crop pixel's 3D point equals the source pixel's under it (same ray within half a pixel).
  const cv::Point s = c.sourcePixel(10, 50, depth.size());
  const Eigen::Vector3d src = vga().backproject(s.x, s.y, 2.0);
  const Eigen::Vector3f p = c.pointAt(10, 50);
  EXPECT_NEAR(p.x(), src.x(), 2.0 / 525.0 * 1.01);
  EXPECT_NEAR(p.y(), src.y(), 2.0 / 525.0 * 1.01);
  EXPECT_FLOAT_EQ(p.z(), 2.0f);
  EXPECT_FALSE(c.pointAt(0, 0).allFinite());

  cv::Mat labels(480, 640, CV_8UC1, cv::Scalar(7));
  labels(cv::Rect(300, 100, 40, 100)).setTo(3);
  const cv::Mat cl = cropLabels(labels, c);
  EXPECT_EQ(cl.at<std::uint8_t>(0, 0), 255);
  EXPECT_EQ(cl.at<std::uint8_t>(10, 10), 3);
  EXPECT_EQ(cl.at<std::uint8_t>(90, 10), 7);
}

TEST(PersonCrop, EmptyMaskGivesEmptyCropAndBadInputsThrow) {
  cv::Mat depth(120, 160, CV_32FC1, cv::Scalar(1.0f));
  cv::Mat mask(120, 160, CV_8UC1, cv::Scalar(0));
  EXPECT_TRUE(makePersonCrop(depth, mask, vga().resized(160, 120), {}, "t").depth.empty());
  EXPECT_THROW(makePersonCrop(depth, cv::Mat(10, 10, CV_8UC1), vga(), {}, "t"), Error);
  EXPECT_THROW(makePersonCrop(depth, mask, Intrinsics{}, {}, "t"), Error);
  try {
    makePersonCrop(cv::Mat(120, 160, CV_16UC1), mask, vga(), {}, "frame_7.png");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("frame_7.png"), std::string::npos);
  }
}

}  // namespace
}  // namespace rgbd_people::pose
