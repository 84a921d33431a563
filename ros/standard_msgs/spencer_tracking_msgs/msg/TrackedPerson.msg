# spencer_tracking_msgs/TrackedPerson, field for field as in spencer_people_tracking (ROS 1).
# Identifier of the track, constant over time.
uint64      track_id
# Not observable at the moment.
bool        is_occluded
# Matched by a detection in this cycle.
bool        is_matched
# The detection matched in this cycle (undefined when occluded).
uint64      detection_id
# Age of the track.
duration    age
# Pose and velocity of the track; unset dimensions have a variance > 99999.
geometry_msgs/PoseWithCovariance    pose
geometry_msgs/TwistWithCovariance   twist
