# All detections of one frame of one sensor (rgbd_people::DetectionFrame).
# header.stamp: acquisition time of the frame; header.frame_id: the camera optical frame.
Header header
string sensor_id
int64 frame_index
# The detector's acceptance thresholds, the base of the tracker's confidence zones (thesis 3.7).
float64 min_confidence
float64 min_confidence_depth
# The colour image the boxes refer to (tracks out of this view are not marked occluded by it).
uint32 image_width
uint32 image_height
float64 fx
float64 fy
float64 cx
float64 cy
# The ground plane the detector estimated and tracks (camera frame, a x + b y + c z + d = 0, unit
# normal pointing up) and T_ground_camera as a pose, valid when ground_valid is true.
bool ground_valid
float64[4] ground_coefficients
geometry_msgs/Pose ground_from_camera
# Processing time of the detector for this frame, ms.
float64 detect_ms
Detection[] detections
