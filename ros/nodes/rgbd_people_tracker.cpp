// rosrun-able tracker node: a thin main over TrackerCore (docs/ros.md).
#include <ros/ros.h>

#include <cstdio>

#include "rgbd_people/core/error.h"
#include "rgbd_people_ros/tracker_core.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "rgbd_people_tracker");
  try {
    rgbd_people::ros_adapter::TrackerCore core(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
    core.flush();
  } catch (const rgbd_people::Error& e) {
    // Also on stderr: rosconsole drops messages while the node shuts down.
    std::fprintf(stderr, "rgbd_people_tracker: %s\n", e.what());
    return 1;
  }
  return 0;
}
