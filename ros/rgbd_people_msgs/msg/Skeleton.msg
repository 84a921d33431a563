# A skeleton (rgbd_people::Skeleton) in joint set "kinect20" or "nite15" (docs/conventions.md).
# Positions are in frame_id (the camera optical frame of the detection).
string frame_id
string joint_set
SkeletonJoint[] joints
