// rgbd-people with ROS bags: `simulate --format bag`, `info x.bag`, `track x.bag --topics`; tracking a
// simulated bag gives the tracks of the same scenario's recording.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>

#include "cli/cli_run.h"
#include "rgbd_people/io/jsonl.h"
#include "support/test_support.h"

namespace rgbd_people {
namespace {

namespace fs = std::filesystem;
using test::runCli;
using test::CliRun;

const char* kSim = " -q --set sensor.resolution_scale=0.5 simulate --scenario ktp-side-by-side-still --seed 3 --frames 60";

TEST(RosBagCli, TrackingASimulatedBagMatchesItsRecording) {
  const std::string dir = test::tempDir();
  const std::string bag = dir + "/sim.bag", rec = dir + "/sim_rec";
  auto r = runCli(std::string(kSim) + " -o " + bag);
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_TRUE(fs::exists(bag));
  r = runCli(std::string(kSim) + " --format recording -o " + rec);
  ASSERT_EQ(r.status, 0) << r.err;

  r = runCli("info --json " + bag);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("\"kind\": \"ros-bag\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"frame_count\": 60"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"frames_with_odometry\": 60"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"frames_with_sensor_pose\": 60"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"ground_truth\""), std::string::npos) << r.out;

  // The default (KTP) topics are the ones written; --topics names them explicitly too.
  r = runCli("-q --set sensor.resolution_scale=0.5 track " + bag + " -o " + dir + "/bag.jsonl");
  ASSERT_EQ(r.status, 0) << r.err;
  r = runCli("-q track " + bag +
             " --topics depth=/camera/depth_registered/image_raw,color=/camera/rgb/image_color,"
             "camera_info=/camera/rgb/camera_info,odometry=/odom -o " + dir + "/bag2.jsonl");
  ASSERT_EQ(r.status, 0) << r.err;
  r = runCli("-q track " + rec + " -o " + dir + "/rec.jsonl");
  ASSERT_EQ(r.status, 0) << r.err;

  const auto from_bag = readTracksJsonl(dir + "/bag.jsonl");
  const auto from_bag2 = readTracksJsonl(dir + "/bag2.jsonl");
  const auto from_rec = readTracksJsonl(dir + "/rec.jsonl");
  ASSERT_EQ(from_bag.size(), 60u);
  ASSERT_EQ(from_rec.size(), 60u);
  ASSERT_EQ(from_bag2.size(), 60u);
  std::size_t compared = 0;
  std::map<int, int> ids;
  double worst = 0;
  for (std::size_t i = 0; i < 60; ++i) {
    EXPECT_NEAR(from_bag[i].stamp, from_rec[i].stamp, 1e-6);
    ASSERT_EQ(from_bag[i].tracks.size(), from_rec[i].tracks.size()) << "frame " << i;
    ASSERT_EQ(from_bag2[i].tracks.size(), from_bag[i].tracks.size()) << "frame " << i;
    for (std::size_t k = 0; k < from_bag[i].tracks.size(); ++k) {
      const Track &a = from_bag[i].tracks[k], &b = from_rec[i].tracks[k];
      EXPECT_EQ(a.id, b.id) << "frame " << i;
      EXPECT_EQ(a.state, b.state) << "frame " << i;
      EXPECT_EQ(from_bag2[i].tracks[k].world_xyz, a.world_xyz);
      // The recording stores depth as millimetre PNGs, the bag as float metres: positions agree to
      // the depth quantisation's effect.
      worst = std::max(worst, (a.world_xyz - b.world_xyz).norm());
      ++ids[a.id];
      ++compared;
    }
  }
  EXPECT_LT(worst, 0.03) << "largest track position difference, m";
  EXPECT_GE(ids.size(), 2u);
  EXPECT_GT(compared, 40u);
  RecordProperty("largest_position_difference_m", std::to_string(worst));
  std::printf("compared %zu track positions, largest difference %.4f m\n", compared, worst);
}

TEST(RosBagCli, TopicErrorsAreOneLine) {
  const std::string dir = test::tempDir();
  const std::string bag = dir + "/short.bag";
  auto r = runCli(std::string(" -q --set sensor.resolution_scale=0.5 simulate --scenario ktp-still --frames 3 -o ") + bag);
  ASSERT_EQ(r.status, 0) << r.err;
  r = runCli("-q track " + bag + " --topics depth=/nope");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err.rfind("rgbd-people: error: " + bag + ": no topic '/nope' (ros.bag_depth_topic); the bag holds ", 0), 0u)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  r = runCli("-q track " + bag + " --topics deep=/x");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, "rgbd-people: error: --topics deep=/x: unknown key 'deep' (expected depth, color, camera_info, points, "
                   "odometry, imu or truth)\n");
  r = runCli("-q simulate --scenario ktp-still --frames 2 --format recording --topics depth=/d -o " + dir + "/x");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("--topics is for --format bag"), std::string::npos) << r.err;
}

// A bag written like a robot's (issue 27): own topic names, compressed depth and colour, colour 0.2 s
// late, no tf. `info` lists its topics and what it picked; `detect` with no option uses the colour.
TEST(RosBagCli, ARobotLikeBagNeedsNoOptions) {
  const std::string dir = test::tempDir(), bag = dir + "/robot.bag";
  CliRun r = runCli("-q --set sensor.resolution_scale=0.5 --set ros.bag_depth_format=compressedDepth "
                    "--set ros.bag_color_format=jpeg --set ros.bag_color_delay=0.2 --set ros.bag_write_tf=false "
                    "simulate --topics depth=/head/depth/image_raw,color=/head/rgb/image_raw,camera_info=/head/rgb/camera_info "
                    "--scenario ktp-back-and-forth-still --frames 60 -o " + bag);
  ASSERT_EQ(r.status, 0) << r.err;
  r = runCli("info --json --max-frames 2 " + bag);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  std::map<std::string, std::string> used;
  for (const auto& t : j["bag_topics"])
    if (t.contains("used_as")) used[t["used_as"]] = t["topic"];
  EXPECT_EQ(used["depth"], "/head/depth/image_raw/compressedDepth");
  EXPECT_EQ(used["color"], "/head/rgb/image_raw/compressed");
  EXPECT_EQ(used["camera_info"], "/head/rgb/camera_info");
  EXPECT_EQ(j["bag_topics_found"].size(), 3u);
  EXPECT_EQ(j["color_pairing"]["with_color"], 60);
  EXPECT_NEAR(j["color_pairing"]["max_gap_s"].get<double>(), 0.2, 1e-6);
  r = runCli("detect " + bag + " -o " + dir + "/d.jsonl");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err.find("depth only"), std::string::npos) << r.err;  // the colour is in use in every frame
  std::size_t people = 0;
  for (const DetectionFrame& f : readDetectionsJsonl(dir + "/d.jsonl")) people += f.detections.size();
  EXPECT_GE(people, 15u);
}

// The user flow on a fixture bag written like the robot's: a level head camera 1.2 m above a
// floor that returns no depth, compressed topics under the robot's names, colour 0.2 s late, no tf.
// `detect BAG --camera-height 1.2` and nothing else finds the person standing 1.8 m ahead (feet
// below the image) in every frame, with colour. (A tilted camera needs --camera-pitch too: without
// floor points nothing corrects the pitch.)
TEST(RosBagCli, DetectOnARobotsBagWithOnlyTheCameraHeight) {
  const std::string dir = test::tempDir(), bag = dir + "/hall.bag";
  // The mount-h1.2-down10 scenario with its camera level, as a user's scenario file.
  CliRun r = runCli("simulate --scenario mount-h1.2-down10 --print");
  ASSERT_EQ(r.status, 0) << r.err;
  std::string yaml = r.out;
  const std::size_t tilt = yaml.find("mount_tilt_deg: ");
  ASSERT_NE(tilt, std::string::npos) << yaml;
  yaml.replace(tilt, yaml.find('}', tilt) - tilt, "mount_tilt_deg: 0");
  test::writeText(dir + "/level.yaml", yaml);
  r = runCli("-q --set sensor.resolution_scale=0.5 --set ros.bag_depth_format=compressedDepth "
             "--set ros.bag_color_format=jpeg --set ros.bag_color_delay=0.2 --set ros.bag_write_tf=false "
             "simulate --topics depth=/xtion/depth/image_raw,color=/xtion/rgb/image_raw,camera_info=/xtion/rgb/camera_info "
             "--scenario " + dir + "/level.yaml --frames 30 -o " + bag);
  ASSERT_EQ(r.status, 0) << r.err;
  r = runCli("detect " + bag + " -o " + dir + "/none.jsonl");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("--camera-height"), std::string::npos) << r.err;  // the fix is named
  r = runCli("detect " + bag + " --camera-height 1.2 -o " + dir + "/d.jsonl");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err.find("depth only"), std::string::npos) << r.err;
  std::size_t frames = 0, with_near_person = 0;
  for (const DetectionFrame& f : readDetectionsJsonl(dir + "/d.jsonl")) {
    ++frames;
    bool near = false;  // the person standing 1.8 m ahead
    for (const Detection& d : f.detections) near = near || (d.camera_xyz.z() > 1.4 && d.camera_xyz.z() < 2.3);
    with_near_person += near;
    EXPECT_EQ(f.ground, "mount");
  }
  EXPECT_EQ(frames, 30u);
  EXPECT_EQ(with_near_person, 30u);
}

// A camera pitched 10 degrees down whose bag has an accelerometer topic: the height alone is enough,
// the tilt comes from gravity (issue 27); without the IMU the level mount plane misses the person.
TEST(RosBagCli, TheImuGivesATiltedCameraItsPitch) {
  const std::string dir = test::tempDir(), bag = dir + "/tilted.bag", plain = dir + "/no_imu.bag";
  for (const auto& [path, imu] : std::vector<std::pair<std::string, bool>>{{bag, true}, {plain, false}}) {
    const CliRun r = runCli(std::string("-q --set sensor.resolution_scale=0.5 --set sensor.imu=") + (imu ? "true" : "false") +
                            " --set ros.bag_write_tf=false simulate --scenario mount-h1.2-down10 --frames 20 -o " + path);
    ASSERT_EQ(r.status, 0) << r.err;
  }
  CliRun info = runCli("info " + bag + " --json");
  ASSERT_EQ(info.status, 0) << info.err;
  EXPECT_NE(info.out.find("imu: /imu (the bag's only sensor_msgs/Imu topic"), std::string::npos) << info.out;
  auto nearFrames = [&](const std::string& input, const std::string& out) {
    const CliRun r = runCli("-q detect " + input + " --camera-height 1.2 -o " + out);
    EXPECT_EQ(r.status, 0) << r.err;
    std::size_t with_near_person = 0;
    for (const DetectionFrame& f : readDetectionsJsonl(out)) {
      bool near = false;  // the person standing 1.8 m ahead
      for (const Detection& d : f.detections) near = near || (d.camera_xyz.z() > 1.4 && d.camera_xyz.z() < 2.3);
      with_near_person += near;
    }
    return with_near_person;
  };
  EXPECT_EQ(nearFrames(bag, dir + "/imu.jsonl"), 20u);
  EXPECT_LT(nearFrames(plain, dir + "/level.jsonl"), 10u);
  // ground.use_gravity=false: the IMU is ignored and the level mount is used again.
  const CliRun off = runCli("-q --set ground.use_gravity=false detect " + bag + " --camera-height 1.2 -o " + dir + "/off.jsonl");
  ASSERT_EQ(off.status, 0) << off.err;
  std::size_t off_near = 0;
  for (const DetectionFrame& f : readDetectionsJsonl(dir + "/off.jsonl"))
    for (const Detection& d : f.detections) off_near += d.camera_xyz.z() > 1.4 && d.camera_xyz.z() < 2.3;
  EXPECT_LT(off_near, 10u);
}

}  // namespace
}  // namespace rgbd_people
