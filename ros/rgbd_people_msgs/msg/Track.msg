# One tracked person at one instant (thesis 3.5-3.7; rgbd_people::Track).
uint8 NEW=0
uint8 VALIDATED=1
uint8 OCCLUDED=2
uint8 DELETED=3
int32 id
uint8 state
# Position in TrackArray.header.frame_id (the world frame, z up), m; velocity on the ground, m/s.
geometry_msgs/Point position
geometry_msgs/Vector3 velocity
# Row-major 4x4 covariance of (x, y, vx, vy).
float64[16] covariance
# Last box in the colour image of the sensor that saw it last, pixels.
float64 box_x
float64 box_y
float64 box_width
float64 box_height
float64 height
float64 confidence
# Seconds since the track was created.
float64 age
# Associated with a detection in this update.
bool visible
# Distance from the sensor of the last update, m.
float64 distance
# Sensor of the detection associated in this update (empty when not visible).
string sensor_id
# Room for later stages: the estimated skeleton (0 or 1 element), a re-identified identity and a
# recognised action (empty when not computed).
Skeleton[] skeleton
string identity
string action
float64 action_score
