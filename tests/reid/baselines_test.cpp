// The thesis 4.1.9 baselines (src/reid/baselines.cpp): global and local RGB histograms, SIFT keypoints.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include <opencv2/imgproc.hpp>

#include "rgbd_people/reid/options.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/reid/signature.h"
#include "synthetic_person.h"

namespace rgbd_people::reid {
namespace {

Signature run(const std::string& method, const PersonView& v, int bins = 8) {
  ReidOptions o;
  o.method = method;
  o.hist_bins = bins;
  return makeExtractor(o)->compute(v);
}

PersonView redPerson() {
  return test::cylinderPerson(320, 240, 2.5, [](const Eigen::Vector3d&) { return cv::Vec3b(0, 0, 255); });
}

TEST(GlobalHist, UniformlyRedPersonPutsAllMassInOneBin) {
  for (int bins : {4, 8}) {
    const Signature s = run("global-hist", redPerson(), bins);
    EXPECT_EQ(s.metric, Metric::Bhattacharyya);
    EXPECT_FALSE(s.per_joint);
    ASSERT_EQ(s.rows.rows, 1);
    ASSERT_EQ(s.rows.cols, bins * bins * bins);
    ASSERT_EQ(s.valid, std::vector<std::uint8_t>{1});
    const int red = (bins - 1) * bins * bins;  // (r = bins-1, g = 0, b = 0); the grey background is out
    EXPECT_FLOAT_EQ(s.rows.at<float>(0, red), 1.0f);
    EXPECT_FLOAT_EQ(float(cv::sum(s.rows)[0]), 1.0f);
  }
}

TEST(GlobalHist, HalfAndHalfAndHigherResolutionColour) {
  // Top half red, bottom half blue: two bins, in proportion to the pixels.
  PersonView v = test::cylinderPerson(320, 240, 2.5, [](const Eigen::Vector3d& p) {
    return p.y() < 0 ? cv::Vec3b(0, 0, 255) : cv::Vec3b(255, 0, 0);
  });
  const Signature s = run("global-hist", v);
  const float red = s.rows.at<float>(0, 7 * 64), blue = s.rows.at<float>(0, 7);
  EXPECT_NEAR(red + blue, 1.0f, 1e-6f);
  EXPECT_NEAR(red, 0.9f / 1.7f, 0.02f);  // the cylinder spans y in [-0.9, 0.8]
  // A colour image of twice the depth resolution (registered): the same histogram.
  PersonView w = v;
  cv::resize(v.frame.color, w.frame.color, cv::Size(), 2, 2, cv::INTER_NEAREST);
  w.frame.color_intrinsics = v.frame.color_intrinsics.scaled(2.0);
  const Signature t = run("global-hist", w);
  EXPECT_LT(cv::norm(s.rows, t.rows, cv::NORM_L1), 1e-4);
  // An empty mask: no histogram.
  v.mask.setTo(0);
  EXPECT_EQ(run("global-hist", v).valid, std::vector<std::uint8_t>{0});
}

TEST(LocalHist, OneRowPerBoneWithTheBonesColour) {
  PersonView v = test::cylinderPerson(320, 240, 2.5, [](const Eigen::Vector3d& p) {
    return p.y() < -0.1 ? cv::Vec3b(0, 0, 255) : cv::Vec3b(255, 0, 0);  // red upper body, blue legs
  });
  const Signature s = run("local-hist", v);
  const auto& bones = Skeleton::bones(JointSet::Kinect20);
  ASSERT_EQ(s.rows.rows, int(bones.size()));
  ASSERT_EQ(s.valid.size(), bones.size());
  EXPECT_FALSE(s.per_joint);
  EXPECT_EQ(s.metric, Metric::Bhattacharyya);
  int checked = 0;
  for (std::size_t b = 0; b < bones.size(); ++b) {
    if (!s.valid[b]) {
      EXPECT_EQ(cv::norm(s.rows.row(int(b))), 0.0);
      continue;
    }
    EXPECT_NEAR(cv::sum(s.rows.row(int(b)))[0], 1.0, 1e-5);
    const auto [p, c] = bones[b];
    const double top = std::min(v.skeleton[std::size_t(p)].position.y(), v.skeleton[std::size_t(c)].position.y());
    if (top > 0.2) {  // knee-ankle: all blue
      EXPECT_FLOAT_EQ(s.rows.at<float>(int(b), 7), 1.0f);
      ++checked;
    }
    if (Skeleton::jointName(JointSet::Kinect20, std::size_t(c)) == "Head") {  // shoulder centre - head: all red
      EXPECT_FLOAT_EQ(s.rows.at<float>(int(b), 7 * 64), 1.0f);
      ++checked;
    }
  }
  EXPECT_GE(checked, 3);
  EXPECT_GE(std::accumulate(s.valid.begin(), s.valid.end(), 0), 8);
  // A bone with a missing joint has no histogram.
  v.skeleton[KinectJoint::Head].position = Eigen::Vector3d(NAN, NAN, NAN);
  const Signature t = run("local-hist", v);
  for (std::size_t b = 0; b < bones.size(); ++b)
    if (bones[b].second == int(KinectJoint::Head)) {
      EXPECT_EQ(t.valid[b], 0);
    }
  PersonView no_depth = v;
  no_depth.frame.depth = cv::Mat();
  EXPECT_THROW(run("local-hist", no_depth), Error);
}

TEST(SiftKeypoints, TexturedPatchHasKeypointsUniformHasNone) {
  PersonView v = redPerson();
  PersonView uniform = v;  // the person in the background's colour: nothing to detect
  uniform.frame.color.setTo(cv::Scalar(0, 0, 255));
  const Signature flat = run("sift-keypoints", uniform);
  EXPECT_EQ(flat.metric, Metric::KeypointRatio);
  EXPECT_EQ(flat.rows.rows, 0);
  EXPECT_EQ(flat.rows.cols, 128);
  EXPECT_TRUE(flat.valid.empty());
  // Random 4x4-pixel blocks inside the person (deterministic seed); texture outside the mask is ignored.
  cv::Mat noise(240 / 4, 320 / 4, CV_8UC3);
  cv::RNG rng(12345);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
  cv::Mat tex;
  cv::resize(noise, tex, cv::Size(320, 240), 0, 0, cv::INTER_NEAREST);
  PersonView t = v;
  t.frame.color = v.frame.color.clone();
  tex.copyTo(t.frame.color, v.mask);
  const Signature s = run("sift-keypoints", t);
  EXPECT_GE(s.rows.rows, 20);
  EXPECT_LE(s.rows.rows, 200);
  EXPECT_EQ(s.rows.type(), CV_32F);
  EXPECT_EQ(s.valid.size(), std::size_t(s.rows.rows));
  // The same texture on the background only: nothing inside the (uniform) person.
  PersonView b = v;
  b.frame.color = tex.clone();
  b.frame.color.setTo(cv::Scalar(0, 0, 255), v.mask);
  // Only keypoints on the silhouette's edge, whose support reaches into the background.
  EXPECT_LT(run("sift-keypoints", b).rows.rows, s.rows.rows / 4);
}

}  // namespace
}  // namespace rgbd_people::reid
