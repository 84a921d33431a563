// Tracks and detections as people_msgs, spencer_tracking_msgs and vision_msgs (docs/ros.md).
#include "rgbd_people_ros/standard_msgs.h"

#include <cmath>
#include <cstdio>

#include "rgbd_people_ros/frame_conversions.h"
#include "rgbd_people_ros/msg_conversions.h"

namespace rgbd_people::ros_adapter {

namespace {

// Below this speed a track's heading is not known: the orientation stays the identity (unset).
constexpr double kHeadingMinSpeed = 0.1;

/// The header of every tracker message: the fused detections' stamp, the world frame.
std_msgs::Header trackHeader(const TrackFrame& tf, const std::string& world_frame) {
  std_msgs::Header h;
  h.stamp.fromSec(tf.stamp);
  h.frame_id = world_frame;
  return h;
}

std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3f", x);
  return buf;
}

/// Pose of a track: position, yaw of its velocity when moving; covariance of x, y from the track,
/// z and the rotations unset (yaw too: its uncertainty is not estimated).
geometry_msgs::PoseWithCovariance trackPose(const Track& t) {
  geometry_msgs::PoseWithCovariance p;
  p.pose.position = pointMsg(t.world_xyz);
  p.pose.orientation.w = 1.0;
  if (t.velocity.norm() > kHeadingMinSpeed) {
    const double yaw = std::atan2(t.velocity.y(), t.velocity.x());
    p.pose.orientation.z = std::sin(yaw / 2);
    p.pose.orientation.w = std::cos(yaw / 2);
  }
  for (int d = 2; d < 6; ++d) p.covariance[std::size_t(6 * d + d)] = kUnsetVariance;
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 2; ++c) p.covariance[std::size_t(6 * r + c)] = t.covariance(r, c);
  return p;
}

}  // namespace

double unitConfidence(double score, double threshold) {
  const double x = score - threshold;
  if (!std::isfinite(x)) return x > 0 ? 1.0 : 0.0;
  return 1.0 / (1.0 + std::exp(-x));
}

std::uint64_t detectionId(std::int64_t frame_index, std::size_t k) {
  return std::uint64_t(std::max<std::int64_t>(frame_index, 0)) * 1000u + std::uint64_t(k);
}

bool publishedAsPerson(const Track& t) {
  return t.state == TrackState::Validated || t.state == TrackState::Occluded;
}

people_msgs::People toPeople(const TrackFrame& tf, const std::string& world_frame, double threshold) {
  people_msgs::People m;
  m.header = trackHeader(tf, world_frame);
  for (const Track& t : tf.tracks) {
    if (!publishedAsPerson(t)) continue;
    people_msgs::Person p;
    p.name = std::to_string(t.id);
    p.position = pointMsg(t.world_xyz);
    p.velocity.x = t.velocity.x();
    p.velocity.y = t.velocity.y();
    p.reliability = unitConfidence(t.confidence, threshold);
    p.tagnames = {"state", "height", "age"};
    p.tags = {toString(t.state), number(t.height), number(t.age)};
    m.people.push_back(std::move(p));
  }
  return m;
}

people_msgs::PositionMeasurementArray toPositionMeasurements(const TrackFrame& tf, const std::string& world_frame,
                                                            double threshold, std::set<int>& started) {
  people_msgs::PositionMeasurementArray m;
  m.header = trackHeader(tf, world_frame);
  for (const Track& t : tf.tracks) {
    if (t.state == TrackState::Deleted) started.erase(t.id);
    if (!publishedAsPerson(t)) continue;
    people_msgs::PositionMeasurement p;
    p.header = m.header;
    p.name = kMeasurementName;
    p.object_id = std::to_string(t.id);
    p.pos = pointMsg(t.world_xyz);
    p.reliability = unitConfidence(t.confidence, threshold);
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 2; ++c) p.covariance[std::size_t(3 * r + c)] = t.covariance(r, c);
    p.covariance[8] = kUnsetVariance;
    p.initialization = started.insert(t.id).second ? 1 : 0;
    m.people.push_back(std::move(p));
  }
  return m;
}

spencer_tracking_msgs::TrackedPersons toTrackedPersons(const TrackFrame& tf, const std::string& world_frame) {
  spencer_tracking_msgs::TrackedPersons m;
  m.header = trackHeader(tf, world_frame);
  for (const Track& t : tf.tracks) {
    if (!publishedAsPerson(t)) continue;
    spencer_tracking_msgs::TrackedPerson p;
    p.track_id = std::uint64_t(std::max(t.id, 0));
    p.is_matched = t.visible && t.detection >= 0;
    p.is_occluded = !p.is_matched;
    p.detection_id = p.is_matched ? detectionId(tf.frame, std::size_t(t.detection)) : 0;
    p.age = ros::Duration(std::max(t.age, 0.0));
    p.pose = trackPose(t);
    p.twist.twist.linear.x = t.velocity.x();
    p.twist.twist.linear.y = t.velocity.y();
    for (int d = 2; d < 6; ++d) p.twist.covariance[std::size_t(6 * d + d)] = kUnsetVariance;
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 2; ++c) p.twist.covariance[std::size_t(6 * r + c)] = t.covariance(2 + r, 2 + c);
    m.tracks.push_back(std::move(p));
  }
  return m;
}

spencer_tracking_msgs::DetectedPersons toDetectedPersons(const rgbd_people_msgs::DetectionArray& a) {
  spencer_tracking_msgs::DetectedPersons m;
  m.header = a.header;
  for (std::size_t k = 0; k < a.detections.size(); ++k) {
    const rgbd_people_msgs::Detection& d = a.detections[k];
    spencer_tracking_msgs::DetectedPerson p;
    p.detection_id = detectionId(a.frame_index, k);
    p.confidence = unitConfidence(d.confidence, d.has_image_confidence ? a.min_confidence : a.min_confidence_depth);
    p.pose.pose.position = d.position;
    p.pose.pose.orientation.w = 1.0;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) p.pose.covariance[std::size_t(6 * r + c)] = d.position_covariance[std::size_t(3 * r + c)];
    for (int q = 3; q < 6; ++q) p.pose.covariance[std::size_t(6 * q + q)] = kUnsetVariance;
    p.modality = spencer_tracking_msgs::DetectedPerson::MODALITY_GENERIC_RGBD;
    m.detections.push_back(std::move(p));
  }
  return m;
}

vision_msgs::Detection3DArray toDetection3DArray(const TrackFrame& tf, const std::string& world_frame, double threshold) {
  vision_msgs::Detection3DArray m;
  m.header = trackHeader(tf, world_frame);
  for (const Track& t : tf.tracks) {
    if (!publishedAsPerson(t)) continue;
    vision_msgs::Detection3D d;
    d.header = m.header;
    vision_msgs::ObjectHypothesisWithPose h;
    h.id = t.id;
    h.score = unitConfidence(t.confidence, threshold);
    h.pose = trackPose(t);
    d.results.push_back(h);
    const double height = trackBoxHeight(t.height);  // as the rviz markers
    d.bbox.center = h.pose.pose;
    d.bbox.center.position.z = height / 2;
    d.bbox.size.x = d.bbox.size.y = kTrackBoxWidth;
    d.bbox.size.z = height;
    m.detections.push_back(std::move(d));
  }
  return m;
}

}  // namespace rgbd_people::ros_adapter
