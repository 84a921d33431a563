// ROS 1 bags without ROS in the header (docs/ros.md, "Bags"): RGB-D frames read from a bag through
// the rosbag C++ API, and recordings written as bags (depth, colour, camera info, tf, odometry and the
// ground truth on its own topic). Built only with ROS installed (target rgbd_people_bag, macro
// RGBDP_HAVE_ROSBAG); without it openFrameSource() says so for a .bag path.
#pragma once
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "rgbd_people/core/frame.h"
#include "rgbd_people/io/options.h"
#include "rgbd_people/io/frame_source.h"
#include "rgbd_people/io/recording.h"

namespace rgbd_people {

/// Makes openFrameSource() open .bag files with openBagSource() (called once by programs that link
/// the bag support; idempotent).
void registerBagSupport();

/// One topic of a bag as `info` lists it.
struct BagTopic {
  std::string topic, type;
  std::string encoding;    ///< images: the first message's encoding, or a CompressedImage's format
  std::size_t messages = 0;
  std::string role;        ///< what the reader uses it as (depth, color, camera_info, ...); empty: unused
};

/// What the bag reader makes of a bag: every topic, the topics it reads (options.ros with those
/// found automatically, docs/ros-bags.md "Topics") and how the colour pairs with the depth.
struct BagLayout {
  std::vector<BagTopic> topics;
  RosOptions ros;                   ///< the topics read
  std::vector<std::string> picked;  ///< topics found automatically, one line each ("depth: /a (...)")
  std::size_t depth_frames = 0;     ///< depth images (or clouds)
  std::size_t paired_frames = 0;    ///< of those, with a colour image within ros.bag_max_pair_interval
  double median_gap = 0, max_gap = 0;  ///< |colour - depth| stamp gap to the nearest colour image, s (NaN: no colour)
};
/// Opens the bag as openBagSource does and returns its layout; throws Error(path, ...) likewise.
BagLayout inspectBag(const std::string& path, const RosOptions& ros);
/// The layout of a source opened by openBagSource (computed when it was opened), or null for any
/// other source.
const BagLayout* bagLayoutOf(const FrameSource& source);

/// Opens a bag as a seekable FrameSource. Topics come from options.ros (bag_depth_topic,
/// bag_color_topic, bag_camera_info_topic, or bag_points_topic for an organized PointCloud2;
/// bag_odometry_topic; tf for sensor poses); a default topic the bag lacks is replaced by the bag's
/// only topic of its kind (inspectBag). Images are sensor_msgs/Image (depth 16UC1 mm or 32FC1 m;
/// colour bgr8, rgb8, bgra8, rgba8, mono8) or sensor_msgs/CompressedImage (compressedDepth png;
/// jpeg / png colour). Each depth image becomes one frame, paired with the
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
