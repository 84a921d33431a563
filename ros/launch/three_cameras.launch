<!-- Three cameras, one tracker (thesis 3.8, Fig. 3.13; the RGB-D People dataset's three Kinects):
     every detector publishes to /detections, the tracker fuses them in time-stamp order. Each
     camera's pose in world_frame comes from tf (a calibration's static transforms). To spread the
     detectors over computers, start detector_only.launch on each camera's computer instead and set
     run_detectors:=false here. -->
<launch>
  <arg name="world_frame" default="world"/>
  <arg name="config_file" default=""/>
  <arg name="camera1" default="camera1"/>
  <arg name="camera2" default="camera2"/>
  <arg name="camera3" default="camera3"/>
  <arg name="run_detectors" default="true"/>
  <group if="$(arg run_detectors)">
    <include file="$(find rgbd_people)/launch/detector.launch">
      <arg name="camera" value="$(arg camera1)"/>
      <arg name="config_file" value="$(arg config_file)"/>
    </include>
    <include file="$(find rgbd_people)/launch/detector.launch">
      <arg name="camera" value="$(arg camera2)"/>
      <arg name="config_file" value="$(arg config_file)"/>
    </include>
    <include file="$(find rgbd_people)/launch/detector.launch">
      <arg name="camera" value="$(arg camera3)"/>
      <arg name="config_file" value="$(arg config_file)"/>
    </include>
  </group>
  <include file="$(find rgbd_people)/launch/tracker.launch">
    <arg name="world_frame" value="$(arg world_frame)"/>
    <arg name="config_file" value="$(arg config_file)"/>
  </include>
</launch>
