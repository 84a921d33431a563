# vision_msgs/ObjectHypothesisWithPose, field for field as in ros-perception/vision_msgs (noetic-devel).
# Numeric id of the hypothesis.
int64 id
# Confidence, by convention 0..1.
float64 score
geometry_msgs/PoseWithCovariance pose
