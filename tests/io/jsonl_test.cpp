#include "rgbd_people/io/jsonl.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "rgbd_people/core/error.h"
#include "rgbd_people/core/atomic_file.h"
#include "support/test_support.h"

namespace fs = std::filesystem;
using namespace rgbd_people;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

// Equality that treats NaN == NaN (the documented null round trip).
bool same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

void expectSame(const Detection& a, const Detection& b) {
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(same(a.camera_xyz[i], b.camera_xyz[i])) << i;
    EXPECT_TRUE(same(a.world_xyz[i], b.world_xyz[i])) << i;
  }
  EXPECT_TRUE(same(a.box.x, b.box.x));
  EXPECT_TRUE(same(a.box.y, b.box.y));
  EXPECT_TRUE(same(a.box.width, b.box.width));
  EXPECT_TRUE(same(a.box.height, b.box.height));
  EXPECT_TRUE(same(a.height, b.height));
  EXPECT_TRUE(same(a.confidence, b.confidence));
  EXPECT_EQ(a.has_image_confidence, b.has_image_confidence);
  EXPECT_EQ(a.occluded, b.occluded);
  EXPECT_EQ(a.sensor_id, b.sensor_id);
}

void expectSame(const Track& a, const Track& b) {
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.state, b.state);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(same(a.world_xyz[i], b.world_xyz[i])) << i;
  for (int i = 0; i < 2; ++i) EXPECT_TRUE(same(a.velocity[i], b.velocity[i])) << i;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) EXPECT_TRUE(same(a.covariance(r, c), b.covariance(r, c))) << r << "," << c;
  EXPECT_TRUE(same(a.box.x, b.box.x));
  EXPECT_TRUE(same(a.box.y, b.box.y));
  EXPECT_TRUE(same(a.box.width, b.box.width));
  EXPECT_TRUE(same(a.box.height, b.box.height));
  EXPECT_TRUE(same(a.height, b.height));
  EXPECT_TRUE(same(a.confidence, b.confidence));
  EXPECT_TRUE(same(a.age, b.age));
  EXPECT_EQ(a.visible, b.visible);
  EXPECT_TRUE(same(a.distance, b.distance));
}

std::vector<DetectionFrame> sampleDetections() {
  std::vector<DetectionFrame> frames(3);
  frames[0].frame = 0;
  frames[0].stamp = 1305031102.175304;
  frames[0].sensor_id = "kinect_front";
  Detection d;
  d.camera_xyz = {0.1, -0.2, 3.0000000000000004};  // needs all 17 digits
  d.world_xyz = {3.0, -0.1, 0.85};
  d.box = cv::Rect2d(101.5, 40.25, 60.125, 180.0);
  d.height = 1.7234567890123456;
  d.confidence = -1.25;
  d.has_image_confidence = false;
  d.occluded = true;
  d.sensor_id = "kinect_front";
  frames[0].detections.push_back(d);
  d.camera_xyz = {kNaN, 1e-300, -0.0};
  d.world_xyz = {kNaN, kNaN, kNaN};
  d.confidence = kNaN;
  d.has_image_confidence = true;
  d.occluded = false;
  d.sensor_id.clear();
  frames[0].detections.push_back(d);
  frames[1].frame = 1;  // empty detection list
  frames[1].stamp = kNaN;
  frames[2].frame = 123456789012345;
  frames[2].stamp = 0.1 + 0.2;
  d.box = cv::Rect2d(0, 0, 1e-7, 123456.789);
  frames[2].detections.push_back(d);
  return frames;
}

std::vector<TrackFrame> sampleTracks() {
  std::vector<TrackFrame> frames(2);
  frames[0].frame = 7;
  frames[0].stamp = 12.3456789;
  Track t;
  t.id = 3;
  t.state = TrackState::Validated;
  t.world_xyz = {1.0 / 3.0, -2.0 / 3.0, 0.9};
  t.velocity = {0.5, -0.25};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) t.covariance(r, c) = (r + 1) * 0.1 + c * 0.01;  // not symmetric: checks row-major
  t.box = cv::Rect2d(10, 20, 30, 90);
  t.height = 1.8;
  t.confidence = 0.75;
  t.age = 2.5;
  t.visible = true;
  t.distance = 3.25;
  frames[0].tracks.push_back(t);
  for (TrackState s : {TrackState::New, TrackState::Occluded, TrackState::Deleted}) {
    t.id++;
    t.state = s;
    t.visible = false;
    t.velocity = {kNaN, 0};
    t.covariance(2, 3) = kNaN;
    frames[0].tracks.push_back(t);
  }
  frames[1].frame = 8;
  frames[1].stamp = 12.4;
  return frames;
}

template <class Frame>
std::string writeAll(const std::string& path, const std::vector<Frame>& frames) {
  JsonlWriter<Frame> w(path);
  for (const Frame& f : frames) w.write(f);
  EXPECT_EQ(w.frameCount(), frames.size());
  w.commit();
  return readFile(path);
}

std::string errorOf(const std::string& text, bool tracks) {
  try {
    if (tracks)
      parseTracksJsonl(text, "t.jsonl");
    else
      parseDetectionsJsonl(text, "d.jsonl");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(Jsonl, DetectionsRoundTripExact) {
  const std::string path = test::tempDir() + "/det.jsonl";
  const auto frames = sampleDetections();
  const std::string text = writeAll(path, frames);
  // One line per frame, each valid JSON (NaN written as null).
  std::size_t lines = 0;
  for (char c : text) lines += c == '\n';
  EXPECT_EQ(lines, 3u);
  EXPECT_EQ(text.find("NaN"), std::string::npos);
  EXPECT_EQ(text.find("nan"), std::string::npos);

  const auto back = readDetectionsJsonl(path);
  ASSERT_EQ(back.size(), frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(back[i].frame, frames[i].frame);
    EXPECT_TRUE(same(back[i].stamp, frames[i].stamp));
    EXPECT_EQ(back[i].sensor_id, frames[i].sensor_id);
    ASSERT_EQ(back[i].detections.size(), frames[i].detections.size());
    for (std::size_t k = 0; k < frames[i].detections.size(); ++k) expectSame(back[i].detections[k], frames[i].detections[k]);
  }
  EXPECT_TRUE(back[1].detections.empty());
  EXPECT_TRUE(std::isnan(back[1].stamp));
  EXPECT_TRUE(std::signbit(back[0].detections[1].camera_xyz.z()));  // -0.0 survives
  // Writing what was read gives the same bytes.
  EXPECT_EQ(writeAll(test::tempDir() + "/again.jsonl", back), text);
}

TEST(Jsonl, DetectionLineSchema) {
  const std::string line = toJsonLine(sampleDetections()[0]);
  const auto j = nlohmann::json::parse(line);
  EXPECT_EQ(j["frame"], 0);
  EXPECT_EQ(j["sensor"], "kinect_front");
  ASSERT_EQ(j["detections"].size(), 2u);
  EXPECT_EQ(j["detections"][0]["box"].size(), 4u);
  EXPECT_EQ(j["detections"][0]["image_confidence"], false);
  EXPECT_TRUE(j["detections"][1]["confidence"].is_null());
  EXPECT_FALSE(j["detections"][1].contains("sensor"));  // empty sensor id is omitted
  EXPECT_FALSE(nlohmann::json::parse(toJsonLine(sampleDetections()[1])).contains("sensor"));
  EXPECT_EQ(line.find('\n'), std::string::npos);
}

TEST(Jsonl, TracksRoundTripExact) {
  const std::string path = test::tempDir() + "/tracks.jsonl";
  const auto frames = sampleTracks();
  const std::string text = writeAll(path, frames);
  const auto back = readTracksJsonl(path);
  ASSERT_EQ(back.size(), frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(back[i].frame, frames[i].frame);
    EXPECT_EQ(back[i].stamp, frames[i].stamp);
    ASSERT_EQ(back[i].tracks.size(), frames[i].tracks.size());
    for (std::size_t k = 0; k < frames[i].tracks.size(); ++k) expectSame(back[i].tracks[k], frames[i].tracks[k]);
  }
  const auto j = nlohmann::json::parse(text.substr(0, text.find('\n')));
  EXPECT_EQ(j["tracks"][0]["state"], "validated");
  EXPECT_EQ(j["tracks"][3]["state"], "deleted");
  ASSERT_EQ(j["tracks"][0]["covariance"].size(), 16u);
  EXPECT_DOUBLE_EQ(j["tracks"][0]["covariance"][1].get<double>(), 0.11);  // row 0, col 1
  EXPECT_DOUBLE_EQ(j["tracks"][0]["covariance"][4].get<double>(), 0.2);   // row 1, col 0
  EXPECT_TRUE(j["tracks"][1]["covariance"][11].is_null());                // (2,3) NaN
  EXPECT_TRUE(j["tracks"][1]["velocity"][0].is_null());
}

TEST(Jsonl, InfinityIsWrittenAsNullAndReadAsNaN) {
  TrackFrame f;
  f.frame = 0;
  Track t;
  t.id = 1;
  t.distance = std::numeric_limits<double>::infinity();
  t.age = -std::numeric_limits<double>::infinity();
  f.tracks.push_back(t);
  const std::string line = toJsonLine(f);
  EXPECT_NO_THROW(nlohmann::json::parse(line));
  const auto back = parseTracksJsonl(line, "mem");
  ASSERT_EQ(back.size(), 1u);
  EXPECT_TRUE(std::isnan(back[0].tracks[0].distance));
  EXPECT_TRUE(std::isnan(back[0].tracks[0].age));
}

TEST(Jsonl, BlankLinesAndCrlfAreAccepted) {
  const std::string a = toJsonLine(sampleDetections()[1]);
  const auto frames = parseDetectionsJsonl("\n" + a + "\r\n   \n" + a, "mem");
  EXPECT_EQ(frames.size(), 2u);
  EXPECT_TRUE(parseDetectionsJsonl("", "mem").empty());
}

TEST(Jsonl, MalformedLinesNameFileAndLine) {
  const std::string good = toJsonLine(sampleDetections()[0]);
  auto err = errorOf(good + "\n" + good + "\n{\"frame\": 1, \"stamp\": 0.5, \"detections\": [\n", false);
  EXPECT_EQ(err.rfind("d.jsonl:3: invalid JSON", 0), 0u) << err;
  EXPECT_EQ(err.find('\n'), std::string::npos);

  err = errorOf("\n{\"frame\": 1, \"stamp\": 0.5}", false);
  EXPECT_EQ(err, "d.jsonl:2: missing member \"detections\"");
  err = errorOf("{\"frame\": 1.5, \"stamp\": 0.5, \"detections\": []}", false);
  EXPECT_EQ(err, "d.jsonl:1: frame: expected an integer, got a number");
  err = errorOf("{\"frame\": 1, \"stamp\": \"x\", \"detections\": []}", false);
  EXPECT_EQ(err, "d.jsonl:1: stamp: expected a number or null, got a string");
  err = errorOf("{\"frame\": 1, \"stamp\": 0, \"detections\": [], \"extra\": 1}", false);
  EXPECT_EQ(err, "d.jsonl:1: unknown member \"extra\"");
  err = errorOf("[1,2]", false);
  EXPECT_EQ(err, "d.jsonl:1: line: expected an object, got an array");
  err = errorOf("{\"frame\": 18446744073709551615, \"stamp\": 0, \"detections\": []}", false);
  EXPECT_EQ(err, "d.jsonl:1: frame: integer out of range");

  std::string bad = good;
  bad.replace(bad.find("\"box\":["), 7, "\"box\":[1,");  // 5 numbers
  err = errorOf(bad, false);
  EXPECT_EQ(err, "d.jsonl:1: detections[0].box: expected 4 numbers, got 5");
  bad = good;
  bad.replace(bad.find("\"occluded\":true"), 15, "\"occluded\":1");
  err = errorOf(bad, false);
  EXPECT_EQ(err, "d.jsonl:1: detections[0].occluded: expected true or false, got an integer");

  const std::string tgood = toJsonLine(sampleTracks()[0]);
  std::string tbad = tgood;
  tbad.replace(tbad.find("\"validated\""), 11, "\"lost\"");
  err = errorOf(tgood + "\n" + tbad, true);
  EXPECT_EQ(err.rfind("t.jsonl:2: tracks[0].state: unknown track state \"lost\"", 0), 0u) << err;
  tbad = tgood;
  tbad.replace(tbad.find("\"id\":3"), 6, "\"id\":4294967296");
  err = errorOf(tbad, true);
  EXPECT_EQ(err, "t.jsonl:1: tracks[0].id: integer 4294967296 out of range");
  err = errorOf("{\"frame\":0,\"stamp\":0,\"tracks\":[{\"id\":1}]}", true);
  EXPECT_EQ(err, "t.jsonl:1: tracks[0]: missing member \"state\"");
  // A detections file is not a tracks file.
  err = errorOf(good, true);
  EXPECT_EQ(err.rfind("t.jsonl:1: unknown member", 0), 0u) << err;
}

TEST(Jsonl, ReaderErrorsNameThePath) {
  const std::string path = test::tempDir() + "/bad.jsonl";
  writeFileAtomic(path, toJsonLine(sampleTracks()[1]) + "\nnot json\n");
  try {
    readTracksJsonl(path);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.source(), path + ":2");
  }
  EXPECT_THROW(readTracksJsonl(test::tempDir() + "/missing.jsonl"), Error);
}

TEST(Jsonl, InvalidUtf8SensorIdThrows) {
  DetectionFrame f;
  f.frame = 4;
  f.sensor_id = "cam\xff";
  EXPECT_THROW(toJsonLine(f), Error);
  const std::string path = test::tempDir() + "/bad_utf8.jsonl";
  {
    DetectionsJsonlWriter w(path);
    EXPECT_THROW(w.write(f), Error);
  }
  EXPECT_FALSE(fs::exists(path));
}

TEST(Jsonl, WriterWithoutCommitLeavesNoFile) {
  const std::string dir = test::tempDir();
  const std::string path = dir + "/out.jsonl";
  {
    TracksJsonlWriter w(path);
    for (const auto& f : sampleTracks()) w.write(f);
  }  // destroyed without commit
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(fs::is_empty(dir)) << "temporary file left behind";
}

TEST(Jsonl, WriterWithoutCommitLeavesExistingFileUntouched) {
  const std::string dir = test::tempDir();
  const std::string path = dir + "/out.jsonl";
  writeFileAtomic(path, "previous run\n");
  {
    DetectionsJsonlWriter w(path);
    for (const auto& f : sampleDetections()) w.write(f);
  }
  EXPECT_EQ(readFile(path), "previous run\n");
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  EXPECT_EQ(n, 1u);
  // Committing replaces it.
  DetectionsJsonlWriter w(path);
  w.write(sampleDetections()[1]);
  w.close();
  w.close();  // idempotent
  EXPECT_EQ(readDetectionsJsonl(path).size(), 1u);
}

TEST(Jsonl, WriterMisuseThrows) {
  TracksJsonlWriter w;
  EXPECT_FALSE(w.isOpen());
  EXPECT_THROW(w.write(sampleTracks()[0]), Error);
  EXPECT_THROW(w.commit(), Error);
  // An empty committed file is a valid, empty stream.
  const std::string path = test::tempDir() + "/empty.jsonl";
  w.open(path);
  w.commit();
  EXPECT_TRUE(readTracksJsonl(path).empty());
}

TEST(Jsonl, DetectionFramesCarryTheirGroundState) {
  DetectionFrame f;
  f.frame = 4;
  f.stamp = 0.5;
  f.ground = "mount";
  const std::string line = toJsonLine(f);
  EXPECT_NE(line.find("\"ground\":\"mount\""), std::string::npos) << line;
  const std::vector<DetectionFrame> back = parseDetectionsJsonl(line + "\n", "g.jsonl");
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].ground, "mount");
  f.ground.clear();  // unknown: not written
  EXPECT_EQ(toJsonLine(f).find("ground"), std::string::npos);
  EXPECT_THROW(parseDetectionsJsonl("{\"frame\":0,\"stamp\":0,\"ground\":3,\"detections\":[]}\n", "g.jsonl"), Error);
}
