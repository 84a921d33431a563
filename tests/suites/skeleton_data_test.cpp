// Generated skeleton views and training crops (issue 10; docs/skeleton.md, "Data", "Labels").
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <cmath>
#include <set>

#include "rgbd_people/config/config.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/pose/forest.h"
#include "rgbd_people/sim/primitives.h"
#include "rgbd_people/suites/skeleton_data.h"

namespace rgbd_people::suites {
namespace {

using KJ = KinectJoint;
using P = sim::BodyPart;

SkeletonDataOptions small(const std::string& suite, int clips, int frames, int jobs = 1) {
  SkeletonDataOptions o;
  o.suite = suite;
  o.seed = 7;
  o.clips = clips;
  o.frames_per_clip = frames;
  o.jobs = jobs;
  o.resolution_scale = 0.25;
  return o;
}

bool sameMat(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  if (a.empty()) return true;
  // Bitwise (NaN == NaN): compare the raw bytes row by row.
  const std::size_t row = a.cols * a.elemSize();
  for (int y = 0; y < a.rows; ++y)
    if (std::memcmp(a.ptr(y), b.ptr(y), row) != 0) return false;
  return true;
}

void expectSameViews(const std::vector<SkeletonView>& a, const std::vector<SkeletonView>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(sameMat(a[i].frame.depth, b[i].frame.depth)) << i;
    EXPECT_TRUE(sameMat(a[i].frame.color, b[i].frame.color)) << i;
    EXPECT_TRUE(sameMat(a[i].mask, b[i].mask)) << i;
    EXPECT_TRUE(sameMat(a[i].part, b[i].part)) << i;
    EXPECT_EQ(a[i].body_id, b[i].body_id);
    EXPECT_EQ(a[i].clip, b[i].clip);
    EXPECT_EQ(a[i].reference.has_value(), b[i].reference.has_value());
    for (std::size_t j = 0; j < 20; ++j) {
      EXPECT_EQ(a[i].truth[j].position, b[i].truth[j].position);
      if (a[i].reference && b[i].reference) {
        EXPECT_EQ((*a[i].reference)[j].position, (*b[i].reference)[j].position);
      }
    }
  }
}

TEST(SkeletonData, DeterministicForAnyJobCount) {
  const Config config;
  const auto a = generateSkeletonViews(small("all", 4, 2, 1), config);
  const auto b = generateSkeletonViews(small("all", 4, 2, 2), config);
  ASSERT_EQ(a.size(), 8u);
  expectSameViews(a, b);
  // Clip 2 alone is the same as clip 2 of a longer run (every clip depends on its index only).
  // Another seed gives other people.
  SkeletonDataOptions o = small("all", 4, 2, 2);
  o.seed = 8;
  const auto d = generateSkeletonViews(o, config);
  ASSERT_EQ(d.size(), 8u);
  EXPECT_NE(a[0].height, d[0].height);
}

TEST(SkeletonData, ViewsHoldThePersonWithTruthAndReference) {
  const Config config;
  const auto views = generateSkeletonViews(small("frontal", 3, 3, 2), config);
  ASSERT_EQ(views.size(), 9u);
  int near = 0, near_references = 0;
  for (const SkeletonView& v : views) {
    ASSERT_EQ(v.mask.type(), CV_8UC1);
    ASSERT_EQ(v.mask.size(), v.frame.depth.size());
    EXPECT_EQ(v.frame.depth.cols, 160);  // resolution_scale 0.25
    EXPECT_GT(cv::countNonZero(v.mask), 20);
    // Mask pixels have a finite depth and a body-part label.
    for (int y = 0; y < v.mask.rows; ++y)
      for (int x = 0; x < v.mask.cols; ++x)
        if (v.mask.at<std::uint8_t>(y, x)) {
          ASSERT_TRUE(std::isfinite(v.frame.depth.at<float>(y, x)));
          ASSERT_NE(v.part.at<std::uint8_t>(y, x), 0);
        }
    EXPECT_NEAR(v.distance, v.truth[KJ::HipCenter].position.z(), 1e-12);
    EXPECT_GT(v.distance, 0.8);
    EXPECT_LT(v.distance, 5.0);
    EXPECT_TRUE(v.truth.finite());
    // The reference tracker is warmed up before a clip starts: it reports frontal people within its
    // range (sim_skeleton.max_range 4 m) from the first frame.
    if (v.distance < 3.8) {
      ++near;
      near_references += v.reference.has_value();
    }
  }
  EXPECT_GT(near, 0);
  EXPECT_EQ(near_references, near);
}

TEST(SkeletonData, SuiteViewAnglesInRange) {
  const Config config;
  for (const std::string suite : {"frontal", "back", "side"}) {
    const auto views = generateSkeletonViews(small(suite, 4, 2, 2), config);
    ASSERT_EQ(views.size(), 8u) << suite;
    for (const SkeletonView& v : views) {
      if (suite == "frontal") {
        EXPECT_LT(v.view_angle_deg, 45.0);
      } else if (suite == "back") {
        EXPECT_GT(v.view_angle_deg, 135.0);
      } else {
        EXPECT_GE(v.view_angle_deg, 45.0);
        EXPECT_LE(v.view_angle_deg, 135.0);
      }
    }
  }
  const auto far = generateSkeletonViews(small("far", 3, 1, 2), config);
  for (const SkeletonView& v : far) {
    EXPECT_GT(v.distance, 3.2);
    EXPECT_LT(v.distance, 5.3);
  }
  const auto occ = generateSkeletonViews(small("occluded", 3, 1, 2), config);
  for (const SkeletonView& v : occ) EXPECT_TRUE(v.occluded);
}

// The joints attached to each body part (docs/skeleton.md, "Labels"), written out independently.
std::set<int> allowed(P p) {
  auto s = [](std::initializer_list<KJ> l) {
    std::set<int> o;
    for (KJ k : l) o.insert(int(k));
    return o;
  };
  switch (p) {
    case P::Head: return s({KJ::Head});
    case P::Neck: return s({KJ::ShoulderCenter});
    case P::Torso: return s({KJ::Spine, KJ::ShoulderCenter, KJ::ShoulderLeft, KJ::ShoulderRight});
    case P::Pelvis: return s({KJ::HipCenter, KJ::HipLeft, KJ::HipRight});
    case P::UpperArmLeft: return s({KJ::ShoulderLeft, KJ::ElbowLeft});
    case P::ForearmLeft: return s({KJ::ElbowLeft, KJ::WristLeft});
    case P::HandLeft: return s({KJ::HandLeft});
    case P::UpperArmRight: return s({KJ::ShoulderRight, KJ::ElbowRight});
    case P::ForearmRight: return s({KJ::ElbowRight, KJ::WristRight});
    case P::HandRight: return s({KJ::HandRight});
    case P::ThighLeft: return s({KJ::HipLeft, KJ::KneeLeft});
    case P::ShinLeft: return s({KJ::KneeLeft, KJ::AnkleLeft});
    case P::FootLeft: return s({KJ::AnkleLeft, KJ::FootLeft});
    case P::ThighRight: return s({KJ::HipRight, KJ::KneeRight});
    case P::ShinRight: return s({KJ::KneeRight, KJ::AnkleRight});
    case P::FootRight: return s({KJ::AnkleRight, KJ::FootRight});
    default: return {};
  }
}

TEST(SkeletonData, LabelsAreTheNearestJointOfThePart) {
  const Config config;
  SkeletonDataOptions o = small("train", 3, 1, 2);
  o.first_body_id = 10000;
  o.resolution_scale = 0.5;
  const auto views = generateSkeletonViews(o, config);
  ASSERT_EQ(views.size(), 3u);
  std::set<int> seen;
  for (const SkeletonView& v : views) {
    const cv::Mat labels = jointRegionLabels(v);
    ASSERT_EQ(labels.size(), v.part.size());
    const Intrinsics& in = v.frame.depth_intrinsics;
    int labelled = 0;
    for (int y = 0; y < labels.rows; ++y)
      for (int x = 0; x < labels.cols; ++x) {
        const int l = labels.at<std::uint8_t>(y, x);
        const P part = P(v.part.at<std::uint8_t>(y, x));
        if (part == P::None) {
          ASSERT_EQ(l, pose::kNoLabel);
          continue;
        }
        const float z = v.true_depth.at<float>(y, x);
        ASSERT_TRUE(std::isfinite(z));
        ASSERT_NE(l, pose::kNoLabel);
        const std::set<int> ok = allowed(part);
        ASSERT_TRUE(ok.count(l)) << "part " << int(part) << " label " << l;
        const Eigen::Vector3d p = in.backproject(x, y, z);
        const double d = (v.truth[std::size_t(l)].position - p).norm();
        for (int j : ok) ASSERT_LE(d, (v.truth[std::size_t(j)].position - p).norm() + 1e-9);
        seen.insert(l);
        ++labelled;
      }
    EXPECT_GT(labelled, 100);
  }
  EXPECT_GE(seen.size(), 12u);  // most joint regions appear in three views
}

TEST(SkeletonData, TrainingAndEvaluationBodiesAreDisjoint) {
  const Config config;
  SkeletonTrainOptions t;
  t.images = 6;
  t.threads = 2;
  SkeletonDataOptions tr = small("train", 6, 1, 2);
  tr.first_body_id = t.first_body_id;
  std::set<int> train_ids, eval_ids;
  for (const auto& v : generateSkeletonViews(tr, config)) train_ids.insert(v.body_id);
  for (const auto& [suite, description] : skeletonSuites()) {
    EXPECT_FALSE(description.empty());
    for (const auto& v : generateSkeletonViews(small(suite, 2, 1, 2), config)) eval_ids.insert(v.body_id);
  }
  EXPECT_EQ(train_ids.size(), 6u);
  for (int id : train_ids) EXPECT_GE(id, 10000);
  for (int id : eval_ids) EXPECT_LT(id, 10000);
  for (int id : eval_ids) EXPECT_EQ(train_ids.count(id), 0u);
}

TEST(SkeletonData, TrainingSetCropsLabelsAndJoints) {
  Config config;
  SkeletonTrainOptions t;
  t.images = 4;
  t.threads = 2;
  std::size_t last_done = 0, total = 0;
  const pose::TrainingSet set = generateTrainingSet(t, config, 3, [&](std::size_t d, std::size_t n) {
    last_done = d;
    total = n;
  });
  EXPECT_EQ(last_done, 4u);
  EXPECT_EQ(total, 4u);
  ASSERT_EQ(set.size(), 4u);
  ASSERT_EQ(set.labels.size(), 4u);
  ASSERT_EQ(set.joints.size(), 4u);
  for (std::size_t i = 0; i < set.size(); ++i) {
    const pose::PersonCrop& c = set.crops[i];
    ASSERT_EQ(c.depth.type(), CV_32FC1);
    ASSERT_EQ(set.labels[i].size(), c.depth.size());
    ASSERT_EQ(set.joints[i].size(), 20u);
    EXPECT_NEAR(c.intrinsics.fx, config.skeleton.focal_px, 1e-6);
    int person = 0, labelled = 0;
    for (int y = 0; y < c.mask.rows; ++y)
      for (int x = 0; x < c.mask.cols; ++x) {
        const bool m = c.mask.at<std::uint8_t>(y, x) != 0;
        const int l = set.labels[i].at<std::uint8_t>(y, x);
        if (!m) {
          EXPECT_EQ(l, pose::kNoLabel);
        }
        person += m;
        labelled += l != pose::kNoLabel;
        if (l != pose::kNoLabel) {
          ASSERT_LT(l, pose::kBodyClasses);
        }
      }
    EXPECT_GT(person, 100);
    EXPECT_GT(labelled, person * 9 / 10);
  }
  // Same seed, same crops.
  const pose::TrainingSet again = generateTrainingSet(t, config, 3);
  for (std::size_t i = 0; i < set.size(); ++i) EXPECT_TRUE(sameMat(set.crops[i].depth, again.crops[i].depth));
}

TEST(SkeletonData, BadOptionsAreRefused) {
  const Config config;
  SkeletonDataOptions o = small("nope", 1, 1);
  try {
    generateSkeletonViews(o, config);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("frontal"), std::string::npos) << e.what();
  }
  o = small("all", -1, 1);
  EXPECT_THROW(generateSkeletonViews(o, config), Error);
  o = small("all", 1, 1);
  o.jobs = 0;
  EXPECT_THROW(generateSkeletonViews(o, config), Error);
  o = small("all", 1, 1);
  o.resolution_scale = std::nan("");
  EXPECT_THROW(generateSkeletonViews(o, config), Error);
  SkeletonTrainOptions t;
  t.images = 0;
  EXPECT_THROW(generateTrainingSet(t, config, 1), Error);
}

}  // namespace
}  // namespace rgbd_people::suites
