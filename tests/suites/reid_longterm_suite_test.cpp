// The long-term re-identification suites on tiny runs (3 people, a few QVGA frames): the frame
// selection keeps frontal Kinect frames only, body models and matching do better than chance in
// another room, the methods' scores are well formed, and bad options throw.
#include "rgbd_people/suites/reid_longterm_suite.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "rgbd_people/core/error.h"
#include "rgbd_people/suites/reid_suite.h"

namespace rgbd_people::suites {
namespace {

Config tinyConfig() {
  Config c;
  c.sensor.resolution_scale = 0.5;
  return c;
}

TEST(ReidLongTermSuite, FindsPeopleAgainInAnotherRoom) {
  LongTermSuiteOptions o;
  o.suite = "ias-like-b";
  o.people = 3;
  o.frames = 14;
  o.score.folds = 2;
  o.score.jobs = 2;
  const LongTermSuiteResult r = runLongTermSuite(o, tinyConfig());
  const LongTermResult& res = r.result;
  EXPECT_EQ(res.gallery_subjects, 3u);
  EXPECT_EQ(res.probe_subjects, 3u);
  EXPECT_GT(res.gallery_selected, 10u);
  EXPECT_LE(res.gallery_selected, res.gallery_views);
  ASSERT_EQ(res.methods.size(), 4u);
  for (const LongTermMethodResult& m : res.methods) {
    EXPECT_EQ(m.test.cmc.size(), 3u) << m.method;
    EXPECT_DOUBLE_EQ(m.test.cmc.back(), 1.0) << m.method;
    EXPECT_TRUE(m.has_cv) << m.method;
    EXPECT_EQ(m.test.mean_rank_per_subject.size(), 3u) << m.method;
  }
  // Same clothes, same bodies, another room: PCM in the standard pose does better than chance (1/3;
  // measured 50 % here, the full suite's numbers are in docs/reid-longterm.md), and the CMC rises.
  const LongTermMethodResult& pcm = res.methods[0];
  ASSERT_EQ(pcm.method, "pcm");
  EXPECT_GT(pcm.test.rank1, 1.0 / 3.0);
  for (const LongTermMethodResult& m : res.methods) {
    for (std::size_t k = 1; k < m.test.cmc.size(); ++k) EXPECT_GE(m.test.cmc[k], m.test.cmc[k - 1]) << m.method;
    for (const auto& [subject, rank] : m.test.mean_rank_per_subject) {
      EXPECT_GE(rank, 1.0) << m.method << " " << subject;
      EXPECT_LE(rank, 3.0) << m.method << " " << subject;
    }
  }
  EXPECT_GT(res.model_points, 1000);
  EXPECT_GT(res.timings.matching_ms, 0);
  EXPECT_GT(res.timings.fps(), 0);
}

TEST(ReidLongTermSuite, KinectBackViewsAreNotSelected) {
  // The BIWI-like training turns on the spot: its back views (mirrored skeletons) are dropped.
  LongTermSuiteOptions o;
  o.suite = "biwi-like-longterm-walking";
  o.people = 2;
  o.frames = 16;
  o.score.methods = {"skeleton"};
  o.score.folds = 0;
  const LongTermSuiteResult r = runLongTermSuite(o, tinyConfig());
  EXPECT_GT(r.result.rejected.count("feet point away from the camera") + r.result.rejected.count("not facing the camera"), 0u);
  EXPECT_LT(r.result.gallery_selected, r.result.gallery_views);
  EXPECT_GT(r.result.gallery_selected, 0u);
  ASSERT_EQ(r.result.methods.size(), 1u);
  EXPECT_FALSE(r.result.methods[0].has_cv);
}

TEST(ReidLongTermSuite, BadOptionsThrow) {
  LongTermSuiteOptions o;
  o.suite = "biwi-like";  // same clothes: short-term
  EXPECT_THROW(runLongTermSuite(o, tinyConfig()), Error);
  o.suite = "ias-like-a";
  o.score.methods = {"sift"};
  EXPECT_THROW(runLongTermSuite(o, tinyConfig()), Error);
  o.score.methods = {"pcm"};
  o.score.skeleton_classifier = "knn";
  EXPECT_THROW(o.score.validate(), Error);
  EXPECT_THROW(scoreLongTerm({}, {}, LongTermScoreOptions{}, tinyConfig()), Error);
}

}  // namespace
}  // namespace rgbd_people::suites
