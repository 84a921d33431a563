// The tracker node's work, shared by the node (ros/nodes/rgbd_people_tracker.cpp) and the nodelet:
// detection arrays of any number of detectors, placed in the world through tf2 (camera poses, robot
// odometry), ordered by time stamp within tracker.max_delay (thesis 3.8, FrameFuser), tracked
// (thesis 3.5-3.7) and published as tracks, rviz markers and the standard people messages
// (standard_msgs.h). docs/ros.md.
#pragma once
#include <ros/ros.h>
#include <rgbd_people_msgs/DetectionArray.h>
#include <rgbd_people_msgs/TrackArray.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "rgbd_people/config/fwd.h"
#include "rgbd_people/pipeline/people_tracker.h"
#include "rgbd_people/track/tracker.h"
#include "rgbd_people_ros/msg_conversions.h"

namespace rgbd_people::ros_adapter {

/// Counters of a tracker node (also logged at shutdown).
struct TrackerNodeStats {
  std::size_t received = 0;       ///< detection arrays received
  std::size_t fused = 0;          ///< given to the tracker
  std::size_t no_transform = 0;   ///< dropped: no tf to the world frame at their stamp
  std::size_t late = 0;           ///< dropped: older than what the tracker already processed
  std::size_t invalid = 0;        ///< dropped: malformed message
  double track_ms_total = 0;      ///< tracker time summed over fused arrays
};

class TrackerCore {
 public:
  /// Subscribes to `detections` (and every topic of the private parameter ~inputs, a list) and
  /// advertises `tracks` and `markers` on `nh`; options from `private_nh` (configFromParameters).
  /// Throws Error for invalid parameters.
  TrackerCore(ros::NodeHandle nh, ros::NodeHandle private_nh);
  ~TrackerCore();

  /// Processes one detection array (what the subscriptions call; public for tests and nodelets).
  void onDetections(const rgbd_people_msgs::DetectionArray::ConstPtr& msg);
  /// Releases every held array to the tracker (end of a stream; the idle timer calls it).
  void flush();

  TrackerNodeStats stats() const;
  const Config& config() const { return *config_; }
  /// The address of the last detection array received, to verify zero-copy delivery in nodelets.
  const void* lastReceived() const { return last_received_; }

 private:
  void release(std::vector<track::TrackerInput> ready);
  void publishStandard(const TrackFrame& tracks);
  /// The held arrays by (sensor, frame index): their skeletons go to the tracks associated with them.
  std::map<std::pair<std::string, std::int64_t>, rgbd_people_msgs::DetectionArray::ConstPtr> held_;
  void onIdle(const ros::WallTimerEvent&);

  std::unique_ptr<Config> config_;  ///< from the private parameters (configFromParameters)
  ros::NodeHandle nh_, pnh_;
  std::vector<ros::Subscriber> subs_;
  ros::Publisher tracks_pub_, markers_pub_;
  /// ros.standard_messages: people, people_tracker_measurements, tracked_persons, detections_3d.
  ros::Publisher people_pub_, measurements_pub_, tracked_persons_pub_, detections_3d_pub_;
  std::set<int> measured_ids_;  ///< tracks that had a PositionMeasurement (initialization flag)
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  std::unique_ptr<track::PeopleTracker> tracker_;  ///< the tracker + re-identification of lost tracks (reid_track)
  std::unique_ptr<track::FrameFuser> fuser_;
  TrackMarkers markers_;
  ros::WallTimer idle_timer_;
  ros::WallTime last_arrival_;
  mutable std::mutex mutex_;
  TrackerNodeStats stats_;
  std::atomic<const void*> last_received_{nullptr};
};

}  // namespace rgbd_people::ros_adapter
