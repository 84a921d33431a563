// Nodelet versions of the detector and the tracker (thesis Table 3.1: nodelets save the copy and the
// serialisation between nodes of one process). Plugin names rgbd_people/Detector and
// rgbd_people/Tracker (nodelet_plugins.xml). docs/ros.md.
#pragma once
#include <nodelet/nodelet.h>

#include <memory>

#include "rgbd_people_ros/detector_core.h"
#include "rgbd_people_ros/tracker_core.h"

namespace rgbd_people::ros_adapter {

class DetectorNodelet : public nodelet::Nodelet {
 public:
  DetectorCore* core() { return core_.get(); }

 private:
  void onInit() override;
  std::unique_ptr<DetectorCore> core_;
};

class TrackerNodelet : public nodelet::Nodelet {
 public:
  TrackerCore* core() { return core_.get(); }

 private:
  void onInit() override;
  std::unique_ptr<TrackerCore> core_;
};

}  // namespace rgbd_people::ros_adapter
