// TrackerCore: detection arrays -> tf2 -> FrameFuser -> Tracker -> tracks and markers.
#include "rgbd_people_ros/tracker_core.h"

#include <chrono>
#include <cstdio>

#include "rgbd_people/config/config.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people_ros/frame_conversions.h"
#include "rgbd_people_ros/params.h"
#include "rgbd_people_ros/standard_msgs.h"

namespace rgbd_people::ros_adapter {

TrackerCore::TrackerCore(ros::NodeHandle nh, ros::NodeHandle private_nh)
    : config_(std::make_unique<Config>(configFromParameters(private_nh))), nh_(nh), pnh_(private_nh), markers_(config_->ros.trajectory_length) {
  tracker_ = std::make_unique<track::PeopleTracker>(*config_);
  tracker_->setLogger([](const std::string& m) { ROS_WARN_STREAM("tracker: " << m); });
  fuser_ = std::make_unique<track::FrameFuser>(config_->tracker.max_delay);
  tf_buffer_ = std::make_unique<tf2_ros::Buffer>(ros::Duration(30.0));
  tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_, nh_);
  const int q = config_->ros.queue_size;
  // One track array per fused detection array: bursts of several when held arrays are released, so
  // the outgoing queue holds as many as the incoming one.
  tracks_pub_ = nh_.advertise<rgbd_people_msgs::TrackArray>("tracks", std::uint32_t(10 * q));
  if (config_->ros.markers) markers_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("markers", q);
  if (config_->ros.standard_messages) {
    people_pub_ = nh_.advertise<people_msgs::People>("people", std::uint32_t(10 * q));
    measurements_pub_ = nh_.advertise<people_msgs::PositionMeasurementArray>("people_tracker_measurements", std::uint32_t(10 * q));
    tracked_persons_pub_ = nh_.advertise<spencer_tracking_msgs::TrackedPersons>("tracked_persons", std::uint32_t(10 * q));
    detections_3d_pub_ = nh_.advertise<vision_msgs::Detection3DArray>("detections_3d", std::uint32_t(10 * q));
  }
  std::vector<std::string> inputs{"detections"};
  std::vector<std::string> extra;
  if (pnh_.getParam("inputs", extra) && !extra.empty()) inputs = extra;
  // Several detectors may publish to one topic (thesis 3.8); queues hold a few arrays per detector.
  for (const std::string& topic : inputs)
    subs_.push_back(nh_.subscribe<rgbd_people_msgs::DetectionArray>(topic, std::uint32_t(10 * q), &TrackerCore::onDetections, this,
                                                                    ros::TransportHints().tcpNoDelay()));
  // Held arrays are released when newer ones arrive; when every detector is silent for longer than
  // ros.idle_flush (end of a bag, all cameras stopped) the rest is released by this timer.
  last_arrival_ = ros::WallTime::now();
  idle_timer_ = nh_.createWallTimer(ros::WallDuration(config_->ros.idle_flush / 2), &TrackerCore::onIdle, this);
  ROS_INFO_STREAM("rgbd_people tracker: world frame " << config_->ros.world_frame << ", inputs " << inputs.size()
                                                      << ", fusion delay " << config_->tracker.max_delay << " s");
}

TrackerCore::~TrackerCore() {
  const TrackerNodeStats s = stats();
  // stdout, not rosconsole: this runs after ros::shutdown(), when rosconsole prints nothing.
  std::printf("rgbd_people tracker: %zu detection arrays received, %zu fused, %zu without transform, %zu late, %zu invalid\n",
              s.received, s.fused, s.no_transform, s.late, s.invalid);
}

TrackerNodeStats TrackerCore::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

void TrackerCore::onDetections(const rgbd_people_msgs::DetectionArray::ConstPtr& msg) {
  last_received_ = msg.get();
  const std::string& world = config_->ros.world_frame;
  Pose world_from_camera = Pose::Identity();
  bool placed = false;
  std::string why;
  try {
    const geometry_msgs::TransformStamped t = tf_buffer_->lookupTransform(
        world, msg->header.frame_id, msg->header.stamp, ros::Duration(config_->ros.tf_timeout));
    world_from_camera = poseFromTransform(t.transform, "tf " + world + " <- " + msg->header.frame_id);
    placed = true;
  } catch (const tf2::TransformException& e) {
    why = e.what();
  } catch (const Error& e) {
    why = e.what();
  }
  if (!placed && config_->ros.fallback_to_ground && msg->ground_valid) {
    world_from_camera = groundFromCamera(*msg);
    placed = true;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  ++stats_.received;
  last_arrival_ = ros::WallTime::now();
  if (!placed) {
    ++stats_.no_transform;
    ROS_WARN_STREAM_THROTTLE(2.0, "rgbd_people tracker: no transform " << world << " <- " << msg->header.frame_id << " at "
                                                                        << msg->header.stamp << ": " << why);
    return;
  }
  track::TrackerInput in;
  try {
    in = toTrackerInput(*msg, world_from_camera);
  } catch (const Error& e) {
    ++stats_.invalid;
    ROS_WARN_STREAM_THROTTLE(2.0, "rgbd_people tracker: " << e.what());
    return;
  }
  bool late = false;
  const std::pair<std::string, std::int64_t> key{in.detections.sensor_id, in.detections.frame};
  std::vector<track::TrackerInput> ready = fuser_->push(std::move(in), &late);
  if (!late) held_[key] = msg;
  if (late) {
    ++stats_.late;
    ROS_WARN_STREAM_THROTTLE(2.0, "rgbd_people tracker: detections of " << msg->sensor_id << " at " << msg->header.stamp
                                                                        << " arrived after newer ones were fused (late, dropped)");
  }
  release(std::move(ready));
}

void TrackerCore::flush() {
  std::lock_guard<std::mutex> lock(mutex_);
  release(fuser_->flush());
}

void TrackerCore::onIdle(const ros::WallTimerEvent&) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (fuser_->pending() == 0) return;
  if ((ros::WallTime::now() - last_arrival_).toSec() < config_->ros.idle_flush) return;
  release(fuser_->flush());
}

// Called with mutex_ held. Each message is built only when somebody listens (except the
// measurements' initialization flags, which must see every update).
void TrackerCore::publishStandard(const TrackFrame& tf) {
  const std::string& world = config_->ros.world_frame;
  const double threshold = minConfidence(config_->detector);
  if (people_pub_.getNumSubscribers() > 0) people_pub_.publish(boost::make_shared<people_msgs::People>(toPeople(tf, world, threshold)));
  auto measurements = boost::make_shared<people_msgs::PositionMeasurementArray>(toPositionMeasurements(tf, world, threshold, measured_ids_));
  if (measurements_pub_.getNumSubscribers() > 0) measurements_pub_.publish(measurements);
  if (tracked_persons_pub_.getNumSubscribers() > 0)
    tracked_persons_pub_.publish(boost::make_shared<spencer_tracking_msgs::TrackedPersons>(toTrackedPersons(tf, world)));
  if (detections_3d_pub_.getNumSubscribers() > 0)
    detections_3d_pub_.publish(boost::make_shared<vision_msgs::Detection3DArray>(toDetection3DArray(tf, world, threshold)));
}

// Called with mutex_ held.
void TrackerCore::release(std::vector<track::TrackerInput> ready) {
  for (track::TrackerInput& in : ready) {
    const auto t0 = std::chrono::steady_clock::now();
    const TrackFrame tf = tracker_->update(in);
    stats_.track_ms_total += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    ++stats_.fused;
    auto out = boost::make_shared<rgbd_people_msgs::TrackArray>(toMessage(tf, config_->ros.world_frame, in.detections.sensor_id));
    const auto it = held_.find({in.detections.sensor_id, in.detections.frame});
    if (it != held_.end()) {
      const rgbd_people_msgs::DetectionArray& dets = *it->second;
      for (std::size_t k = 0; k < tf.tracks.size(); ++k) {
        const int d = tf.tracks[k].detection;
        if (d >= 0 && std::size_t(d) < dets.detections.size()) out->tracks[k].skeleton = dets.detections[std::size_t(d)].skeleton;
      }
      held_.erase(it);
    }
    if (config_->ros.markers && markers_pub_.getNumSubscribers() > 0)
      markers_pub_.publish(boost::make_shared<visualization_msgs::MarkerArray>(markers_.update(*out)));
    else if (config_->ros.markers)
      markers_.update(*out);  // keep the trajectories for a later subscriber
    tracks_pub_.publish(rgbd_people_msgs::TrackArray::ConstPtr(out));
    if (config_->ros.standard_messages) publishStandard(tf);
  }
}

}  // namespace rgbd_people::ros_adapter
