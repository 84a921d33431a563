// The nodelets (docs/ros.md, "Nodelets"): detector and tracker in one process hand the detection
// arrays over without a copy, and Debian's nodelet tool finds the plugins through ROS_PACKAGE_PATH.
#include <gtest/gtest.h>
#include <nodelet/loader.h>
#include <ros/ros.h>

#include <boost/make_shared.hpp>

#include "rgbd_people_ros/nodelets.h"
#include "ros_harness.h"
#include "ros_scene.h"

using namespace rgbd_people;
using namespace rgbd_people::ros_test;
namespace h = rgbd_people::ros_harness;

TEST(RosNodelets, DetectionsReachTheTrackerWithoutACopy) {
  const std::string dir = scratchDir("nodelets");
  std::vector<CameraStream> cams = makeScene(dir, 1, 30);
  const Config cfg = sceneConfig();
  const std::string config = writeConfig(dir, cfg);
  h::Master master(dir);
  initRos(master.env(), "rgbdp_test_nodelets");
  ros::NodeHandle nh;
  // This process is the nodelet manager: the nodelets are made here (no plugin lookup), so that the
  // test can look inside them.
  // The loader owns the nodelets (it must destroy them itself); the test only looks at them.
  ros_adapter::DetectorNodelet* detector = nullptr;
  ros_adapter::TrackerNodelet* tracker = nullptr;
  nodelet::Loader loader([&](const std::string& type) -> boost::shared_ptr<nodelet::Nodelet> {
    if (type == "rgbd_people/Detector") {
      auto n = boost::make_shared<ros_adapter::DetectorNodelet>();
      detector = n.get();
      return n;
    }
    if (type == "rgbd_people/Tracker") {
      auto n = boost::make_shared<ros_adapter::TrackerNodelet>();
      tracker = n.get();
      return n;
    }
    return nullptr;
  });
  ros::param::set("/cam1/detector/config_file", config);
  ros::param::set("/tracker/config_file", config);
  ros::param::set("/cam1/detector/sensor_id", std::string("cam1"));
  nodelet::M_string detector_remap{{"/cam1/detections", "/detections"}};
  ASSERT_TRUE(loader.load("/cam1/detector", "rgbd_people/Detector", detector_remap, {}));
  ASSERT_TRUE(loader.load("/tracker", "rgbd_people/Tracker", {}, {}));
  ASSERT_TRUE(detector && detector->core() && tracker && tracker->core());
  Drivers drivers(cams, cfg);
  Feeder& feeder = *drivers.feeders[0];
  Collector& got = drivers.got;
  ASSERT_TRUE(drivers.connected(20.0));
  std::size_t zero_copy = 0;
  for (std::size_t i = 0; i < cams[0].frames.size(); ++i) {
    feeder.publish(cams[0].frames[i]);
    ASSERT_TRUE(Collector::waitFor([&] { return got.detections("cam1") > i && tracker->core()->stats().received > i; }, 20.0));
    // The tracker's array is the detector's object itself (intra-process delivery of a ConstPtr).
    zero_copy += tracker->core()->lastReceived() == detector->core()->lastPublished();
  }
  EXPECT_EQ(zero_copy, cams[0].frames.size());
  EXPECT_TRUE(Collector::waitFor([&] { return got.trackArrays() >= cams[0].frames.size(); }, 10.0));
  EXPECT_EQ(detector->core()->stats().frames, cams[0].frames.size());
  drivers.spinner.stop();
  loader.clear();
}

TEST(RosNodelets, DebiansNodeletToolLoadsThePlugins) {
  const std::string dir = scratchDir("nodelet-tool");
  h::Master master(dir);
  h::RosEnv env = master.env();
  env.extra["ROS_PACKAGE_PATH"] = std::string(RGBDP_ROS_SHARE_DIR) + ":/usr/share";
  h::Process manager({"/usr/lib/nodelet/nodelet", "standalone", "rgbd_people/Tracker", "__name:=people_tracker"},
                     withSanitizerRuntime(env),
                     dir + "/nodelet.log");
  initRos(env, "rgbdp_test_nodelet_tool");
  ros::NodeHandle nh;
  // The standalone nodelet advertises the tracker's topics once the plugin is loaded.
  bool advertised = false;
  for (int i = 0; i < 200 && !advertised && manager.running(); ++i) {
    ros::master::V_TopicInfo topics;
    ros::master::getTopics(topics);
    for (const auto& t : topics) advertised |= t.name == "/tracks";
    if (!advertised) ros::WallDuration(0.05).sleep();
  }
  std::string log;
  h::shell("cat " + dir + "/nodelet.log", &log);
  EXPECT_TRUE(advertised) << "the nodelet tool did not load rgbd_people/Tracker:\n" << log;
  ros::shutdown();
}
