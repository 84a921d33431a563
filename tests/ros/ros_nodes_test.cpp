// The detector and tracker nodes with a real rosmaster (docs/ros.md, "Tests"): the same ids as the
// library alone, three distributed detectors (in network namespaces where the machine allows it),
// and a detector killed and restarted mid-run.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <array>
#include <filesystem>
#include <map>
#include <random>
#include <memory>
#include <mutex>
#include <optional>
#include <set>

#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud2.h>
#include <topic_tools/shape_shifter.h>
#include <visualization_msgs/MarkerArray.h>

#include "rgbd_people/core/error.h"
#include "rgbd_people/detect/people_detector.h"
#include "rgbd_people/eval/mot_eval.h"
#include "rgbd_people/suites/tracking_suite.h"
#include "rgbd_people/pipeline/tracking_pipeline.h"
#include "rgbd_people/track/tracker.h"
#include "rgbd_people_ros/frame_conversions.h"
#include "rgbd_people_ros/msg_conversions.h"
#include "rgbd_people_ros/standard_msgs.h"
#include "ros_harness.h"
#include "ros_scene.h"

using namespace rgbd_people;
using namespace rgbd_people::ros_test;
namespace h = rgbd_people::ros_harness;

namespace {

std::vector<std::string> detectorArgs(const std::string& cam, const std::string& config, bool skeletons = false) {
  std::vector<std::string> a{nodePath("rgbd_people_detector"), "__name:=detector_" + cam, "__ns:=" + cam, "_config_file:=" + config,
                             "_sensor_id:=" + cam, "detections:=/detections"};
  if (skeletons) a.push_back("_skeletons:=true");
  return a;
}
std::vector<std::string> trackerArgs(const std::string& config) {
  return {nodePath("rgbd_people_tracker"), "__name:=tracker", "_config_file:=" + config};
}

/// One detector process per camera; in network namespace lan->hostNamespace(c) when `lan` is given.
std::vector<std::unique_ptr<h::Process>> startDetectors(const std::vector<CameraStream>& cams, const std::string& config,
                                                        const h::RosEnv& env, const std::string& dir, const h::Lan* lan = nullptr) {
  std::vector<std::unique_ptr<h::Process>> out;
  for (std::size_t c = 0; c < cams.size(); ++c) {
    h::RosEnv e = env;
    if (lan) e.ip = lan->hostAddress(int(c));
    out.push_back(std::make_unique<h::Process>(detectorArgs(cams[c].name, config), e, dir + "/detector" + std::to_string(c + 1) + ".log",
                                               lan ? lan->hostNamespace(int(c)) : ""));
  }
  return out;
}

/// Feeds every camera's frame i, then waits for each live detector's array of it (lockstep, so no
/// synchroniser queue overflows on a loaded machine). `live(c)` says whether camera c's detector
/// should answer.
void feed(std::vector<CameraStream>& cams, std::vector<std::unique_ptr<Feeder>>& feeders, Collector& got, std::size_t from,
          std::size_t to, const std::function<bool(int)>& live, std::vector<std::size_t>& expected) {
  for (std::size_t i = from; i < to; ++i) {
    for (std::size_t c = 0; c < cams.size(); ++c)
      if (i < cams[c].frames.size()) feeders[c]->publish(cams[c].frames[i]);
    for (std::size_t c = 0; c < cams.size(); ++c) {
      if (!live(int(c)) || i >= cams[c].frames.size()) continue;
      ++expected[c];
      const std::string name = cams[c].name;
      const std::size_t want = expected[c];
      ASSERT_TRUE(Collector::waitFor([&] { return got.detections(name) >= want; }, 20.0))
          << name << ": no detections for frame " << i << " after 20 s";
    }
  }
}

/// CLEAR MOT 2D of fused track arrays against each sensor's truth (as the tracking suite's stress test).
eval::MotMetrics fusedMota(const std::vector<CameraStream>& cams, const std::vector<TrackFrame>& updates,
                           const std::vector<std::pair<int, std::size_t>>& keys) {
  std::vector<eval::MotFrame> frames;
  for (std::size_t u = 0; u < updates.size(); ++u) {
    const CameraStream& s = cams[std::size_t(keys[u].first)];
    const std::size_t i = keys[u].second;
    frames.push_back(suites::fusedMotFrame(s.truth[i], *s.frames[i].sensor_pose, s.frames[i].color_intrinsics, updates[u],
                                           std::int64_t(u), 0.3));
  }
  return eval::computeMetrics(eval::accumulate(frames, eval::MotOptions(), "fused tracks"));
}

/// The library alone: the same streams fused in one process (FrameFuser + Tracker).
std::vector<TrackFrame> libraryFused(const std::vector<CameraStream>& cams, const Config& cfg,
                                     std::vector<std::pair<int, std::size_t>>* keys) {
  std::vector<track::TrackerInput> all;
  std::map<std::pair<std::string, std::int64_t>, std::pair<int, std::size_t>> where;
  for (std::size_t c = 0; c < cams.size(); ++c) {
    detect::PeopleDetector detector(cfg.detector, cfg.ground);
    for (std::size_t i = 0; i < cams[c].frames.size(); ++i) {
      Frame f = cams[c].frames[i];
      f.index = std::int64_t(i);
      const detect::DetectionResult r = detector.detect(f);
      rgbd_people_msgs::DetectionArray m = ros_adapter::toMessage(r, f, cfg, cams[c].name);
      for (auto& d : m.detections) d.sensor_id = cams[c].name;
      all.push_back(ros_adapter::toTrackerInput(m, *f.sensor_pose));
      where[{cams[c].name, std::int64_t(i)}] = {int(c), i};
    }
  }
  std::stable_sort(all.begin(), all.end(),
                   [](const track::TrackerInput& a, const track::TrackerInput& b) { return a.detections.stamp < b.detections.stamp; });
  track::Tracker tracker(cfg.tracker, cfg.color_classifier);
  track::FrameFuser fuser(cfg.tracker.max_delay);
  std::vector<TrackFrame> out;
  auto run = [&](std::vector<track::TrackerInput> ready) {
    for (auto& in : ready) {
      keys->push_back(where.at({in.detections.sensor_id, in.detections.frame}));
      out.push_back(tracker.update(in));
    }
  };
  for (auto& in : all) run(fuser.push(in));
  run(fuser.flush());
  return out;
}

std::vector<std::pair<int, std::size_t>> keysOf(const std::vector<rgbd_people_msgs::TrackArray>& msgs,
                                                const std::vector<CameraStream>& cams) {
  std::vector<std::pair<int, std::size_t>> keys;
  for (const auto& m : msgs)
    for (std::size_t c = 0; c < cams.size(); ++c)
      if (cams[c].name == m.sensor_id) keys.emplace_back(int(c), std::size_t(m.frame_index));
  return keys;
}

}  // namespace

TEST(RosNodes, DetectorAndTrackerGiveTheLibrarysTracks) {
  const std::string dir = scratchDir("single");
  std::vector<CameraStream> cams = makeScene(dir, 1, 60);
  const Config cfg = sceneConfig();
  const std::string config = writeConfig(dir, cfg);

  // The library alone on the same frames (read back from the same bag).
  track::TrackingPipeline pipeline(cfg);
  std::vector<TrackFrame> expected;
  for (const Frame& f : cams[0].frames) expected.push_back(pipeline.process(f).tracks);

  h::Master master(dir);
  const h::RosEnv env = master.env();
  auto detectors = startDetectors(cams, config, env, dir);
  h::Process tracker(trackerArgs(config), env, dir + "/tracker.log");
  initRos(env, "rgbdp_test_single");
  Drivers drivers(cams, cfg);
  Collector& got = drivers.got;
  ASSERT_TRUE(drivers.connected(20.0)) << "the detector did not subscribe (see " << dir << ")";
  std::vector<std::size_t> n(1, 0);
  feed(cams, drivers.feeders, got, 0, cams[0].frames.size(), [](int) { return true; }, n);
  ASSERT_TRUE(Collector::waitFor([&] { return got.trackArrays() >= expected.size(); }, 20.0))
      << got.trackArrays() << " track arrays of " << expected.size();
  const std::vector<rgbd_people_msgs::TrackArray> msgs = got.tracks();
  ASSERT_EQ(msgs.size(), expected.size());
  std::set<int> ids;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const TrackFrame ros = ros_adapter::fromMessage(msgs[i]);
    ASSERT_EQ(ros.tracks.size(), expected[i].tracks.size()) << "frame " << i;
    for (std::size_t k = 0; k < ros.tracks.size(); ++k) {
      EXPECT_EQ(ros.tracks[k].id, expected[i].tracks[k].id) << "frame " << i;
      EXPECT_EQ(ros.tracks[k].state, expected[i].tracks[k].state) << "frame " << i;
      EXPECT_LT((ros.tracks[k].world_xyz - expected[i].tracks[k].world_xyz).norm(), 1e-6) << "frame " << i;
      if (ros.tracks[k].state == TrackState::Validated) ids.insert(ros.tracks[k].id);
    }
  }
  EXPECT_GE(ids.size(), 1u) << "the scene should produce validated tracks";
}

TEST(RosNodes, ThreeDistributedDetectorsFuseAsWellAsOneProcess) {
  const std::string dir = scratchDir("distributed");
  std::vector<CameraStream> cams = makeScene(dir, 3, 45);
  const Config cfg = sceneConfig();
  const std::string config = writeConfig(dir, cfg);

  std::vector<std::pair<int, std::size_t>> lib_keys;
  const std::vector<TrackFrame> lib = libraryFused(cams, cfg, &lib_keys);
  const eval::MotMetrics lib_mota = fusedMota(cams, lib, lib_keys);

  // Separate hosts where the machine allows it: the master, the tracker and this test (the camera
  // drivers) on one, each detector on its own, all on an emulated LAN.
  std::string why;
  const bool netns = h::Lan::available(&why);
  std::unique_ptr<h::Lan> lan;
  if (netns) lan = std::make_unique<h::Lan>("rgbdp" + std::to_string(getpid() % 10000), 3);
  else std::cout << "[ INFO ] network namespaces not available (" << why << "): all processes on loopback\n";
  const std::string hub_ip = netns ? lan->hubAddress() : "127.0.0.1";
  if (netns) h::enterNamespace(lan->hubNamespace());
  h::Master master(dir, hub_ip, 0);
  const h::RosEnv env = master.env();
  auto detectors = startDetectors(cams, config, env, dir, lan.get());
  h::Process tracker(trackerArgs(config), env, dir + "/tracker.log");
  initRos(env, "rgbdp_test_distributed");
  Drivers drivers(cams, cfg);
  Collector& got = drivers.got;
  ASSERT_TRUE(drivers.connected(30.0)) << "a detector did not subscribe (see " << dir << ")";
  std::vector<std::size_t> n(3, 0);
  feed(cams, drivers.feeders, got, 0, cams[0].frames.size(), [](int) { return true; }, n);
  const std::size_t total = n[0] + n[1] + n[2];
  ASSERT_TRUE(Collector::waitFor([&] { return got.trackArrays() >= total; }, 20.0)) << got.trackArrays() << " of " << total;
  const auto msgs = got.tracks();
  std::vector<TrackFrame> fused;
  for (const auto& m : msgs) fused.push_back(ros_adapter::fromMessage(m));
  const eval::MotMetrics ros_mota = fusedMota(cams, fused, keysOf(msgs, cams));
  std::cout << "[ INFO ] " << (netns ? "3 hosts (network namespaces)" : "loopback") << ": MOTA " << ros_mota.mota
            << " (library in one process " << lib_mota.mota << "), " << msgs.size() << " updates\n";
  EXPECT_GE(ros_mota.mota, lib_mota.mota - 1e-9);
  EXPECT_GT(ros_mota.mota, 0.25);
}

TEST(RosNodes, TrackerSurvivesADetectorKilledAndRestarted) {
  const std::string dir = scratchDir("restart");
  std::vector<CameraStream> cams = makeScene(dir, 3, 60);
  const Config cfg = sceneConfig();
  const std::string config = writeConfig(dir, cfg);
  h::Master master(dir);
  const h::RosEnv env = master.env();
  auto detectors = startDetectors(cams, config, env, dir);
  h::Process tracker(trackerArgs(config), env, dir + "/tracker.log");
  initRos(env, "rgbdp_test_restart");
  Drivers drivers(cams, cfg);
  Collector& got = drivers.got;
  auto& feeders = drivers.feeders;
  ASSERT_TRUE(drivers.connected(30.0)) << "a detector did not subscribe (see " << dir << ")";
  std::vector<std::size_t> n(3, 0);
  bool cam1_alive = true;  // camera 1 sees the people from the start
  auto live = [&](int c) { return c != 0 || cam1_alive; };
  feed(cams, feeders, got, 0, 20, live, n);
  detectors[0]->kill();  // a crash: nothing unregistered
  cam1_alive = false;
  const std::size_t before = got.trackArrays();
  feed(cams, feeders, got, 20, 40, live, n);
  EXPECT_TRUE(tracker.running()) << "the tracker died with its detector";
  EXPECT_TRUE(Collector::waitFor([&] { return got.trackArrays() > before + 20; }, 10.0)) << "no tracks while cam1 was down";
  detectors[0] = std::make_unique<h::Process>(detectorArgs("cam1", config), env, dir + "/detector1-restarted.log");
  ASSERT_TRUE(Collector::waitFor([&] { return feeders[0]->connected(); }, 30.0)) << "restarted detector did not subscribe";
  ros::Duration(0.3).sleep();
  cam1_alive = true;
  const std::size_t cam1_before = got.detections("cam1");
  feed(cams, feeders, got, 40, 60, live, n);
  EXPECT_GE(got.detections("cam1"), cam1_before + 20);
  EXPECT_TRUE(tracker.running());
  ASSERT_TRUE(Collector::waitFor([&] { return got.trackArrays() >= n[0] + n[1] + n[2]; }, 20.0));
  // After the restart the tracker fuses cam1 again: updates from cam1 with tracks seen by it.
  std::size_t cam1_updates_after = 0, cam1_visible_after = 0, cam1_visible_before = 0;
  for (const auto& m : got.tracks()) {
    if (m.sensor_id != "cam1") continue;
    const bool after = m.header.stamp.toSec() > cams[0].frames[40].stamp - 1e-6;
    cam1_updates_after += after;
    for (const auto& t : m.tracks) (after ? cam1_visible_after : cam1_visible_before) += t.visible;
  }
  std::cout << "[ INFO ] cam1: " << cam1_visible_before << " track associations before the kill, " << cam1_visible_after
            << " after the restart\n";
  EXPECT_EQ(cam1_updates_after, 20u);
  EXPECT_GT(cam1_visible_after, 0u) << "cam1's detections are not associated after its restart";
}

TEST(RosNodes, SkeletonsTravelFromTheDetectorToTheTracks) {
  const std::string dir = scratchDir("skeletons");
  std::vector<CameraStream> cams = makeScene(dir, 1, 60);
  const Config cfg = sceneConfig();
  const std::string config = writeConfig(dir, cfg);
  h::Master master(dir);
  const h::RosEnv env = master.env();
  h::Process detector(detectorArgs("cam1", config, true), env, dir + "/detector.log");
  h::Process tracker(trackerArgs(config), env, dir + "/tracker.log");
  initRos(env, "rgbdp_test_skeletons");
  Drivers drivers(cams, cfg);
  ASSERT_TRUE(drivers.connected(20.0)) << "the detector did not subscribe (see " << dir << ")";
  std::vector<std::size_t> n(1, 0);
  feed(cams, drivers.feeders, drivers.got, 0, cams[0].frames.size(), [](int) { return true; }, n);
  ASSERT_TRUE(Collector::waitFor([&] { return drivers.got.trackArrays() >= n[0]; }, 20.0));
  std::size_t visible = 0, with_skeleton = 0;
  for (const auto& m : drivers.got.tracks())
    for (const TrackFrame& tf : {ros_adapter::fromMessage(m)})
      for (const Track& t : tf.tracks) {
        if (!t.visible) {
          EXPECT_FALSE(t.skeleton) << "a track not seen in this frame has no skeleton";
          continue;
        }
        ++visible;
        if (!t.skeleton) continue;
        ++with_skeleton;
        EXPECT_EQ(t.skeleton->jointSet(), JointSet::Kinect20);
        EXPECT_EQ(t.skeleton->frame_id, "cam1_optical");
        EXPECT_TRUE(t.skeleton->finite());
      }
  ASSERT_GT(visible, 20u);
  EXPECT_GT(with_skeleton, visible / 2) << with_skeleton << " of " << visible << " associated tracks have a skeleton";
}

namespace {

/// The sizes of the DetectionArrays arriving on /detections, in order (one detector, one array per
/// frame fed).
class DetectionSizes {
 public:
  explicit DetectionSizes(ros::NodeHandle& nh)
      : sub_(nh.subscribe<rgbd_people_msgs::DetectionArray>("/detections", 100, [this](const rgbd_people_msgs::DetectionArray::ConstPtr& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          sizes_.push_back(m->detections.size());
        })) {}
  bool connected() const { return sub_.getNumPublishers() > 0; }
  /// The size of the i-th array, waiting for it up to 20 s; nullopt when it does not come.
  std::optional<std::size_t> waitFor(std::size_t i) {
    if (!Collector::waitFor([&] {
          std::lock_guard<std::mutex> lock(mutex_);
          return sizes_.size() > i;
        }, 20.0))
      return std::nullopt;
    std::lock_guard<std::mutex> lock(mutex_);
    return sizes_[i];
  }

 private:
  std::mutex mutex_;
  std::vector<std::size_t> sizes_;
  ros::Subscriber sub_;
};

/// One detector node (camera cam1, `extra` private parameters, config `cfg`) with this process as
/// its driver and observer: the master, ros::init as `node`, a spinner and the sizes of /detections.
struct OneDetector {
  OneDetector(const std::string& dir, const Config& cfg, const std::vector<std::string>& extra, const std::string& node)
      : master(dir), env(master.env()) {
    std::vector<std::string> args = detectorArgs("cam1", writeConfig(dir, cfg));
    args.insert(args.end(), extra.begin(), extra.end());
    detector = std::make_unique<h::Process>(args, env, dir + "/detector.log");
    initRos(env, node);
    nh = std::make_unique<ros::NodeHandle>();
    spinner = std::make_unique<ros::AsyncSpinner>(1);
    spinner->start();
    got = std::make_unique<DetectionSizes>(*nh);
  }
  ~OneDetector() { spinner->stop(); }
  h::Master master;
  h::RosEnv env;
  std::unique_ptr<h::Process> detector;
  std::unique_ptr<ros::NodeHandle> nh;
  std::unique_ptr<ros::AsyncSpinner> spinner;
  std::unique_ptr<DetectionSizes> got;
};

}  // namespace

TEST(RosNodes, DetectorTakesAnOrganizedCloud) {
  // ros/input: cloud, as from a driver's depth_registered/points: the same detections as the library
  // on the frames the cloud converts to.
  const std::string dir = scratchDir("cloud");
  std::vector<CameraStream> cams = makeScene(dir, 1, 40);
  const Config cfg = sceneConfig();
  OneDetector node(dir, cfg, {"_ros/input:=cloud"}, "rgbdp_test_cloud");
  DetectionSizes& got = *node.got;
  ros::Publisher points = node.nh->advertise<sensor_msgs::PointCloud2>("/cam1/points", 10);
  ASSERT_TRUE(Collector::waitFor([&] { return points.getNumSubscribers() > 0 && got.connected(); }, 20.0));
  detect::PeopleDetector library(cfg.detector, cfg.ground);
  std::size_t expected_total = 0;
  for (std::size_t i = 0; i < cams[0].frames.size(); ++i) {
    const Frame& f = cams[0].frames[i];
    const sensor_msgs::PointCloud2 cloud = ros_adapter::cloudFromFrame(f, ros_adapter::headerOf(f));
    Frame same = ros_adapter::frameFromCloud(cloud, "points");
    same.index = std::int64_t(i);
    const std::size_t expected = library.detect(same).frame.detections.size();
    expected_total += expected;
    points.publish(cloud);
    const std::optional<std::size_t> size = got.waitFor(i);
    ASSERT_TRUE(size) << "no detections for cloud " << i;
    EXPECT_EQ(*size, expected) << "frame " << i;
  }
  EXPECT_GE(expected_total, 5u) << "the scene should have people in it";
}

TEST(RosNodes, DetectorTakesTheGroundFromTf) {
  // ~ground_frame (issue 27): the floor is that frame's z = 0 plane, from tf. The floor can never be
  // estimated here (ground.min_inliers beyond any cloud), so every detection comes from the tf ground;
  // they are the library's on the same frames given the same plane.
  const std::string dir = scratchDir("ground_tf");
  std::vector<CameraStream> cams = makeScene(dir, 1, 60);
  Config cfg = sceneConfig();
  cfg.ground.min_inliers = 1000000;
  // ~ground_frame: the simulator's world, whose z = 0 is the floor.
  OneDetector node(dir, cfg, {"_ground_frame:=" + cfg.ros.world_frame}, "rgbdp_test_ground_tf");
  DetectionSizes& got = *node.got;
  Feeder feeder(*node.nh, "cam1", cfg.ros.world_frame);
  ASSERT_TRUE(Collector::waitFor([&] { return feeder.connected() && got.connected(); }, 20.0));
  detect::PeopleDetector library(cfg.detector, cfg.ground);
  std::size_t expected_total = 0;
  for (std::size_t i = 0; i < cams[0].frames.size(); ++i) {
    Frame f = cams[0].frames[i];
    ASSERT_TRUE(f.sensor_pose);
    const Eigen::Vector3d n = f.sensor_pose->linear().row(2).transpose();
    const GroundPlane floor(n.x(), n.y(), n.z(), f.sensor_pose->translation().z());
    f.index = std::int64_t(i);
    const std::size_t expected = library.detect(f, &floor).frame.detections.size();
    EXPECT_EQ(library.detect(f).frame.detections.size(), 0u) << "the floor must not be estimable here";
    expected_total += expected;
    feeder.publish(cams[0].frames[i]);
    const std::optional<std::size_t> size = got.waitFor(i);
    ASSERT_TRUE(size) << "no detections for frame " << i;
    EXPECT_EQ(*size, expected) << "frame " << i;
  }
  EXPECT_GE(expected_total, 5u) << "the scene should have people in it";
}

TEST(RosNodes, DetectorTakesGravityFromAnImuTopic) {
  // ~ros/imu_topic (issue 27): the accelerometer gives the up direction. The floor cannot be estimated
  // (ground.min_inliers beyond any cloud) and the mount's pitch is 30 degrees wrong, so only gravity
  // gives a usable ground: the node's detections are the library's given the same up direction.
  const std::string dir = scratchDir("imu");
  std::vector<CameraStream> cams = makeScene(dir, 1, 40);
  Config cfg = sceneConfig();
  cfg.ground.min_inliers = 1000000;
  ASSERT_TRUE(cams[0].frames[0].sensor_pose);
  const Pose& T0 = *cams[0].frames[0].sensor_pose;
  const Eigen::Vector3d true_up = T0.linear().transpose() * Eigen::Vector3d::UnitZ();
  cfg.ground.camera_height = T0.translation().z();
  cfg.ground.camera_pitch_deg = std::asin(std::clamp(true_up.z(), -1.0, 1.0)) * 180 / M_PI - 30.0;
  OneDetector node(dir, cfg, {"_ros/imu_topic:=imu"}, "rgbdp_test_imu");
  DetectionSizes& got = *node.got;
  Feeder feeder(*node.nh, "cam1", cfg.ros.world_frame);
  ros::Publisher imu = node.nh->advertise<sensor_msgs::Imu>("/cam1/imu", 100);
  ASSERT_TRUE(Collector::waitFor([&] { return feeder.connected() && got.connected() && imu.getNumSubscribers() > 0; }, 20.0));
  detect::PeopleDetector with_gravity(cfg.detector, cfg.ground), without(cfg.detector, cfg.ground);
  std::size_t expected_total = 0, without_total = 0;
  for (std::size_t i = 0; i < cams[0].frames.size(); ++i) {
    Frame f = cams[0].frames[i];
    const Eigen::Vector3d up = f.sensor_pose->linear().transpose() * Eigen::Vector3d::UnitZ();
    sensor_msgs::Imu m;  // an accelerometer at rest in the camera frame
    m.header = ros_adapter::headerOf(f);
    m.linear_acceleration.x = 9.81 * up.x();
    m.linear_acceleration.y = 9.81 * up.y();
    m.linear_acceleration.z = 9.81 * up.z();
    imu.publish(m);
    ros::WallDuration(0.05).sleep();  // the sample arrives before its frame
    f.index = std::int64_t(i);
    without_total += without.detect(f).frame.detections.size();
    f.up = up;
    const std::size_t expected = with_gravity.detect(f).frame.detections.size();
    expected_total += expected;
    feeder.publish(cams[0].frames[i]);
    const std::optional<std::size_t> size = got.waitFor(i);
    ASSERT_TRUE(size) << "no detections for frame " << i;
    EXPECT_EQ(*size, expected) << "frame " << i;
  }
  EXPECT_GE(expected_total, 5u) << "the scene should have people in it";
  EXPECT_LT(without_total * 2, expected_total) << "the wrong mount alone should miss most people";
}

TEST(RosNodes, MarkersFollowTheTracksAndTheDebugImageShowsTheDetections) {
  const std::string dir = scratchDir("markers");
  std::vector<CameraStream> cams = makeScene(dir, 1, 45);
  const Config cfg = sceneConfig();
  const std::string config = writeConfig(dir, cfg);
  h::Master master(dir);
  const h::RosEnv env = master.env();
  std::vector<std::string> args = detectorArgs("cam1", config);
  args.push_back("_ros/debug_image:=true");
  h::Process detector(args, env, dir + "/detector.log");
  h::Process tracker(trackerArgs(config), env, dir + "/tracker.log");
  initRos(env, "rgbdp_test_markers");
  Drivers drivers(cams, cfg);
  std::mutex mutex;
  std::set<int> box_ids, text_ids, line_ids;
  std::size_t images = 0;
  cv::Size image_size;
  ros::Subscriber markers = drivers.nh.subscribe<visualization_msgs::MarkerArray>(
      "/markers", 100, [&](const visualization_msgs::MarkerArray::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex);
        for (const auto& k : m->markers) {
          if (k.action != visualization_msgs::Marker::ADD) continue;
          EXPECT_EQ(k.header.frame_id, cfg.ros.world_frame);
          if (k.ns == "boxes" && k.type == visualization_msgs::Marker::CUBE) box_ids.insert(k.id);
          if (k.ns == "ids" && k.type == visualization_msgs::Marker::TEXT_VIEW_FACING && k.text == std::to_string(k.id)) text_ids.insert(k.id);
          if (k.ns == "trajectories" && k.type == visualization_msgs::Marker::LINE_STRIP && k.points.size() >= 2) line_ids.insert(k.id);
        }
      });
  ros::Subscriber debug = drivers.nh.subscribe<sensor_msgs::Image>("/cam1/debug_image", 100, [&](const sensor_msgs::Image::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex);
    ++images;
    image_size = cv::Size(int(m->width), int(m->height));
  });
  ASSERT_TRUE(drivers.connected(20.0));
  ASSERT_TRUE(Collector::waitFor([&] { return markers.getNumPublishers() > 0 && debug.getNumPublishers() > 0; }, 20.0));
  ros::WallDuration(0.3).sleep();
  std::vector<std::size_t> n(1, 0);
  feed(cams, drivers.feeders, drivers.got, 0, cams[0].frames.size(), [](int) { return true; }, n);
  ASSERT_TRUE(Collector::waitFor([&] { return drivers.got.trackArrays() >= n[0]; }, 20.0));
  ros::WallDuration(0.3).sleep();
  std::set<int> track_ids;
  for (const auto& m : drivers.got.tracks())
    for (const auto& t : m.tracks)
      if (t.state != rgbd_people_msgs::Track::DELETED) track_ids.insert(t.id);
  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_FALSE(track_ids.empty());
  EXPECT_EQ(box_ids, track_ids);
  EXPECT_EQ(text_ids, track_ids);
  EXPECT_FALSE(line_ids.empty()) << "no trajectory has two positions yet";
  EXPECT_EQ(images, cams[0].frames.size());
  EXPECT_EQ(image_size, cams[0].frames[0].color.size());
}

/// A consumer of one upstream type as the upstream tools subscribe to it: any type on the wire
/// (ShapeShifter), so the publisher's own type name and md5sum are what is checked, then the bytes
/// read as the upstream type.
template <class M>
struct UpstreamConsumer {
  UpstreamConsumer(ros::NodeHandle& nh, const std::string& topic) {
    sub = nh.subscribe<topic_tools::ShapeShifter>(topic, 200, [this](const topic_tools::ShapeShifter::ConstPtr& m) {
      std::lock_guard<std::mutex> lock(mutex);
      types.insert(m->getDataType() + " " + m->getMD5Sum());
      got.push_back(*m->instantiate<M>());
    });
  }
  std::size_t size() {
    std::lock_guard<std::mutex> lock(mutex);
    return got.size();
  }
  ros::Subscriber sub;
  std::mutex mutex;
  std::set<std::string> types;
  std::vector<M> got;
};

TEST(RosNodes, StandardPeopleMessagesReachTheirConsumers) {
  // ros.standard_messages (issue 27): beside its own messages, the tracker publishes people_msgs,
  // spencer_tracking_msgs and vision_msgs, the detector spencer's DetectedPersons; a consumer of the
  // upstream types gets them, with the tracker's confirmed tracks in them.
  const std::string dir = scratchDir("standard_msgs");
  std::vector<CameraStream> cams = makeScene(dir, 1, 45);
  const Config cfg = sceneConfig();
  const std::string config = writeConfig(dir, cfg);
  h::Master master(dir);
  const h::RosEnv env = master.env();
  h::Process detector(detectorArgs("cam1", config), env, dir + "/detector.log");
  h::Process tracker(trackerArgs(config), env, dir + "/tracker.log");
  initRos(env, "rgbdp_test_standard_msgs");
  Drivers drivers(cams, cfg);
  UpstreamConsumer<people_msgs::People> people(drivers.nh, "/people");
  UpstreamConsumer<people_msgs::PositionMeasurementArray> measurements(drivers.nh, "/people_tracker_measurements");
  UpstreamConsumer<spencer_tracking_msgs::TrackedPersons> tracked(drivers.nh, "/tracked_persons");
  UpstreamConsumer<vision_msgs::Detection3DArray> boxes(drivers.nh, "/detections_3d");
  UpstreamConsumer<spencer_tracking_msgs::DetectedPersons> detected(drivers.nh, "/cam1/detected_persons");
  ASSERT_TRUE(drivers.connected(20.0));
  ASSERT_TRUE(Collector::waitFor([&] {
    return people.sub.getNumPublishers() > 0 && measurements.sub.getNumPublishers() > 0 && tracked.sub.getNumPublishers() > 0 &&
           boxes.sub.getNumPublishers() > 0 && detected.sub.getNumPublishers() > 0;
  }, 20.0));
  ros::WallDuration(0.3).sleep();
  std::vector<std::size_t> n(1, 0);
  feed(cams, drivers.feeders, drivers.got, 0, cams[0].frames.size(), [](int) { return true; }, n);
  ASSERT_TRUE(Collector::waitFor([&] { return drivers.got.trackArrays() >= n[0]; }, 20.0));
  ASSERT_TRUE(Collector::waitFor([&] {
    return people.size() >= n[0] && measurements.size() >= n[0] && tracked.size() >= n[0] && boxes.size() >= n[0] &&
           detected.size() >= n[0];
  }, 20.0)) << people.size() << " People, " << detected.size() << " DetectedPersons of " << n[0] << " frames";
  EXPECT_EQ(people.types, (std::set<std::string>{"people_msgs/People 18722f4b8db20cc2369740732357847b"}));
  EXPECT_EQ(measurements.types, (std::set<std::string>{"people_msgs/PositionMeasurementArray 59c860d40aa739ec920eb3ad24ae019e"}));
  EXPECT_EQ(tracked.types, (std::set<std::string>{"spencer_tracking_msgs/TrackedPersons 21c0b1a57c4933e68f39aa3802861828"}));
  EXPECT_EQ(boxes.types, (std::set<std::string>{"vision_msgs/Detection3DArray 05c51d9aea1fb4cfdc8effb94f197b6f"}));
  EXPECT_EQ(detected.types, (std::set<std::string>{"spencer_tracking_msgs/DetectedPersons 38e416cebb5dfd7363bde91113e7f3bd"}));
  // Update by update, the same people as the tracker's own messages (validated and occluded tracks).
  const std::vector<rgbd_people_msgs::TrackArray> own = drivers.got.tracks();
  std::size_t people_seen = 0, detections_seen = 0;
  for (std::size_t u = 0; u < own.size() && u < people.got.size(); ++u) {
    std::vector<std::string> ids;
    for (const auto& t : own[u].tracks)
      if (t.state == rgbd_people_msgs::Track::VALIDATED || t.state == rgbd_people_msgs::Track::OCCLUDED) ids.push_back(std::to_string(t.id));
    std::vector<std::string> names, object_ids, track_ids, box_ids;
    for (const auto& p : people.got[u].people) names.push_back(p.name);
    for (const auto& p : measurements.got[u].people) object_ids.push_back(p.object_id);
    for (const auto& p : tracked.got[u].tracks) track_ids.push_back(std::to_string(p.track_id));
    for (const auto& d : boxes.got[u].detections) box_ids.push_back(std::to_string(d.results.at(0).id));
    EXPECT_EQ(names, ids) << "update " << u;
    EXPECT_EQ(object_ids, ids) << "update " << u;
    EXPECT_EQ(track_ids, ids) << "update " << u;
    EXPECT_EQ(box_ids, ids) << "update " << u;
    EXPECT_EQ(people.got[u].header.frame_id, cfg.ros.world_frame);
    EXPECT_EQ(people.got[u].header.stamp, own[u].header.stamp);
    people_seen += ids.size();
  }
  for (const auto& d : detected.got) {
    detections_seen += d.detections.size();
    for (const auto& p : d.detections) {
      EXPECT_EQ(p.modality, "rgbd");
      EXPECT_GE(p.confidence, 0.0);
      EXPECT_LE(p.confidence, 1.0);
    }
  }
  EXPECT_GT(people_seen, 0u) << "no confirmed track in the scene";
  EXPECT_GT(detections_seen, 0u);
}

TEST(RosNodes, AMisspeltParameterStopsTheNodeWithOneLine) {
  const std::string dir = scratchDir("bad-param");
  h::Master master(dir);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"_tracker/max_dealy:=0.2", "unknown parameter tracker.max_dealy"},
      {"_tracker/max_delay:=-1", "max_delay"},
      {"_ros/input:=video", "ros: input: must be images or cloud"}};
  int k = 0;
  for (const auto& [arg, expected] : cases) {
    const std::string log = dir + "/tracker" + std::to_string(k) + ".log";
    h::Process node({nodePath("rgbd_people_tracker"), "__name:=bad" + std::to_string(k++), arg}, master.env(), log);
    for (int i = 0; i < 200 && node.running(); ++i) ros::WallDuration(0.05).sleep();
    ASSERT_FALSE(node.running()) << arg << ": the node kept running";
    EXPECT_EQ(node.stop(), 1) << arg;
    std::string out;
    h::shell("cat " + log, &out);
    EXPECT_NE(out.find(expected), std::string::npos) << arg << " printed:\n" << out;
    EXPECT_NE(out.find("rgbd_people_tracker: "), std::string::npos) << out;
  }
}

namespace {

// One frame of two people as a detector would publish it: a static camera 1.2 m above the floor
// looking level (ground plane valid, no tf: the tracker places them on that ground), each person a
// box, a height and the BGR colour samples of its clothes; `present` says who is in view.
rgbd_people_msgs::DetectionArray twoPeopleArray(int k, double stamp, const std::array<bool, 2>& present,
                                                const Config& cfg) {
  Frame f;
  f.index = k;
  f.stamp = stamp;
  f.frame_id = "cam_optical";
  f.depth_intrinsics = Intrinsics::kinectV1();
  detect::DetectionResult r;
  r.ground.plane = GroundPlane(0, -1, 0, 1.2, "test ground");  // camera 1.2 m above the floor
  const std::array<Eigen::Vector3d, 2> at{Eigen::Vector3d(-1.0, 0.33, 3.0), Eigen::Vector3d(1.0, 0.33, 3.5)};
  const std::array<cv::Vec3b, 2> clothes{cv::Vec3b(30, 30, 200), cv::Vec3b(200, 60, 20)};  // red, blue (BGR)
  std::mt19937 rng(std::uint32_t(17 + k));
  std::uniform_int_distribution<int> noise(-12, 12);
  for (int p = 0; p < 2; ++p) {
    if (!present[std::size_t(p)]) continue;
    Detection d;
    d.camera_xyz = at[std::size_t(p)] + Eigen::Vector3d(0.01 * (k % 3), 0, 0);
    const Intrinsics& K = f.depth_intrinsics;
    const double z = d.camera_xyz.z(), head = 1.2 - 1.75, feet = 1.2;
    const double u = K.fx * d.camera_xyz.x() / z + K.cx, w = K.fx * 0.5 / z;
    d.box = cv::Rect2d(u - w / 2, K.fy * head / z + K.cy, w, K.fy * (feet - head) / z);
    d.height = 1.75;
    d.confidence = cfg.detector.min_confidence_opencv + 2.0;  // green: creates tracks
    d.has_image_confidence = true;
    for (int s = 0; s < 200; ++s) {
      cv::Vec3b c = clothes[std::size_t(p)];
      for (int ch = 0; ch < 3; ++ch) c[ch] = cv::saturate_cast<uchar>(c[ch] + noise(rng));
      d.colors.push_back(c);
    }
    r.frame.detections.push_back(d);
  }
  return ros_adapter::toMessage(r, f, cfg, "cam");
}

}  // namespace

// Re-identification of new tracks against lost ones runs inside the tracker node (the library's
// track::PeopleTracker, reid_track.enabled): two people are tracked, both leave the view for 5 s
// (their tracks are deleted), the second comes back and keeps its id; without re-identification it
// gets a new one.
TEST(RosNodes, AReenteringPersonKeepsItsIdWithReidentification) {
  const std::string dir = scratchDir("reentry");
  Config cfg = sceneConfig();
  cfg.ros.tf_timeout = 0.001;  // no tf in this test: the ground plane places the detections
  cfg.reid_track.enabled = true;
  const std::string on_config = writeConfig(dir, cfg);
  cfg.reid_track.enabled = false;
  std::filesystem::create_directories(dir + "/off");
  const std::string off_config = writeConfig(dir + "/off", cfg);
  h::Master master(dir);
  const h::RosEnv env = master.env();
  h::Process on({nodePath("rgbd_people_tracker"), "__name:=tracker", "__ns:=on", "_config_file:=" + on_config}, env,
                dir + "/tracker_on.log");
  h::Process off({nodePath("rgbd_people_tracker"), "__name:=tracker", "__ns:=off", "_config_file:=" + off_config}, env,
                 dir + "/tracker_off.log");
  initRos(env, "rgbdp_test_reentry");
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(2);
  spinner.start();
  std::mutex m;
  std::map<std::string, std::vector<rgbd_people_msgs::TrackArray>> got;
  std::map<std::string, ros::Publisher> pubs;
  std::vector<ros::Subscriber> subs;
  for (const std::string ns : {"on", "off"}) {
    pubs[ns] = nh.advertise<rgbd_people_msgs::DetectionArray>("/" + ns + "/detections", 100);
    subs.push_back(nh.subscribe<rgbd_people_msgs::TrackArray>("/" + ns + "/tracks", 1000,
                                                             [&m, &got, ns](const rgbd_people_msgs::TrackArray::ConstPtr& t) {
                                                               std::lock_guard<std::mutex> lock(m);
                                                               got[ns].push_back(*t);
                                                             }));
  }
  auto count = [&](const std::string& ns) {
    std::lock_guard<std::mutex> lock(m);
    return got[ns].size();
  };
  ASSERT_TRUE(Collector::waitFor([&] {
    return pubs["on"].getNumSubscribers() > 0 && pubs["off"].getNumSubscribers() > 0 && subs[0].getNumPublishers() > 0 &&
           subs[1].getNumPublishers() > 0;
  }, 20.0)) << "the tracker nodes did not connect (see " << dir << ")";
  // 10 Hz: both people for 3 s, nobody for 5 s, the second person (blue) alone for 3 s.
  const int frames = 110;
  for (int k = 0; k < frames; ++k) {
    const std::array<bool, 2> present = k < 30 ? std::array<bool, 2>{true, true}
                                               : k < 80 ? std::array<bool, 2>{false, false} : std::array<bool, 2>{false, true};
    const auto msg = boost::make_shared<rgbd_people_msgs::DetectionArray>(twoPeopleArray(k, 100.0 + 0.1 * k, present, cfg));
    pubs["on"].publish(msg);
    pubs["off"].publish(msg);
    // The tracker holds the newest array for time-stamp ordering: wait for the one before it.
    ASSERT_TRUE(Collector::waitFor([&] { return count("on") >= std::size_t(k) && count("off") >= std::size_t(k); }, 10.0))
        << "frame " << k;
  }
  ASSERT_TRUE(Collector::waitFor([&] { return count("on") >= std::size_t(frames) && count("off") >= std::size_t(frames); }, 10.0));
  // The ids of the blue person before it left (the track at x > 0) and after it came back.
  auto ids = [&](const std::string& ns, int from, int to) {
    std::set<int> out;
    std::lock_guard<std::mutex> lock(m);
    for (const auto& a : got[ns]) {
      const std::int64_t k = std::llround((a.header.stamp.toSec() - 100.0) / 0.1);
      if (k < from || k >= to) continue;
      for (const auto& t : a.tracks)
        if (t.state == rgbd_people_msgs::Track::VALIDATED && t.visible) out.insert(int(t.id));
    }
    return out;
  };
  for (const std::string ns : {"on", "off"}) {
    const std::set<int> both = ids(ns, 20, 30), back = ids(ns, 100, 110);
    ASSERT_EQ(both.size(), 2u) << ns << ": two people tracked before they left";
    ASSERT_EQ(back.size(), 1u) << ns << ": one person tracked after the return";
  }
  // Which id was the blue person's: its box is in the right half of the image.
  auto blueId = [&](const std::string& ns) {
    std::lock_guard<std::mutex> lock(m);
    for (const auto& a : got[ns])
      if (std::llround((a.header.stamp.toSec() - 100.0) / 0.1) == 25)
        for (const auto& t : a.tracks)
          if (t.state == rgbd_people_msgs::Track::VALIDATED && t.visible && t.box_x + t.box_width / 2 > 320) return int(t.id);
    return -1;
  };
  const int blue_on = blueId("on"), blue_off = blueId("off");
  ASSERT_GE(blue_on, 0);
  ASSERT_GE(blue_off, 0);
  EXPECT_EQ(*ids("on", 100, 110).begin(), blue_on) << "with re-identification the returning person keeps its id";
  EXPECT_NE(*ids("off", 100, 110).begin(), blue_off) << "without it the tracker gives a new id";
  spinner.stop();
}
