# One detected person in one frame (thesis 3.3-3.4; rgbd_people::Detection).
# Positions are metres; `position` is in the camera optical frame of DetectionArray.header.frame_id
# (REP-103: x right, y down, z forward).
geometry_msgs/Point position
# Row-major 3x3 covariance of `position`, m^2 (the detector's localisation noise grows with depth).
float64[9] position_covariance
# The same position in the detector's ground frame (z up, floor at z = 0) when ground_valid is set in
# the array; the tracker uses tf (or that ground frame) to place it in the world.
geometry_msgs/Point ground_position
# Head-to-feet box in colour-image pixels (x, y = top-left corner).
float64 box_x
float64 box_y
float64 box_width
float64 box_height
# Height of the head above the floor, m.
float64 height
# HOG+SVM confidence (larger = more person-like); shape-based when has_image_confidence is false.
float64 confidence
bool has_image_confidence
# Not fully visible (cut by the image border or occluded).
bool occluded
# Which sensor saw it (multi-camera setups).
string sensor_id
# BGR colour samples of the person's points (3 bytes per sample): the tracker's colour appearance
# input (thesis 3.5, online Adaboost). Empty without a colour image.
uint8[] colors_bgr
# The person's skeleton estimated by the project's skeletal tracker (docs/skeleton.md), camera
# optical frame; 0 or 1 element (the detector's ~skeletons switch).
Skeleton[] skeleton
