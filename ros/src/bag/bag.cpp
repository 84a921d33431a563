// ROS 1 bags (rgbd_people/io/bag.h, docs/ros-bags.md): a seekable FrameSource over a bag through the
// rosbag C++ API, the ground truth stored in one, and a writer of frames as a bag.
#include "rgbd_people/io/bag.h"

#include <nav_msgs/Odometry.h>
#include <sensor_msgs/Imu.h>
#include <rgbd_people_msgs/GroundTruth.h>
#include <rosbag/bag.h>
#include <rosbag/exceptions.h>
#include <rosbag/view.h>
#include <tf2/buffer_core.h>
#include <tf2/exceptions.h>
#include <tf2_msgs/TFMessage.h>
#include <unistd.h>

#include <boost/make_shared.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <mutex>

#include "rgbd_people/core/error.h"
#include "rgbd_people/core/gravity.h"
#include "rgbd_people_ros/frame_conversions.h"

namespace rgbd_people {
namespace ra = ros_adapter;
namespace fs = std::filesystem;

namespace {

void initRosTime() {
  static std::once_flag once;
  std::call_once(once, [] { ros::Time::init(); });
}

/// The first line of an exception text (rosbag's messages may hold several).
std::string firstLine(const std::string& text) {
  const std::string line = text.substr(0, text.find('\n'));
  return line.empty() ? std::string("unknown error") : line;
}

/// An image topic without its image_transport suffix: ".../image_raw/compressedDepth" -> ".../image_raw".
std::string transportBase(const std::string& topic) {
  for (const std::string suffix : {"/compressedDepth", "/compressed"})
    if (topic.size() > suffix.size() && topic.compare(topic.size() - suffix.size(), suffix.size(), suffix) == 0)
      return topic.substr(0, topic.size() - suffix.size());
  return topic;
}

/// "/camera/depth_registered/image_raw" (or its /compressedDepth) -> "/camera/depth_registered/camera_info".
std::string siblingCameraInfo(const std::string& image_topic) {
  const std::string base = transportBase(image_topic);
  const std::size_t slash = base.rfind('/');
  return (slash == std::string::npos ? std::string() : base.substr(0, slash)) + "/camera_info";
}

constexpr const char* kImageType = "sensor_msgs/Image";
constexpr const char* kCompressedType = "sensor_msgs/CompressedImage";
constexpr const char* kInfoType = "sensor_msgs/CameraInfo";
constexpr const char* kCloudType = "sensor_msgs/PointCloud2";
constexpr const char* kOdomType = "nav_msgs/Odometry";
constexpr const char* kTfType = "tf2_msgs/TFMessage";
constexpr const char* kTruthType = "rgbd_people_msgs/GroundTruth";
constexpr const char* kImuType = "sensor_msgs/Imu";
/// The writer's IMU topic when ros.bag_imu_topic is empty.
constexpr const char* kDefaultImuTopic = "/imu";

void openBag(rosbag::Bag& bag, const std::string& path) {
  initRosTime();
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(path, "no such file");
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const ros::Exception& e) {
    throw Error(path, "not a readable ROS bag (" + firstLine(e.what()) + ")");
  }
}

/// topic -> message type of every connection of the bag.
std::map<std::string, std::string> topicTypes(const rosbag::Bag& bag) {
  std::map<std::string, std::string> types;
  rosbag::View all(bag);
  for (const rosbag::ConnectionInfo* c : all.getConnections()) types.emplace(c->topic, c->datatype);
  return types;
}

std::string topicList(const std::map<std::string, std::string>& types) {
  if (types.empty()) return "no topics";
  std::string list;
  for (const auto& [topic, type] : types) list += (list.empty() ? "" : ", ") + topic + " (" + type + ")";
  return list;
}

/// Throws unless the bag holds `topic` with messages of `type`; `option` names the setting.
void requireTopic(const std::map<std::string, std::string>& types, const std::string& topic, const char* type,
                  const std::string& option, const std::string& path) {
  const auto it = types.find(topic);
  if (it == types.end())
    throw Error(path, "no topic '" + topic + "' (" + option + "); the bag holds " + topicList(types));
  if (it->second != type) throw Error(path, "topic " + topic + " holds " + it->second + ", expected " + type);
}

bool hasTopic(const std::map<std::string, std::string>& types, const std::string& topic, const char* type) {
  const auto it = types.find(topic);
  return it != types.end() && it->second == type;
}

/// The header stamp of a message that starts with a std_msgs/Header, read from its serialized bytes
/// (seq, sec, nsec little-endian) without deserializing the payload.
double headerStamp(const rosbag::MessageInstance& m, std::vector<std::uint8_t>& buffer, const std::string& path) {
  try {
    buffer.resize(m.size());
    ros::serialization::OStream stream(buffer.data(), static_cast<std::uint32_t>(buffer.size()));
    m.write(stream);
  } catch (const ros::Exception& e) {
    throw Error(path, "cannot read a message on " + m.getTopic() + " (" + firstLine(e.what()) + ")");
  }
  if (buffer.size() < 12) throw Error(path, "a message on " + m.getTopic() + " is too short for a header");
  std::uint32_t sec = 0, nsec = 0;
  for (int i = 0; i < 4; ++i) {
    sec |= std::uint32_t{buffer[4 + i]} << (8 * i);
    nsec |= std::uint32_t{buffer[8 + i]} << (8 * i);
  }
  return ra::toSeconds(ros::Time(sec, nsec));
}

template <class T>
boost::shared_ptr<T> load(const rosbag::MessageInstance& m, const std::string& path) {
  boost::shared_ptr<T> msg;
  try {
    msg = m.instantiate<T>();
  } catch (const ros::Exception& e) {
    throw Error(path, "cannot read a message on " + m.getTopic() + " (" + firstLine(e.what()) + ")");
  }
  if (!msg)
    throw Error(path, "a message on " + m.getTopic() + " is a " + m.getDataType() + ", expected " +
                          ros::message_traits::DataType<T>::value());
  return msg;
}

/// Throws unless the bag holds `topic` as sensor_msgs/Image or sensor_msgs/CompressedImage.
void requireImageTopic(const std::map<std::string, std::string>& types, const std::string& topic, const char* option,
                       const std::string& path) {
  const auto it = types.find(topic);
  if (it == types.end()) requireTopic(types, topic, kImageType, option, path);  // the error listing the topics
  if (it->second != kImageType && it->second != kCompressedType)
    throw Error(path, "topic " + topic + " holds " + it->second + ", expected sensor_msgs/Image or sensor_msgs/CompressedImage");
}

/// A raw image from an Image or a CompressedImage message (decompressed).
boost::shared_ptr<sensor_msgs::Image> loadImage(const rosbag::MessageInstance& m, const std::string& path) {
  if (m.getDataType() == kCompressedType) {
    const auto c = load<sensor_msgs::CompressedImage>(m, path);
    return boost::make_shared<sensor_msgs::Image>(ra::imageFromCompressed(*c, m.getTopic()));
  }
  return load<sensor_msgs::Image>(m, path);
}

enum class ImageRole { None, Depth, Color };

ImageRole imageRole(const BagTopic& t) {
  if (t.type == kCompressedType) return ra::isCompressedDepth(t.encoding) ? ImageRole::Depth : ImageRole::Color;
  if (t.type != kImageType) return ImageRole::None;
  const std::string& e = t.encoding;
  if (e == "16UC1" || e == "mono16" || e == "32FC1") return ImageRole::Depth;
  if (e == "bgr8" || e == "rgb8" || e == "bgra8" || e == "rgba8" || e == "mono8" || e == "8UC1") return ImageRole::Color;
  return ImageRole::None;
}

/// Every topic with its type, message count and (images) the first message's encoding or format.
std::vector<BagTopic> listTopics(rosbag::Bag& bag, const std::string& path) {
  std::map<std::string, BagTopic> by;
  rosbag::View all(bag);
  for (const rosbag::ConnectionInfo* c : all.getConnections()) {
    BagTopic& t = by[c->topic];
    t.topic = c->topic;
    t.type = c->datatype;
  }
  std::vector<BagTopic> out;
  for (auto& [name, t] : by) {
    rosbag::View v(bag, rosbag::TopicQuery(name));
    t.messages = v.size();
    if (t.type == kImageType || t.type == kCompressedType)
      for (const rosbag::MessageInstance& m : v) {
        if (t.type == kImageType) t.encoding = load<sensor_msgs::Image>(m, path)->encoding;
        else t.encoding = load<sensor_msgs::CompressedImage>(m, path)->format;
        break;
      }
    out.push_back(t);
  }
  return out;
}

/// The reader's topics (docs/ros-bags.md, "Topics"): a topic the bag holds, or one the user named,
/// stays; a default the bag lacks is replaced by the bag's only topic of that kind (an image_transport
/// raw topic and its compressed one are the same stream: the raw one is taken). Several: Error naming
/// them and the option. No colour topic at all: depth only.
RosOptions resolveTopics(const std::vector<BagTopic>& topics, RosOptions ros, const std::string& path,
                         std::vector<std::string>& picked) {
  const RosOptions defaults;
  auto has = [&](const std::string& name) {
    return std::any_of(topics.begin(), topics.end(), [&](const BagTopic& t) { return t.topic == name; });
  };
  auto pick = [&](std::string& field, const std::string& fallback, ImageRole role, const std::string& kind,
                  const std::string& key) {
    if (field.empty() || has(field) || field != fallback) return;
    std::map<std::string, std::vector<const BagTopic*>> groups;  // by transport base
    for (const BagTopic& t : topics)
      if (imageRole(t) == role) groups[transportBase(t.topic)].push_back(&t);
    if (groups.empty()) {
      if (role == ImageRole::Color) {
        field.clear();
        picked.push_back("color: none (the bag has no colour image topic): depth only");
      }
      return;
    }
    if (groups.size() > 1) {
      std::string list;
      for (const auto& [base, g] : groups)
        for (const BagTopic* t : g) list += (list.empty() ? "" : ", ") + t->topic;
      throw Error(path, "several " + kind + " image topics (" + list + "): choose one with --topics " + key + "=TOPIC");
    }
    const std::vector<const BagTopic*>& g = groups.begin()->second;
    const BagTopic* best = g.front();
    for (const BagTopic* t : g)
      if (t->type == kImageType) best = t;
    field = best->topic;
    picked.push_back(kind + ": " + field + " (" + best->encoding + "; the bag's only " + kind + " image topic)");
  };
  if (ros.bag_points_topic.empty()) pick(ros.bag_depth_topic, defaults.bag_depth_topic, ImageRole::Depth, "depth", "depth");
  pick(ros.bag_color_topic, defaults.bag_color_topic, ImageRole::Color, "color", "color");
  std::string& info = ros.bag_camera_info_topic;
  if (!info.empty() && !has(info) && info == defaults.bag_camera_info_topic) {
    std::vector<std::string> infos;
    for (const BagTopic& t : topics)
      if (t.type == kInfoType) infos.push_back(t.topic);
    const std::string beside_color = ros.bag_color_topic.empty() ? "" : siblingCameraInfo(ros.bag_color_topic);
    const std::string beside_depth = siblingCameraInfo(ros.bag_depth_topic);
    std::string chosen;
    if (!beside_color.empty() && has(beside_color)) chosen = beside_color;
    else if (has(beside_depth)) chosen = beside_depth;
    else if (infos.size() == 1) chosen = infos.front();
    else if (infos.size() > 1) {
      std::string list;
      for (const std::string& t : infos) list += (list.empty() ? "" : ", ") + t;
      throw Error(path, "several camera_info topics (" + list + "), none beside the images: choose one with --topics camera_info=TOPIC");
    }
    if (!chosen.empty()) {
      info = chosen;
      picked.push_back("camera_info: " + info + (chosen == beside_color || chosen == beside_depth ? " (beside the images)" : " (the bag's only one)"));
    }
  }
  if (ros.bag_imu_topic.empty()) {  // gravity: the bag's only sensor_msgs/Imu topic, if any
    std::vector<std::string> imus;
    for (const BagTopic& t : topics)
      if (t.type == kImuType) imus.push_back(t.topic);
    if (imus.size() == 1) {
      ros.bag_imu_topic = imus.front();
      picked.push_back("imu: " + ros.bag_imu_topic + " (the bag's only sensor_msgs/Imu topic: its accelerometer gives the up direction)");
    } else if (imus.size() > 1) {
      std::string list;
      for (const std::string& t : imus) list += (list.empty() ? "" : ", ") + t;
      throw Error(path, "several sensor_msgs/Imu topics (" + list + "): choose one with --topics imu=TOPIC");
    }
  }
  return ros;
}

/// Roles of the topics the reader uses, for `info`.
void markRoles(std::vector<BagTopic>& topics, const RosOptions& ros) {
  for (BagTopic& t : topics) {
    if (t.topic == ros.bag_depth_topic && ros.bag_points_topic.empty()) t.role = "depth";
    else if (!ros.bag_color_topic.empty() && t.topic == ros.bag_color_topic) t.role = "color";
    else if (t.topic == ros.bag_camera_info_topic) t.role = "camera_info";
    else if (t.topic == siblingCameraInfo(ros.bag_depth_topic)) t.role = "depth camera_info";
    else if (!ros.bag_points_topic.empty() && t.topic == ros.bag_points_topic) t.role = "points";
    else if (t.topic == ros.bag_odometry_topic) t.role = "odometry";
    else if (!ros.bag_imu_topic.empty() && t.topic == ros.bag_imu_topic) t.role = "imu";
    else if (t.topic == ros.bag_truth_topic) t.role = "ground truth";
    else if (t.topic == "/tf" || t.topic == "/tf_static") t.role = "tf";
  }
}

template <class T>
struct Stamped {
  double stamp;
  T value;
};

/// Index of the last element with stamp <= t (the first when all are later); -1 when empty.
template <class T>
long latestAtOrBefore(const std::vector<Stamped<T>>& v, double t) {
  if (v.empty()) return -1;
  const auto it = std::upper_bound(v.begin(), v.end(), t, [](double s, const Stamped<T>& e) { return s < e.stamp; });
  return it == v.begin() ? 0 : static_cast<long>(it - v.begin()) - 1;
}

template <class T>
void sortByStamp(std::vector<Stamped<T>>& v) {
  std::stable_sort(v.begin(), v.end(), [](const Stamped<T>& a, const Stamped<T>& b) { return a.stamp < b.stamp; });
}

Intrinsics fitTo(const Intrinsics& k, int w, int h) { return k.width == w && k.height == h ? k : k.resized(w, h); }

class BagSource : public FrameSource {
 public:
  BagSource(const std::string& path, const SourceOptions& options) : path_(path), options_(options) {
    options_.ros.validate();
    openBag(bag_, path_);
    layout_.topics = listTopics(bag_, path_);
    options_.ros = resolveTopics(layout_.topics, options_.ros, path_, layout_.picked);
    markRoles(layout_.topics, options_.ros);
    layout_.ros = options_.ros;
    const RosOptions& ros = options_.ros;
    std::map<std::string, std::string> types;
    for (const BagTopic& t : layout_.topics) types.emplace(t.topic, t.type);
    points_ = !ros.bag_points_topic.empty();
    std::vector<std::uint8_t> buffer;
    try {
      if (points_) {
        requireTopic(types, ros.bag_points_topic, kCloudType, "ros.bag_points_topic", path_);
        for (const rosbag::MessageInstance& m : rosbag::View(bag_, rosbag::TopicQuery(ros.bag_points_topic)))
          frames_.push_back({headerStamp(m, buffer, path_), keep(m)});
      } else {
        requireImageTopic(types, ros.bag_depth_topic, "ros.bag_depth_topic", path_);
        depth_info_topic_ = siblingCameraInfo(ros.bag_depth_topic);
        const bool depth_info = hasTopic(types, depth_info_topic_, kInfoType);
        const bool color_info = hasTopic(types, ros.bag_camera_info_topic, kInfoType);
        if (!depth_info && !color_info) {
          requireTopic(types, ros.bag_camera_info_topic, kInfoType, "ros.bag_camera_info_topic", path_);
        }
        for (const rosbag::MessageInstance& m : rosbag::View(bag_, rosbag::TopicQuery(ros.bag_depth_topic)))
          frames_.push_back({headerStamp(m, buffer, path_), keep(m)});
        if (!ros.bag_color_topic.empty()) {
          requireImageTopic(types, ros.bag_color_topic, "ros.bag_color_topic; empty for depth only", path_);
          for (const rosbag::MessageInstance& m : rosbag::View(bag_, rosbag::TopicQuery(ros.bag_color_topic)))
            color_.push_back({headerStamp(m, buffer, path_), keep(m)});
        }
        if (color_info) color_info_ = loadInfos(ros.bag_camera_info_topic);
        depth_info_ = depth_info ? loadInfos(depth_info_topic_) : color_info_;
        if (!depth_info) depth_info_topic_ = ros.bag_camera_info_topic;
        if (depth_info_.empty()) throw Error(path_, "topic " + depth_info_topic_ + " holds no camera info");
      }
      if (!ros.bag_odometry_topic.empty() && hasTopic(types, ros.bag_odometry_topic, kOdomType))
        for (const rosbag::MessageInstance& m : rosbag::View(bag_, rosbag::TopicQuery(ros.bag_odometry_topic))) {
          const auto odom = load<nav_msgs::Odometry>(m, path_);
          odometry_.push_back({ra::toSeconds(odom->header.stamp),
                               ra::poseFromPoseMsg(odom->pose.pose, ros.bag_odometry_topic)});
        }
      loadTf(types);
      if (!ros.bag_imu_topic.empty()) loadImu(types);
    } catch (const Error& e) {
      if (e.source() == path_) throw;
      throw Error(path_, e.what());
    }
    sortByStamp(frames_);
    sortByStamp(color_);
    sortByStamp(odometry_);
    checkImuFrame();
    // How the colour pairs with the depth: the gap from each frame to its nearest colour image.
    layout_.depth_frames = frames_.size();
    std::vector<double> gaps;
    for (const Stamped<std::size_t>& f : frames_) {
      if (color_.empty()) break;
      const auto [index, gap] = nearestColor(f.stamp);
      (void)index;
      gaps.push_back(gap);
      layout_.paired_frames += gap <= ros.bag_max_pair_interval;
    }
    layout_.median_gap = layout_.max_gap = std::numeric_limits<double>::quiet_NaN();
    if (!gaps.empty()) {
      layout_.max_gap = *std::max_element(gaps.begin(), gaps.end());
      std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 2, gaps.end());
      layout_.median_gap = gaps[gaps.size() / 2];
    }
  }

  /// The bag's topics, the ones read and the colour pairing (inspectBag).
  const BagLayout& layout() const { return layout_; }

  std::string name() const override { return path_; }
  std::optional<std::size_t> frameCount() const override { return frames_.size(); }
  bool seekable() const override { return true; }
  void seek(std::size_t index) override {
    if (index > frames_.size())
      throw Error(path_, "cannot seek to frame " + std::to_string(index) + " of " + std::to_string(frames_.size()));
    next_ = index;
  }

  bool next(Frame& frame) override {
    if (next_ >= frames_.size()) return false;
    const std::size_t i = next_++;
    const double t = frames_[i].stamp;
    const RosOptions& ros = options_.ros;
    try {
      if (points_) {
        const auto cloud = load<sensor_msgs::PointCloud2>(messages_[frames_[i].value], path_);
        frame = ra::frameFromCloud(*cloud, ros.bag_points_topic,
                                   options_.intrinsics ? *options_.intrinsics : kinectIntrinsics(options_.io));
      } else {
        const auto depth = loadImage(messages_[frames_[i].value], path_);
        boost::shared_ptr<sensor_msgs::Image> color;
        const auto [c, gap] = nearestColor(t);
        if (c >= 0 && gap <= ros.bag_max_pair_interval)
          color = loadImage(messages_[color_[static_cast<std::size_t>(c)].value], path_);
        const sensor_msgs::CameraInfo& dinfo = depth_info_[static_cast<std::size_t>(latestAtOrBefore(depth_info_, t))].value;
        const long ci = latestAtOrBefore(color_info_, t);
        const sensor_msgs::CameraInfo* cinfo = ci >= 0 ? &color_info_[static_cast<std::size_t>(ci)].value : nullptr;
        ra::ImageTopics topics{ros.bag_depth_topic, depth_info_topic_, ros.bag_color_topic, ros.bag_camera_info_topic};
        if (!cinfo) {  // colour intrinsics from the depth camera info (rescaled to the colour size)
          cinfo = &dinfo;
          topics.color_info = depth_info_topic_;
        }
        frame = ra::frameFromImages(*depth, dinfo, color.get(), color ? cinfo : nullptr, topics);
      }
    } catch (const Error& e) {
      if (e.source() == path_) throw;
      throw Error(path_, e.what());
    }
    frame.index = static_cast<std::int64_t>(i);
    frame.source = path_ + " (frame " + std::to_string(i) + ")";
    if (options_.intrinsics && !points_) {
      options_.intrinsics->validate("intrinsics");
      frame.depth_intrinsics = fitTo(*options_.intrinsics, frame.depth.cols, frame.depth.rows);
      if (frame.hasColor()) frame.color_intrinsics = fitTo(*options_.intrinsics, frame.color.cols, frame.color.rows);
    }
    const long o = latestAtOrBefore(odometry_, t);
    if (o >= 0 && odometry_[static_cast<std::size_t>(o)].stamp <= t) frame.odometry = odometry_[static_cast<std::size_t>(o)].value;
    if (gravity_) frame.up = upAt(t, frame.frame_id);
    if (tf_) {
      try {
        // tf2 reads time 0 as "the latest": a frame stamped 0 (the simulator's first) asks 1 ns later.
        const ros::Time at = std::max(ra::toRosTime(t), ros::TIME_MIN);
        const geometry_msgs::TransformStamped ts = tf_->lookupTransform(ros.world_frame, frame.frame_id, at);
        frame.sensor_pose = ra::poseFromTransform(ts.transform, path_ + " (tf " + ros.world_frame + " <- " + frame.frame_id + ")");
      } catch (const tf2::TransformException&) {
        // no pose at this stamp: sensor_pose stays unset
      }
    }
    return true;
  }

 private:
  std::size_t keep(const rosbag::MessageInstance& m) {
    messages_.push_back(m);
    return messages_.size() - 1;
  }

  std::vector<Stamped<sensor_msgs::CameraInfo>> loadInfos(const std::string& topic) {
    std::vector<Stamped<sensor_msgs::CameraInfo>> infos;
    for (const rosbag::MessageInstance& m : rosbag::View(bag_, rosbag::TopicQuery(topic))) {
      const auto info = load<sensor_msgs::CameraInfo>(m, path_);
      infos.push_back({ra::toSeconds(info->header.stamp), *info});
    }
    sortByStamp(infos);
    return infos;
  }

  void loadTf(const std::map<std::string, std::string>& types) {
    std::vector<std::pair<geometry_msgs::TransformStamped, bool>> all;  // transform, static
    for (const char* topic : {"/tf", "/tf_static"}) {
      if (!hasTopic(types, topic, kTfType)) continue;
      const bool is_static = std::strcmp(topic, "/tf_static") == 0;
      for (const rosbag::MessageInstance& m : rosbag::View(bag_, rosbag::TopicQuery(topic))) {
        const auto tf = load<tf2_msgs::TFMessage>(m, path_);
        for (const auto& t : tf->transforms) all.emplace_back(t, is_static);
      }
    }
    if (all.empty()) return;
    std::stable_sort(all.begin(), all.end(),
                     [](const auto& a, const auto& b) { return a.first.header.stamp < b.first.header.stamp; });
    const double span = ra::toSeconds(all.back().first.header.stamp) - ra::toSeconds(all.front().first.header.stamp);
    tf_ = std::make_unique<tf2::BufferCore>(ros::Duration(span + 60.0));
    for (const auto& [t, is_static] : all) {
      try {
        tf_->setTransform(t, "bag", is_static);
      } catch (const tf2::TransformException& e) {
        throw Error(path_, "bad transform " + t.header.frame_id + " -> " + t.child_frame_id + " (" + firstLine(e.what()) + ")");
      }
    }
  }

  /// The accelerometer of ros.bag_imu_topic (layout_.picked says when it cannot be used).
  void loadImu(const std::map<std::string, std::string>& types) {
    const std::string& topic = options_.ros.bag_imu_topic;
    requireTopic(types, topic, kImuType, "ros.bag_imu_topic", path_);
    gravity_ = std::make_unique<GravityFilter>(options_.ros.imu_window, path_ + " (" + topic + ")");
    for (const rosbag::MessageInstance& m : rosbag::View(bag_, rosbag::TopicQuery(topic))) {
      const auto imu = load<sensor_msgs::Imu>(m, path_);
      if (imu_frame_.empty()) imu_frame_ = imu->header.frame_id;
      const auto& a = imu->linear_acceleration;
      gravity_->add(ra::toSeconds(imu->header.stamp), Eigen::Vector3d(a.x, a.y, a.z));
    }
    if (gravity_->size() == 0) {
      gravity_.reset();
      layout_.picked.push_back("imu: " + topic + " holds no finite accelerometer sample: not used");
    }
  }

  /// The up direction at t in the camera frame `camera`: the IMU's, rotated by the bag's tf when the
  /// IMU has a frame of its own (empty when there is no sample near t or no such transform).
  std::optional<Eigen::Vector3d> upAt(double t, const std::string& camera) {
    const std::optional<Eigen::Vector3d> up = gravity_->upAt(t);
    if (!up || imu_frame_.empty() || imu_frame_ == camera) return up;
    if (tf_) {
      try {
        const ros::Time at = std::max(ra::toRosTime(t), ros::TIME_MIN);
        const Pose camera_from_imu = ra::poseFromTransform(tf_->lookupTransform(camera, imu_frame_, at).transform, path_);
        return camera_from_imu.linear() * *up;
      } catch (const tf2::TransformException&) {
      }
    }
    return std::nullopt;
  }

  /// At opening: whether the IMU's samples can be turned into the camera frame (same frame, or a tf
  /// between them); says so in layout_.picked when they cannot.
  void checkImuFrame() {
    if (!gravity_ || frames_.empty() || imu_frame_.empty()) return;
    const rosbag::MessageInstance& first = messages_[frames_.front().value];
    const std::string camera = points_ ? load<sensor_msgs::PointCloud2>(first, path_)->header.frame_id
                                       : loadImage(first, path_)->header.frame_id;
    if (camera == imu_frame_) return;
    if (tf_ && tf_->canTransform(camera, imu_frame_, ros::Time(0))) return;
    layout_.picked.push_back("imu: no tf from " + imu_frame_ + " to the camera frame " + camera +
                             " in the bag: gravity not used");
    gravity_.reset();
  }

  /// The colour image nearest in time to t (index into color_, -1 when there is none) and its stamp
  /// gap; the reader pairs it when the gap is within ros.bag_max_pair_interval.
  std::pair<long, double> nearestColor(double t) const {
    const auto it = std::lower_bound(color_.begin(), color_.end(), t,
                                     [](const Stamped<std::size_t>& e, double s) { return e.stamp < s; });
    long best = -1;
    double best_d = INFINITY;
    for (auto c : {it - 1, it}) {
      if (c < color_.begin() || c >= color_.end()) continue;
      const double d = std::abs(c->stamp - t);
      if (d <= best_d) {
        best_d = d;
        best = static_cast<long>(c - color_.begin());
      }
    }
    return {best, best_d};
  }

  std::string path_;
  SourceOptions options_;
  BagLayout layout_;
  rosbag::Bag bag_;
  bool points_ = false;
  std::string depth_info_topic_;
  std::vector<rosbag::MessageInstance> messages_;   // depth images or clouds, colour images
  std::vector<Stamped<std::size_t>> frames_, color_;  // stamp, index into messages_
  std::vector<Stamped<sensor_msgs::CameraInfo>> depth_info_, color_info_;
  std::vector<Stamped<Pose>> odometry_;
  std::unique_ptr<tf2::BufferCore> tf_;
  std::unique_ptr<GravityFilter> gravity_;  ///< ros.bag_imu_topic's accelerometer
  std::string imu_frame_;
  std::size_t next_ = 0;
};

}  // namespace

void registerBagSupport() { setBagOpener(&openBagSource); }

std::unique_ptr<FrameSource> openBagSource(const std::string& path, const SourceOptions& options) {
  return std::make_unique<BagSource>(path, options);
}

BagLayout inspectBag(const std::string& path, const RosOptions& ros) {
  SourceOptions options;
  options.ros = ros;
  return BagSource(path, options).layout();
}

const BagLayout* bagLayoutOf(const FrameSource& source) {
  const auto* bag = dynamic_cast<const BagSource*>(&source);
  return bag ? &bag->layout() : nullptr;
}

std::vector<FrameTruth> readBagTruth(const std::string& path, const RosOptions& ros) {
  rosbag::Bag bag;
  openBag(bag, path);
  std::vector<FrameTruth> truth;
  if (ros.bag_truth_topic.empty()) return truth;
  const auto types = topicTypes(bag);
  if (!types.count(ros.bag_truth_topic)) return truth;
  requireTopic(types, ros.bag_truth_topic, kTruthType, "ros.bag_truth_topic", path);
  for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery(ros.bag_truth_topic)))
    truth.push_back(ra::truthFromMessage(*load<rgbd_people_msgs::GroundTruth>(m, path)));
  std::stable_sort(truth.begin(), truth.end(), [](const FrameTruth& a, const FrameTruth& b) { return a.index < b.index; });
  return truth;
}

// ---- writer -------------------------------------------------------------------------------------------

struct BagWriter::Impl {
  std::string path, temp;
  RosOptions ros;
  rosbag::Bag bag;
  bool open = false;
  std::size_t count = 0;
};

BagWriter::BagWriter(std::string path, RosOptions ros) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.path = std::move(path);
  m.ros = std::move(ros);
  m.ros.validate();
  m.temp = m.path + ".tmp-" + std::to_string(::getpid());
  initRosTime();
  try {
    m.bag.open(m.temp, rosbag::bagmode::Write);
  } catch (const ros::Exception& e) {
    throw Error(m.path, "cannot write the bag (" + firstLine(e.what()) + ")");
  }
  m.open = true;
}

BagWriter::~BagWriter() {
  if (!impl_ || !impl_->open) return;
  try {
    impl_->bag.close();
  } catch (...) {
  }
  std::error_code ec;
  fs::remove(impl_->temp, ec);
}

void BagWriter::write(const Frame& frame, const FrameTruth* truth) {
  Impl& m = *impl_;
  if (!m.open) throw Error(m.path, "write after close");
  frame.validate();
  const RosOptions& ros = m.ros;
  const std_msgs::Header header = ra::headerOf(frame);
  const ros::Time time = std::max(header.stamp, ros::TIME_MIN);  // rosbag refuses time 0
  try {
    if (frame.hasDepth()) {
      if (ros.bag_depth_format == "compressedDepth")
        m.bag.write(ros.bag_depth_topic + "/compressedDepth", time, ra::depthToCompressed(frame.depth, header));
      else if (ros.bag_depth_format == "16UC1")
        m.bag.write(ros.bag_depth_topic, time, ra::depthToImage16(frame.depth, header));
      else
        m.bag.write(ros.bag_depth_topic, time, ra::depthToImage(frame.depth, header));
      m.bag.write(siblingCameraInfo(ros.bag_depth_topic), time, ra::cameraInfoFromIntrinsics(frame.depth_intrinsics, header));
    }
    if (frame.hasColor()) {
      // A colour camera with latency: its images stamped (and recorded) bag_color_delay later.
      std_msgs::Header ch = header;
      ch.stamp = ra::toRosTime(std::max(0.0, frame.stamp + ros.bag_color_delay), "colour stamp");
      const ros::Time ctime = std::max(ch.stamp, ros::TIME_MIN);
      if (ros.bag_color_format == "bgr8")
        m.bag.write(ros.bag_color_topic, ctime, ra::colorToImage(frame.color, ch));
      else
        m.bag.write(ros.bag_color_topic + "/compressed", ctime, ra::colorToCompressed(frame.color, ch, ros.bag_color_format));
      m.bag.write(ros.bag_camera_info_topic, ctime, ra::cameraInfoFromIntrinsics(frame.color_intrinsics, ch));
    }
    if (!ros.bag_points_topic.empty()) m.bag.write(ros.bag_points_topic, time, ra::cloudFromFrame(frame, header));
    if (frame.up) {  // an accelerometer at rest in the camera frame: the reaction to gravity, up
      sensor_msgs::Imu imu;
      imu.header = header;
      imu.orientation_covariance[0] = -1;  // REP-145: no orientation estimate
      imu.angular_velocity_covariance[0] = -1;
      const Eigen::Vector3d a = frame.up->normalized() * GravityFilter::kStandardGravity;
      imu.linear_acceleration.x = a.x();
      imu.linear_acceleration.y = a.y();
      imu.linear_acceleration.z = a.z();
      m.bag.write(ros.bag_imu_topic.empty() ? kDefaultImuTopic : ros.bag_imu_topic, time, imu);
    }
    tf2_msgs::TFMessage tf;
    if (frame.sensor_pose) {
      tf.transforms.push_back(ra::stampedTransform(header.stamp, ros.world_frame, frame.frame_id, *frame.sensor_pose));
    }
    if (frame.odometry) {
      nav_msgs::Odometry odom;
      odom.header.stamp = header.stamp;
      odom.header.seq = header.seq;
      odom.header.frame_id = ros.odom_frame;
      odom.child_frame_id = ros.base_frame;
      odom.pose.pose = ra::poseMsgFromPose(*frame.odometry);
      if (!ros.bag_odometry_topic.empty()) m.bag.write(ros.bag_odometry_topic, time, odom);
      geometry_msgs::TransformStamped t = ra::stampedTransform(header.stamp, ros.odom_frame, ros.base_frame, *frame.odometry);
      t.header.seq = odom.header.seq;
      tf.transforms.push_back(t);
    }
    if (!tf.transforms.empty() && ros.bag_write_tf) m.bag.write("/tf", time, tf);
    if (truth && !ros.bag_truth_topic.empty()) {
      FrameTruth t = *truth;
      if (t.index < 0) t.index = frame.index;
      m.bag.write(ros.bag_truth_topic, time, ra::truthToMessage(t, ros.world_frame));
    }
  } catch (const ros::Exception& e) {
    throw Error(m.path, "cannot write frame " + std::to_string(frame.index) + " (" + firstLine(e.what()) + ")");
  }
  ++m.count;
}

void BagWriter::close() {
  Impl& m = *impl_;
  if (!m.open) return;
  try {
    m.bag.close();
  } catch (const ros::Exception& e) {
    throw Error(m.path, "cannot finish the bag (" + firstLine(e.what()) + ")");
  }
  m.open = false;
  std::error_code ec;
  fs::rename(m.temp, m.path, ec);
  if (ec) {
    const std::string why = ec.message();
    fs::remove(m.temp, ec);
    throw Error(m.path, "cannot move the finished bag into place (" + why + ")");
  }
}

std::size_t BagWriter::framesWritten() const { return impl_->count; }

}  // namespace rgbd_people
