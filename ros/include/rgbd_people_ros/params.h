// ROS parameters onto the library's Config (docs/ros.md, "Parameters"): one set of defaults, the
// parameter table (config/config.h); a node only overrides what its private namespace sets.
#pragma once
#include <ros/node_handle.h>

#include <string>

#include "rgbd_people/config/fwd.h"

namespace rgbd_people::ros_adapter {

/// The node's Config: the defaults, then the YAML file named by ~config_file (when set), then every
/// private parameter ~<section>/<key> (e.g. ~detector/voxel_size, ~tracker/max_delay, ~ros/world_frame)
/// as `rgbd-people --set section.key=value` would set it. Throws Error naming the parameter for an
/// unknown key or a wrong type; `applied`, when given, receives one "section.key=value" per line.
Config configFromParameters(const ros::NodeHandle& private_nh, std::string* applied = nullptr);

/// A private string parameter that is not part of Config (topic-level names such as ~sensor_id).
std::string stringParameter(const ros::NodeHandle& private_nh, const std::string& name, const std::string& fallback);

}  // namespace rgbd_people::ros_adapter
