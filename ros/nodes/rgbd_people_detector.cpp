// rosrun-able detector node: a thin main over DetectorCore (docs/ros.md).
#include <ros/ros.h>

#include <cstdio>

#include "rgbd_people/core/error.h"
#include "rgbd_people_ros/detector_core.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "rgbd_people_detector");
  try {
    rgbd_people::ros_adapter::DetectorCore core(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
  } catch (const rgbd_people::Error& e) {
    // Also on stderr: rosconsole drops messages while the node shuts down.
    std::fprintf(stderr, "rgbd_people_detector: %s\n", e.what());
    return 1;
  }
  return 0;
}
