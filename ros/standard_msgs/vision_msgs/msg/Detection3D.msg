# vision_msgs/Detection3D, field for field as in ros-perception/vision_msgs (noetic-devel).
Header header
ObjectHypothesisWithPose[] results
BoundingBox3D bbox
# The 3D data the detection came from (may be empty).
sensor_msgs/PointCloud2 source_cloud
