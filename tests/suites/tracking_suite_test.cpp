// The tracking benchmark's plumbing on very short videos (the real run is a command, not a test).
#include "rgbd_people/config/config.h"
#include "rgbd_people/suites/tracking_suite.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "rgbd_people/core/error.h"
#include "support/test_support.h"

namespace fs = std::filesystem;

namespace rgbd_people::suites {
namespace {

TEST(TrackingSuite, KtpLikeHasTheFiveSituationsTimesFourMotions) {
  const std::vector<SuiteVideo> v = suiteVideos("ktp-like");
  ASSERT_EQ(v.size(), 20u);
  EXPECT_EQ(v.front().scenario, "ktp-back-and-forth-still");
  EXPECT_EQ(v.back().scenario, "ktp-group-arc");
  EXPECT_THROW(suiteVideos("kitti"), Error);
}

TEST(TrackingSuite, OptionsAreValidated) {
  TrackingSuiteOptions o;
  o.ablations = "some";
  EXPECT_THROW(o.validate(), Error);
  o = {};
  o.jobs = 0;
  EXPECT_THROW(o.validate(), Error);
  o = {};
  o.min_visible = 2;
  EXPECT_THROW(o.validate(), Error);
}

TEST(TrackingSuite, ShortRunScoresEveryVideoAndWritesTheReport) {
  Config c;
  c.sensor.resolution_scale = 0.5;
  TrackingSuiteOptions o;
  o.frames = 75;  // the first people enter after about 1.5 s
  o.ablations = "none";
  o.stress = false;
  o.jobs = 2;
  const TrackingSuiteResult r = runTrackingSuite(c, o);
  ASSERT_EQ(r.variants.size(), 1u);
  ASSERT_EQ(r.full().videos.size(), 20u);
  EXPECT_EQ(r.frames, 20u * 75u);
  std::size_t objects = 0;
  for (const SequenceScore& s : r.full().videos) {
    EXPECT_EQ(s.frames, 75u) << s.video.scenario;
    objects += s.d2.objects;
  }
  EXPECT_GT(objects, 100u) << "nobody to track in the first 2.5 s of the videos";
  EXPECT_EQ(r.full().d2.objects, objects);  // overall sums the videos
  EXPECT_GT(r.full().d2.mota, 0.5);
  EXPECT_LT(r.full().d3.motp, 0.2);
  const std::string dir = test::tempDir() + "/report";
  writeTrackingReport(dir, r);
  EXPECT_TRUE(fs::exists(dir + "/report.md"));
  EXPECT_TRUE(fs::exists(dir + "/videos.csv"));
  const std::string md = trackingReportMarkdown(r);
  EXPECT_NE(md.find("thesis Table 3.5"), std::string::npos);
  EXPECT_NE(md.find("ktp-group-arc"), std::string::npos);
}

}  // namespace
}  // namespace rgbd_people::suites
