# spencer_tracking_msgs/DetectedPerson, field for field as in spencer-project/spencer_people_tracking
# (ROS 1). One detection of a person.
# Unique id of the detection, increasing over time.
uint64          detection_id
# Confidence of the detector, 0..1.
float64         confidence
# Pose of the detection's centre; dimensions not measured have a variance > 9999.
geometry_msgs/PoseWithCovariance    pose
# Sensor modality / detector type (the constants below).
string          modality

string          MODALITY_GENERIC_LASER_2D = laser2d
string          MODALITY_GENERIC_LASER_3D = laser3d
string          MODALITY_GENERIC_MONOCULAR_VISION = mono
string          MODALITY_GENERIC_STEREO_VISION = stereo
string          MODALITY_GENERIC_RGBD = rgbd
