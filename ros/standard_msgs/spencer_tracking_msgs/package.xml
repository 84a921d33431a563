<?xml version="1.0"?>
<package format="2">
  <name>spencer_tracking_msgs</name>
  <version>0.1.0</version>
  <description>The spencer_tracking_msgs message types, field for field as upstream (spencer-project/spencer_people_tracking (ROS 1, BSD)), generated in-tree by rgbd_people because Debian does not package them (docs/ros.md, "Standard people messages"). Same package and type names and md5sums as upstream: nodes built against the upstream package talk to rgbd_people unchanged.</description>
  <maintainer email="rgbd-people@example.org">rgbd_people developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>
