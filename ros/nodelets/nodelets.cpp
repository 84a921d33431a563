// DetectorNodelet / TrackerNodelet: the same cores as the nodes, in a nodelet manager's process.
#include "rgbd_people_ros/nodelets.h"

#include <pluginlib/class_list_macros.hpp>

#include "rgbd_people/core/error.h"

namespace rgbd_people::ros_adapter {

void DetectorNodelet::onInit() {
  try {
    core_ = std::make_unique<DetectorCore>(getNodeHandle(), getPrivateNodeHandle());
  } catch (const Error& e) {
    NODELET_FATAL_STREAM("rgbd_people/Detector: " << e.what());
    throw;
  }
}

void TrackerNodelet::onInit() {
  try {
    core_ = std::make_unique<TrackerCore>(getNodeHandle(), getPrivateNodeHandle());
  } catch (const Error& e) {
    NODELET_FATAL_STREAM("rgbd_people/Tracker: " << e.what());
    throw;
  }
}

}  // namespace rgbd_people::ros_adapter

PLUGINLIB_EXPORT_CLASS(rgbd_people::ros_adapter::DetectorNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(rgbd_people::ros_adapter::TrackerNodelet, nodelet::Nodelet)
