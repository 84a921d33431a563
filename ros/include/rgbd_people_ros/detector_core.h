// The detector node's work, shared by the node (ros/nodes/rgbd_people_detector.cpp) and the nodelet:
// registered depth + colour images with their camera info (approximate-time synchronised) or an
// organized PointCloud2, from any driver, -> the library's PeopleDetector (thesis 3.3-3.4; it
// estimates and tracks the ground plane itself) -> a DetectionArray, and optionally a debug image.
// docs/ros.md.
#pragma once
#include <message_filters/subscriber.h>
#include <message_filters/sync_policies/approximate_time.h>
#include <message_filters/synchronizer.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "rgbd_people/core/gravity.h"
#include "rgbd_people/core/frame.h"
#include "rgbd_people/config/fwd.h"
#include "rgbd_people/detect/people_detector.h"
#include "rgbd_people/pose/skeleton_estimator.h"
#include "rgbd_people_ros/frame_conversions.h"

namespace rgbd_people::ros_adapter {

struct DetectorNodeStats {
  std::size_t frames = 0;        ///< frames detected
  std::size_t errors = 0;        ///< frames rejected (bad encoding, zero intrinsics, ...)
  std::size_t detections = 0;    ///< detections published
  double detect_ms_total = 0;    ///< detector time summed over frames
  std::size_t skeletons = 0;     ///< skeletons estimated (~skeletons)
  double skeleton_ms_total = 0;  ///< skeleton time summed over frames
};

class DetectorCore {
 public:
  /// Topics (relative to `nh`, remap them in launch files): with ros.input "images"
  /// depth/image, depth/camera_info, rgb/image, rgb/camera_info; with "cloud" points. Publishes
  /// `detections` and, with ros.debug_image, `debug_image`. Options from `private_nh`
  /// (configFromParameters); ~sensor_id names the sensor (default: the depth image's frame id);
  /// ~skeletons (bool, default false, as `rgbd-people track --skeletons`) estimates each
  /// detection's skeleton with pose::SkeletonEstimator (options skeleton.*) and sends it along.
  /// ~ground_frame (string, default empty), e.g. base_footprint: the floor is that frame's z = 0 plane,
  /// looked up in tf at each frame's stamp (within ros.tf_timeout); when the transform is not known
  /// the ground is estimated as without it (one warning). Throws Error for invalid parameters.
  DetectorCore(ros::NodeHandle nh, ros::NodeHandle private_nh);
  ~DetectorCore();

  void onImages(const sensor_msgs::Image::ConstPtr& depth, const sensor_msgs::CameraInfo::ConstPtr& depth_info,
                const sensor_msgs::Image::ConstPtr& color, const sensor_msgs::CameraInfo::ConstPtr& color_info);
  void onCloud(const sensor_msgs::PointCloud2::ConstPtr& cloud);

  DetectorNodeStats stats() const;
  const Config& config() const { return *config_; }
  /// The address of the last DetectionArray published (zero-copy check in nodelets).
  const void* lastPublished() const { return last_published_; }

 private:
  /// Converts the input (a bad message is counted and logged) and detects.
  void convertAndProcess(const std::function<Frame()>& convert);
  void process(Frame& frame);

  using Policy = message_filters::sync_policies::ApproximateTime<sensor_msgs::Image, sensor_msgs::CameraInfo,
                                                                 sensor_msgs::Image, sensor_msgs::CameraInfo>;
  std::unique_ptr<Config> config_;  ///< from the private parameters (configFromParameters)
  ros::NodeHandle nh_, pnh_;
  std::string sensor_id_;
  std::unique_ptr<detect::PeopleDetector> detector_;
  detect::GroundReport ground_report_;  ///< one warning on the first frame without ground
  std::string ground_frame_;            ///< ~ground_frame: the floor from tf (empty: estimated)
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  bool ground_tf_warned_ = false;
  /// ros.imu_topic: the accelerometer's samples (IMU frame) and that frame; gravity in the camera frame
  /// comes from tf when the frames differ.
  void onImu(const sensor_msgs::Imu::ConstPtr& imu);
  std::optional<Eigen::Vector3d> gravityAt(const Frame& frame);
  ros::Subscriber imu_sub_;
  std::unique_ptr<GravityFilter> gravity_;
  std::string imu_frame_;
  std::mutex imu_mutex_;
  bool imu_tf_warned_ = false;
  std::unique_ptr<pose::SkeletonEstimator> skeletons_;  ///< null: ~skeletons off
  message_filters::Subscriber<sensor_msgs::Image> depth_sub_, color_sub_;
  message_filters::Subscriber<sensor_msgs::CameraInfo> depth_info_sub_, color_info_sub_;
  std::unique_ptr<message_filters::Synchronizer<Policy>> sync_;
  ImageTopics topics_;
  ros::Subscriber cloud_sub_;
  ros::Publisher detections_pub_, debug_pub_;
  ros::Publisher detected_persons_pub_;  ///< ros.standard_messages: spencer_tracking_msgs/DetectedPersons
  std::int64_t next_index_ = 0;
  mutable std::mutex mutex_;
  DetectorNodeStats stats_;
  std::atomic<const void*> last_published_{nullptr};
};

}  // namespace rgbd_people::ros_adapter
