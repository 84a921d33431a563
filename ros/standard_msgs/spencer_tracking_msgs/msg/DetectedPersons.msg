# spencer_tracking_msgs/DetectedPersons, field for field as in spencer_people_tracking (ROS 1).
std_msgs/Header         header
DetectedPerson[]        detections
