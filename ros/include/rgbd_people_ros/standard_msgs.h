// Library tracks and detections as the standard people messages that existing ROS tools consume
// (docs/ros.md, "Standard people messages"): people_msgs People and PositionMeasurementArray (the
// people stack, social navigation layers), spencer_tracking_msgs TrackedPersons and DetectedPersons
// (the SPENCER stack and its rviz plugins), vision_msgs Detection3DArray. Plain functions over message
// types, shared by the nodes, the nodelets and the tests.
#pragma once
#include <people_msgs/People.h>
#include <people_msgs/PositionMeasurementArray.h>
#include <rgbd_people_msgs/DetectionArray.h>
#include <spencer_tracking_msgs/DetectedPersons.h>
#include <spencer_tracking_msgs/TrackedPersons.h>
#include <vision_msgs/Detection3DArray.h>

#include <cstdint>
#include <set>
#include <string>

#include "rgbd_people/core/track.h"

namespace rgbd_people::ros_adapter {

/// Variance of a dimension a message carries but the project does not estimate (z of a track, any
/// orientation): SPENCER's convention ("unset dimensions have a variance > 99999").
constexpr double kUnsetVariance = 99999.0;
/// The `name` of every PositionMeasurement and the `modality` of every DetectedPerson.
constexpr const char* kMeasurementName = "rgbd_people";

/// Confidence in 0..1 from the detector's score (HOG+SVM margin, or the depth classifier's), as the
/// standard messages expect: the logistic 1 / (1 + exp(-(score - threshold))), 0.5 at the detector's
/// acceptance threshold.
double unitConfidence(double score, double threshold);

/// detection_id of detection `k` of frame `frame_index`: frame_index * 1000 + k (unique per sensor,
/// increasing over time, as SPENCER's detectors number theirs). The tracker's TrackedPerson uses the
/// same numbering, so detections and tracks can be joined.
std::uint64_t detectionId(std::int64_t frame_index, std::size_t k);

/// Which tracks the standard messages carry: validated and occluded ones (new tracks are not yet
/// confirmed people, deleted ones are gone).
bool publishedAsPerson(const Track& t);

/// people_msgs/People in `world_frame`: name = track id, position, velocity (z = 0), reliability =
/// unitConfidence(confidence, threshold), tagnames/tags "state", "height", "age".
people_msgs::People toPeople(const TrackFrame& tracks, const std::string& world_frame, double threshold);

/// people_msgs/PositionMeasurementArray in `world_frame`: name kMeasurementName, object_id = track id,
/// pos, reliability, covariance (x, y from the track; z kUnsetVariance), initialization 1 on the first
/// measurement of a track (`started` remembers which ids had one).
people_msgs::PositionMeasurementArray toPositionMeasurements(const TrackFrame& tracks, const std::string& world_frame,
                                                            double threshold, std::set<int>& started);

/// spencer_tracking_msgs/TrackedPersons in `world_frame`: track_id, is_occluded (not seen in this
/// update), is_matched, detection_id (detectionId of the associated detection), age, pose (position,
/// yaw of the velocity when moving faster than 0.1 m/s, covariance of x, y; z and rotations unset),
/// twist (vx, vy with their covariance; the rest unset).
spencer_tracking_msgs::TrackedPersons toTrackedPersons(const TrackFrame& tracks, const std::string& world_frame);

/// spencer_tracking_msgs/DetectedPersons in the detections' camera frame: detection_id, confidence
/// (unitConfidence against the array's threshold), pose (position with its covariance; orientation
/// unset), modality "rgbd".
spencer_tracking_msgs::DetectedPersons toDetectedPersons(const rgbd_people_msgs::DetectionArray& detections);

/// vision_msgs/Detection3DArray in `world_frame`, one Detection3D per published track: results[0]
/// id = track id (vision_msgs 0.x has no object id; the class is always person), score, pose; bbox
/// centred at half the person's height, 0.5 x 0.5 x height m (as the rviz markers).
vision_msgs::Detection3DArray toDetection3DArray(const TrackFrame& tracks, const std::string& world_frame, double threshold);

}  // namespace rgbd_people::ros_adapter
