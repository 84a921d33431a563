// DetectorCore: images or an organized cloud -> PeopleDetector -> DetectionArray (+ debug image).
#include "rgbd_people_ros/detector_core.h"

#include <rgbd_people_msgs/DetectionArray.h>

#include <chrono>
#include <cstdio>

#include "rgbd_people/config/config.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/pose/person_mask.h"
#include "rgbd_people/viz/draw.h"
#include "rgbd_people_ros/frame_conversions.h"
#include "rgbd_people_ros/msg_conversions.h"
#include "rgbd_people_ros/params.h"
#include "rgbd_people_ros/standard_msgs.h"

#include <optional>

namespace rgbd_people::ros_adapter {

DetectorCore::DetectorCore(ros::NodeHandle nh, ros::NodeHandle private_nh)
    : config_(std::make_unique<Config>(configFromParameters(private_nh))), nh_(nh), pnh_(private_nh) {
  sensor_id_ = stringParameter(pnh_, "sensor_id", "");
  ground_frame_ = stringParameter(pnh_, "ground_frame", "");
  if (!ground_frame_.empty()) {
    tf_buffer_ = std::make_unique<tf2_ros::Buffer>(ros::Duration(30.0));
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_, nh_);
  }
  detector_ = std::make_unique<detect::PeopleDetector>(config_->detector, config_->ground);
  bool skeletons = false;
  pnh_.param("skeletons", skeletons, false);
  if (skeletons) skeletons_ = std::make_unique<pose::SkeletonEstimator>(config_->skeleton);
  const int q = config_->ros.queue_size;
  detections_pub_ = nh_.advertise<rgbd_people_msgs::DetectionArray>("detections", std::uint32_t(q));
  if (config_->ros.debug_image) debug_pub_ = nh_.advertise<sensor_msgs::Image>("debug_image", 1);
  if (!config_->ros.imu_topic.empty()) {
    gravity_ = std::make_unique<GravityFilter>(config_->ros.imu_window, config_->ros.imu_topic);
    if (!tf_buffer_) {
      tf_buffer_ = std::make_unique<tf2_ros::Buffer>(ros::Duration(30.0));
      tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_, nh_);
    }
    imu_sub_ = nh_.subscribe<sensor_msgs::Imu>(config_->ros.imu_topic, 200, &DetectorCore::onImu, this);
  }
  if (config_->ros.standard_messages)
    detected_persons_pub_ = nh_.advertise<spencer_tracking_msgs::DetectedPersons>("detected_persons", std::uint32_t(q));
  const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
  if (config_->ros.input == RosInput::Cloud) {
    cloud_sub_ = nh_.subscribe<sensor_msgs::PointCloud2>("points", std::uint32_t(q), &DetectorCore::onCloud, this, hints);
  } else {
    const std::uint32_t sq = std::uint32_t(config_->ros.sync_queue);
    depth_sub_.subscribe(nh_, "depth/image", sq, hints);
    depth_info_sub_.subscribe(nh_, "depth/camera_info", sq, hints);
    color_sub_.subscribe(nh_, "rgb/image", sq, hints);
    color_info_sub_.subscribe(nh_, "rgb/camera_info", sq, hints);
    topics_ = {depth_sub_.getTopic(), depth_info_sub_.getTopic(), color_sub_.getTopic(), color_info_sub_.getTopic()};
    sync_ = std::make_unique<message_filters::Synchronizer<Policy>>(Policy(sq), depth_sub_, depth_info_sub_, color_sub_, color_info_sub_);
    sync_->setMaxIntervalDuration(ros::Duration(config_->ros.sync_max_interval));
    sync_->registerCallback(boost::bind(&DetectorCore::onImages, this, boost::placeholders::_1, boost::placeholders::_2, boost::placeholders::_3, boost::placeholders::_4));
  }
  ROS_INFO_STREAM("rgbd_people detector: input " << enumName(config_->ros.input) << ", classifier "
                                                 << enumName(config_->detector.classifier));
}

DetectorCore::~DetectorCore() {
  const DetectorNodeStats s = stats();
  // stdout, not rosconsole: this runs after ros::shutdown(), when rosconsole prints nothing.
  std::printf("rgbd_people detector: %zu frames, %zu detections, %.2f ms per frame, %zu rejected\n", s.frames, s.detections,
              s.frames > 0 ? s.detect_ms_total / double(s.frames) : 0.0, s.errors);
}

DetectorNodeStats DetectorCore::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

void DetectorCore::onImages(const sensor_msgs::Image::ConstPtr& depth, const sensor_msgs::CameraInfo::ConstPtr& depth_info,
                            const sensor_msgs::Image::ConstPtr& color, const sensor_msgs::CameraInfo::ConstPtr& color_info) {
  convertAndProcess([&] { return frameFromImages(*depth, *depth_info, color.get(), color_info.get(), topics_); });
}

void DetectorCore::onCloud(const sensor_msgs::PointCloud2::ConstPtr& cloud) {
  convertAndProcess([&] { return frameFromCloud(*cloud, cloud_sub_.getTopic()); });
}

void DetectorCore::convertAndProcess(const std::function<Frame()>& convert) {
  Frame frame;
  try {
    frame = convert();
  } catch (const Error& e) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.errors;
    ROS_ERROR_STREAM_THROTTLE(2.0, "rgbd_people detector: " << e.what());
    return;
  }
  process(frame);
}

void DetectorCore::onImu(const sensor_msgs::Imu::ConstPtr& imu) {
  std::lock_guard<std::mutex> lock(imu_mutex_);
  imu_frame_ = imu->header.frame_id;
  const auto& a = imu->linear_acceleration;
  gravity_->add(toSeconds(imu->header.stamp), Eigen::Vector3d(a.x, a.y, a.z));
}

std::optional<Eigen::Vector3d> DetectorCore::gravityAt(const Frame& frame) {
  std::optional<Eigen::Vector3d> up;
  std::string imu_frame;
  {
    std::lock_guard<std::mutex> lock(imu_mutex_);
    up = gravity_->upAt(frame.stamp);
    gravity_->dropBefore(frame.stamp - 1.0);  // keep a second for frames that arrive late
    imu_frame = imu_frame_;
  }
  if (!up || imu_frame.empty() || imu_frame == frame.frame_id) return up;
  try {
    const geometry_msgs::TransformStamped t = tf_buffer_->lookupTransform(frame.frame_id, imu_frame, toRosTime(frame.stamp),
                                                                          ros::Duration(config_->ros.tf_timeout));
    return Pose(poseFromTransform(t.transform, "tf " + frame.frame_id + " <- " + imu_frame)).linear() * *up;
  } catch (const std::exception& e) {
    if (!imu_tf_warned_)
      ROS_WARN_STREAM("rgbd_people detector: no transform " << frame.frame_id << " <- " << imu_frame << " (" << e.what()
                                                            << "); the IMU's gravity is not used");
    imu_tf_warned_ = true;
    return std::nullopt;
  }
}

void DetectorCore::process(Frame& frame) {
  std::lock_guard<std::mutex> lock(mutex_);
  frame.index = next_index_++;
  if (gravity_) frame.up = gravityAt(frame);
  // ~ground_frame: the floor is that frame's z = 0 plane; in the camera frame its normal is the third
  // row of R (T_ground_camera = [R | t]) and its offset t_z (the camera's height above it).
  std::optional<GroundPlane> from_tf;
  if (!ground_frame_.empty()) {
    try {
      const geometry_msgs::TransformStamped t = tf_buffer_->lookupTransform(
          ground_frame_, frame.frame_id, toRosTime(frame.stamp), ros::Duration(config_->ros.tf_timeout));
      const Pose T = poseFromTransform(t.transform, "tf " + ground_frame_ + " <- " + frame.frame_id);
      const Eigen::Vector3d n = T.linear().row(2).transpose();
      from_tf = GroundPlane(n.x(), n.y(), n.z(), T.translation().z(), "tf " + ground_frame_);
    } catch (const std::exception& e) {
      if (!ground_tf_warned_)
        ROS_WARN_STREAM("rgbd_people detector: no transform " << ground_frame_ << " <- " << frame.frame_id << " ("
                                                              << e.what() << "); the ground is estimated instead");
      ground_tf_warned_ = true;
    }
  }
  detect::DetectionResult r;
  try {
    r = detector_->detect(frame, from_tf ? &*from_tf : nullptr);
  } catch (const Error& e) {
    ++stats_.errors;
    ROS_ERROR_STREAM_THROTTLE(2.0, "rgbd_people detector: " << e.what());
    return;
  }
  ++stats_.frames;
  if (const std::string w = ground_report_.add(r.ground, frame.index); !w.empty())
    ROS_WARN_STREAM("rgbd_people detector: " << w << " (ROS: the ~ground/camera_height parameter)");
  stats_.detections += r.frame.detections.size();
  stats_.detect_ms_total += r.profile.total_ms;
  const std::string sensor = sensor_id_.empty() ? frame.frame_id : sensor_id_;
  for (Detection& d : r.frame.detections) d.sensor_id = sensor;
  auto msg = boost::make_shared<rgbd_people_msgs::DetectionArray>(toMessage(r, frame, *config_, sensor));
  if (skeletons_ && r.ground.plane) {
    // One skeleton per detection, without temporal smoothing (no track ids here: the tracker's
    // ids come later, on another computer perhaps).
    std::vector<double> ms;
    const std::vector<std::optional<Skeleton>> s =
        pose::detectionSkeletons(frame, r.frame.detections, *r.ground.plane, *skeletons_, config_->skeleton, &ms);
    for (std::size_t k = 0; k < s.size(); ++k)
      if (s[k]) {
        msg->detections[k].skeleton.push_back(toMessage(*s[k]));
        ++stats_.skeletons;
      }
    for (double x : ms) stats_.skeleton_ms_total += x;
  }
  last_published_ = msg.get();
  // Published as a shared pointer to const: subscribers in the same process (nodelets) get this very
  // object, without serialisation.
  detections_pub_.publish(rgbd_people_msgs::DetectionArray::ConstPtr(msg));
  if (detected_persons_pub_ && detected_persons_pub_.getNumSubscribers() > 0)
    detected_persons_pub_.publish(boost::make_shared<spencer_tracking_msgs::DetectedPersons>(toDetectedPersons(*msg)));
  if (debug_pub_ && debug_pub_.getNumSubscribers() > 0 && frame.hasColor()) {
    cv::Mat image = frame.color.clone();
    drawDetections(image, r.frame);
    debug_pub_.publish(colorToImage(image, headerOf(frame)));
  }
}

}  // namespace rgbd_people::ros_adapter
