// Generated scenes for the ROS tests: one or several static cameras watching the same people,
// written as bags, and a feeder that publishes a camera's frames like a driver would.
#pragma once
#include <ros/ros.h>
#include <rgbd_people_msgs/DetectionArray.h>
#include <rgbd_people_msgs/TrackArray.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <tf2_msgs/TFMessage.h>

#include <atomic>
#include <functional>
#include <memory>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "rgbd_people/core/frame.h"
#include "rgbd_people/config/config.h"
#include "rgbd_people/io/recording.h"
#include "ros_harness.h"

namespace rgbd_people::ros_test {

/// One camera's generated stream.
struct CameraStream {
  std::string name;                 ///< "cam1", ...: ROS namespace and optical frame "<name>_optical"
  std::string bag;                  ///< the bag it was written to
  std::vector<Frame> frames;        ///< read back from the bag (what the nodes and the library consume)
  std::vector<FrameTruth> truth;    ///< per frame
};

/// The test configuration: QVGA sensor, defaults otherwise.
Config sceneConfig();

/// `cameras` static cameras (1: the first of the three; 3: around the lab as the RGB-D People dataset's
/// three Kinects, Fig. 3.20) watching ktp-random-walk-still for `frames` frames, stamps from 100 s,
/// camera c's stamps offset by c x 11 ms (unsynchronised sensors). Each stream is written to
/// `dir`/<name>.bag and read back through openBagSource.
std::vector<CameraStream> makeScene(const std::string& dir, int cameras, std::size_t frames, std::uint64_t seed = 3);

/// Publishes a camera's frames on <ns>/depth/image, depth/camera_info, rgb/image, rgb/camera_info and
/// the world -> camera transform on /tf, as a driver plus a static transform publisher would.
class Feeder {
 public:
  Feeder(ros::NodeHandle& nh, const std::string& ns, const std::string& world_frame);
  void publish(const Frame& frame);
  /// Subscribers connected to every image topic.
  bool connected() const;

 private:
  ros::Publisher depth_, depth_info_, color_, color_info_, tf_;
  std::string world_;
};

/// Collects what the nodes publish: detection arrays per sensor and track arrays.
class Collector {
 public:
  explicit Collector(ros::NodeHandle& nh);
  std::size_t detections(const std::string& sensor) const;
  std::size_t trackArrays() const;
  std::vector<rgbd_people_msgs::TrackArray> tracks() const;
  /// Waits until `pred` holds or `timeout` s pass (the spinner runs the callbacks).
  static bool waitFor(const std::function<bool()>& pred, double timeout);

 private:
  ros::Subscriber det_sub_, track_sub_;
  mutable std::mutex mutex_;
  std::map<std::string, std::size_t> detections_;
  std::vector<rgbd_people_msgs::TrackArray> tracks_;
};

/// `env` for a process that is not built with the sanitizers but loads this build's plugins (Debian's
/// nodelet manager, and roslaunch's python that starts it). In the Asan build the sanitizer runtimes
/// must come first in such a process, so they are preloaded (LD_PRELOAD), with leak detection off for
/// the foreign process (the ROS and python libraries' own allocations); the plugins' memory errors are
/// still reported. Other builds: `env` unchanged.
ros_harness::RosEnv withSanitizerRuntime(ros_harness::RosEnv env);

/// This process as a ROS node of the master at `env` (ros::init works once per process; CTest runs
/// each test in a process of its own).
void initRos(const ros_harness::RosEnv& env, const std::string& name);

/// This test process as the camera drivers and the observer: a feeder per camera, a collector and
/// a spinner for their callbacks. Make it after initRos().
struct Drivers {
  Drivers(const std::vector<CameraStream>& cams, const Config& config);
  ~Drivers();
  /// Waits until every camera's detector has subscribed, then a moment for the tracker's
  /// subscriptions; false after `timeout` s.
  bool connected(double timeout);
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner{2};
  std::vector<std::unique_ptr<Feeder>> feeders;
  Collector got{nh};
};

/// Paths of the built nodes and the test's scratch folder.
std::string nodePath(const std::string& name);
std::string scratchDir(const std::string& test);

/// Writes `config` as a YAML file for ~config_file.
std::string writeConfig(const std::string& dir, const Config& config);

}  // namespace rgbd_people::ros_test
