// Left/right mirroring of skeleton clips and mirrored training / test (docs/actions.md, "The body descriptor").
#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/core.hpp>

#include "rgbd_people/action/sequence.h"
#include "rgbd_people/action/skeleton_descriptor.h"
#include "rgbd_people/core/error.h"

namespace rgbd_people::action {
namespace {

using K = KinectJoint;

/// A person facing the camera, symmetric about their sagittal plane (x = 0 of the body), with both
/// hands raised by `raise` m (symmetric) or the right hand only (one-handed).
Skeleton person(double raise, bool both, Eigen::Vector3d offset = {0, 0.1, 2.5}) {
  Skeleton s(JointSet::Kinect20);
  auto set = [&](K j, double x, double y, double z = 0) {
    s[j].position = offset + Eigen::Vector3d(x, y, z);
    s[j].state = JointState::Tracked;
  };
  set(K::HipCenter, 0, 0);
  set(K::Spine, 0, -0.25);
  set(K::ShoulderCenter, 0, -0.5);
  set(K::Head, 0, -0.7);
  set(K::ShoulderLeft, 0.18, -0.48);
  set(K::ElbowLeft, 0.2, -0.2);
  set(K::WristLeft, 0.2, 0.05 - (both ? raise : 0), -0.1);
  set(K::HandLeft, 0.2, 0.12 - (both ? raise : 0), -0.1);
  set(K::ShoulderRight, -0.18, -0.48);
  set(K::ElbowRight, -0.2, -0.2);
  set(K::WristRight, -0.2, 0.05 - raise, -0.1);
  set(K::HandRight, -0.2, 0.12 - raise, -0.1);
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

std::vector<Skeleton> raising(bool both, int n = 16) {
  std::vector<Skeleton> clip;
  for (int i = 0; i < n; ++i) {
    Skeleton s = person(0.04 * i, both);
    s.stamp = i / 30.0;
    clip.push_back(s);
  }
  return clip;
}

/// The clip seen from another camera: rotated about the vertical and moved (a non-trivial pose).
std::vector<Skeleton> seenFrom(const std::vector<Skeleton>& clip, double yaw, Eigen::Vector3d t) {
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()).toRotationMatrix();
  std::vector<Skeleton> out = clip;
  for (Skeleton& s : out)
    for (std::size_t j = 0; j < s.size(); ++j) s[j].position = rot * s[j].position + t;
  return out;
}

TEST(Mirror, TwiceIsTheIdentity) {
  std::vector<Skeleton> clip = seenFrom(raising(false), 0.7, {0.4, 0, 1});
  clip[3][K::ElbowRight].orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, 2, 3).normalized()));
  const std::vector<Skeleton> twice = mirrorClip(mirrorClip(clip));
  ASSERT_EQ(twice.size(), clip.size());
  for (std::size_t i = 0; i < clip.size(); ++i) {
    EXPECT_DOUBLE_EQ(twice[i].stamp, clip[i].stamp);
    for (std::size_t j = 0; j < clip[i].size(); ++j) {
      EXPECT_EQ((twice[i][j].position - clip[i][j].position).norm(), 0.0) << i << " " << j;
      EXPECT_EQ(twice[i][j].state, clip[i][j].state);
    }
  }
  ASSERT_TRUE(twice[3][K::ElbowRight].orientation.has_value());
  EXPECT_LT((twice[3][K::ElbowRight].orientation->coeffs() - clip[3][K::ElbowRight].orientation->coeffs()).norm(), 1e-15);
}

TEST(Mirror, SwapsSidesAndFlipsX) {
  const Skeleton s = person(0.3, false, {0.5, 0.1, 2.5});
  Skeleton o = s;
  o[K::ElbowRight].orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()));
  const Skeleton m = mirrorSkeleton(o);
  // The raised right hand becomes a raised left hand at mirrored x.
  EXPECT_DOUBLE_EQ(m[K::HandLeft].position.x(), -s[K::HandRight].position.x());
  EXPECT_DOUBLE_EQ(m[K::HandLeft].position.y(), s[K::HandRight].position.y());
  EXPECT_DOUBLE_EQ(m[K::HandLeft].position.z(), s[K::HandRight].position.z());
  EXPECT_DOUBLE_EQ(m[K::Head].position.x(), -s[K::Head].position.x());
  // A rotation about the optical axis z turns the other way in the mirror.
  ASSERT_TRUE(m[K::ElbowLeft].orientation.has_value());
  EXPECT_FALSE(m[K::ElbowRight].orientation.has_value());
  const Eigen::AngleAxisd aa(*m[K::ElbowLeft].orientation);
  EXPECT_NEAR(aa.angle() * aa.axis().z(), -0.4, 1e-12);
}

TEST(Mirror, SymmetricActionHasTheSameBodyDescriptor) {
  // Both hands raised symmetrically, seen from an oblique camera: the mirror is the same action seen
  // from a mirrored camera, and the body descriptor is view-invariant, so it is unchanged.
  const std::vector<Skeleton> clip = seenFrom(raising(true), 0.6, {0.8, 0, 0.5});
  const cv::Mat a = bodyClipDescriptor(clip, 1.75), b = bodyClipDescriptor(mirrorClip(clip), 1.75);
  ASSERT_EQ(a.cols, b.cols);
  EXPECT_LT(cv::norm(a, b, cv::NORM_INF), 1e-4);
  // A one-handed action changes under the mirror (the raised hand is the other one).
  const std::vector<Skeleton> one = seenFrom(raising(false), 0.6, {0.8, 0, 0.5});
  EXPECT_GT(cv::norm(bodyClipDescriptor(one, 1.75), bodyClipDescriptor(mirrorClip(one), 1.75), cv::NORM_INF), 0.1);
  // ... and its mirror equals the left-handed performance (built directly).
  std::vector<Skeleton> left;
  for (const Skeleton& s : raising(false)) left.push_back(mirrorSkeleton(s));  // mirror at x = 0 of the camera
  EXPECT_LT(cv::norm(bodyClipDescriptor(mirrorClip(one), 1.75), bodyClipDescriptor(left, 1.75), cv::NORM_INF), 1e-4);
}

TEST(Mirror, SkeletonClipFeaturesFillMirroredRows) {
  ActionOptions o;
  const std::vector<Skeleton> clip = raising(false);
  EXPECT_TRUE(skeletonClipFeatures(clip, "body", o).mirrored.empty());
  o.mirror_train = true;
  for (const char* m : {"dP", "dO", "dTOT", "body"}) {
    const ClipFeatures f = skeletonClipFeatures(clip, m, o);
    ASSERT_EQ(f.mirrored.rows, f.frames.rows) << m;
    ASSERT_EQ(f.mirrored.cols, f.frames.cols) << m;
    EXPECT_GT(cv::norm(f.frames, f.mirrored, cv::NORM_INF), 1e-3) << m;
    // The mirrored rows are the features of the mirrored clip.
    o.mirror_train = false;
    EXPECT_EQ(cv::norm(f.mirrored, skeletonClipFeatures(mirrorClip(clip), m, o).frames, cv::NORM_INF), 0.0) << m;
    o.mirror_train = true;
  }
  // dP of a mirrored frame: x of every joint negated, sides swapped.
  const ClipFeatures p = skeletonClipFeatures(clip, "dP", o);
  const int hr = 3 * static_cast<int>(K::HandRight), hl = 3 * static_cast<int>(K::HandLeft);
  EXPECT_FLOAT_EQ(p.mirrored.at<float>(5, hl), -p.frames.at<float>(5, hr));
  EXPECT_FLOAT_EQ(p.mirrored.at<float>(5, hl + 1), p.frames.at<float>(5, hr + 1));
}

TEST(Mirror, MirroredTrainingRecognizesTheOtherHand) {
  // Class 0 = raise the right hand, class 1 = squat-like (both knees forward). Trained on right-handed
  // raises only; tested on a left-handed raise: nearest neighbour needs the mirrored training clip.
  auto squat = [](int n) {
    std::vector<Skeleton> c;
    for (int i = 0; i < n; ++i) {
      Skeleton s = person(0, false);
      for (K j : {K::HipCenter, K::Spine, K::ShoulderCenter, K::Head, K::ShoulderLeft, K::ElbowLeft, K::WristLeft,
                  K::HandLeft, K::ShoulderRight, K::ElbowRight, K::WristRight, K::HandRight, K::HipLeft, K::HipRight})
        s[j].position.y() += 0.02 * i;
      c.push_back(s);
    }
    return c;
  };
  ActionOptions o;
  o.classifier = ActionClassifier::NearestNeighbour;
  o.frames = 1;
  o.pca_variance = 0;
  std::vector<ClipFeatures> train;
  for (int k = 0; k < 2; ++k) {
    const std::vector<Skeleton> c = k == 0 ? raising(false, 14) : squat(14);
    o.mirror_train = true;
    ClipFeatures f = skeletonClipFeatures(c, "body", o);
    f.label = k;
    train.push_back(f);
  }
  // The left-handed raise: exactly the mirror of the training raise.
  const ClipFeatures test = skeletonClipFeatures(mirrorClip(raising(false, 14)), "body", o);
  o.mirror_train = false;
  const auto plain = trainClipClassifier(train, 2, o);
  o.mirror_train = true;
  const auto mirrored = trainClipClassifier(train, 2, o);
  std::vector<double> s_plain, s_mirror;
  plain->predict(test, nullptr, &s_plain);
  EXPECT_EQ(mirrored->predict(test, nullptr, &s_mirror), 0);
  EXPECT_NEAR(s_mirror[0], 1.0, 1e-6);  // distance 0 to the mirrored training clip
  EXPECT_LT(s_plain[0], 0.99);
  // mirror_test: the test clip's own mirror (= the training raise) is scored too and averaged.
  o.mirror_train = false;
  o.mirror_test = true;
  const auto tested = trainClipClassifier(train, 2, o);
  std::vector<double> s_test;
  EXPECT_EQ(tested->predict(test, nullptr, &s_test), 0);
  EXPECT_NEAR(s_test[0], 0.5 * (1.0 + s_plain[0]), 1e-6);
  // A mirrored block of the wrong width is refused.
  train[1].mirrored = cv::Mat::zeros(1, 3, CV_32F);
  EXPECT_THROW(trainClipClassifier(train, 2, o), Error);
}

TEST(Mirror, BodyPyramidLevels) {
  const std::vector<Skeleton> clip = raising(false);
  const int dim = 2 * (3 * 20 + 3 + 45 + 9);
  EXPECT_EQ(bodyClipDescriptor(clip, 1.75, 3).cols, dim * 8);
  EXPECT_EQ(bodyClipDescriptor(clip, 1.75, 4).cols, dim * 16);
  EXPECT_EQ(bodyClipDescriptor(clip, 1.75, 1).cols, dim * 2);
  // The first levels are shared.
  EXPECT_EQ(cv::norm(bodyClipDescriptor(clip, 1.75, 4).colRange(0, 7 * dim), bodyClipDescriptor(clip, 1.75, 3).colRange(0, 7 * dim),
                     cv::NORM_INF),
            0.0);
  EXPECT_THROW(bodyClipDescriptor(clip, 1.75, 0), Error);
  EXPECT_THROW(bodyClipDescriptor(clip, 1.75, 7), Error);
  ActionOptions o;
  o.body_levels = 0;
  EXPECT_THROW(o.validate(), Error);
}

TEST(BodyDescriptor, JointAngles) {
  // Right upper arm hanging, forearm pointing forward (towards the camera, -z): a right angle at the
  // elbow; the upper arm points opposite the trunk (pi).
  std::vector<Skeleton> clip(6, person(0, false));
  for (Skeleton& s : clip) {
    s[K::ShoulderRight].position = Eigen::Vector3d(-0.18, -0.38, 2.5);
    s[K::ElbowRight].position = Eigen::Vector3d(-0.18, -0.1, 2.5);
    s[K::WristRight].position = Eigen::Vector3d(-0.18, -0.1, 2.25);
    s[K::HandRight].position = Eigen::Vector3d(-0.18, -0.1, 2.2);
  }
  const cv::Mat d = bodyClipDescriptor(clip, 1.75);
  const int angles = 3 * 20 + 3 + 45;  // first angle column of the whole-clip mean
  EXPECT_NEAR(d.at<float>(0, angles + 1), M_PI / 2, 1e-5);  // right elbow
  EXPECT_NEAR(d.at<float>(0, angles + 3), M_PI, 1e-3);      // right upper arm vs trunk
  EXPECT_NEAR(d.at<float>(0, angles + 5), M_PI, 1e-3);      // right knee: straight leg
  EXPECT_NEAR(d.at<float>(0, angles + 8), 0.0, 1e-3);       // upright trunk
  // A still clip: zero angle velocities.
  const int pose_dim = angles + 9;
  EXPECT_NEAR(d.at<float>(0, pose_dim + angles + 1), 0.0, 1e-6);
}

}  // namespace
}  // namespace rgbd_people::action
