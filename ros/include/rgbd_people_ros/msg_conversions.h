// Library types <-> rgbd_people_msgs (docs/ros.md, "Messages"). Plain functions over message types:
// no node handles, so the nodes, the nodelets and the tests share them.
#pragma once
#include <rgbd_people_msgs/DetectionArray.h>
#include <rgbd_people_msgs/TrackArray.h>
#include <visualization_msgs/MarkerArray.h>

#include <deque>
#include <map>
#include <string>

#include "rgbd_people/core/detection.h"
#include "rgbd_people/core/frame.h"
#include "rgbd_people/config/fwd.h"
#include "rgbd_people/core/skeleton.h"
#include "rgbd_people/core/track.h"
#include "rgbd_people/detect/people_detector.h"
#include "rgbd_people/track/tracker.h"

namespace rgbd_people::ros_adapter {

/// A track's box in rviz markers and vision_msgs: kTrackBoxWidth wide and deep, trackBoxHeight tall
/// (the person's height, 1.7 m when not known).
constexpr double kTrackBoxWidth = 0.5;
double trackBoxHeight(double height);

/// The detector's acceptance threshold of a configuration (image confidence), as the pipeline uses it.
double minConfidence(const DetectorOptions& detector);

/// One frame's detections as a message: header from the frame (stamp, camera frame_id), the view
/// (colour intrinsics, else depth), the ground plane, thresholds, and per detection everything the
/// tracker needs (camera position, box, height, confidences, occlusion, colour samples).
/// `position_covariance` is the tracker's measurement model, isotropic with std
/// tracker.position_std + tracker.position_std_z2 z^2 (z = depth).
rgbd_people_msgs::DetectionArray toMessage(const detect::DetectionResult& result, const Frame& frame,
                                           const Config& config, const std::string& sensor_id);

/// The tracker's input from a message and the camera pose at its stamp. Throws Error("<sensor>: ...")
/// for a message with non-finite intrinsics or mismatched colour samples.
track::TrackerInput toTrackerInput(const rgbd_people_msgs::DetectionArray& msg, const Pose& world_from_camera);

/// The detections of a message (camera_xyz, box, ...), as the detector produced them.
DetectionFrame toDetectionFrame(const rgbd_people_msgs::DetectionArray& msg);

/// T_ground_camera of a message (valid when msg.ground_valid).
Pose groundFromCamera(const rgbd_people_msgs::DetectionArray& msg);

rgbd_people_msgs::Skeleton toMessage(const Skeleton& skeleton);
Skeleton fromMessage(const rgbd_people_msgs::Skeleton& msg);

/// Tracks as a message in `world_frame`, stamped with the fused input's stamp.
rgbd_people_msgs::TrackArray toMessage(const TrackFrame& tracks, const std::string& world_frame,
                                       const std::string& sensor_id);
/// The tracks of a message (the inverse of toMessage, for tests and consumers).
TrackFrame fromMessage(const rgbd_people_msgs::TrackArray& msg);

/// rviz markers of the tracks: a box (CUBE, the person's height, coloured by id), the id as text and
/// the trajectory (LINE_STRIP of the last `ros.trajectory_length` positions, kept in `trajectories`);
/// deleted tracks get DELETE markers and their trajectory is forgotten.
class TrackMarkers {
 public:
  explicit TrackMarkers(int trajectory_length) : length_(trajectory_length) {}
  visualization_msgs::MarkerArray update(const rgbd_people_msgs::TrackArray& tracks);

 private:
  int length_;
  std::map<int, std::deque<Eigen::Vector3d>> trajectories_;
};

}  // namespace rgbd_people::ros_adapter
