// The long-term re-identification suites on tiny runs (3 people, a few QVGA frames): the frame
// selection keeps Kinect frames with a face only, body models and matching do better than chance in
// another room, the face methods score the frames with a face, the methods' scores are well formed,
// and bad options throw.
#include "rgbd_people/config/config.h"
#include "rgbd_people/suites/reid_longterm_suite.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "rgbd_people/core/error.h"
#include "rgbd_people/suites/reid_suite.h"

namespace rgbd_people::suites {
namespace {

Config halfResolution() {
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
  const LongTermSuiteResult r = runLongTermSuite(o, halfResolution());
  const LongTermResult& res = r.result;
  EXPECT_EQ(res.gallery_subjects, 3u);
  EXPECT_EQ(res.probe_subjects, 3u);
  EXPECT_GT(res.gallery_selected, 10u);
  EXPECT_LE(res.gallery_selected, res.gallery_views);
  ASSERT_EQ(res.methods.size(), 4u);
  for (const LongTermMethodResult& m : res.methods) {
    EXPECT_EQ(m.test.cmc.size(), 3u) << m.method;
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
  o.score.methods = {"skeleton", "face"};
  o.score.folds = 0;
  // Thesis 4.2.7: by the face search near the head joint (the suites draw faces).
  const LongTermSuiteResult r = runLongTermSuite(o, halfResolution());
  EXPECT_GT(r.result.rejected.count("no face near the head joint"), 0u);
  EXPECT_EQ(r.result.rejected.count("feet point away from the camera"), 0u);
  EXPECT_LT(r.result.gallery_selected, r.result.gallery_views);
  EXPECT_GT(r.result.gallery_selected, 0u);
  ASSERT_EQ(r.result.methods.size(), 2u);
  EXPECT_FALSE(r.result.methods[0].has_cv);
  // Every selected Kinect frame has a face: the face method sees them all.
  EXPECT_EQ(r.result.methods[1].probe_frames, r.result.methods[0].probe_frames);
  EXPECT_EQ(r.result.methods[1].gallery_frames, r.result.methods[0].gallery_frames);
  // Without the face search ("pose"): by the skeleton's front and feet.
  Config pose = halfResolution();
  pose.reid_frames.kinect_view_check = KinectViewCheck::Pose;
  const LongTermSuiteResult q = runLongTermSuite(o, pose);
  EXPECT_GT(q.result.rejected.count("feet point away from the camera") + q.result.rejected.count("not facing the camera"), 0u);
  EXPECT_EQ(q.result.rejected.count("no face near the head joint"), 0u);
  EXPECT_GT(q.result.gallery_selected, 0u);
}

TEST(ReidLongTermSuite, FaceMethodsScoreTheFramesWithAFace) {
  // Faces drawn and searched in every view; the face methods use the selected frames with a face.
  // VGA: at QVGA the heads of 2-3 m are 12-18 px wide and few faces are found. (How well the face
  // descriptor tells people apart: LongTermFace.DescriptorTellsPeopleApartAcrossClothes; the full
  // suites: docs/results.md.)
  LongTermSuiteOptions o;
  o.suite = "ias-like-a";
  o.people = 5;
  o.frames = 20;
  o.score.methods = {"skeleton", "face", "face+skeleton"};
  o.score.folds = 0;
  const Config vga;
  std::vector<LongTermSample> gallery, probes;
  generateLongTermSamples(o, vga, gallery, probes);
  std::size_t found = 0, missing = 0;
  for (const auto* list : {&gallery, &probes}) {
    for (const LongTermSample& s : *list) {
      EXPECT_NE(s.face_check, reid::FaceCheck::NotSearched);
      if (s.face_check == reid::FaceCheck::Found) {
        ++found;
        EXPECT_EQ(s.face.size(), reid::kFaceDescriptorSize);
      } else {
        ++missing;
        EXPECT_TRUE(s.face.empty());
      }
    }
  }
  EXPECT_GT(found, 10u);    // walking up to the camera
  EXPECT_GT(missing, 30u);  // turned away, walking away
  const LongTermResult r = scoreLongTerm(gallery, probes, o.score, vga);
  ASSERT_EQ(r.methods.size(), 3u);
  const LongTermMethodResult &skel = r.methods[0], &face = r.methods[1], &both = r.methods[2];
  EXPECT_EQ(face.method, "face");
  EXPECT_GT(face.probe_frames, 0u);
  EXPECT_GT(face.gallery_frames, 0u);
  // NiTE-like frames need no face to be selected: the face methods see a subset.
  EXPECT_LT(face.probe_frames, skel.probe_frames);
  EXPECT_LT(face.gallery_frames, skel.gallery_frames);
  EXPECT_EQ(both.probe_frames, face.probe_frames);
  for (const LongTermMethodResult* m : {&face, &both}) {
    ASSERT_EQ(m->test.cmc.size(), 5u);
    for (std::size_t k = 1; k < 5; ++k) EXPECT_GE(m->test.cmc[k], m->test.cmc[k - 1]);
  }
  // Samples without any face: the face methods have nothing to score, the others are unchanged.
  for (auto* list : {&gallery, &probes})
    for (LongTermSample& s : *list) s.face.clear(), s.face_check = reid::FaceCheck::NotSearched;
  const LongTermResult none = scoreLongTerm(gallery, probes, o.score, vga);
  EXPECT_EQ(none.methods[1].probe_frames, 0u);
  EXPECT_EQ(none.methods[0].probe_frames, skel.probe_frames);
}

TEST(ReidLongTermSuite, BadOptionsThrow) {
  LongTermSuiteOptions o;
  o.suite = "biwi-like";  // same clothes: short-term
  EXPECT_THROW(runLongTermSuite(o, halfResolution()), Error);
  o.suite = "ias-like-a";
  o.score.methods = {"sift"};
  EXPECT_THROW(runLongTermSuite(o, halfResolution()), Error);
  o.score.methods = {"pcm"};
  o.score.skeleton_classifier = "knn";
  EXPECT_THROW(o.score.validate(), Error);
  EXPECT_THROW(scoreLongTerm({}, {}, LongTermScoreOptions{}, halfResolution()), Error);
}

}  // namespace
}  // namespace rgbd_people::suites
