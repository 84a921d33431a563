format: rgbd_people-recording
version: 1
name: seed
created_by: hand
frame_count: 2
depth_scale: 0.001
color_format: png
has_groundtruth: true
sensor:
  id: camera
  frame_id: camera_optical
  depth_intrinsics: {fx: 525, fy: 525, cx: 319.5, cy: 239.5, width: 640, height: 480}
  color_intrinsics: {fx: 525, fy: 525, cx: 319.5, cy: 239.5, width: 640, height: 480}
metadata:
  seed: "7"
