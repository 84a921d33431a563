#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "rgbd_people/core/error.h"
#include "rgbd_people/core/frame.h"
#include "rgbd_people/core/ground_plane.h"
#include "rgbd_people/core/intrinsics.h"
#include "rgbd_people/core/track.h"

using namespace rgbd_people;

TEST(Intrinsics, KinectDefaultsAndScaling) {
  const Intrinsics k = Intrinsics::kinectV1();
  EXPECT_EQ(k.fx, 525.0);
  EXPECT_EQ(k.cx, 319.5);
  EXPECT_EQ(k.width, 640);
  const Intrinsics q = k.scaled(0.5);  // QVGA
  EXPECT_DOUBLE_EQ(q.fx, 262.5);
  EXPECT_DOUBLE_EQ(q.cx, 159.5);
  EXPECT_DOUBLE_EQ(q.cy, 119.5);
  EXPECT_EQ(q.width, 320);
  const Intrinsics qq = k.scaled(0.25);  // QQVGA
  EXPECT_DOUBLE_EQ(qq.cx, 79.5);
  EXPECT_EQ(qq.height, 120);
  EXPECT_EQ(k.resized(160, 120), qq);
  // A point projects to the same relative position at every resolution.
  const Eigen::Vector3d p(0.3, -0.2, 2.0);
  const Eigen::Vector2d a = k.project(p), b = qq.project(p);
  EXPECT_NEAR((b.x() + 0.5) * 4 - 0.5, a.x(), 1e-9);
  EXPECT_NEAR((b.y() + 0.5) * 4 - 0.5, a.y(), 1e-9);
}

TEST(Intrinsics, BackprojectInvertsProject) {
  const Intrinsics k = Intrinsics::kinectV1();
  const Eigen::Vector3d p(-0.7, 0.4, 3.1);
  const Eigen::Vector2d uv = k.project(p);
  EXPECT_TRUE(k.backproject(uv.x(), uv.y(), p.z()).isApprox(p, 1e-12));
}

TEST(Intrinsics, ValidateNamesTheBadValue) {
  Intrinsics k = Intrinsics::kinectV1();
  k.fx = 0;
  EXPECT_FALSE(k.valid());
  try {
    k.validate("cam.yaml");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "cam.yaml: invalid intrinsics: fx = 0 (must be a positive number)");
    EXPECT_EQ(e.source(), "cam.yaml");
  }
  k = Intrinsics::kinectV1();
  k.cy = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(k.validate("x"), Error);
  k = Intrinsics::kinectV1();
  k.height = -1;
  EXPECT_THROW(k.validate("x"), Error);
}

TEST(Error, IsOneLine) {
  const Error e("a.pcd", "bad\nheader");
  EXPECT_EQ(std::string(e.what()), "a.pcd: bad header");
}

TEST(GroundPlane, NormalisesPclCoefficients) {
  // PCL's five-people test plane: normal points down in the camera frame, d < 0.
  const GroundPlane g(-0.0103586, 0.997011, 0.0765573, -1.26614);
  EXPECT_NEAR(g.normal().norm(), 1.0, 1e-12);
  EXPECT_LT(g.normal().y(), 0);  // up = -y in the optical frame
  EXPECT_GT(g.offset(), 0);
  const double scale = Eigen::Vector3d(-0.0103586, 0.997011, 0.0765573).norm();
  EXPECT_NEAR(g.offset(), 1.26614 / scale, 1e-9);  // camera height
  EXPECT_NEAR(g.height(Eigen::Vector3d::Zero()), g.offset(), 1e-12);
  // A floor point has height 0; a point 1.7 m above it along the normal has height 1.7.
  const Eigen::Vector3d floor = g.project(Eigen::Vector3d(0.5, 1.0, 3.0));
  EXPECT_NEAR(g.height(floor), 0.0, 1e-12);
  EXPECT_NEAR(g.height(floor + 1.7 * g.normal()), 1.7, 1e-12);
}

TEST(GroundPlane, GroundFrameIsRep103) {
  const GroundPlane g(0, -1, 0, 1.2);  // camera 1.2 m above a level floor, looking forward
  const Eigen::Isometry3d T = g.groundFromCamera();
  EXPECT_TRUE((T * Eigen::Vector3d(0, 0, 0)).isApprox(Eigen::Vector3d(0, 0, 1.2), 1e-12));
  EXPECT_TRUE((T * Eigen::Vector3d(0, 1.2, 2.0)).isApprox(Eigen::Vector3d(2.0, 0, 0), 1e-12));   // forward
  EXPECT_TRUE((T * Eigen::Vector3d(-1, 1.2, 0.0)).isApprox(Eigen::Vector3d(0, 1.0, 0), 1e-12));  // left = +y
  EXPECT_THROW(GroundPlane(0, 0, 1, 2).groundFromCamera(), Error);  // looking straight at the floor
}

TEST(GroundPlane, FromPointsAndErrors) {
  const GroundPlane g = GroundPlane::fromPoints({0, 1, 1}, {1, 1, 2}, {-1, 1, 3});
  EXPECT_TRUE(g.normal().isApprox(Eigen::Vector3d(0, -1, 0), 1e-12));
  EXPECT_NEAR(g.offset(), 1.0, 1e-12);
  EXPECT_NEAR(g.angleTo(GroundPlane(0, 1, 0, -1)), 0.0, 1e-7);
  EXPECT_THROW(GroundPlane::fromPoints({0, 0, 1}, {0, 0, 2}, {0, 0, 3}), Error);
  EXPECT_THROW(GroundPlane(0, 0, 0, 1), Error);
  EXPECT_THROW(GroundPlane(0, 1, 0, 0), Error);
  EXPECT_THROW(GroundPlane(std::nan(""), 1, 0, 1), Error);
}

TEST(Frame, ValidateAndPoints) {
  Frame f;
  EXPECT_THROW(f.validate(), Error);  // empty
  const Intrinsics k = Intrinsics::kinectV1().scaled(0.125);  // 80x60
  f.depth = cv::Mat(k.height, k.width, CV_32FC1, cv::Scalar(2.0f));
  f.depth.at<float>(0, 0) = std::numeric_limits<float>::quiet_NaN();
  f.depth.at<float>(1, 0) = 0.0f;
  f.depth_intrinsics = k;
  EXPECT_NO_THROW(f.validate());
  EXPECT_EQ(f.validDepthCount(), static_cast<std::size_t>(80 * 60 - 2));
  const Eigen::Vector3f p = f.pointAt(10, 20);
  EXPECT_TRUE(p.isApprox(k.backproject(10, 20, 2.0).cast<float>()));
  EXPECT_TRUE(std::isnan(f.pointAt(0, 0).z()));
  EXPECT_TRUE(std::isnan(f.pointAt(-1, 0).z()));
  f.points = depthToPoints(f.depth, k);
  const Intrinsics est = estimateIntrinsicsFromPoints(f.points, "test");
  EXPECT_NEAR(est.fx, k.fx, 1e-3);
  EXPECT_NEAR(est.cx, k.cx, 1e-3);
  EXPECT_NEAR(est.cy, k.cy, 1e-3);
  f.depth_intrinsics.width = 81;
  EXPECT_THROW(f.validate(), Error);
  f.depth_intrinsics = k;
  f.color = cv::Mat(10, 10, CV_8UC1);
  EXPECT_THROW(f.validate(), Error);
}

TEST(Frame, EstimateIntrinsicsNeedsPoints) {
  cv::Mat pts(10, 10, CV_32FC3, cv::Scalar::all(std::numeric_limits<float>::quiet_NaN()));
  EXPECT_THROW(estimateIntrinsicsFromPoints(pts, "few"), Error);
}

TEST(Track, StateNames) {
  for (TrackState s : {TrackState::New, TrackState::Validated, TrackState::Occluded, TrackState::Deleted})
    EXPECT_EQ(trackStateFromString(toString(s)), s);
  EXPECT_THROW(trackStateFromString("lost"), Error);
}

TEST(Error, PrintableExcerpt) {
  EXPECT_EQ(printableExcerpt("abc"), "abc");
  EXPECT_EQ(printableExcerpt("a\nb\x01\xff", 10), "a?b??");
  EXPECT_EQ(printableExcerpt("0123456789", 4), "0123...");
  EXPECT_EQ(printableExcerpt("", 4), "");
}
