<!-- One rgbd_people detector for one RGB-D camera (docs/ros.md). Include it once per camera, on
     the computer the camera is plugged into (thesis 3.8: detectors next to the sensors).
     The topic arguments default to openni_launch / openni2_launch / freenect_launch names with
     depth registration on; see docs/ros.md for RealSense and Azure Kinect. -->
<launch>
  <arg name="camera" default="camera"/>                                  <!-- the driver's namespace -->
  <arg name="depth_image" default="depth_registered/image_raw"/>         <!-- 16UC1 mm or 32FC1 m -->
  <arg name="depth_info" default="depth_registered/camera_info"/>
  <arg name="rgb_image" default="rgb/image_color"/>
  <arg name="rgb_info" default="rgb/camera_info"/>
  <arg name="input" default="images"/>                                   <!-- images or cloud -->
  <arg name="points" default="depth_registered/points"/>
  <arg name="detections" default="/detections"/>                         <!-- shared by all detectors -->
  <arg name="config_file" default=""/>                                   <!-- YAML as in docs/parameters.md -->
  <arg name="debug_image" default="false"/>
  <arg name="nodelet_manager" default=""/>                               <!-- empty: a node; else load into it -->

  <group ns="$(arg camera)">
    <node if="$(eval nodelet_manager == '')" pkg="rgbd_people" type="rgbd_people_detector" name="rgbd_people_detector" output="screen">
      <param name="config_file" value="$(arg config_file)"/>
      <param name="sensor_id" value="$(arg camera)"/>
      <param name="ros/input" value="$(arg input)"/>
      <param name="ros/debug_image" value="$(arg debug_image)"/>
      <remap from="depth/image" to="$(arg depth_image)"/>
      <remap from="depth/camera_info" to="$(arg depth_info)"/>
      <remap from="rgb/image" to="$(arg rgb_image)"/>
      <remap from="rgb/camera_info" to="$(arg rgb_info)"/>
      <remap from="points" to="$(arg points)"/>
      <remap from="detections" to="$(arg detections)"/>
    </node>
    <node unless="$(eval nodelet_manager == '')" pkg="nodelet" type="nodelet" name="rgbd_people_detector"
          args="load rgbd_people/Detector $(arg nodelet_manager)" output="screen">
      <param name="config_file" value="$(arg config_file)"/>
      <param name="sensor_id" value="$(arg camera)"/>
      <param name="ros/input" value="$(arg input)"/>
      <param name="ros/debug_image" value="$(arg debug_image)"/>
      <remap from="depth/image" to="$(arg depth_image)"/>
      <remap from="depth/camera_info" to="$(arg depth_info)"/>
      <remap from="rgb/image" to="$(arg rgb_image)"/>
      <remap from="rgb/camera_info" to="$(arg rgb_info)"/>
      <remap from="points" to="$(arg points)"/>
      <remap from="detections" to="$(arg detections)"/>
    </node>
  </group>
</launch>
