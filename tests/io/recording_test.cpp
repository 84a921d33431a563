#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "rgbd_people/core/error.h"
#include "rgbd_people/core/atomic_file.h"
#include "rgbd_people/io/recording.h"
#include "rgbd_people/io/mot.h"
#include "support/test_support.h"

namespace fs = std::filesystem;
using namespace rgbd_people;

namespace {

Frame makeFrame(int i) {
  Frame f;
  const Intrinsics k = Intrinsics::kinectV1().scaled(0.125);
  f.index = i;
  f.stamp = 100.0 + i * 0.04;
  f.depth_intrinsics = f.color_intrinsics = k;
  f.depth.create(k.height, k.width, CV_32FC1);
  f.color.create(k.height, k.width, CV_8UC3);
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u) {
      f.depth.at<float>(v, u) = (u + v) % 7 == 0 ? std::numeric_limits<float>::quiet_NaN() : 0.5f + 0.001f * (u + 80 * v + i);
      f.color.at<cv::Vec3b>(v, u) = cv::Vec3b(u * 3, v * 4, i * 10);
    }
  Pose p = Pose::Identity();
  p.translate(Eigen::Vector3d(i * 0.1, 0, 1.2));
  p.rotate(Eigen::AngleAxisd(0.3 * i, Eigen::Vector3d::UnitZ()));
  f.sensor_pose = p;
  f.odometry = Pose::Identity();
  return f;
}

RecordingInfo makeInfo() {
  RecordingInfo info;
  info.name = "test";
  info.created_by = "recording_test";
  info.depth_intrinsics = info.color_intrinsics = Intrinsics::kinectV1().scaled(0.125);
  info.metadata["seed"] = "42";
  return info;
}

FrameTruth makeTruth(int i) {
  FrameTruth t;
  PersonTruth p;
  p.id = 7;
  p.head_world = {1, 2, 1.8};
  p.centroid_world = {1, 2, 0.9};
  p.head_camera = {0.1, -0.6, 2.5};
  p.centroid_camera = {0.1, 0.3, 2.5};
  p.height = 1.8;
  p.box = cv::Rect2d(10.5, 5, 20, 40);
  p.visible_fraction = 0.75;
  p.occluded = true;
  Skeleton s(JointSet::Nite15);
  s.person_id = 7;
  for (std::size_t j = 0; j < s.size(); ++j) {
    s[j].position = {0.01 * j, -0.1 * j, 2.5 + i};
    s[j].state = static_cast<JointState>(j % 3);
  }
  s[NiteJoint::Head].orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY()));
  p.skeleton = s;
  t.persons.push_back(p);
  return t;
}

void writeText(const fs::path& p, const std::string& s) { std::ofstream(p) << s; }

}  // namespace

TEST(Recording, RoundTripIsExact) {
  const std::string dir = test::tempDir() + "/rec";
  {
    RecordingWriter w(dir, makeInfo());
    cv::Mat mask = cv::Mat::zeros(60, 80, CV_16UC1);
    mask.at<std::uint16_t>(3, 4) = 7;
    for (int i = 0; i < 3; ++i) {
      const FrameTruth t = makeTruth(i);
      w.write(makeFrame(i), &t, i == 0 ? &mask : nullptr);
    }
    w.addAction({7, "wave", 0, 2});
    EXPECT_FALSE(fs::exists(dir));  // nothing at the final path before commit
    w.commit();
  }
  ASSERT_TRUE(isRecording(dir));
  RecordingSource src(dir);
  EXPECT_EQ(src.frameCount(), 3u);
  EXPECT_EQ(src.info().metadata.at("seed"), "42");
  EXPECT_TRUE(src.info().has_groundtruth);
  for (int i = 0; i < 3; ++i) {
    Frame f;
    ASSERT_TRUE(src.next(f));
    const Frame e = makeFrame(i);
    EXPECT_EQ(f.index, i);
    EXPECT_DOUBLE_EQ(f.stamp, e.stamp);
    EXPECT_EQ(f.depth_intrinsics, e.depth_intrinsics);
    for (int v = 0; v < e.depth.rows; ++v)
      for (int u = 0; u < e.depth.cols; ++u) {
        const float a = f.depth.at<float>(v, u), b = e.depth.at<float>(v, u);
        if (std::isnan(b)) EXPECT_TRUE(std::isnan(a));
        else EXPECT_NEAR(a, b, 0.0005 + 1e-6);  // millimetre quantization
      }
    EXPECT_EQ(cv::norm(f.color, e.color, cv::NORM_INF), 0.0);  // png is lossless
    EXPECT_TRUE(f.sensor_pose->isApprox(*e.sensor_pose, 1e-12));
    const FrameTruth* t = src.truth(i);
    ASSERT_NE(t, nullptr);
    ASSERT_EQ(t->persons.size(), 1u);
    const PersonTruth& p = t->persons[0];
    EXPECT_EQ(p.id, 7);
    EXPECT_EQ(p.box, cv::Rect2d(10.5, 5, 20, 40));
    EXPECT_TRUE(p.occluded);
    ASSERT_TRUE(p.skeleton.has_value());
    EXPECT_EQ(p.skeleton->jointSet(), JointSet::Nite15);
    EXPECT_EQ((*p.skeleton)[5].state, JointState::Tracked);
    EXPECT_DOUBLE_EQ((*p.skeleton)[14].position.y(), -1.4);
    EXPECT_TRUE((*p.skeleton)[NiteJoint::Head].orientation->isApprox(*makeTruth(0).persons[0].skeleton->joints()[0].orientation));
    EXPECT_FALSE((*p.skeleton)[1].orientation.has_value());
  }
  Frame f;
  EXPECT_FALSE(src.next(f));
  src.seek(1);
  ASSERT_TRUE(src.next(f));
  EXPECT_EQ(f.index, 1);
  EXPECT_THROW(src.seek(4), Error);
  const cv::Mat mask = src.loadTruthImage(src.truth(0)->person_mask);
  EXPECT_EQ(mask.at<std::uint16_t>(3, 4), 7);
  ASSERT_EQ(src.actions().size(), 1u);
  EXPECT_EQ(src.actions()[0].label, "wave");
}

TEST(Recording, UncommittedWriterLeavesOldRecording) {
  const std::string dir = test::tempDir() + "/rec";
  {
    RecordingWriter w(dir, makeInfo());
    w.write(makeFrame(0));
    w.commit();
  }
  {
    RecordingWriter w(dir, makeInfo());
    w.write(makeFrame(0));
    w.write(makeFrame(1));
    // destroyed without commit: an error in the middle of a run
  }
  EXPECT_EQ(RecordingSource(dir).frameCount(), 1u);
  for (const auto& e : fs::directory_iterator(fs::path(dir).parent_path()))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  {
    RecordingWriter w(dir, makeInfo());
    w.write(makeFrame(0));
    w.write(makeFrame(1));
    w.commit();  // replaces the old one
  }
  EXPECT_EQ(RecordingSource(dir).frameCount(), 2u);
}

TEST(Recording, WriterRejectsOtherIntrinsics) {
  RecordingWriter w(test::tempDir() + "/rec", makeInfo());
  Frame f = makeFrame(0);
  f.depth_intrinsics.fx += 1;
  EXPECT_THROW(w.write(f), Error);
  EXPECT_THROW(w.commit(), Error);  // no frames
}

TEST(Recording, BadRecordingsGiveOneLineErrors) {
  const std::string dir = test::tempDir() + "/rec";
  {
    RecordingWriter w(dir, makeInfo());
    w.write(makeFrame(0));
    w.write(makeFrame(1));
    w.commit();
  }
  const fs::path root(dir);
  auto message = [&] {
    try {
      RecordingSource s(dir);
      Frame f;
      while (s.next(f)) {
      }
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string frames = readFile((root / "frames.jsonl").string());
  // Truncated index: one frame fewer than the header says.
  writeText(root / "frames.jsonl", frames.substr(0, frames.find('\n') + 1));
  EXPECT_NE(message().find("frames.jsonl: holds 1 frames but recording.yaml says 2"), std::string::npos) << message();
  // A line cut in the middle.
  writeText(root / "frames.jsonl", frames.substr(0, frames.size() - 20));
  EXPECT_NE(message().find("frames.jsonl:2: not valid JSON"), std::string::npos) << message();
  writeText(root / "frames.jsonl", frames);
  // Missing and truncated depth image.
  fs::rename(root / "depth/000001.png", root / "x.png");
  EXPECT_NE(message().find("000001.png: depth image listed in frames.jsonl is missing"), std::string::npos) << message();
  writeText(root / "depth/000001.png", readFile((root / "x.png").string()).substr(0, 50));
  EXPECT_NE(message().find("000001.png: cannot decode the depth image"), std::string::npos) << message();
  fs::rename(root / "x.png", root / "depth/000001.png");
  EXPECT_EQ(message(), "no error");
  // 8-bit depth image.
  cv::imwrite((root / "depth/000001.png").string(), cv::Mat(60, 80, CV_8UC1, cv::Scalar(3)));
  EXPECT_NE(message().find("depth image must be 16-bit"), std::string::npos) << message();
  // Zero intrinsics in the header.
  std::string header = readFile((root / "recording.yaml").string());
  const std::string fx = "fx: 65.625";
  ASSERT_NE(header.find(fx), std::string::npos) << header;
  writeText(root / "recording.yaml", std::string(header).replace(header.find(fx), fx.size(), "fx: 0"));
  EXPECT_NE(message().find("invalid intrinsics: fx = 0"), std::string::npos) << message();
  writeText(root / "recording.yaml", "format: something-else\n");
  EXPECT_NE(message().find("not a recording header"), std::string::npos) << message();
  fs::remove(root / "recording.yaml");
  EXPECT_THROW(RecordingSource s(dir), Error);
  EXPECT_THROW(RecordingSource s("/nonexistent/rec"), Error);
}

TEST(Recording, IndexParserChecks) {
  const char* bad[] = {
      R"({"index":1,"stamp":0,"depth":"d.png"})",                         // out of order
      R"({"index":0,"stamp":null,"depth":"d.png"})",                      // NaN stamp
      R"({"index":0,"stamp":0})",                                         // no images
      R"({"index":0,"stamp":0,"depth":"/etc/passwd"})",                   // absolute path
      R"({"index":0,"stamp":0,"depth":"../../x.png"})",                   // leaves the folder
      R"({"index":0,"stamp":0,"depth":"d.png","sensor_pose":[0,0,0,0,0,0,2]})",  // not a unit quaternion
      R"([1,2])",
      R"({"index":2222222222222222222222220,"stamp":0,"depth":"d.png"})",  // huge float (found by fuzzing)
      R"({"index":0.5,"stamp":0,"depth":"d.png"})",                       // not an integer
  };
  for (const char* line : bad) EXPECT_THROW(parseFrameIndex(line, "frames.jsonl"), Error) << line;
  EXPECT_THROW(parseFrameIndex("{\"index\":0,\"stamp\":1,\"depth\":\"a\"}\n{\"index\":1,\"stamp\":0.5,\"depth\":\"b\"}",
                               "frames.jsonl"),
               Error);  // stamps going backwards
  EXPECT_EQ(parseFrameIndex("\n{\"index\":0,\"stamp\":1,\"color\":\"a.png\"}\n\n", "f").size(), 1u);
}

TEST(Recording, SkeletonJsonRoundTripAndErrors) {
  Skeleton s(JointSet::Kinect20);
  s.person_id = 3;
  s[KinectJoint::Head].position = {0.1, -0.8, 2.0};
  s[KinectJoint::Head].state = JointState::Tracked;
  const Skeleton r = skeletonFromJson(skeletonToJson(s), "s");
  EXPECT_EQ(r.person_id, 3);
  EXPECT_TRUE(r[KinectJoint::Head].position.isApprox(s[KinectJoint::Head].position));
  EXPECT_EQ(r[KinectJoint::Head].state, JointState::Tracked);
  EXPECT_THROW(skeletonFromJson(R"({"set":"kinect20","joints":[]})", "s"), Error);
  EXPECT_THROW(skeletonFromJson(R"({"set":"openpose","joints":[]})", "s"), Error);
  EXPECT_THROW(skeletonFromJson("{", "s"), Error);
}

TEST(AtomicFile, CommitAndDiscard) {
  const std::string dir = test::tempDir();
  const std::string path = dir + "/sub/out.txt";
  writeFileAtomic(path, "first");
  EXPECT_EQ(readFile(path), "first");
  {
    AtomicFile f(path);
    f.stream() << "second, never committed";
    EXPECT_NE(f.tempPath(), path);
    EXPECT_EQ(fs::path(f.tempPath()).extension(), ".txt");
  }
  EXPECT_EQ(readFile(path), "first");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir + "/sub"), fs::directory_iterator()), 1);
  EXPECT_THROW(readFile(dir + "/missing.txt"), Error);
  EXPECT_THROW(readFile(dir), Error);
  EXPECT_THROW(AtomicFile a(dir), Error);  // a folder
}

TEST(Recording, GroundTruthAlsoAsMotChallengeGt) {
  const std::string dir = test::tempDir() + "/rec_gt";
  {
    RecordingWriter w(dir, makeInfo());
    for (int i = 0; i < 3; ++i) {
      FrameTruth t = makeTruth(i);
      if (i == 2) t.persons[0].visible_fraction = 0.3;  // don't care below kMotGtMinVisible
      w.write(makeFrame(i), &t);
    }
    w.commit();
  }
  const std::vector<MotRow> rows = readMot(dir + "/gt/gt.txt");
  ASSERT_EQ(rows.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    const MotRow& r = rows[std::size_t(i)];
    EXPECT_EQ(r.frame, i + 1);  // MOTChallenge frames are 1-based
    EXPECT_EQ(r.id, 7);
    EXPECT_TRUE(r.ground_truth);
    EXPECT_EQ(r.object_class, 1);
    EXPECT_EQ(r.box, cv::Rect2d(10.5, 5, 20, 40));
    EXPECT_EQ(r.consider, i < 2) << i;
    EXPECT_DOUBLE_EQ(r.visibility, i < 2 ? 0.75 : 0.3);
  }
  // Without ground truth there is no gt.txt.
  const std::string plain = test::tempDir() + "/rec_plain";
  RecordingWriter w(plain, makeInfo());
  w.write(makeFrame(0));
  w.commit();
  EXPECT_FALSE(fs::exists(plain + "/gt"));
}

TEST(AtomicFolder, AppearsWholeAndReplacesOnlyItsOwnFolders) {
  const std::string base = test::tempDir();
  const std::string dir = base + "/images";
  {
    AtomicFolder f(dir, ".marker", "a test folder");
    writeFileAtomic(f.tempPath() + "/a.txt", "1");
    writeFileAtomic(f.tempPath() + "/b.txt", "2");
    EXPECT_FALSE(fs::exists(dir));  // nothing before commit
    f.commit();
  }
  EXPECT_TRUE(fs::exists(dir + "/.marker"));
  {
    AtomicFolder f(dir, ".marker", "a test folder");  // a re-run replaces the earlier run's folder
    writeFileAtomic(f.tempPath() + "/a.txt", "3");
    f.commit();
  }
  EXPECT_EQ(readFile(dir + "/a.txt"), "3");
  EXPECT_FALSE(fs::exists(dir + "/b.txt"));  // no mixing of runs
  {
    AtomicFolder f(dir, ".marker", "a test folder");
    writeFileAtomic(f.tempPath() + "/a.txt", "never committed");
  }
  EXPECT_EQ(readFile(dir + "/a.txt"), "3");  // an interrupted run leaves the old folder
  // A folder this project did not write is refused (the message names --force), and kept.
  const std::string mine = base + "/mine";
  fs::create_directories(mine);
  writeFileAtomic(mine + "/notes.txt", "keep me");
  const std::string e = test::errorOf([&] { AtomicFolder f(mine, ".marker", "a test folder"); });
  EXPECT_NE(e.find("exists and is not a test folder (no .marker)"), std::string::npos) << e;
  EXPECT_NE(e.find("--force"), std::string::npos) << e;
  EXPECT_EQ(readFile(mine + "/notes.txt"), "keep me");
  {
    AtomicFolder f(mine, ".marker", "a test folder", /*replace_other=*/true);
    f.commit();
  }
  EXPECT_FALSE(fs::exists(mine + "/notes.txt"));
  // No temporary or set-aside folders are left behind.
  for (const auto& entry : fs::directory_iterator(base))
    EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos) << entry.path();
  for (const auto& entry : fs::directory_iterator(base))
    EXPECT_EQ(entry.path().filename().string().find(".old-"), std::string::npos) << entry.path();
}
