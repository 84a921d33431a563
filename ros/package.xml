<?xml version="1.0"?>
<package format="2">
  <name>rgbd_people</name>
  <version>0.1.0</version>
  <description>People detection and tracking with RGB-D cameras on a CPU: ROS 1 nodes and nodelets of the rgbd_people library (docs/ros.md).</description>
  <maintainer email="rgbd-people@example.org">rgbd_people developers</maintainer>
  <license>BSD-3-Clause</license>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>message_filters</depend>
  <depend>visualization_msgs</depend>
  <depend>rgbd_people_msgs</depend>
  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
