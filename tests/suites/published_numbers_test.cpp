// Guards of the numbers docs/results.md publishes ("Guarded numbers"): each test runs a reduced,
// seeded version of a published run and fails when a figure falls more than a few points below what
// the reduced run measured when its bound was set (the value is in the comment and in the table of
// docs/results.md; the full runs are commands, listed there with their last value). Every run is
// deterministic, so a change in a figure is a change in the code or its defaults.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "rgbd_people/config/config.h"
#include "rgbd_people/reid/signature.h"
#include "rgbd_people/suites/reid_longterm_suite.h"
#include "rgbd_people/suites/reid_suite.h"
#include "rgbd_people/suites/skeleton_data.h"
#include "rgbd_people/suites/tracking_suite.h"

namespace rgbd_people::suites {
namespace {

// Multi-person tracking (docs/results.md "Multi-person tracking", full run 2D MOTA 95.5 %): the 20
// KTP-like videos, their first 300 frames at QVGA, no ablations. The tracking suite's own test
// checks its plumbing; this one its accuracy.
TEST(PublishedNumbers, TrackingOnTheKtpLikeSuite) {
  Config c;
  c.sensor.resolution_scale = 0.5;
  TrackingSuiteOptions o;
  o.frames = 300;
  o.ablations = "none";
  o.stress = false;
  o.jobs = 2;
  const TrackingSuiteResult r = runTrackingSuite(c, o);
  const VariantScore& f = r.full();
  std::printf("tracking: 2D MOTA %.4f IDF1 %.4f idsw %zu HOTA %.4f; 3D MOTA %.4f MOTP %.4f m\n", f.d2.mota, f.d2.idf1,
              f.d2.idsw, f.h2.HOTA, f.d3.mota, f.d3.motp);
  // Measured (2026-12-25): 2D MOTA 0.931, IDF1 0.918, 9 ID switches, HOTA 0.872; 3D MOTA 0.919, MOTP 0.060 m.
  EXPECT_GT(f.d2.mota, 0.90);
  EXPECT_GT(f.d2.idf1, 0.89);
  EXPECT_LE(f.d2.idsw, 15u);
  EXPECT_GT(f.h2.HOTA, 0.84);
  EXPECT_GT(f.d3.mota, 0.89);
  EXPECT_LT(f.d3.motp, 0.07);
}

// Short-term re-identification, Table 4.1 (docs/results.md, full run: the default opponent-sift
// 90.8 % rank-1 on biwi-like, 98.1 % on ias-like-b): 10 people, 10 frames per sequence, VGA.
TEST(PublishedNumbers, ShortTermReidWithTheDefaultDescriptor) {
  const std::vector<std::string> names = reid::methodNames();
  if (std::find(names.begin(), names.end(), "opponent-sift") == names.end()) GTEST_SKIP() << "no opponent-sift";
  for (const char* suite : {"biwi-like", "ias-like-b"}) {
    ReidSuiteOptions o;
    o.suite = suite;
    o.people = 10;
    o.frames = 10;
    o.jobs = 2;
    o.methods = {"opponent-sift"};
    const ReidSuiteResult r = runReidSuite(o, Config{});
    ASSERT_EQ(r.methods.size(), 1u);
    const eval::ReidScores& s = r.methods[0].scores;
    std::printf("reid %s: rank-1 %.4f nAUC %.4f multi %.4f\n", suite, s.rank1, s.nauc, s.rank1_multi);
    // Measured (2026-12-25): biwi-like 94.4 % / 99.44 / 100 %, ias-like-b 94.4 % / 99.33 / 100 %.
    EXPECT_GE(s.rank1, 0.91) << suite;
    EXPECT_GE(s.nauc, 0.98) << suite;
    EXPECT_GE(s.rank1_multi, 0.9) << suite;  // 10 sequences: one wrong vote at most
  }
}

// Long-term re-identification, Table 4.4 (docs/results.md, IAS-Lab-like): the published run itself
// (11 people, VGA, 60 frames per sequence, 2-fold cross-validation on the gallery, TestingB probes),
// without pcm-no-warp (the slowest, a baseline).
TEST(PublishedNumbers, LongTermReidInAnotherRoom) {
  LongTermSuiteOptions o;
  o.suite = "ias-like-b";
  o.score.methods = {"pcm", "skeleton", "pcm+skeleton"};
  o.score.jobs = 2;
  const LongTermSuiteResult r = runLongTermSuite(o, Config{});
  ASSERT_EQ(r.result.methods.size(), 3u);
  for (const LongTermMethodResult& m : r.result.methods)
    std::printf("longterm %s: test rank-1 %.4f nAUC %.4f; cv rank-1 %.4f\n", m.method.c_str(), m.test.rank1,
                m.test.nauc, m.cv.rank1);
  // Measured (2026-12-25), as published: TestingB rank-1 15.7 / 21.8 / 18.8 %, cross-validation
  // 16.2 / 24.5 / 26.4 % (chance 9.1 %).
  const auto& pcm = r.result.methods[0];
  const auto& skeleton = r.result.methods[1];
  const auto& both = r.result.methods[2];
  ASSERT_EQ(pcm.method, "pcm");
  ASSERT_EQ(both.method, "pcm+skeleton");
  EXPECT_GE(pcm.test.rank1, 0.13);
  EXPECT_GE(pcm.test.nauc, 0.55);
  EXPECT_GE(skeleton.test.rank1, 0.19);
  EXPECT_GE(both.test.rank1, 0.16);
  EXPECT_GE(pcm.cv.rank1, 0.13);
  EXPECT_GE(skeleton.cv.rank1, 0.21);
  EXPECT_GE(both.cv.rank1, 0.23);
}

// The own skeletal tracker (docs/results.md "Skeletal tracking", full frontal run: 6.3 cm mean error,
// 86.7 % of the joints within 10 cm): the published run itself, 150 frontal clips of 10 frames.
TEST(PublishedNumbers, SkeletonsOfFrontalViews) {
  SkeletonDataOptions o;
  o.suite = "frontal";
  o.jobs = 2;
  const SkeletonEvalResult r = runSkeletonSuite(o, Config{});
  std::printf("skeleton frontal: mean %.4f m within %.4f; reference %.4f m within %.4f; views %zu\n",
              r.estimated.mean_error, r.estimated.within, r.reference.mean_error, r.reference.within, r.views);
  EXPECT_EQ(r.views, 1500u);
  // Measured (2026-12-25), as published: 6.32 cm, 86.7 %; the reference tracker 6.72 cm, 64.3 %.
  EXPECT_LT(r.estimated.mean_error, 0.066);
  EXPECT_GT(r.estimated.within, 0.84);
  EXPECT_LT(r.reference.mean_error, 0.070);
  EXPECT_GT(r.reference.within, 0.62);
}

}  // namespace
}  // namespace rgbd_people::suites
