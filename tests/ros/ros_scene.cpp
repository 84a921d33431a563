// Generated scenes and the feeder of the ROS tests.
#include "ros_scene.h"

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include "rgbd_people/io/bag.h"
#include "rgbd_people/sim/scenario.h"
#include "rgbd_people/sim/world.h"
#include "rgbd_people/suites/tracking_suite.h"
#include "rgbd_people_ros/frame_conversions.h"
#include "support/test_support.h"

namespace rgbd_people::ros_test {

Config sceneConfig() {
  Config c;
  c.sensor.resolution_scale = 0.5;
  return c;
}

std::vector<CameraStream> makeScene(const std::string& dir, int cameras, std::size_t frames, std::uint64_t seed) {
  std::filesystem::create_directories(dir);
  std::vector<CameraStream> out;
  for (int c = 0; c < cameras; ++c) {
    // The tracking suite's three static cameras around the lab (the RGB-D People set-up).
    sim::Scenario sc = suites::staticCameraScenario("ktp-random-walk-still", c, seed);
    Config cfg = sceneConfig();
    sim::World world(sc, cfg, seed + 1000 * std::uint64_t(c + 1), frames);
    CameraStream s;
    s.name = "cam" + std::to_string(c + 1);
    s.bag = dir + "/" + s.name + ".bag";
    const double offset = 100.0 + 0.011 * c;
    {
      BagWriter writer(s.bag, cfg.ros);
      sim::WorldFrame wf;
      while (world.next(wf)) {
        Frame f = wf.sensor.frame;
        f.stamp += offset;
        f.frame_id = s.name + "_optical";
        f.odometry.reset();  // static calibrated cameras: the world pose comes from tf alone
        FrameTruth t = wf.truth;
        t.stamp += offset;
        writer.write(f, &t);
        s.truth.push_back(t);
      }
      writer.close();
    }
    SourceOptions so;
    so.ros = cfg.ros;
    auto source = openBagSource(s.bag, so);
    Frame f;
    while (source->next(f)) s.frames.push_back(f);
    out.push_back(std::move(s));
  }
  return out;
}

Feeder::Feeder(ros::NodeHandle& nh, const std::string& ns, const std::string& world_frame) : world_(world_frame) {
  depth_ = nh.advertise<sensor_msgs::Image>(ns + "/depth/image", 10);
  depth_info_ = nh.advertise<sensor_msgs::CameraInfo>(ns + "/depth/camera_info", 10);
  color_ = nh.advertise<sensor_msgs::Image>(ns + "/rgb/image", 10);
  color_info_ = nh.advertise<sensor_msgs::CameraInfo>(ns + "/rgb/camera_info", 10);
  tf_ = nh.advertise<tf2_msgs::TFMessage>("/tf", 100);
}

bool Feeder::connected() const {
  return depth_.getNumSubscribers() > 0 && depth_info_.getNumSubscribers() > 0 && color_.getNumSubscribers() > 0 &&
         color_info_.getNumSubscribers() > 0;
}

void Feeder::publish(const Frame& f) {
  const std_msgs::Header h = ros_adapter::headerOf(f);
  if (f.sensor_pose) {
    tf2_msgs::TFMessage tf;
    tf.transforms.push_back(ros_adapter::stampedTransform(h.stamp, world_, f.frame_id, *f.sensor_pose));
    tf_.publish(tf);
  }
  depth_info_.publish(ros_adapter::cameraInfoFromIntrinsics(f.depth_intrinsics, h));
  color_info_.publish(ros_adapter::cameraInfoFromIntrinsics(f.color_intrinsics, h));
  color_.publish(ros_adapter::colorToImage(f.color, h));
  depth_.publish(ros_adapter::depthToImage(f.depth, h));
}

Collector::Collector(ros::NodeHandle& nh) {
  det_sub_ = nh.subscribe<rgbd_people_msgs::DetectionArray>("/detections", 1000, [this](const rgbd_people_msgs::DetectionArray::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++detections_[m->sensor_id];
  });
  track_sub_ = nh.subscribe<rgbd_people_msgs::TrackArray>("/tracks", 1000, [this](const rgbd_people_msgs::TrackArray::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    tracks_.push_back(*m);
  });
}

std::size_t Collector::detections(const std::string& sensor) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = detections_.find(sensor);
  return it == detections_.end() ? 0 : it->second;
}

std::size_t Collector::trackArrays() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return tracks_.size();
}

std::vector<rgbd_people_msgs::TrackArray> Collector::tracks() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return tracks_;
}

bool Collector::waitFor(const std::function<bool()>& pred, double timeout) {
  const auto t0 = std::chrono::steady_clock::now();
  while (!pred()) {
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > timeout) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

ros_harness::RosEnv withSanitizerRuntime(ros_harness::RosEnv env) {
#ifdef RGBDP_SANITIZER_PRELOAD
  env.extra["LD_PRELOAD"] = RGBDP_SANITIZER_PRELOAD;
  const char* options = std::getenv("ASAN_OPTIONS");
  env.extra["ASAN_OPTIONS"] = std::string(options && *options ? std::string(options) + ":" : "") + "detect_leaks=0";
#endif
  return env;
}

void initRos(const ros_harness::RosEnv& env, const std::string& name) {
  ros::M_string remap{{"__master", env.master_uri}, {"__ip", env.ip}};
  setenv("ROS_HOME", env.home.c_str(), 1);
  setenv("ROS_LOG_DIR", (env.home + "/log").c_str(), 1);
  ros::init(remap, name, ros::init_options::NoSigintHandler | ros::init_options::NoRosout);
}

Drivers::Drivers(const std::vector<CameraStream>& cams, const Config& config) {
  spinner.start();
  for (const CameraStream& s : cams) feeders.push_back(std::make_unique<Feeder>(nh, "/" + s.name, config.ros.world_frame));
}

Drivers::~Drivers() { spinner.stop(); }

bool Drivers::connected(double timeout) {
  for (const auto& f : feeders)
    if (!Collector::waitFor([&] { return f->connected(); }, timeout)) return false;
  ros::WallDuration(0.3).sleep();  // the tracker's subscriptions to /detections and /tf
  return true;
}

std::string nodePath(const std::string& name) { return std::string(RGBDP_ROS_BIN_DIR) + "/" + name; }

std::string scratchDir(const std::string& test) {
  const std::string d = test::tempDir() + "/ros-" + test;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

std::string writeConfig(const std::string& dir, const Config& config) {
  const std::string path = dir + "/config.yaml";
  std::ofstream(path) << dumpConfigYaml(config);
  return path;
}

}  // namespace rgbd_people::ros_test
