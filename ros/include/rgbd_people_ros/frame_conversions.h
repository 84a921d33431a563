// Conversions between ROS 1 messages and rgbd_people types (docs/ros-bags.md, "Encodings"): images,
// camera info, organized point clouds, transforms and poses. Message types only, no node handles, so
// the bag reader/writer (ros/src/bag) and the nodes share them. Every conversion of bad input throws
// rgbd_people::Error("<topic>: <problem>") with one line naming the topic and the problem.
#pragma once

#include <geometry_msgs/Point.h>
#include <geometry_msgs/Pose.h>
#include <geometry_msgs/Transform.h>
#include <geometry_msgs/TransformStamped.h>
#include <ros/time.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Header.h>

#include <rgbd_people_msgs/GroundTruth.h>

#include <optional>
#include <string>

#include "rgbd_people/core/frame.h"
#include "rgbd_people/core/intrinsics.h"
#include "rgbd_people/io/recording.h"

namespace rgbd_people::ros_adapter {

// ---- time -------------------------------------------------------------------------------------------

/// Seconds of a ROS time (sec + nsec * 1e-9).
double toSeconds(const ros::Time& time);
/// ROS time of `seconds` (rounded to the nanosecond). Throws Error(source, ...) for a negative,
/// non-finite or out-of-range (beyond 2^32 s) time.
ros::Time toRosTime(double seconds, const std::string& source = "stamp");
/// Header of a frame's messages: stamp = Frame::stamp, frame_id = Frame::frame_id, seq = index.
std_msgs::Header headerOf(const Frame& frame);

// ---- messages -> frames -----------------------------------------------------------------------------

/// Pinhole intrinsics from a CameraInfo's K matrix (fx = K[0], cx = K[2], fy = K[4], cy = K[5]).
/// When image_width/height are given (> 0) the result is for that image: a camera info with size 0
/// takes the image's size, one of another size with the same aspect ratio is rescaled (a registered
/// depth image at a lower resolution than the colour camera's info); a different aspect ratio is an
/// error. Throws Error(topic, ...) for zero, negative or non-finite intrinsics.
Intrinsics intrinsicsFromCameraInfo(const sensor_msgs::CameraInfo& info, const std::string& topic,
                                    int image_width = 0, int image_height = 0);

/// Depth image in metres (CV_32FC1, NaN where missing) from encoding 16UC1 / mono16 (millimetres,
/// 0 = missing) or 32FC1 (metres; 0, negative, NaN and +-Inf = missing). Byte order from
/// is_bigendian. Throws Error(topic, ...) for another encoding, a zero size, a step shorter than a
/// row or data shorter than step x height (truncated).
cv::Mat depthFromImage(const sensor_msgs::Image& image, const std::string& topic);
/// Colour image as CV_8UC3 BGR from bgr8, rgb8, bgra8, rgba8 or mono8. Errors as depthFromImage.
cv::Mat colorFromImage(const sensor_msgs::Image& image, const std::string& topic);

/// A raw image from a sensor_msgs/CompressedImage as image_transport writes them: `compressed`
/// colour (format "jpeg", "png", "bgr8; jpeg compressed bgr8", ...) decoded to bgr8, and
/// `compressedDepth` depth (format "16UC1; compressedDepth png": 16UC1 millimetres; "32FC1;
/// compressedDepth png": the inverse-depth quantisation of compressed_depth_image_transport, depth =
/// A / (q - B) with A, B from the 12-byte header, q = 0 missing) decoded to 16UC1 / 32FC1. Throws
/// Error(topic, ...) for RVL depth, a truncated header, data that does not decode, or a decoded
/// image of the wrong type.
sensor_msgs::Image imageFromCompressed(const sensor_msgs::CompressedImage& image, const std::string& topic);
/// True when a CompressedImage format is compressed depth ("...compressedDepth...").
bool isCompressedDepth(const std::string& format);

/// Topic names used in the error messages of frameFromImages().
struct ImageTopics {
  std::string depth = "depth";
  std::string depth_info = "depth camera_info";
  std::string color = "color";
  std::string color_info = "color camera_info";
};

/// One frame from a depth image and its camera info, optionally with a colour image (registered to
/// the depth image, any resolution of the same aspect ratio) and its camera info. Without a colour
/// camera info the colour intrinsics are the depth intrinsics rescaled to the colour size. Frame::stamp
/// and frame_id come from the depth header (frame_id kept at its default when the header's is empty);
/// Frame::source is the depth topic; index, sensor_pose and odometry stay unset. The result passes
/// Frame::validate().
Frame frameFromImages(const sensor_msgs::Image& depth, const sensor_msgs::CameraInfo& depth_info,
                      const sensor_msgs::Image* color = nullptr, const sensor_msgs::CameraInfo* color_info = nullptr,
                      const ImageTopics& topics = {});

/// One frame from an organized PointCloud2 (height > 1) with float32 fields x, y, z and optionally rgb
/// or rgba (PCL packing: the 32-bit value 0xAARRGGBB). Frame::points holds x, y, z (NaN where any
/// is non-finite), Frame::depth the z channel (NaN where z <= 0), Frame::color the colours (when
/// present), both intrinsics estimated from the points (estimateIntrinsicsFromPoints); when fewer than
/// 100 points are valid or no pinhole fits, `fallback` (rescaled to the cloud size) is used, or
/// without one an Error is thrown. Throws Error(topic, ...) for an unorganized cloud, missing or
/// non-float32 x/y/z, fields outside point_step, or data shorter than row_step x height.
Frame frameFromCloud(const sensor_msgs::PointCloud2& cloud, const std::string& topic,
                     const std::optional<Intrinsics>& fallback = std::nullopt);

// ---- frames -> messages -----------------------------------------------------------------------------

/// 32FC1 image (metres, NaN kept) from a CV_32FC1 depth image; little-endian, step = 4 x width.
sensor_msgs::Image depthToImage(const cv::Mat& depth, const std_msgs::Header& header);
/// bgr8 image from a CV_8UC3 BGR image; step = 3 x width.
sensor_msgs::Image colorToImage(const cv::Mat& bgr, const std_msgs::Header& header);
/// 16UC1 image (millimetres, 0 where missing or beyond 65.535 m) from a CV_32FC1 depth image in metres.
sensor_msgs::Image depthToImage16(const cv::Mat& depth, const std_msgs::Header& header);
/// "16UC1; compressedDepth png" of a CV_32FC1 depth image in metres (millimetres, lossless at 1 mm),
/// as compressed_depth_image_transport writes it (12-byte header, then the PNG).
sensor_msgs::CompressedImage depthToCompressed(const cv::Mat& depth, const std_msgs::Header& header);
/// "bgr8; jpeg compressed bgr8" (quality 90) or "bgr8; png compressed bgr8" of a CV_8UC3 BGR image;
/// `codec` is "jpeg" or "png".
sensor_msgs::CompressedImage colorToCompressed(const cv::Mat& bgr, const std_msgs::Header& header,
                                               const std::string& codec);
/// CameraInfo with K and P from the intrinsics, R = identity, plumb_bob with D = 0 (no distortion).
sensor_msgs::CameraInfo cameraInfoFromIntrinsics(const Intrinsics& k, const std_msgs::Header& header);
/// Organized PointCloud2 (x, y, z, rgb float32, point_step 16, is_dense false) of a frame: from
/// Frame::points, else back-projected from Frame::depth. Colour from Frame::color, resized (area
/// interpolation) to the cloud's size when it differs; rgb = 0 without colour. Throws Error(source)
/// for a frame with neither points nor depth.
sensor_msgs::PointCloud2 cloudFromFrame(const Frame& frame, const std_msgs::Header& header);

// ---- transforms ---------------------------------------------------------------------------------------

geometry_msgs::Transform transformFromPose(const Pose& pose);
/// A tf transform `parent` -> `child` (T_parent_child = pose) at `stamp`, as /tf carries it.
geometry_msgs::TransformStamped stampedTransform(const ros::Time& stamp, const std::string& parent, const std::string& child,
                                                 const Pose& pose);
geometry_msgs::Pose poseMsgFromPose(const Pose& pose);
/// The rigid transform of a message; the quaternion is normalised. Throws Error(source, ...) for
/// non-finite values or a zero quaternion.
Pose poseFromTransform(const geometry_msgs::Transform& transform, const std::string& source = "transform");
Pose poseFromPoseMsg(const geometry_msgs::Pose& pose, const std::string& source = "pose");
geometry_msgs::Point pointMsg(const Eigen::Vector3d& p);
Eigen::Vector3d vectorFromPoint(const geometry_msgs::Point& p);

// ---- ground truth (rgbd_people_msgs/GroundTruth, docs/ros-bags.md) ------------------------------------

/// The truth of one frame as a message: header stamp = truth.stamp, frame_id = world_frame,
/// frame_index = truth.index; per person everything but the skeletons and the mask/label images.
rgbd_people_msgs::GroundTruth truthToMessage(const FrameTruth& truth, const std::string& world_frame);
/// The inverse (skeletons, person_mask and part_labels empty).
FrameTruth truthFromMessage(const rgbd_people_msgs::GroundTruth& msg);

}  // namespace rgbd_people::ros_adapter
