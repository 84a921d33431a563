<!-- A detector-only host (thesis Table 3.11, distributed): the camera's computer runs its detector
     and publishes to the tracker's master. Set ROS_MASTER_URI to the tracker computer's master and
     ROS_IP to this computer's address before roslaunch (docs/ros.md, "Several computers").
     Example: roslaunch rgbd_people detector_only.launch camera:=camera2 -->
<launch>
  <arg name="camera" default="camera"/>
  <arg name="config_file" default=""/>
  <arg name="input" default="images"/>
  <include file="$(find rgbd_people)/launch/detector.launch">
    <arg name="camera" value="$(arg camera)"/>
    <arg name="config_file" value="$(arg config_file)"/>
    <arg name="input" value="$(arg input)"/>
  </include>
</launch>
