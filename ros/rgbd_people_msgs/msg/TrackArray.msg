# Every live track after one tracker update, plus the tracks deleted in it.
# header.stamp: the stamp of the detections just fused; header.frame_id: the world frame.
Header header
# Sensor and frame index of the detections this update fused.
string sensor_id
int64 frame_index
Track[] tracks
