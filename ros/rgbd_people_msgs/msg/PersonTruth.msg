# Ground truth of one person in one frame, written by the simulator into bags (rgbd_people::PersonTruth).
int32 id
# Top of the head and body centroid, world frame (z up) and camera optical frame, m.
geometry_msgs/Point head_world
geometry_msgs/Point centroid_world
geometry_msgs/Point head_camera
geometry_msgs/Point centroid_camera
float64 height
# KTP-convention box, colour pixels.
float64 box_x
float64 box_y
float64 box_width
float64 box_height
float64 visible_fraction
bool occluded
