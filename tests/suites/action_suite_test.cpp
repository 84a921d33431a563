// The synthetic IAS-Lab-Action-like suite: clip layout, descriptors, skeletons, determinism, options.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "rgbd_people/config/config.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/sim/motion.h"
#include "rgbd_people/suites/action_suite.h"

namespace rgbd_people::suites {
namespace {

ActionSuiteOptions small(int jobs) {
  ActionSuiteOptions o;
  o.actions = 1;  // check_watch
  o.actors = 2;
  o.repetitions = 1;
  o.jobs = jobs;
  o.resolution_scale = 0.25;
  o.flow_frames = 8;
  return o;
}

// 10 Hz keeps the test short (every frame is rendered).
Config tenHertz() {
  Config c;
  c.sensor.frame_rate = 10;
  return c;
}

TEST(ActionSuite, ClipsCarryFlowDescriptorsAndSkeletons) {
  const std::vector<ActionClipData> a = generateActionClips(small(2), tenHertz());
  ASSERT_EQ(a.size(), 2u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    const ActionClipData& c = a[i];
    EXPECT_EQ(c.action, 0);
    EXPECT_EQ(c.actor, int(i));
    EXPECT_EQ(c.repetition, 0);
    EXPECT_EQ(c.name, "check_watch/actor" + std::to_string(i) + "/rep0");
    const int n = int(c.stamps.size());
    ASSERT_EQ(n, 8);
    for (const cv::Mat* m : {&c.sumflow, &c.sumflow_raw, &c.meanflow}) {
      ASSERT_EQ(m->rows, n);
      ASSERT_EQ(m->cols, 192);
      for (int r = 0; r < n; ++r) {
        const double norm = cv::norm(m->row(r));
        EXPECT_TRUE(norm == 0 || std::abs(norm - 1) < 1e-5) << norm;
      }
    }
    // The arm moves during check_watch: most frames have some SUMFLOW.
    int moving = 0;
    for (int r = 0; r < n; ++r) moving += cv::norm(c.sumflow.row(r)) > 0;
    EXPECT_GT(moving, n / 3);
    ASSERT_EQ(int(c.skeletons.size()), n);
    int with = 0;
    for (const auto& s : c.skeletons) with += s.has_value() && s->jointSet() == JointSet::Kinect20;
    EXPECT_GE(with, n * 3 / 4);
    for (double h : c.heights) EXPECT_GT(h, 1.4);
    for (std::size_t k = 1; k < c.stamps.size(); ++k) EXPECT_GT(c.stamps[k], c.stamps[k - 1]);
  }
  const std::vector<action::ClipFeatures> f = flowClipFeatures(a, "meanflow");
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[1].subject, 1);
  EXPECT_EQ(f[1].label, 0);
  EXPECT_EQ(cv::norm(f[1].frames, a[1].meanflow, cv::NORM_INF), 0.0);
  EXPECT_THROW(flowClipFeatures(a, "maxflow"), Error);

  // Deterministic, whatever the number of threads.
  const std::vector<ActionClipData> b = generateActionClips(small(1), tenHertz());
  ASSERT_EQ(b.size(), a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(b[i].sumflow.size(), a[i].sumflow.size());
    EXPECT_EQ(cv::norm(a[i].sumflow, b[i].sumflow, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(a[i].meanflow, b[i].meanflow, cv::NORM_INF), 0.0);
  }
}

TEST(ActionSuite, EstimatedSkeletonsFollowTheActor) {
  ActionSuiteOptions o = small(1);
  o.actors = 1;
  o.resolution_scale = 0.5;  // the estimator's crops are made for QVGA-like focal lengths
  o.estimated_skeletons = true;
  const std::vector<ActionClipData> a = generateActionClips(o, tenHertz());
  ASSERT_EQ(a.size(), 1u);
  const ActionClipData& c = a[0];
  ASSERT_EQ(c.estimated_skeletons.size(), c.stamps.size());
  int with = 0;
  double err = 0;
  int joints = 0;
  for (std::size_t k = 0; k < c.stamps.size(); ++k) {
    if (!c.estimated_skeletons[k]) continue;
    ++with;
    EXPECT_EQ(c.estimated_skeletons[k]->stamp, c.stamps[k]);
    for (std::size_t j = 0; j < c.true_skeletons[k].joints().size(); ++j) {
      err += (c.estimated_skeletons[k]->joints()[j].position - c.true_skeletons[k].joints()[j].position).norm();
      ++joints;
    }
  }
  EXPECT_EQ(with, int(c.stamps.size()));  // a frontal actor at 3 m: a skeleton in every frame
  ASSERT_GT(joints, 0);
  EXPECT_LT(err / joints, 0.25) << "mean joint error, m";  // issue 10 measures ~0.15-0.2 m on such views
  // Off by default: nothing estimated.
  EXPECT_TRUE(generateActionClips(small(1), tenHertz())[0].estimated_skeletons.empty());
}

TEST(ActionSuite, BadOptionsThrow) {
  ActionSuiteOptions o;
  o.suite = "msr-like";
  EXPECT_THROW(generateActionClips(o, Config()), Error);
  o = ActionSuiteOptions();
  o.actions = 16;
  EXPECT_THROW(o.validate(), Error);
  o = ActionSuiteOptions();
  o.jobs = 0;
  EXPECT_THROW(o.validate(), Error);
  o = ActionSuiteOptions();
  o.flow_frames = 1;
  EXPECT_THROW(o.validate(), Error);
  o = ActionSuiteOptions();
  o.resolution_scale = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(o.validate(), Error);
}

}  // namespace
}  // namespace rgbd_people::suites
