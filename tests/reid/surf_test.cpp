// SURF at the joints (src/reid/surf.cpp): known answers on synthetic images.
#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "rgbd_people/reid/options.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/reid/signature.h"
#include "synthetic_person.h"

namespace rgbd_people::reid {
namespace {

/// A VGA view with a vertical step edge (dark left, bright right) between columns 319 and 320, the
/// whole image is the person at 2.5 m; HipCenter projects onto the edge (319.5, 239.5), the other
/// joints 60 px apart on a grid over the image.
PersonView stepEdgeView(int dark = 50, int bright = 200) {
  PersonView v;
  const Intrinsics K = Intrinsics::kinectV1();
  v.frame.color_intrinsics = v.frame.depth_intrinsics = K;
  v.frame.color = cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(dark));
  v.frame.color.colRange(320, 640).setTo(cv::Scalar::all(bright));
  v.frame.depth = cv::Mat(480, 640, CV_32F, cv::Scalar(2.5f));
  v.mask = cv::Mat(480, 640, CV_8U, cv::Scalar(255));
  for (std::size_t i = 0; i < v.skeleton.size(); ++i) {
    const double u = 100 + 60.0 * double(i % 8), w = 120 + 100.0 * double(i / 8);
    v.skeleton[i].position = K.backproject(u, w, 2.5);
    v.skeleton[i].state = JointState::Tracked;
  }
  v.skeleton[KinectJoint::HipCenter].position = Eigen::Vector3d(0, 0, 2.5);
  return v;
}

ReidOptions surfOptions() {
  ReidOptions o;
  o.method = "surf";
  return o;
}

TEST(Surf, StepEdgeGivesDominantPositiveSumDx) {
  auto e = makeExtractor(surfOptions());
  ASSERT_EQ(e->dims(), 64);
  EXPECT_EQ(e->metric(), Metric::L2);
  const PersonView v = stepEdgeView();
  const Signature s = e->compute(v);
  ASSERT_EQ(s.rows.rows, 20);
  ASSERT_EQ(s.rows.type(), CV_32F);
  const int hip = int(KinectJoint::HipCenter);
  ASSERT_TRUE(s.valid[std::size_t(hip)]);
  const float* d = s.rows.ptr<float>(hip);
  double sdx = 0, sdy = 0, sadx = 0, sady = 0, n2 = 0;
  for (int k = 0; k < 16; ++k) {
    sdx += d[4 * k], sdy += d[4 * k + 1], sadx += d[4 * k + 2], sady += d[4 * k + 3];
    EXPECT_GE(d[4 * k + 2], std::abs(d[4 * k]) - 1e-6f);  // |dx| sums bound dx sums
  }
  for (int k = 0; k < 64; ++k) n2 += double(d[k]) * d[k];
  EXPECT_NEAR(n2, 1.0, 1e-5);
  EXPECT_GT(sdx, 0.5);                 // bright on the right: positive dx
  EXPECT_NEAR(sdy, 0.0, 1e-6);         // no vertical gradient at all
  EXPECT_NEAR(sady, 0.0, 1e-6);
  EXPECT_NEAR(sdx, sadx, 1e-6);        // every response points the same way
  // The edge runs between the two middle columns of subregions: only they carry it, the rows near
  // the keypoint most (Gaussian weighting).
  EXPECT_GT(d[4 * (1 * 4 + 1)], d[4 * (0 * 4 + 1)]);
  for (int row = 0; row < 4; ++row) {
    EXPECT_NEAR(d[4 * (row * 4 + 0)], 0.0f, 1e-6f);
    EXPECT_GT(d[4 * (row * 4 + 1)], 0.04f);
    EXPECT_GT(d[4 * (row * 4 + 2)], 0.04f);
    EXPECT_NEAR(d[4 * (row * 4 + 1)], d[4 * (row * 4 + 2)], 1e-6f);  // symmetric about the edge
    EXPECT_NEAR(d[4 * (row * 4 + 3)], 0.0f, 1e-6f);
  }
  // Joints on the uniform parts: all-zero descriptor, still a valid observation.
  const int knee = int(KinectJoint::KneeLeft);  // (400, 220): uniform bright region
  ASSERT_TRUE(s.valid[std::size_t(knee)]);
  EXPECT_EQ(cv::norm(s.rows.row(knee)), 0.0);
  EXPECT_EQ(s.state[std::size_t(hip)], JointState::Tracked);
}

TEST(Surf, ContrastInvariantAndOppositeEdgeFlipsSign) {
  auto e = makeExtractor(surfOptions());
  const int hip = int(KinectJoint::HipCenter);
  const Signature a = e->compute(stepEdgeView(50, 200));
  const Signature b = e->compute(stepEdgeView(20, 80));    // lower contrast, other offset
  const Signature c = e->compute(stepEdgeView(200, 50));   // edge the other way
  EXPECT_LT(cv::norm(a.rows.row(hip), b.rows.row(hip)), 1e-5);
  for (int k = 0; k < 16; ++k) {
    EXPECT_NEAR(c.rows.at<float>(hip, 4 * k), -a.rows.at<float>(hip, 4 * k), 1e-6f);
    EXPECT_NEAR(c.rows.at<float>(hip, 4 * k + 2), a.rows.at<float>(hip, 4 * k + 2), 1e-6f);
  }
}

TEST(Surf, TwiceTheResolutionWithTwiceTheFocalGivesTheSameDescriptor) {
  ReidOptions o = surfOptions();
  auto e = makeExtractor(o);
  // Texture at the joints: the striped cylinder person at 2.5 m, QVGA and VGA.
  PersonView v = test::cylinderPerson(320, 240, 2.5, [](const Eigen::Vector3d& p) { return test::stripedColour(p, 2.5); });
  PersonView v2 = v;
  cv::resize(v.frame.color, v2.frame.color, cv::Size(), 2, 2, cv::INTER_NEAREST);
  cv::resize(v.frame.depth, v2.frame.depth, cv::Size(), 2, 2, cv::INTER_NEAREST);
  cv::resize(v.mask, v2.mask, cv::Size(), 2, 2, cv::INTER_NEAREST);
  v2.frame.color_intrinsics = v.frame.color_intrinsics.scaled(2.0);
  v2.frame.depth_intrinsics = v.frame.depth_intrinsics.scaled(2.0);
  const Signature a = e->compute(v), b = e->compute(v2);
  int compared = 0;
  for (int i = 0; i < 20; ++i) {
    ASSERT_EQ(a.valid[std::size_t(i)], b.valid[std::size_t(i)]) << i;
    if (!a.valid[std::size_t(i)]) continue;
    EXPECT_GT(cv::norm(a.rows.row(i)), 0.99) << i;
    EXPECT_LT(cv::norm(a.rows.row(i), b.rows.row(i)), 1e-3) << i;
    ++compared;
  }
  EXPECT_EQ(compared, 20);
  // A different radius R changes the descriptor (it is computed over another window).
  o.radius_m = 0.2;
  const Signature c = makeExtractor(o)->compute(v);
  EXPECT_GT(cv::norm(a.rows.row(0), c.rows.row(0)), 0.05);
}

TEST(Surf, InvalidJointsAreZeroRows) {
  ReidOptions o = surfOptions();
  o.no_hands_feet = true;
  auto e = makeExtractor(o);
  PersonView v = stepEdgeView();
  v.mask.setTo(0);
  v.mask(cv::Rect(310, 220, 20, 40)).setTo(255);  // only around the hip centre
  v.skeleton[KinectJoint::Head].position = Eigen::Vector3d(0, 0, -1);   // behind the camera
  v.skeleton[KinectJoint::Spine].position = Eigen::Vector3d(10, 0, 1);  // off the image
  const Signature s = e->compute(v);
  const int hip = int(KinectJoint::HipCenter);
  for (int i = 0; i < 20; ++i) {
    if (i == hip) continue;
    EXPECT_EQ(s.valid[std::size_t(i)], 0) << i;
    EXPECT_EQ(cv::norm(s.rows.row(i)), 0.0) << i;
  }
  EXPECT_EQ(s.valid[std::size_t(hip)], 1);
  // NHF: a hand on the mask is still left out.
  v.mask.setTo(255);
  const Signature t = e->compute(v);
  EXPECT_EQ(t.valid[std::size_t(KinectJoint::HandLeft)], 0);
  EXPECT_EQ(t.valid[std::size_t(KinectJoint::ElbowLeft)], 1);
}

TEST(Surf, MalformedViewsThrow) {
  auto e = makeExtractor(surfOptions());
  PersonView v = stepEdgeView();
  PersonView no_colour = v;
  no_colour.frame.color = cv::Mat();
  EXPECT_THROW(e->compute(no_colour), Error);
  PersonView bad_mask = v;
  bad_mask.mask = cv::Mat(10, 10, CV_8U, cv::Scalar(255));
  EXPECT_THROW(e->compute(bad_mask), Error);
  PersonView no_k = v;
  no_k.frame.color_intrinsics = Intrinsics();
  EXPECT_THROW(e->compute(no_k), Error);
}

}  // namespace
}  // namespace rgbd_people::reid
