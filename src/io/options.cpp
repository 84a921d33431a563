// The I/O options: the configured Kinect intrinsics and RosOptions::validate (the ROS adapters' and
// the bag reader's options, docs/ros.md).
#include <cmath>
#include <string>

#include "rgbd_people/core/error.h"
#include "rgbd_people/io/options.h"

namespace rgbd_people {

Intrinsics kinectIntrinsics(const IoOptions& io) {
  const Intrinsics k{io.kinect_fx, io.kinect_fy, io.kinect_cx, io.kinect_cy, io.kinect_width, io.kinect_height};
  k.validate("io.kinect_* parameters");
  return k;
}

namespace {
void need(bool ok, const std::string& key, const std::string& problem) {
  if (!ok) throw Error("ros", key + ": " + problem);
}
}  // namespace

void RosOptions::validate() const {
  need(!world_frame.empty(), "world_frame", "must not be empty");
  need(!odom_frame.empty(), "odom_frame", "must not be empty");
  need(!base_frame.empty() && base_frame != odom_frame, "base_frame", "must be set and differ from odom_frame");
  need(std::isfinite(tf_timeout) && tf_timeout >= 0, "tf_timeout", "must be >= 0");
  need(std::isfinite(idle_flush) && idle_flush > 0, "idle_flush", "must be positive");
  need(input == "images" || input == "cloud", "input", "must be images or cloud, not '" + input + "'");
  need(sync_queue >= 1, "sync_queue", "must be at least 1");
  need(std::isfinite(sync_max_interval) && sync_max_interval > 0, "sync_max_interval", "must be positive");
  need(queue_size >= 1, "queue_size", "must be at least 1");
  need(trajectory_length >= 2, "trajectory_length", "must be at least 2");
  need(!bag_depth_topic.empty() || !bag_points_topic.empty(), "bag_depth_topic", "bag_depth_topic or bag_points_topic must be set");
  need(std::isfinite(bag_max_pair_interval) && bag_max_pair_interval > 0, "bag_max_pair_interval", "must be positive");
}

}  // namespace rgbd_people
