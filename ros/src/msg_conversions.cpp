// Library types <-> rgbd_people_msgs.
#include "rgbd_people/config/config.h"
#include "rgbd_people_ros/msg_conversions.h"

#include <cmath>

#include "rgbd_people/core/error.h"
#include "rgbd_people_ros/frame_conversions.h"

namespace rgbd_people::ros_adapter {

namespace {

// Detection and Track carry their box as box_x, box_y, box_width, box_height.
template <class Msg>
void setBox(Msg& m, const cv::Rect2d& b) {
  m.box_x = b.x;
  m.box_y = b.y;
  m.box_width = b.width;
  m.box_height = b.height;
}
template <class Msg>
cv::Rect2d boxOf(const Msg& m) {
  return {m.box_x, m.box_y, m.box_width, m.box_height};
}

std_msgs::ColorRGBA idColor(int id) {
  // Evenly spread hues (golden angle) so neighbouring ids differ.
  const double h = std::fmod(id * 137.508, 360.0) / 60.0;
  const double x = 1.0 - std::fabs(std::fmod(h, 2.0) - 1.0);
  double r = 0, g = 0, b = 0;
  if (h < 1) r = 1, g = x;
  else if (h < 2) r = x, g = 1;
  else if (h < 3) g = 1, b = x;
  else if (h < 4) g = x, b = 1;
  else if (h < 5) r = x, b = 1;
  else r = 1, b = x;
  std_msgs::ColorRGBA c;
  c.r = float(r);
  c.g = float(g);
  c.b = float(b);
  c.a = 0.8f;
  return c;
}

}  // namespace

double trackBoxHeight(double height) { return height > 0.5 ? height : 1.7; }

double minConfidence(const DetectorOptions& d) {
  return d.imageThreshold();
}

rgbd_people_msgs::DetectionArray toMessage(const detect::DetectionResult& result, const Frame& frame,
                                           const Config& config, const std::string& sensor_id) {
  rgbd_people_msgs::DetectionArray m;
  m.header = headerOf(frame);
  m.sensor_id = sensor_id;
  m.frame_index = frame.index;
  m.min_confidence = minConfidence(config.detector);
  m.min_confidence_depth = config.detector.min_confidence_depth;
  const Intrinsics& view = frame.hasColor() ? frame.color_intrinsics : frame.depth_intrinsics;
  m.image_width = std::uint32_t(std::max(0, view.width));
  m.image_height = std::uint32_t(std::max(0, view.height));
  m.fx = view.fx;
  m.fy = view.fy;
  m.cx = view.cx;
  m.cy = view.cy;
  m.ground_valid = result.ground.plane && result.ground.plane->valid();
  if (m.ground_valid) {
    const Eigen::Vector4d c = result.ground.plane->coefficients();
    for (int i = 0; i < 4; ++i) m.ground_coefficients[std::size_t(i)] = c[i];
    m.ground_from_camera = poseMsgFromPose(result.ground.plane->groundFromCamera());
  } else {
    m.ground_from_camera.orientation.w = 1.0;
  }
  m.detect_ms = result.profile.total_ms;
  m.detections.reserve(result.frame.detections.size());
  for (const Detection& d : result.frame.detections) {
    rgbd_people_msgs::Detection o;
    o.position = pointMsg(d.camera_xyz);
    const double z = d.camera_xyz.z();
    const double sigma = config.tracker.position_std + config.tracker.position_std_z2 * z * z;
    for (int i = 0; i < 3; ++i) o.position_covariance[std::size_t(4 * i)] = sigma * sigma;
    o.ground_position = pointMsg(d.world_xyz);
    setBox(o, d.box);
    o.height = d.height;
    o.confidence = d.confidence;
    o.has_image_confidence = d.has_image_confidence;
    o.occluded = d.occluded;
    o.sensor_id = d.sensor_id.empty() ? sensor_id : d.sensor_id;
    o.colors_bgr.resize(3 * d.colors.size());
    for (std::size_t i = 0; i < d.colors.size(); ++i)
      for (int c = 0; c < 3; ++c) o.colors_bgr[3 * i + std::size_t(c)] = d.colors[i][c];
    m.detections.push_back(std::move(o));
  }
  return m;
}

DetectionFrame toDetectionFrame(const rgbd_people_msgs::DetectionArray& msg) {
  DetectionFrame f;
  f.frame = msg.frame_index;
  f.stamp = msg.header.stamp.toSec();
  f.sensor_id = msg.sensor_id;
  f.detections.reserve(msg.detections.size());
  for (const rgbd_people_msgs::Detection& o : msg.detections) {
    Detection d;
    d.camera_xyz = vectorFromPoint(o.position);
    d.world_xyz = vectorFromPoint(o.ground_position);
    d.box = boxOf(o);
    d.height = o.height;
    d.confidence = o.confidence;
    d.has_image_confidence = o.has_image_confidence;
    d.occluded = o.occluded;
    d.sensor_id = o.sensor_id;
    if (o.colors_bgr.size() % 3 != 0)
      throw Error(msg.sensor_id.empty() ? "detections" : msg.sensor_id,
                  "colors_bgr holds " + std::to_string(o.colors_bgr.size()) + " bytes, not a multiple of 3");
    d.colors.resize(o.colors_bgr.size() / 3);
    for (std::size_t i = 0; i < d.colors.size(); ++i)
      d.colors[i] = cv::Vec3b(o.colors_bgr[3 * i], o.colors_bgr[3 * i + 1], o.colors_bgr[3 * i + 2]);
    f.detections.push_back(std::move(d));
  }
  return f;
}

Pose groundFromCamera(const rgbd_people_msgs::DetectionArray& msg) {
  return poseFromPoseMsg(msg.ground_from_camera, msg.sensor_id + " ground_from_camera");
}

track::TrackerInput toTrackerInput(const rgbd_people_msgs::DetectionArray& msg, const Pose& world_from_camera) {
  track::TrackerInput in;
  in.detections = toDetectionFrame(msg);
  in.world_from_camera = world_from_camera;
  in.min_confidence = msg.min_confidence;
  in.min_confidence_depth = msg.min_confidence_depth;
  if (msg.image_width > 0 && msg.image_height > 0) {
    Intrinsics K;
    K.fx = msg.fx;
    K.fy = msg.fy;
    K.cx = msg.cx;
    K.cy = msg.cy;
    K.width = int(msg.image_width);
    K.height = int(msg.image_height);
    if (!K.valid()) throw Error(msg.sensor_id.empty() ? "detections" : msg.sensor_id, "invalid view intrinsics in the message");
    in.view = K;
  }
  return in;
}

rgbd_people_msgs::Skeleton toMessage(const Skeleton& s) {
  rgbd_people_msgs::Skeleton m;
  m.frame_id = s.frame_id;
  m.joint_set = s.jointSet() == JointSet::Kinect20 ? "kinect20" : "nite15";
  for (std::size_t j = 0; j < s.size(); ++j) {
    rgbd_people_msgs::SkeletonJoint o;
    o.name = Skeleton::jointName(s.jointSet(), j);
    o.position = pointMsg(s[j].position);
    o.state = std::uint8_t(s[j].state);
    o.has_orientation = s[j].orientation.has_value();
    const Eigen::Quaterniond q = s[j].orientation.value_or(Eigen::Quaterniond::Identity());
    o.orientation.x = q.x();
    o.orientation.y = q.y();
    o.orientation.z = q.z();
    o.orientation.w = q.w();
    m.joints.push_back(std::move(o));
  }
  return m;
}

Skeleton fromMessage(const rgbd_people_msgs::Skeleton& m) {
  JointSet set;
  if (m.joint_set == "kinect20") set = JointSet::Kinect20;
  else if (m.joint_set == "nite15") set = JointSet::Nite15;
  else throw Error("skeleton message", "unknown joint_set '" + m.joint_set + "' (kinect20 or nite15)");
  Skeleton s(set);
  s.frame_id = m.frame_id;
  if (m.joints.size() != s.size())
    throw Error("skeleton message", m.joint_set + " needs " + std::to_string(s.size()) + " joints, got " +
                                        std::to_string(m.joints.size()));
  for (std::size_t j = 0; j < s.size(); ++j) {
    const auto& o = m.joints[j];
    if (o.state > 2) throw Error("skeleton message", "joint " + o.name + ": state " + std::to_string(o.state) + " (0-2)");
    s[j].position = vectorFromPoint(o.position);
    s[j].state = JointState(o.state);
    if (o.has_orientation) s[j].orientation = Eigen::Quaterniond(o.orientation.w, o.orientation.x, o.orientation.y, o.orientation.z);
  }
  return s;
}

rgbd_people_msgs::TrackArray toMessage(const TrackFrame& tf, const std::string& world_frame, const std::string& sensor_id) {
  rgbd_people_msgs::TrackArray m;
  m.header.stamp.fromSec(tf.stamp);
  m.header.frame_id = world_frame;
  m.sensor_id = sensor_id;
  m.frame_index = tf.frame;
  for (const Track& t : tf.tracks) {
    rgbd_people_msgs::Track o;
    o.id = t.id;
    o.state = std::uint8_t(t.state);
    o.position = pointMsg(t.world_xyz);
    o.velocity.x = t.velocity.x();
    o.velocity.y = t.velocity.y();
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) o.covariance[std::size_t(4 * r + c)] = t.covariance(r, c);
    setBox(o, t.box);
    o.height = t.height;
    o.confidence = t.confidence;
    o.age = t.age;
    o.visible = t.visible;
    o.distance = t.distance;
    if (t.visible) o.sensor_id = sensor_id;
    if (t.skeleton) o.skeleton.push_back(toMessage(*t.skeleton));
    m.tracks.push_back(std::move(o));
  }
  return m;
}

TrackFrame fromMessage(const rgbd_people_msgs::TrackArray& m) {
  TrackFrame tf;
  tf.frame = m.frame_index;
  tf.stamp = m.header.stamp.toSec();
  for (const auto& o : m.tracks) {
    Track t;
    t.id = o.id;
    if (o.state > 3) throw Error("track message", "track " + std::to_string(o.id) + ": state " + std::to_string(o.state) + " (0-3)");
    t.state = TrackState(o.state);
    t.world_xyz = vectorFromPoint(o.position);
    t.velocity = Eigen::Vector2d(o.velocity.x, o.velocity.y);
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) t.covariance(r, c) = o.covariance[std::size_t(4 * r + c)];
    t.box = boxOf(o);
    t.height = o.height;
    t.confidence = o.confidence;
    t.age = o.age;
    t.visible = o.visible;
    t.distance = o.distance;
    if (!o.skeleton.empty()) t.skeleton = fromMessage(o.skeleton.front());
    tf.tracks.push_back(std::move(t));
  }
  return tf;
}

visualization_msgs::MarkerArray TrackMarkers::update(const rgbd_people_msgs::TrackArray& tracks) {
  visualization_msgs::MarkerArray out;
  auto base = [&](const rgbd_people_msgs::Track& t, const char* ns, int type) {
    visualization_msgs::Marker mk;
    mk.header = tracks.header;
    mk.ns = ns;
    mk.id = t.id;
    mk.type = type;
    mk.pose.orientation.w = 1.0;
    mk.color = idColor(t.id);
    return mk;
  };
  for (const rgbd_people_msgs::Track& t : tracks.tracks) {
    if (t.state == rgbd_people_msgs::Track::DELETED) {
      for (const char* ns : {"boxes", "ids", "trajectories"}) {
        visualization_msgs::Marker mk = base(t, ns, visualization_msgs::Marker::CUBE);
        mk.action = visualization_msgs::Marker::DELETE;
        out.markers.push_back(mk);
      }
      trajectories_.erase(t.id);
      continue;
    }
    const double h = trackBoxHeight(t.height);
    visualization_msgs::Marker box = base(t, "boxes", visualization_msgs::Marker::CUBE);
    box.pose.position = t.position;
    box.pose.position.z = h / 2;
    box.scale.x = box.scale.y = kTrackBoxWidth;
    box.scale.z = h;
    if (t.state == rgbd_people_msgs::Track::OCCLUDED || t.state == rgbd_people_msgs::Track::NEW) box.color.a = 0.3f;
    out.markers.push_back(box);
    visualization_msgs::Marker id = base(t, "ids", visualization_msgs::Marker::TEXT_VIEW_FACING);
    id.pose.position = t.position;
    id.pose.position.z = h + 0.2;
    id.scale.z = 0.3;
    id.text = std::to_string(t.id);
    out.markers.push_back(id);
    std::deque<Eigen::Vector3d>& path = trajectories_[t.id];
    path.emplace_back(t.position.x, t.position.y, 0.02);
    while (int(path.size()) > length_) path.pop_front();
    visualization_msgs::Marker line = base(t, "trajectories", visualization_msgs::Marker::LINE_STRIP);
    line.scale.x = 0.04;
    for (const Eigen::Vector3d& p : path) line.points.push_back(pointMsg(p));
    if (line.points.size() >= 2) out.markers.push_back(line);
  }
  return out;
}

}  // namespace rgbd_people::ros_adapter
