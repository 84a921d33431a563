// Options of the I/O layer: the readers' defaults (Kinect v1 intrinsics, depth scale, disparity
// model) and the ROS adapters' frames, topics and queues (the bag reader uses them too).
//
// Each options struct carries its defaults in its member initialisers, next to a comment naming the
// thesis section or table they come from, and lists its members once more in `visit()` with a dotted
// key, a unit, a one-line description and the source; that list drives YAML config files, --set,
// ROS parameters, `rgbd-people config dump` and docs/parameters.md (config/config.h). `validate()`
// throws Error("<section>", "<key>: <problem and allowed range>").
#pragma once

#include <optional>
#include <string>

#include "rgbd_people/core/intrinsics.h"
#include "rgbd_people/core/option_value.h"

namespace rgbd_people {

/// Defaults of the I/O layer (readers and writers). Members in the order of docs/parameters.md.
struct IoOptions {
  // Kinect v1 factory intrinsics at VGA (thesis 2.4.1; PCL's people test uses the same values).
  double kinect_fx = Intrinsics::kKinectFx;
  double kinect_fy = Intrinsics::kKinectFy;
  double kinect_cx = Intrinsics::kKinectCx;
  double kinect_cy = Intrinsics::kKinectCy;
  int kinect_width = Intrinsics::kKinectWidth;
  int kinect_height = Intrinsics::kKinectHeight;
  /// Metres per unit of a 16-bit depth image (OpenNI / TUM-style millimetre PNG or TIFF).
  double depth_scale = 0.001;
  /// Nominal frame period of a sequence with no time stamps (Kinect v1 runs at 30 Hz, thesis 2.4.1).
  double default_frame_period = 1.0 / 30.0;
  /// Kinect v1 raw 11-bit disparity to depth: z = 1 / (a * raw + b) (Freiburg RGB-D People dataset,
  /// thesis Table 3.9 data; see ../shared/data/freiburg-rgbd-people/SOURCE.md).
  double disparity_a = -0.0030711016;
  double disparity_b = 3.3309495161;
  /// Raw disparity value that marks a missing measurement (Kinect v1: 2047).
  int disparity_invalid = 2047;

  template <class V>
  void visit(V& v) {
    v("kinect_fx", kinect_fx, "px", "default focal length x for sources without intrinsics", "thesis 2.4.1, Kinect v1");
    v("kinect_fy", kinect_fy, "px", "default focal length y", "thesis 2.4.1, Kinect v1");
    v("kinect_cx", kinect_cx, "px", "default principal point x", "Kinect v1 (PCL people test)");
    v("kinect_cy", kinect_cy, "px", "default principal point y", "Kinect v1 (PCL people test)");
    v("kinect_width", kinect_width, "px", "default image width", "thesis 2.4.1 (640x480)");
    v("kinect_height", kinect_height, "px", "default image height", "thesis 2.4.1 (640x480)");
    v("depth_scale", depth_scale, "m/unit", "metres per unit of 16-bit depth images", "OpenNI / TUM RGB-D convention (mm)");
    v("default_frame_period", default_frame_period, "s", "frame period assumed when a source has no time stamps", "thesis 2.4.1 (30 Hz)");
    v("disparity_a", disparity_a, "1/(m*unit)", "Kinect v1 disparity to depth z = 1/(a*raw+b): a", "Freiburg RGB-D People (thesis Table 3.9 data)");
    v("disparity_b", disparity_b, "1/m", "Kinect v1 disparity to depth: b", "Freiburg RGB-D People (thesis Table 3.9 data)");
    v("disparity_invalid", disparity_invalid, "raw", "raw disparity value meaning no measurement", "Kinect v1 (2047)");
  }
  /// Throws Error("io", "<key>: ...") for a value out of range (the Kinect intrinsics, the depth
  /// scale, the frame period, the disparity model). Defined in src/io/options.cpp.
  void validate() const;
};

/// What the ROS detector node subscribes to (RosOptions::input).
enum class RosInput {
  Images,  ///< "images": registered depth + colour + camera info, approximate-time synchronised
  Cloud,   ///< "cloud": an organized XYZRGB sensor_msgs/PointCloud2
};
template <>
struct EnumNames<RosInput> {
  static constexpr std::pair<RosInput, const char*> values[] = {{RosInput::Images, "images"}, {RosInput::Cloud, "cloud"}};
};

/// ROS 1 adapters (ros/, docs/ros.md): tf frames, topic synchronisation, markers and the bag reader's
/// topics. Only the ROS nodes and the bag reader use them; the algorithms never see ROS.
struct RosOptions {
  /// World frame of tracks and markers (REP-105: a fixed frame such as "world", "map" or "odom").
  std::string world_frame = "world";
  /// Robot frames for the bag writer's odometry (REP-105).
  std::string odom_frame = "odom";
  std::string base_frame = "base_link";
  /// Tracker node: without a tf from the detection's camera frame to world_frame, use the detector's
  /// ground plane as the world (a static camera; thesis 3.3.2), as tracker.world_frame "ground" does.
  bool fallback_to_ground = true;
  /// Longest wait for a transform at a message's stamp, s.
  double tf_timeout = 0.1;
  /// Tracker node: detection arrays held for time-stamp ordering (tracker.max_delay) are released
  /// when no array has arrived for this long (wall clock, s): the end of a bag, every camera stopped.
  double idle_flush = 0.5;
  /// Detector node: input "images" (registered depth + colour + camera info, approximate-time
  /// synchronised) or "cloud" (an organized XYZRGB PointCloud2).
  RosInput input = RosInput::Images;
  /// Approximate-time synchroniser queue (messages per topic) and largest stamp spread of a set, s.
  int sync_queue = 10;
  double sync_max_interval = 0.05;
  /// Subscriber / publisher queue sizes (messages).
  int queue_size = 5;
  /// Detector node: also publish the colour image with the detections drawn (debug_image).
  bool debug_image = false;
  /// Tracker node: rviz markers (boxes, ids, trajectories) and how many positions a trajectory keeps.
  bool markers = true;
  int trajectory_length = 100;
  /// Tracker node: also publish the standard people messages (people_msgs People and
  /// PositionMeasurementArray, spencer_tracking_msgs TrackedPersons, vision_msgs Detection3DArray);
  /// detector node: spencer_tracking_msgs DetectedPersons (docs/ros.md, "Standard people messages").
  bool standard_messages = true;
  /// Detector node: a sensor_msgs/Imu topic whose accelerometer gives the up direction (gravity,
  /// issue 27; empty: none). Bags: the Imu topic read (empty: the bag's only Imu topic, if any).
  std::string imu_topic = "";
  std::string bag_imu_topic = "";
  /// Accelerometer samples averaged for a frame's up direction: those within this many seconds
  /// before its stamp (a robot's vibration and braking average out; project choice).
  double imu_window = 0.2;
  /// Bag reader (`rgbd-people track x.bag`) and writer (`simulate --format bag`): topics, KTP-era
  /// openni_launch names (thesis B.1.2 KTP bags: RGB, registered depth, odometry, tf).
  std::string bag_depth_topic = "/camera/depth_registered/image_raw";
  std::string bag_color_topic = "/camera/rgb/image_color";
  std::string bag_camera_info_topic = "/camera/rgb/camera_info";
  /// An organized sensor_msgs/PointCloud2 topic read instead of depth + colour when not empty.
  std::string bag_points_topic = "";
  std::string bag_odometry_topic = "/odom";
  std::string bag_truth_topic = "/rgbd_people/ground_truth";
  /// Largest stamp difference between a depth image and the colour image paired with it, s
  /// (issue 27: robots record colour up to 0.2 s after the depth; the nearest colour is taken).
  double bag_max_pair_interval = 0.25;
  /// Bag writer only: how depth and colour are written (what robots record): depth 32FC1 (metres),
  /// 16UC1 (millimetres) or compressedDepth (16UC1 PNG on <depth topic>/compressedDepth); colour
  /// bgr8, or jpeg / png on <colour topic>/compressed. Colour stamped this much after the depth (s),
  /// and tf written or not.
  std::string bag_depth_format = "32FC1";
  std::string bag_color_format = "bgr8";
  double bag_color_delay = 0.0;
  bool bag_write_tf = true;

  template <class V>
  void visit(V& v) {
    v("world_frame", world_frame, "-", "tf frame of tracks and markers", "REP-105 (fixed frame)");
    v("odom_frame", odom_frame, "-", "odometry frame written into bags", "REP-105");
    v("base_frame", base_frame, "-", "robot base frame written into bags", "REP-105");
    v("fallback_to_ground", fallback_to_ground, "-", "without a tf to world_frame, use the detector's ground plane", "thesis 3.3.2 (static camera)");
    v("tf_timeout", tf_timeout, "s", "longest wait for a transform at a message's stamp", "project choice");
    v("idle_flush", idle_flush, "s", "tracker node releases held detections after this long without input", "project choice (> a loaded detector's frame time)");
    v("input", input, "-", "detector node input: images (depth + colour + camera info) or cloud (PointCloud2)", "thesis 3.8 (any driver)");
    v("sync_queue", sync_queue, "msgs", "approximate-time synchroniser queue per topic", "project choice (message_filters default scale)");
    v("sync_max_interval", sync_max_interval, "s", "largest stamp spread of a synchronised set", "project choice (Kinect registration: < 1 frame)");
    v("queue_size", queue_size, "msgs", "subscriber and publisher queue sizes", "project choice");
    v("debug_image", debug_image, "-", "detector node publishes the colour image with its detections", "project choice");
    v("markers", markers, "-", "tracker node publishes rviz markers", "project choice");
    v("trajectory_length", trajectory_length, "positions", "positions kept per track trajectory marker", "project choice");
    v("standard_messages", standard_messages, "-", "also publish people_msgs, spencer_tracking_msgs and vision_msgs people messages", "issue 27 (what ROS tools consume)");
    v("imu_topic", imu_topic, "-", "detector node: sensor_msgs/Imu topic giving the up direction (empty: none)", "issue 27 (gravity)");
    v("bag_imu_topic", bag_imu_topic, "-", "sensor_msgs/Imu topic read from bags (empty: the bag's only one)", "issue 27 (gravity)");
    v("imu_window", imu_window, "s", "accelerometer samples averaged before each frame", "project choice (vibration averages out)");
    v("bag_depth_topic", bag_depth_topic, "-", "depth image topic read from / written to bags", "KTP-era openni_launch names (thesis B.1.2)");
    v("bag_color_topic", bag_color_topic, "-", "colour image topic in bags", "KTP-era openni_launch names (thesis B.1.2)");
    v("bag_camera_info_topic", bag_camera_info_topic, "-", "camera info topic in bags", "KTP-era openni_launch names (thesis B.1.2)");
    v("bag_points_topic", bag_points_topic, "-", "organized PointCloud2 topic read instead of images when set", "project choice");
    v("bag_odometry_topic", bag_odometry_topic, "-", "nav_msgs/Odometry topic in bags", "thesis B.1.2 (KTP robot odometry)");
    v("bag_truth_topic", bag_truth_topic, "-", "ground-truth topic written by the simulator", "project choice");
    v("bag_max_pair_interval", bag_max_pair_interval, "s", "largest depth-colour stamp difference when pairing bag images (the nearest is taken)", "issue 27 (robots' colour up to 0.2 s late)");
    v("bag_depth_format", bag_depth_format, "-", "bag writer: depth as 32FC1, 16UC1 or compressedDepth", "ROS image_transport formats");
    v("bag_color_format", bag_color_format, "-", "bag writer: colour as bgr8, jpeg or png (compressed)", "ROS image_transport formats");
    v("bag_color_delay", bag_color_delay, "s", "bag writer: colour stamped this much after the depth", "issue 27 (a robot's bag: 0.2 s)");
    v("bag_write_tf", bag_write_tf, "-", "bag writer: write /tf (sensor pose, odometry)", "project choice");
  }

  /// Throws Error("ros", "<key>: ...") for an invalid value (defined in src/io/ros_options.cpp).
  void validate() const;
};

/// Options shared by the file readers.
struct SourceOptions {
  IoOptions io;                      ///< defaults (Kinect intrinsics, depth scale, disparity model)
  std::optional<Intrinsics> intrinsics;  ///< overrides the file's / the default intrinsics
  /// `intrinsics` were given without an image size (the CLI's `--intrinsics fx,fy,cx,cy`): they are
  /// the images' own at whatever size the images have, never rescaled (their width and height are
  /// replaced by each image's).
  bool intrinsics_any_size = false;
  std::string intrinsics_file;       ///< YAML intrinsics file for image pairs (see docs/formats-images.md)
  std::string associations_file;     ///< TUM RGB-D associations file for image pairs
  bool rotate90 = false;             ///< disparity PGM: undo the Freiburg sensors' 90 degree mounting
  RosOptions ros;                    ///< ROS bags: topics and frames (io/bag.h)
};

/// The Kinect v1 intrinsics of the configuration (io.kinect_*): what readers use for sources without
/// intrinsics. Throws Error("io.kinect_* parameters", ...) when they are invalid.
Intrinsics kinectIntrinsics(const IoOptions& io);

}  // namespace rgbd_people
