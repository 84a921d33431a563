// Joint proposals: weighted mean shift on synthetic blobs (include/rgbd_people/pose/joint_proposals.h).
#include "rgbd_people/pose/joint_proposals.h"

#include <gtest/gtest.h>

#include <cmath>

#include "rgbd_people/core/error.h"

namespace rgbd_people::pose {
namespace {

// A flat person at depth z filling a w x h crop (every pixel on the person).
PersonCrop flatCrop(int w, int h, float z) {
  PersonCrop c;
  c.depth = cv::Mat(h, w, CV_32FC1, cv::Scalar(z));
  c.mask = cv::Mat(h, w, CV_8UC1, cv::Scalar(255));
  c.intrinsics.width = w;
  c.intrinsics.height = h;
  c.intrinsics.fx = c.intrinsics.fy = 262.5;
  c.intrinsics.cx = 0.5 * (w - 1);
  c.intrinsics.cy = 0.5 * (h - 1);
  return c;
}

struct Blob {
  int cls;
  cv::Point centre;
  int radius;
  float p;
};

// Every crop pixel classified; each blob paints probability p of its class on a disc.
PixelProbabilities paint(const PersonCrop& c, const std::vector<Blob>& blobs) {
  PixelProbabilities out;
  for (int y = 0; y < c.depth.rows; ++y)
    for (int x = 0; x < c.depth.cols; ++x) out.pixels.emplace_back(x, y);
  out.probs = cv::Mat(static_cast<int>(out.pixels.size()), kBodyClasses, CV_32F, cv::Scalar(0));
  for (std::size_t i = 0; i < out.pixels.size(); ++i) {
    const cv::Point q = out.pixels[i];
    float rest = 1.0f;
    for (const Blob& b : blobs) {
      const int dx = q.x - b.centre.x, dy = q.y - b.centre.y;
      if (dx * dx + dy * dy <= b.radius * b.radius) {
        out.probs.at<float>(static_cast<int>(i), b.cls) += b.p;
        rest -= b.p;
      }
    }
    // The rest spread over all classes: below the vote threshold everywhere.
    for (int c = 0; c < kBodyClasses; ++c) out.probs.at<float>(static_cast<int>(i), c) += std::max(0.0f, rest) / kBodyClasses;
  }
  return out;
}

Eigen::Vector3d pointOf(const PersonCrop& c, cv::Point px) { return c.pointAt(px.x, px.y).cast<double>(); }

TEST(JointProposals, MeanShiftFindsBlobCentresSortedByWeight) {
  const PersonCrop crop = flatCrop(160, 120, 2.0f);
  const int head = static_cast<int>(KinectJoint::Head), hand = static_cast<int>(KinectJoint::HandLeft);
  // Pixel pitch at 2 m: 7.6 mm; blobs 60 px (0.46 m) apart.
  const PixelProbabilities probs =
      paint(crop, {{head, {40, 40}, 9, 0.9f}, {hand, {110, 60}, 8, 0.8f}, {hand, {50, 95}, 5, 0.8f}});
  SkeletonOptions o;
  const auto modes = jointProposals(probs, crop, {}, o);
  ASSERT_EQ(modes.size(), static_cast<std::size_t>(kBodyClasses));
  ASSERT_EQ(modes[head].size(), 1u);
  EXPECT_LT((modes[head][0].position - pointOf(crop, {40, 40})).norm(), 0.01);
  ASSERT_EQ(modes[hand].size(), 2u);
  EXPECT_LT((modes[hand][0].position - pointOf(crop, {110, 60})).norm(), 0.01);
  EXPECT_LT((modes[hand][1].position - pointOf(crop, {50, 95})).norm(), 0.01);
  EXPECT_GT(modes[hand][0].weight, modes[hand][1].weight);
  // Weight: the summed p z^2 of the blob's pixels (all pixels of a lone blob reach its mode).
  double expected = 0;
  for (int y = 0; y < 120; ++y)
    for (int x = 0; x < 160; ++x)
      if ((x - 40) * (x - 40) + (y - 40) * (y - 40) <= 81) expected += (0.9 + 0.1 / kBodyClasses) * 4.0;
  EXPECT_NEAR(modes[head][0].weight, expected, 1e-3 * expected);
  // Classes nobody votes for have no mode.
  EXPECT_TRUE(modes[static_cast<int>(KinectJoint::FootRight)].empty());

  o.max_proposals = 1;
  EXPECT_EQ(jointProposals(probs, crop, {}, o)[hand].size(), 1u);
}

TEST(JointProposals, ProbabilityThresholdAndMerging) {
  const PersonCrop crop = flatCrop(120, 100, 3.0f);
  const int knee = static_cast<int>(KinectJoint::KneeLeft), elbow = static_cast<int>(KinectJoint::ElbowRight);
  // Below the 0.14 threshold (0.08 + 0.92 / 20): no vote. Two blobs 3 px apart (3.4 cm < bandwidth): one mode.
  const PixelProbabilities probs =
      paint(crop, {{knee, {30, 30}, 10, 0.08f}, {elbow, {70, 50}, 6, 0.5f}, {elbow, {73, 50}, 6, 0.5f}});
  const auto modes = jointProposals(probs, crop, {}, SkeletonOptions{});
  EXPECT_TRUE(modes[knee].empty());
  ASSERT_EQ(modes[elbow].size(), 1u);
  EXPECT_LT((modes[elbow][0].position - 0.5 * (pointOf(crop, {70, 50}) + pointOf(crop, {73, 50}))).norm(), 0.01);
}

TEST(JointProposals, PushBackMovesModesAlongTheViewingRay) {
  const PersonCrop crop = flatCrop(160, 120, 2.5f);
  const int shoulder = static_cast<int>(KinectJoint::ShoulderLeft);
  const PixelProbabilities probs = paint(crop, {{shoulder, {20, 25}, 7, 1.0f}});
  std::vector<float> push(kBodyClasses, 0.0f);
  const auto flat = jointProposals(probs, crop, push, SkeletonOptions{});
  push[shoulder] = 0.05f;
  const auto pushed = jointProposals(probs, crop, push, SkeletonOptions{});
  ASSERT_EQ(flat[shoulder].size(), 1u);
  ASSERT_EQ(pushed[shoulder].size(), 1u);
  const Eigen::Vector3d a = flat[shoulder][0].position, b = pushed[shoulder][0].position;
  EXPECT_NEAR((b - a).norm(), 0.05, 1e-9);
  EXPECT_NEAR(b.norm() - a.norm(), 0.05, 1e-9);              // away from the camera
  EXPECT_NEAR((b - a).normalized().dot(a.normalized()), 1.0, 1e-9);  // along the ray
  EXPECT_GT(b.z(), a.z());
  EXPECT_DOUBLE_EQ(pushed[shoulder][0].weight, flat[shoulder][0].weight);
}

TEST(JointProposals, DeterministicAndChecksItsInput) {
  const PersonCrop crop = flatCrop(80, 60, 1.5f);
  const PixelProbabilities probs = paint(crop, {{3, {20, 20}, 6, 0.7f}, {5, {60, 40}, 6, 0.7f}});
  const auto a = jointProposals(probs, crop, {}, SkeletonOptions{});
  const auto b = jointProposals(probs, crop, {}, SkeletonOptions{});
  for (int c = 0; c < kBodyClasses; ++c) {
    ASSERT_EQ(a[c].size(), b[c].size());
    for (std::size_t m = 0; m < a[c].size(); ++m) {
      EXPECT_EQ(a[c][m].position, b[c][m].position);
      EXPECT_EQ(a[c][m].weight, b[c][m].weight);
    }
  }
  PixelProbabilities bad = probs;
  bad.probs = cv::Mat(static_cast<int>(probs.pixels.size()), 7, CV_32F, cv::Scalar(0));
  EXPECT_THROW(jointProposals(bad, crop, {}, SkeletonOptions{}), Error);
  EXPECT_THROW(jointProposals(probs, crop, std::vector<float>(3, 0.f), SkeletonOptions{}), Error);
  // No pixels: no proposals, no error.
  const auto none = jointProposals(PixelProbabilities{}, crop, {}, SkeletonOptions{});
  for (const auto& m : none) EXPECT_TRUE(m.empty());
}

}  // namespace
}  // namespace rgbd_people::pose
