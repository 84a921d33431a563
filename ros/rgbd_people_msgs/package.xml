<?xml version="1.0"?>
<package format="2">
  <name>rgbd_people_msgs</name>
  <version>0.1.0</version>
  <description>Messages of rgbd_people: person detections, tracks, skeletons and ground truth (docs/ros.md).</description>
  <maintainer email="rgbd-people@example.org">rgbd_people developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>
