// The I/O options: the configured Kinect intrinsics and RosOptions::validate (the ROS adapters' and
// the bag reader's options, docs/ros.md).
#include <cmath>
#include <string>

#include "rgbd_people/core/error.h"
#include "rgbd_people/io/options.h"

namespace rgbd_people {

void IoOptions::validate() const {
  auto need = [](bool ok, const std::string& key, const std::string& problem) {
    if (!ok) throw Error("io", key + ": " + problem);
  };
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  need(positive(kinect_fx), "kinect_fx", "must be a positive number of pixels");
  need(positive(kinect_fy), "kinect_fy", "must be a positive number of pixels");
  need(std::isfinite(kinect_cx), "kinect_cx", "must be finite");
  need(std::isfinite(kinect_cy), "kinect_cy", "must be finite");
  need(kinect_width > 0, "kinect_width", "must be at least 1 pixel");
  need(kinect_height > 0, "kinect_height", "must be at least 1 pixel");
  need(positive(depth_scale), "depth_scale", "must be a positive number of metres per unit");
  need(positive(default_frame_period), "default_frame_period", "must be a positive number of seconds");
  need(std::isfinite(disparity_a) && disparity_a != 0, "disparity_a", "must be finite and not 0");
  need(std::isfinite(disparity_b), "disparity_b", "must be finite");
  need(disparity_invalid >= 0, "disparity_invalid", "must be >= 0");
}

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
  need(enumName(input)[0] != '?', "input", "must be images or cloud");
  need(sync_queue >= 1, "sync_queue", "must be at least 1");
  need(std::isfinite(sync_max_interval) && sync_max_interval > 0, "sync_max_interval", "must be positive");
  need(queue_size >= 1, "queue_size", "must be at least 1");
  need(trajectory_length >= 2, "trajectory_length", "must be at least 2");
  need(!bag_depth_topic.empty() || !bag_points_topic.empty(), "bag_depth_topic", "bag_depth_topic or bag_points_topic must be set");
  need(std::isfinite(bag_max_pair_interval) && bag_max_pair_interval > 0, "bag_max_pair_interval", "must be positive");
  need(bag_depth_format == "32FC1" || bag_depth_format == "16UC1" || bag_depth_format == "compressedDepth",
       "bag_depth_format", "must be 32FC1, 16UC1 or compressedDepth");
  need(bag_color_format == "bgr8" || bag_color_format == "jpeg" || bag_color_format == "png", "bag_color_format",
       "must be bgr8, jpeg or png");
  need(std::isfinite(bag_color_delay) && std::abs(bag_color_delay) <= 10, "bag_color_delay", "must lie in [-10, 10] s");
}

}  // namespace rgbd_people
