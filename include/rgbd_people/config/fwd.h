// A declaration of Config for headers that take one by reference (pipelines, suites, ROS adapters):
// their users include rgbd_people/config/config.h only where they build or read a configuration, so
// that editing one room's options rebuilds only what uses them.
#pragma once

namespace rgbd_people {
struct Config;
}  // namespace rgbd_people
