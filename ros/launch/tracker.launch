<!-- The rgbd_people tracker: fuses the detections of every detector publishing to
     $(arg detections) in $(arg world_frame) through tf (docs/ros.md). -->
<launch>
  <arg name="detections" default="/detections"/>
  <arg name="world_frame" default="world"/>
  <arg name="config_file" default=""/>
  <arg name="nodelet_manager" default=""/>
  <node if="$(eval nodelet_manager == '')" pkg="rgbd_people" type="rgbd_people_tracker" name="rgbd_people_tracker" output="screen">
    <param name="config_file" value="$(arg config_file)"/>
    <param name="ros/world_frame" value="$(arg world_frame)"/>
    <remap from="detections" to="$(arg detections)"/>
  </node>
  <node unless="$(eval nodelet_manager == '')" pkg="nodelet" type="nodelet" name="rgbd_people_tracker"
        args="load rgbd_people/Tracker $(arg nodelet_manager)" output="screen">
    <param name="config_file" value="$(arg config_file)"/>
    <param name="ros/world_frame" value="$(arg world_frame)"/>
    <remap from="detections" to="$(arg detections)"/>
  </node>
</launch>
