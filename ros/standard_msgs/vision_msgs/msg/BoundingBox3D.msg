# vision_msgs/BoundingBox3D, field for field as in ros-perception/vision_msgs (noetic-devel, 0.0.x).
# Centre and orientation of the box, and its size along its own axes.
geometry_msgs/Pose center
geometry_msgs/Vector3 size
