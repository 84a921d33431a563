// The re-identification suites on tiny runs (3 people, a few QVGA frames): the views' determinism,
// masks, sequences and roles, the brightness change of ias-like-b, and rank-1 on well-separated people.
#include "rgbd_people/config/config.h"
#include "rgbd_people/suites/reid_suite.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <map>
#include <set>
#include <tuple>

#include "rgbd_people/core/error.h"

namespace rgbd_people::suites {
namespace {

struct ViewInfo {
  int person, sequence;
  bool gallery;
  std::int64_t frame;
  int mask_pixels;
  JointSet set;
  double root_z;
  double mean_colour;  // mean grey level of the person's pixels
  double colour_sum;   // of the whole colour image (determinism)
  bool operator<(const ViewInfo& o) const { return std::tie(sequence, frame) < std::tie(o.sequence, o.frame); }
};

Config tinyConfig() {
  Config c;
  c.sensor.resolution_scale = 0.5;
  return c;
}

std::vector<ViewInfo> views(const std::string& suite, int jobs, int frames = 5) {
  ReidSuiteOptions o;
  o.suite = suite;
  o.people = 3;
  o.frames = frames;
  o.jobs = jobs;
  std::vector<ViewInfo> out;
  generateReidViews(o, tinyConfig(), [&](const reid::PersonView& v, bool gallery) {
    cv::Mat grey;
    cv::cvtColor(v.frame.color, grey, cv::COLOR_BGR2GRAY);
    const cv::Scalar all = cv::sum(v.frame.color);
    out.push_back({v.person, v.sequence, gallery, v.frame.index, cv::countNonZero(v.mask), v.skeleton.jointSet(),
                   v.skeleton[std::size_t(reid::rootJoint(v.skeleton.jointSet()))].position.z(), cv::mean(grey, v.mask)[0],
                   all[0] + all[1] + all[2]});
  });
  std::sort(out.begin(), out.end());
  return out;
}

TEST(ReidSuite, ListsTheSuitesAndValidatesOptions) {
  const auto s = reidSuites();
  ASSERT_EQ(s.size(), 5u);
  EXPECT_EQ(s[0].first, "biwi-like");
  EXPECT_EQ(s[1].first, "ias-like-a");
  EXPECT_EQ(s[2].first, "ias-like-b");
  EXPECT_EQ(s[3].first, "biwi-like-longterm-still");  // the long-term ones (reid_longterm_suite.h)
  EXPECT_EQ(s[4].first, "biwi-like-longterm-walking");
  ReidSuiteOptions o;
  EXPECT_NO_THROW(o.validate());
  o.suite = "viper";
  EXPECT_THROW(o.validate(), Error);
  o = {};
  o.methods.clear();
  EXPECT_THROW(o.validate(), Error);
  o = {};
  o.jobs = 0;
  EXPECT_THROW(o.validate(), Error);
  o = {};
  o.people = -1;
  EXPECT_THROW(o.validate(), Error);
  o = {};
  o.methods = {"sift", "sift"};
  EXPECT_THROW(o.validate(), Error);
}

TEST(ReidSuite, BiwiLikeViewsAreDeterministicWithMasksSequencesAndRoles) {
  const std::vector<ViewInfo> a = views("biwi-like", 2);
  const std::vector<ViewInfo> b = views("biwi-like", 1);  // another thread count, same views
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 3u * 2u * 3u);  // most of the 5 frames of each of the 6 sequences have a skeleton
  std::map<int, std::set<int>> gallery_seq, probe_seq;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].sequence, b[i].sequence);
    EXPECT_EQ(a[i].frame, b[i].frame);
    EXPECT_EQ(a[i].mask_pixels, b[i].mask_pixels);
    EXPECT_EQ(a[i].colour_sum, b[i].colour_sum);
    EXPECT_GT(a[i].mask_pixels, 500) << "sequence " << a[i].sequence << " frame " << a[i].frame;
    EXPECT_EQ(a[i].set, JointSet::Kinect20);
    EXPECT_GE(a[i].person, 1);
    EXPECT_LE(a[i].person, 3);
    EXPECT_GT(a[i].root_z, 1.5);  // BIWI: 1-3 m (here 2-3.4 m so the head stays in view)
    EXPECT_LT(a[i].root_z, 3.7);
    (a[i].gallery ? gallery_seq : probe_seq)[a[i].person].insert(a[i].sequence);
  }
  for (int p = 1; p <= 3; ++p) {
    ASSERT_EQ(gallery_seq[p].size(), 1u) << p;
    ASSERT_EQ(probe_seq[p].size(), 1u) << p;
    EXPECT_EQ(*gallery_seq[p].begin(), p * 10 + 0);  // Still
    EXPECT_EQ(*probe_seq[p].begin(), p * 10 + 1);    // Walking
  }
}

TEST(ReidSuite, IasLikeUsesNiteSkeletonsAndTestingBChangesTheBrightnessStrongly) {
  const std::vector<ViewInfo> a = views("ias-like-a", 2, 4);
  ASSERT_FALSE(a.empty());
  for (const ViewInfo& v : a) {
    EXPECT_EQ(v.set, JointSet::Nite15);
    EXPECT_EQ(v.sequence % 10, v.gallery ? 2 : 3);
  }
  const std::vector<ViewInfo> b = views("ias-like-b", 2, 4);
  std::map<int, std::vector<double>> train, test;
  for (const ViewInfo& v : b) {
    EXPECT_EQ(v.sequence % 10, v.gallery ? 2 : 4);
    (v.gallery ? train : test)[v.person].push_back(v.mean_colour);
  }
  // The same clothes; the person's mean brightness changes by a factor far from 1 (darker for odd
  // subjects, brighter for even ones).
  for (int p = 1; p <= 3; ++p) {
    ASSERT_FALSE(train[p].empty());
    ASSERT_FALSE(test[p].empty());
    double mt = 0, mp = 0;
    for (double x : train[p]) mt += x / train[p].size();
    for (double x : test[p]) mp += x / test[p].size();
    const double ratio = mp / mt;
    if (p % 2) EXPECT_LT(ratio, 0.75) << "subject " << p;
    else EXPECT_GT(ratio, 1.25) << "subject " << p;
  }
}

TEST(ReidSuite, WellSeparatedPeopleAreRecognised) {
  ReidSuiteOptions o;
  o.suite = "biwi-like";
  o.people = 3;
  o.frames = 6;
  o.jobs = 2;
  std::vector<std::string> available;
  const std::vector<std::string> names = reid::methodNames();
  for (const char* m : {"global-hist", "sift"})
    if (std::find(names.begin(), names.end(), m) != names.end()) available.push_back(m);
  o.methods = available;
  ReidSuiteResult r;
  try {
    r = runReidSuite(o, tinyConfig());
  } catch (const Error& e) {
    if (std::string(e.what()).find("not available") != std::string::npos) GTEST_SKIP() << e.what();
    throw;
  }
  EXPECT_EQ(r.suite, "biwi-like");
  EXPECT_GT(r.gallery_views, 6u);
  EXPECT_GT(r.probe_views, 6u);
  ASSERT_EQ(r.methods.size(), available.size());
  for (const ReidMethodResult& m : r.methods) {
    EXPECT_EQ(m.gallery_frames, r.gallery_views) << m.method;
    EXPECT_EQ(m.probe_frames, r.probe_views) << m.method;
    EXPECT_EQ(m.scores.cmc.size(), 3u) << m.method;
    if (m.method == "global-hist") {  // three people in different clothes: the colours tell them apart
      EXPECT_DOUBLE_EQ(m.scores.rank1, 1.0) << m.method;
      EXPECT_DOUBLE_EQ(m.scores.rank1_multi, 1.0) << m.method;
    } else {  // sift at QVGA from a few frames: better than chance (nAUC 2/3 for 3 subjects)
      EXPECT_GT(m.scores.nauc, 0.75) << m.method;
    }
    EXPECT_EQ(m.scores.sequences, 3u) << m.method;
    EXPECT_GT(m.extract_ms, 0.0) << m.method;
  }
}

}  // namespace
}  // namespace rgbd_people::suites
