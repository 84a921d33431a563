// ROS 1 bags without ROS in the header (docs/ros.md, "Bags"): RGB-D frames read from a bag through
// the rosbag C++ API, and recordings written as bags (depth, colour, camera info, tf, odometry and the
// ground truth on its own topic). Built only with ROS installed (target rgbd_people_bag, macro
// RGBDP_HAVE_ROSBAG); without it openFrameSource() says so for a .bag path.
#pragma once
#include <memory>
#include <string>

#include "rgbd_people/core/frame.h"
#include "rgbd_people/io/options.h"
#include "rgbd_people/io/frame_source.h"
#include "rgbd_people/io/recording.h"

namespace rgbd_people {

/// Makes openFrameSource() open .bag files with openBagSource() (called once by programs that link
/// the bag support; idempotent).
void registerBagSupport();

/// Opens a bag as a seekable FrameSource. Topics come from options.ros (bag_depth_topic,
/// bag_color_topic, bag_camera_info_topic, or bag_points_topic for an organized PointCloud2;
/// bag_odometry_topic; tf for sensor poses). Each depth image becomes one frame, paired with the
/// colour image nearest in time (within ros.bag_max_pair_interval) and the latest camera info;
/// Frame::stamp is the depth header stamp, Frame::frame_id its header frame. Frame::sensor_pose is
/// the tf transform world_frame <- camera frame at that stamp when the bag's /tf or /tf_static hold
/// it; Frame::odometry the latest odometry message at or before it. Throws Error("<path>: ...")
/// for a missing or unreadable bag, a missing topic (the message lists the bag's topics), an
/// unsupported image encoding or a camera info with zero intrinsics.
std::unique_ptr<FrameSource> openBagSource(const std::string& path, const SourceOptions& options);

/// Ground truth stored in a bag by BagWriter (topic options.ros.bag_truth_topic), one FrameTruth per
/// frame with a truth message, keyed by index. Empty when the bag has none.
std::vector<FrameTruth> readBagTruth(const std::string& path, const RosOptions& ros);

/// Writes frames as a ROS bag: depth (32FC1, metres, NaN where missing), colour (bgr8), the camera
/// info, tf (world_frame -> camera when Frame::sensor_pose is set; odom -> base when odometry is
/// set), nav_msgs/Odometry, and rgbd_people_msgs/GroundTruth when given. Writes to "<path>.tmp-<pid>"
/// and renames on close(), so an existing bag is never left half-written. Throws Error("<path>: ...").
class BagWriter {
 public:
  BagWriter(std::string path, RosOptions ros);
  ~BagWriter();  ///< an unclosed writer removes its temporary file
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;
  void write(const Frame& frame, const FrameTruth* truth = nullptr);
  void close();
  std::size_t framesWritten() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rgbd_people
