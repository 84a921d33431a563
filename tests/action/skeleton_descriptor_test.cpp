// Skeleton descriptors (src/action/skeleton_descriptor.cpp).
#include "rgbd_people/action/skeleton_descriptor.h"

#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/core.hpp>

#include "rgbd_people/core/error.h"

namespace rgbd_people::action {
namespace {

using K = KinectJoint;

/// A standing person in the optical frame (y down), 2 m in front of the camera, facing it.
/// Bone lengths: trunk 0.25 + 0.25 + 0.2 (head) = 0.7; legs 0.44 + 0.43 = 0.87 -> chain 1.57 m.
Skeleton standing(double scale = 1.0, Eigen::Vector3d offset = {0.3, 0.1, 2.0}) {
  Skeleton s(JointSet::Kinect20);
  auto set = [&](K j, double x, double y, double z = 0) {
    s[j].position = offset + scale * Eigen::Vector3d(x, y, z);
    s[j].state = JointState::Tracked;
  };
  // The person faces the camera: their left is the camera's right (+x in the optical frame).
  set(K::HipCenter, 0, 0);
  set(K::Spine, 0, -0.25);
  set(K::ShoulderCenter, 0, -0.5);
  set(K::Head, 0, -0.7);
  set(K::ShoulderLeft, 0.18, -0.48);
  set(K::ElbowLeft, 0.2, -0.2);
  set(K::WristLeft, 0.2, 0.05);
  set(K::HandLeft, 0.2, 0.12);
  set(K::ShoulderRight, -0.18, -0.48);
  set(K::ElbowRight, -0.2, -0.2);
  set(K::WristRight, -0.2, 0.05);
  set(K::HandRight, -0.2, 0.12);
  set(K::HipLeft, 0.1, 0.0);
  set(K::KneeLeft, 0.1, 0.44);
  set(K::AnkleLeft, 0.1, 0.87);
  set(K::FootLeft, 0.1, 0.9, -0.1);
  set(K::HipRight, -0.1, 0.0);
  set(K::KneeRight, -0.1, 0.44);
  set(K::AnkleRight, -0.1, 0.87);
  set(K::FootRight, -0.1, 0.9, -0.1);
  return s;
}

TEST(SkeletonDescriptor, PositionsRelativeToTheRootAndScaled) {
  const Skeleton s = standing();
  const cv::Mat d = jointPositionDescriptor(s, 2.0);
  ASSERT_EQ(d.cols, 60);
  EXPECT_FLOAT_EQ(d.at<float>(0, 0), 0.0f);  // root
  const int head = 3 * static_cast<int>(K::Head);
  EXPECT_NEAR(d.at<float>(0, head + 0), 0.0, 1e-6);
  EXPECT_NEAR(d.at<float>(0, head + 1), -1.4, 1e-6);  // -0.7 m * 2
  const int knee = 3 * static_cast<int>(K::KneeRight);
  EXPECT_NEAR(d.at<float>(0, knee + 0), -0.2, 1e-6);
  EXPECT_NEAR(d.at<float>(0, knee + 1), 0.88, 1e-6);
}

TEST(SkeletonDescriptor, HeightScalingToTheStandardHeight) {
  const double h = skeletonHeight(standing());
  EXPECT_NEAR(h, 1.57 * (1 + 0.18 / 1.57), 1e-9);  // 1.75 m
  EXPECT_NEAR(skeletonHeight(standing(0.8)), 0.8 * h, 1e-9);
  // A small person (0.8x) is scaled up to the standard height: same d_P as the full-size one.
  const std::vector<Skeleton> small(3, standing(0.8)), big(3, standing(1.0));
  EXPECT_NEAR(clipScale(small, 1.75), 1.75 / (0.8 * h), 1e-9);
  ActionOptions o;
  const ClipFeatures a = skeletonClipFeatures(small, "dP", o), b = skeletonClipFeatures(big, "dP", o);
  ASSERT_EQ(a.frames.rows, 3);
  EXPECT_LT(cv::norm(a.frames, b.frames, cv::NORM_INF), 1e-5);
}

TEST(SkeletonDescriptor, QuaternionOfAKnownBone) {
  Skeleton s = standing();
  // Left forearm horizontal towards +x: the rotation from up (0,-1,0) to +x is 90 deg about -z... check by
  // applying it.
  s[K::WristLeft].position = s[K::ElbowLeft].position + Eigen::Vector3d(0.25, 0, 0);
  const Eigen::Quaterniond q = linkOrientation(s, static_cast<int>(K::WristLeft));
  EXPECT_GE(q.w(), 0);
  const Eigen::Vector3d v = q * Eigen::Vector3d(0, -1, 0);
  EXPECT_NEAR(v.x(), 1.0, 1e-9);
  EXPECT_NEAR(v.y(), 0.0, 1e-9);
  EXPECT_NEAR(q.w(), std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(std::abs(q.z()), std::sqrt(0.5), 1e-9);
  // The spine points up: identity.
  const Eigen::Quaterniond up = linkOrientation(s, static_cast<int>(K::Spine));
  EXPECT_NEAR(up.w(), 1.0, 1e-9);
  // A tracker's orientation wins over the computed one (sign made canonical).
  s[K::Head].orientation = Eigen::Quaterniond(-0.5, -0.5, -0.5, -0.5);
  const Eigen::Quaterniond h = linkOrientation(s, static_cast<int>(K::Head));
  EXPECT_NEAR(h.w(), 0.5, 1e-12);
  EXPECT_NEAR(h.x(), 0.5, 1e-12);
  // Root: body frame of a person facing the camera: right axis = person's left hip -> right hip = -x.
  const Eigen::Matrix3d r = linkOrientation(s, static_cast<int>(K::HipCenter)).toRotationMatrix();
  EXPECT_NEAR(r(0, 0), -1.0, 1e-9);
  EXPECT_NEAR(r(1, 1), 1.0, 1e-9);
  const cv::Mat d = linkOrientationDescriptor(s);
  EXPECT_EQ(d.cols, 80);
  EXPECT_EQ(combinedDescriptor(s, 1.0).cols, 140);
  EXPECT_NEAR(d.at<float>(0, 4 * static_cast<int>(K::WristLeft)), std::sqrt(0.5), 1e-6);
}

TEST(SkeletonDescriptor, BodyDescriptorIgnoresTheViewpoint) {
  // The same clip seen from a camera rotated 60 degrees about the vertical axis and moved.
  std::vector<Skeleton> clip, turned;
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(M_PI / 3, Eigen::Vector3d::UnitY()).toRotationMatrix();
  for (int i = 0; i < 20; ++i) {
    Skeleton s = standing();
    s[K::HandRight].position += Eigen::Vector3d(0, -0.03 * i, 0.01 * i);  // raising a hand
    s[K::HipCenter].position += Eigen::Vector3d(0.0, 0.0, 0.0);
    clip.push_back(s);
    Skeleton t = s;
    for (std::size_t j = 0; j < t.size(); ++j) t[j].position = rot * s[j].position + Eigen::Vector3d(1, 0, 3);
    turned.push_back(t);
  }
  const cv::Mat a = bodyClipDescriptor(clip, 1.75), b = bodyClipDescriptor(turned, 1.75);
  ASSERT_EQ(a.cols, b.cols);
  EXPECT_LT(cv::norm(a, b, cv::NORM_INF), 1e-4);
  // ... but a different motion gives a different descriptor.
  std::vector<Skeleton> still(20, standing());
  EXPECT_GT(cv::norm(a, bodyClipDescriptor(still, 1.75), cv::NORM_INF), 0.1);
  ActionOptions o;
  const ClipFeatures f = skeletonClipFeatures(clip, "body", o);
  EXPECT_EQ(f.frames.rows, 1);
  EXPECT_TRUE(isClipLevelMethod("body"));
}

TEST(SkeletonDescriptor, FtpIsViewInvariantAndShiftInvariantInTime) {
  // A hand waving (a sinusoid over the clip): the same clip from another viewpoint gives the same
  // descriptor; a wave of another amplitude a different one; its layout is pairs x 3 x K x segments.
  auto waving = [](double amplitude, int shift) {
    std::vector<Skeleton> clip;
    for (int i = 0; i < 32; ++i) {
      Skeleton s = standing();
      s[K::HandRight].position += Eigen::Vector3d(amplitude * std::sin(2 * M_PI * (i + shift) / 32.0), 0, 0);
      clip.push_back(s);
    }
    return clip;
  };
  ActionOptions o;
  o.ftp_rotations = false;
  o.ftp_levels = 1;  // one segment: magnitudes do not see a circular shift in time
  const std::vector<Skeleton> clip = waving(0.2, 0);
  std::vector<Skeleton> turned = clip;
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitY()).toRotationMatrix();
  for (Skeleton& t : turned)
    for (std::size_t j = 0; j < t.size(); ++j) t[j].position = rot * t[j].position + Eigen::Vector3d(-1, 0, 2);
  const cv::Mat a = ftpClipDescriptor(clip, o);
  EXPECT_EQ(a.cols, 190 * 3 * o.ftp_coefficients);
  EXPECT_LT(cv::norm(a, ftpClipDescriptor(turned, o), cv::NORM_INF), 1e-4);
  EXPECT_LT(cv::norm(a, ftpClipDescriptor(waving(0.2, 8), o), cv::NORM_INF), 1e-4);  // a quarter period later
  EXPECT_GT(cv::norm(a, ftpClipDescriptor(waving(0.4, 0), o), cv::NORM_INF), 0.05);
  // With the bone pairs' relative rotations (19 bones: 171 pairs): also view- and shift-invariant.
  o.ftp_rotations = true;
  const cv::Mat r = ftpClipDescriptor(clip, o);
  EXPECT_EQ(r.cols, (190 + 171) * 3 * o.ftp_coefficients);
  EXPECT_LT(cv::norm(r, ftpClipDescriptor(turned, o), cv::NORM_INF), 1e-4);
  EXPECT_LT(cv::norm(r, ftpClipDescriptor(waving(0.2, 8), o), cv::NORM_INF), 1e-4);
  o.ftp_rotations = false;
  o.ftp_levels = 3;
  EXPECT_EQ(ftpClipDescriptor(clip, o).cols, 190 * 3 * o.ftp_coefficients * 7);
  const ClipFeatures f = skeletonClipFeatures(clip, "ftp", o);
  EXPECT_EQ(f.frames.rows, 1);
  EXPECT_TRUE(isClipLevelMethod("ftp"));
  o.ftp_levels = 0;
  EXPECT_THROW(o.validate(), Error);
}

TEST(SkeletonDescriptor, BadInput) {
  ActionOptions o;
  EXPECT_THROW(skeletonClipFeatures({}, "dP", o, "empty"), Error);
  std::vector<Skeleton> clip(2, standing());
  try {
    skeletonClipFeatures(clip, "angles", o);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("dTOT"), std::string::npos);
  }
  clip[1][K::Head].position.x() = std::nan("");
  EXPECT_THROW(skeletonClipFeatures(clip, "dP", o), Error);
  clip[1] = Skeleton(JointSet::Nite15);
  EXPECT_THROW(skeletonClipFeatures(clip, "dP", o), Error);
}

TEST(FeatureScaling, FittedOnTrainingClipsOnly) {
  ClipFeatures a, b, test;
  a.frames = (cv::Mat_<float>(2, 2) << 0, 5, 2, 5);
  b.frames = (cv::Mat_<float>(2, 2) << 4, 5, 6, 5);
  test.frames = (cv::Mat_<float>(1, 2) << 100, 9);
  const FeatureScaling f = fitFeatureScaling({a, b});
  EXPECT_FLOAT_EQ(f.mean.at<float>(0, 0), 3.0f);
  EXPECT_FLOAT_EQ(f.mean.at<float>(0, 1), 5.0f);
  EXPECT_NEAR(f.inv_std.at<float>(0, 0), 1.0 / std::sqrt(5.0), 1e-6);
  EXPECT_FLOAT_EQ(f.inv_std.at<float>(0, 1), 1.0f);  // constant feature
  // The test clip is scaled with the training statistics: it does not move them.
  const cv::Mat t = applyFeatureScaling(f, test.frames);
  EXPECT_NEAR(t.at<float>(0, 0), 97.0 / std::sqrt(5.0), 1e-4);
  EXPECT_FLOAT_EQ(t.at<float>(0, 1), 4.0f);
  const cv::Mat tr = applyFeatureScaling(f, a.frames);
  EXPECT_NEAR(tr.at<float>(0, 0), -3.0 / std::sqrt(5.0), 1e-6);
  EXPECT_THROW(applyFeatureScaling(f, cv::Mat::zeros(1, 3, CV_32F)), Error);
  EXPECT_THROW(fitFeatureScaling({}), Error);
}

}  // namespace
}  // namespace rgbd_people::action
