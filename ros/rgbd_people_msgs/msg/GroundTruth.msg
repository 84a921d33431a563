# Ground truth of one frame (header.stamp = the frame's stamp, header.frame_id = the world frame).
Header header
int64 frame_index
PersonTruth[] persons
