# One joint of a skeleton (rgbd_people::Joint).
uint8 NOT_TRACKED=0
uint8 INFERRED=1
uint8 TRACKED=2
string name
geometry_msgs/Point position
uint8 state
# Absolute orientation of the link the joint ends; has_orientation false when unknown.
bool has_orientation
geometry_msgs/Quaternion orientation
