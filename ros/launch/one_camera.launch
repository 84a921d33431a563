<!-- One camera: detector + tracker on one computer. With use_nodelets both run in one nodelet
     manager (and a driver nodelet started in the same manager is zero-copy too).
     Example: roslaunch rgbd_people one_camera.launch camera:=camera world_frame:=camera_link
     A static camera needs no tf: the tracker falls back to the detector's ground plane
     (ros/fallback_to_ground). rviz: -d $(find rgbd_people)/rviz/rgbd_people.rviz -->
<launch>
  <arg name="camera" default="camera"/>
  <arg name="world_frame" default="world"/>
  <arg name="config_file" default=""/>
  <arg name="use_nodelets" default="false"/>
  <arg name="debug_image" default="false"/>
  <!-- the driver's topics, relative to the camera namespace (detector.launch has the defaults) -->
  <arg name="depth_image" default="depth_registered/image_raw"/>
  <arg name="depth_info" default="depth_registered/camera_info"/>
  <arg name="rgb_image" default="rgb/image_color"/>
  <arg name="rgb_info" default="rgb/camera_info"/>
  <arg name="input" default="images"/>
  <arg name="points" default="depth_registered/points"/>
  <arg name="manager" value="$(eval '/rgbd_people_manager' if use_nodelets else '')"/>  <!-- absolute: the detector runs in the camera's namespace -->
  <node if="$(arg use_nodelets)" pkg="nodelet" type="nodelet" name="rgbd_people_manager" args="manager" output="screen"/>
  <include file="$(find rgbd_people)/launch/detector.launch">
    <arg name="camera" value="$(arg camera)"/>
    <arg name="config_file" value="$(arg config_file)"/>
    <arg name="debug_image" value="$(arg debug_image)"/>
    <arg name="nodelet_manager" value="$(arg manager)"/>
    <arg name="depth_image" value="$(arg depth_image)"/>
    <arg name="depth_info" value="$(arg depth_info)"/>
    <arg name="rgb_image" value="$(arg rgb_image)"/>
    <arg name="rgb_info" value="$(arg rgb_info)"/>
    <arg name="input" value="$(arg input)"/>
    <arg name="points" value="$(arg points)"/>
  </include>
  <include file="$(find rgbd_people)/launch/tracker.launch">
    <arg name="world_frame" value="$(arg world_frame)"/>
    <arg name="config_file" value="$(arg config_file)"/>
    <arg name="nodelet_manager" value="$(arg manager)"/>
  </include>
</launch>
