# vision_msgs/Detection3DArray, field for field as in ros-perception/vision_msgs (noetic-devel).
Header header
Detection3D[] detections
