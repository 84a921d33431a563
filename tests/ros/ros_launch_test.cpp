// The launch files (docs/ros.md, "Launch files"): roslaunch finds the package in the build tree,
// parses every file, and one_camera.launch starts a detector and a tracker, as nodes or nodelets.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include "ros_harness.h"
#include "ros_scene.h"

using namespace rgbd_people::ros_test;
namespace h = rgbd_people::ros_harness;

namespace {

h::RosEnv packageEnv(h::RosEnv env) {
  env.extra["ROS_PACKAGE_PATH"] = std::string(RGBDP_ROS_SHARE_DIR) + ":/usr/share";
  return env;
}

/// `roslaunch --nodes` of a file: the nodes it would start, one per line; empty on failure.
std::string launchNodes(const std::string& dir, const std::string& file, const std::string& args = "") {
  const h::RosEnv env = packageEnv(h::RosEnv{"http://127.0.0.1:1/", "127.0.0.1", dir, {}});
  std::string cmd = "env -i";
  for (const std::string& v : env.variables()) cmd += " '" + v + "'";
  std::string out;
  const int rc = h::shell(cmd + " /usr/bin/roslaunch --nodes rgbd_people " + file + " " + args, &out);
  return rc == 0 ? out : "";
}

bool advertised(const std::string& topic) {
  ros::master::V_TopicInfo topics;
  ros::master::getTopics(topics);
  for (const auto& t : topics)
    if (t.name == topic) return true;
  return false;
}

}  // namespace

TEST(RosLaunch, EveryFileParsesAndNamesItsNodes) {
  const std::string dir = scratchDir("launch-parse");
  EXPECT_EQ(launchNodes(dir, "one_camera.launch"), "/camera/rgbd_people_detector\n/rgbd_people_tracker\n");
  EXPECT_EQ(launchNodes(dir, "one_camera.launch", "use_nodelets:=true"),
            "/rgbd_people_manager\n/camera/rgbd_people_detector\n/rgbd_people_tracker\n");
  EXPECT_EQ(launchNodes(dir, "three_cameras.launch"),
            "/camera1/rgbd_people_detector\n/camera2/rgbd_people_detector\n/camera3/rgbd_people_detector\n/rgbd_people_tracker\n");
  EXPECT_EQ(launchNodes(dir, "three_cameras.launch", "run_detectors:=false"), "/rgbd_people_tracker\n");
  EXPECT_EQ(launchNodes(dir, "detector_only.launch", "camera:=camera2"), "/camera2/rgbd_people_detector\n");
}

TEST(RosLaunch, OneCameraStartsTheDetectorAndTheTracker) {
  const std::string dir = scratchDir("launch-nodes");
  h::Master master(dir);
  h::Process launch({"/usr/bin/python3", "/usr/bin/roslaunch", "rgbd_people", "one_camera.launch", "camera:=cam"}, packageEnv(master.env()),
                    dir + "/roslaunch.log");
  initRos(master.env(), "rgbdp_test_launch_nodes");
  const bool up = Collector::waitFor([] { return advertised("/detections") && advertised("/tracks") && advertised("/markers"); }, 30.0);
  std::string log;
  h::shell("tail -20 " + dir + "/roslaunch.log", &log);
  EXPECT_TRUE(up) << "one_camera.launch did not bring up /detections, /tracks and /markers:\n" << log;
}

TEST(RosLaunch, OneCameraWithNodeletsStartsBothInAManager) {
  const std::string dir = scratchDir("launch-nodelets");
  h::Master master(dir);
  h::Process launch({"/usr/bin/python3", "/usr/bin/roslaunch", "rgbd_people", "one_camera.launch", "camera:=cam", "use_nodelets:=true"},
                    withSanitizerRuntime(packageEnv(master.env())), dir + "/roslaunch.log");
  initRos(master.env(), "rgbdp_test_launch_nodelets");
  const bool up = Collector::waitFor([] { return advertised("/detections") && advertised("/tracks") && advertised("/markers"); }, 30.0);
  std::string log;
  h::shell("tail -20 " + dir + "/roslaunch.log", &log);
  EXPECT_TRUE(up) << "one_camera.launch use_nodelets:=true did not bring up /detections, /tracks and /markers:\n" << log;
}

TEST(RosLaunch, ABagReplaysIntoOneCameraLaunch) {
  // The documented replay (docs/ros-bags.md): roslaunch one_camera.launch, then rosbag play --clock
  // with /use_sim_time; the default topics are the simulator's bag topics. The nodes are real-time
  // (queue size 1), so a loaded machine drops frames: the bag plays at a quarter of its rate and the
  // test asks for two thirds of its 30 frames, not all of them.
  const std::string dir = scratchDir("launch-replay");
  std::vector<CameraStream> cams = makeScene(dir, 1, 30);
  h::Master master(dir);
  const h::RosEnv env = packageEnv(master.env());
  initRos(master.env(), "rgbdp_test_launch_replay");
  ros::param::set("/use_sim_time", true);
  h::Process launch({"/usr/bin/python3", "/usr/bin/roslaunch", "rgbd_people", "one_camera.launch"}, env, dir + "/roslaunch.log");
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(1);
  spinner.start();
  Collector got(nh);
  ASSERT_TRUE(Collector::waitFor([] { return advertised("/tracks") && advertised("/detections"); }, 30.0));
  ros::WallDuration(1.0).sleep();  // the detector's image subscriptions
  std::string out;
  ASSERT_EQ(h::shell("cd " + dir + " && env -i PATH=/usr/bin:/bin ROS_MASTER_URI=" + env.master_uri +
                         " ROS_IP=127.0.0.1 ROS_HOME=" + dir + " /usr/bin/rosbag play --clock -q -r 0.25 " + cams[0].bag,
                     &out),
            0)
      << out;
  EXPECT_TRUE(Collector::waitFor([&] { return got.detections("camera") >= 20; }, 10.0))
      << "detections from the replay: " << got.detections("camera");
  EXPECT_TRUE(Collector::waitFor([&] { return got.trackArrays() >= 20; }, 10.0)) << got.trackArrays() << " track arrays";
  spinner.stop();
}
