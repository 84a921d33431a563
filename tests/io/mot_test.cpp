#include "rgbd_people/io/mot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "rgbd_people/core/error.h"
#include "rgbd_people/core/atomic_file.h"
#include "support/test_support.h"

namespace fs = std::filesystem;
using namespace rgbd_people;

namespace {

std::vector<TrackFrame> sampleMotTracks() {
  std::vector<TrackFrame> frames(2);
  frames[0].frame = 0;
  frames[1].frame = 1;
  Track t;
  t.id = 1;
  t.state = TrackState::Validated;
  t.box = cv::Rect2d(100.5, 50.25, 40.125, 120.0000000000001);
  t.confidence = 0.87654321;
  t.world_xyz = {2.5, -0.75, 0.0};
  frames[0].tracks.push_back(t);
  t.id = 2;
  t.state = TrackState::New;
  t.box = cv::Rect2d(300, 60, 50, 150);
  t.world_xyz = {std::nan(""), 1.0, 0.0};
  frames[0].tracks.push_back(t);
  t.id = 1;
  t.state = TrackState::Occluded;
  t.visible = false;
  frames[1].tracks.push_back(t);
  t.id = 9;
  t.state = TrackState::Deleted;
  frames[1].tracks.push_back(t);
  return frames;
}

std::string errorOf(const std::string& text) {
  try {
    parseMot(text, "gt.txt");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(Mot, TracksRoundTripAndOneBasedFrames) {
  const std::string path = test::tempDir() + "/tracks.txt";
  writeMot(path, sampleMotTracks());
  const std::string text = readFile(path);
  EXPECT_EQ(text.substr(0, text.find('\n')), "1,1,100.5,50.25,40.125,120.0000000000001,0.87654321,2.5,-0.75,0");
  const auto rows = readMot(path);
  ASSERT_EQ(rows.size(), 3u);  // the deleted track is not written by default
  EXPECT_EQ(rows[0].frame, 1);
  EXPECT_EQ(rows[0].frameIndex(), 0);
  EXPECT_EQ(rows[0].id, 1);
  EXPECT_EQ(rows[0].box, sampleMotTracks()[0].tracks[0].box);  // exact
  EXPECT_EQ(rows[0].confidence, 0.87654321);
  EXPECT_EQ(rows[0].xyz, Eigen::Vector3d(2.5, -0.75, 0.0));
  EXPECT_FALSE(rows[0].ground_truth);
  EXPECT_EQ(rows[1].id, 2);
  EXPECT_EQ(rows[1].xyz.x(), -1.0);  // NaN written as the MOT "unknown" -1
  EXPECT_EQ(rows[2].frame, 2);
  EXPECT_EQ(rows[2].id, 1);
}

TEST(Mot, TrackFilter) {
  MotTrackFilter f;
  f.include_new = false;
  f.include_invisible = false;
  const auto frames = sampleMotTracks();
  EXPECT_EQ(toMotRows(frames[0], f).size(), 1u);
  EXPECT_EQ(toMotRows(frames[1], f).size(), 0u);
  f = MotTrackFilter();
  f.include_deleted = true;
  EXPECT_EQ(toMotRows(frames[1], f).size(), 2u);
}

TEST(Mot, DetectionsHaveIdMinusOne) {
  DetectionFrame d;
  d.frame = 41;
  Detection det;
  det.box = cv::Rect2d(1, 2, 3, 4);
  det.confidence = -0.5;
  det.world_xyz = {1, 2, 3};
  d.detections = {det, det};
  const std::string path = test::tempDir() + "/det.txt";
  writeMot(path, std::vector<DetectionFrame>{d});
  EXPECT_EQ(readFile(path), "42,-1,1,2,3,4,-0.5,1,2,3\n42,-1,1,2,3,4,-0.5,1,2,3\n");
  const auto rows = readMot(path);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].id, -1);
  EXPECT_EQ(rows[1].frameIndex(), 41);
}

TEST(Mot, NineColumnGroundTruth) {
  // MOT16/17 gt: frame,id,l,t,w,h,consider,class,visibility
  const std::string text = "1,1,912,484,97,109,0,7,1\n1, 2, 1338, 418, 167, 379, 1, 1, 0.86173\r\n\n2,2,1342,417,168,380,1,1,0.8\n";
  const auto rows = parseMot(text, "gt.txt");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_TRUE(rows[0].ground_truth);
  EXPECT_FALSE(rows[0].consider);
  EXPECT_EQ(rows[0].object_class, 7);
  EXPECT_EQ(rows[0].visibility, 1.0);
  EXPECT_TRUE(rows[1].consider);
  EXPECT_EQ(rows[1].object_class, 1);
  EXPECT_EQ(rows[1].visibility, 0.86173);
  EXPECT_EQ(rows[1].box, cv::Rect2d(1338, 418, 167, 379));
  EXPECT_EQ(rows[2].frame, 2);
  // Written back in the same 9-column form.
  EXPECT_EQ(toMotLine(rows[1]), "1,2,1338,418,167,379,1,1,0.86173");
  const std::string path = test::tempDir() + "/gt.txt";
  MotWriter w(path);
  for (const auto& r : rows) w.write(r);
  w.commit();
  EXPECT_EQ(readFile(path), "1,1,912,484,97,109,0,7,1\n1,2,1338,418,167,379,1,1,0.86173\n2,2,1342,417,168,380,1,1,0.8\n");
}

TEST(Mot, MalformedRowsNameFileAndLine) {
  const std::string good = "1,1,10,20,30,40,1,-1,-1,-1\n";
  EXPECT_EQ(errorOf(good + "1,1,10,20,30\n"),
            "gt.txt:2: expected 10 columns (frame,id,bb_left,bb_top,bb_width,bb_height,conf,x,y,z) or 9 (MOT16/17 "
            "gt: ...,consider,class,visibility), got 5");
  EXPECT_EQ(errorOf(good + good + "0,1,10,20,30,40,1,-1,-1,-1\n"), "gt.txt:3: column 1 (frame): integer out of range \"0\"");
  EXPECT_EQ(errorOf("1,x,10,20,30,40,1,-1,-1,-1"), "gt.txt:1: column 2 (id): not a number \"x\"");
  EXPECT_EQ(errorOf("1,1.5,10,20,30,40,1,-1,-1,-1"), "gt.txt:1: column 2 (id): expected an integer, got \"1.5\"");
  EXPECT_EQ(errorOf("1,1,10,20,nan,40,1,-1,-1,-1"), "gt.txt:1: column 5 (bb_width): non-finite number \"nan\"");
  EXPECT_EQ(errorOf("1,1,10,20,-3,40,1,-1,-1,-1"), "gt.txt:1: column 5 (bb_width): negative width");
  EXPECT_EQ(errorOf("1,1,10,20,30,40,1,1,1.5"), "gt.txt:1: column 9 (visibility): visibility outside [0, 1]");
  EXPECT_EQ(errorOf("1,1,10,20,30,40,,1,1"), "gt.txt:1: column 7 (consider): empty value");
  EXPECT_EQ(errorOf("1,1,10,20,30,40,1e999,1,1"), "gt.txt:1: column 7 (consider): number out of range \"1e999\"");
  EXPECT_EQ(errorOf("1,1,10,20,30,40,1,2,3,4,5,6,7"), "gt.txt:1: expected 10 columns (frame,id,bb_left,bb_top,"
                                                     "bb_width,bb_height,conf,x,y,z) or 9 (MOT16/17 gt: ...,consider,"
                                                     "class,visibility), got more than 10");
  EXPECT_EQ(errorOf("1,1,10,20,30,40,1,1,0.5 junk"), "gt.txt:1: column 9 (visibility): not a number \"0.5 junk\"");
  EXPECT_TRUE(parseMot("", "empty").empty());
}

TEST(Mot, WriterRejectsBadBoxesAndLeavesNoFile) {
  const std::string dir = test::tempDir();
  const std::string path = dir + "/out.txt";
  auto frames = sampleMotTracks();
  frames[1].tracks[0].box.width = std::numeric_limits<double>::infinity();
  EXPECT_THROW(writeMot(path, frames), Error);
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(fs::is_empty(dir));
  TrackFrame negative;
  negative.frame = -1;
  negative.tracks.push_back(Track());
  negative.tracks.back().box = cv::Rect2d(1, 2, 30, 60);
  ASSERT_EQ(toMotRows(negative).size(), 1u);
  EXPECT_THROW(toMotLine(toMotRows(negative)[0]), Error);
}

TEST(Mot, TracksWithoutABoxAreNotWrittenUnlessAsked) {
  // Out-of-view and long-occluded tracks have an empty box: no MOT row (it would be a false positive).
  TrackFrame f;
  f.frame = 3;
  f.tracks.resize(2);
  f.tracks[0].id = 1;
  f.tracks[0].box = cv::Rect2d(1, 2, 30, 60);
  f.tracks[1].id = 2;
  const std::vector<MotRow> rows = toMotRows(f);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].id, 1);
  MotTrackFilter all;
  all.include_empty_boxes = true;
  EXPECT_EQ(toMotRows(f, all).size(), 2u);
}

TEST(Mot, WriterWithoutCommitLeavesExistingFileUntouched) {
  const std::string path = test::tempDir() + "/out.txt";
  writeFileAtomic(path, "old\n");
  {
    MotWriter w(path);
    for (const auto& f : sampleMotTracks()) w.write(f);
    EXPECT_EQ(w.rowCount(), 3u);
  }
  EXPECT_EQ(readFile(path), "old\n");
}
