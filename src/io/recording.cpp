#include "rgbd_people/io/recording.h"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "rgbd_people/core/error.h"
#include "rgbd_people/core/atomic_file.h"
#include "rgbd_people/io/mot.h"
#include "text_lines.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace rgbd_people {

namespace {

constexpr int kFormatVersion = 1;
constexpr const char* kFormatName = "rgbd_people-recording";

// ---- JSON helpers: strict accessors that throw Error(source, ...) -------------------------

double number(const json& j, const std::string& src, const char* what) {
  if (j.is_null()) return std::numeric_limits<double>::quiet_NaN();  // NaN is written as null
  if (!j.is_number()) throw Error(src, std::string(what) + " must be a number");
  return j.get<double>();
}

// An integer in [lo, hi]; floats and out-of-range values are errors (nlohmann's get<int>() on a
// float like 2e24 would be undefined behaviour).
template <class T>
T integer(const json& j, const std::string& src, const char* what) {
  const auto lo = std::numeric_limits<T>::min(), hi = std::numeric_limits<T>::max();
  if (j.is_number_unsigned()) {
    const auto v = j.get<std::uint64_t>();
    if (v > static_cast<std::uint64_t>(hi)) throw Error(src, std::string(what) + " is out of range");
    return static_cast<T>(v);
  }
  if (!j.is_number_integer()) throw Error(src, std::string(what) + " must be an integer");
  const auto v = j.get<std::int64_t>();
  if (v < static_cast<std::int64_t>(lo) || v > static_cast<std::int64_t>(hi))
    throw Error(src, std::string(what) + " is out of range");
  return static_cast<T>(v);
}

double finiteNumber(const json& j, const std::string& src, const char* what) {
  const double v = number(j, src, what);
  if (!std::isfinite(v)) throw Error(src, std::string(what) + " must be a finite number");
  return v;
}

const json& field(const json& obj, const char* key, const std::string& src) {
  auto it = obj.find(key);
  if (it == obj.end()) throw Error(src, std::string("missing \"") + key + "\"");
  return *it;
}

Eigen::Vector3d vec3(const json& j, const std::string& src, const char* what) {
  if (!j.is_array() || j.size() != 3) throw Error(src, std::string(what) + " must be [x, y, z]");
  return {number(j[0], src, what), number(j[1], src, what), number(j[2], src, what)};
}

json vec3Json(const Eigen::Vector3d& v) {
  json a = json::array();
  for (int i = 0; i < 3; ++i) a.push_back(std::isfinite(v[i]) ? json(v[i]) : json(nullptr));
  return a;
}

// Poses are [x, y, z, qx, qy, qz, qw] (ROS order).
Pose pose(const json& j, const std::string& src, const char* what) {
  if (!j.is_array() || j.size() != 7) throw Error(src, std::string(what) + " must be [x, y, z, qx, qy, qz, qw]");
  double v[7];
  for (int i = 0; i < 7; ++i) v[i] = finiteNumber(j[i], src, what);
  Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
  if (std::abs(q.norm() - 1.0) > 1e-3) throw Error(src, std::string(what) + " quaternion is not unit length");
  Pose p = Pose::Identity();
  p.linear() = q.normalized().toRotationMatrix();
  p.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return p;
}

json poseJson(const Pose& p) {
  const Eigen::Quaterniond q(p.rotation());
  const Eigen::Vector3d t = p.translation();
  return json::array({t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()});
}

cv::Rect2d box(const json& j, const std::string& src) {
  if (!j.is_array() || j.size() != 4) throw Error(src, "box must be [x, y, w, h]");
  const cv::Rect2d r(finiteNumber(j[0], src, "box"), finiteNumber(j[1], src, "box"), finiteNumber(j[2], src, "box"),
                     finiteNumber(j[3], src, "box"));
  if (r.width < 0 || r.height < 0) throw Error(src, "box has a negative size");
  return r;
}

std::string relativePath(const json& j, const std::string& src, const char* what) {
  if (j.is_null()) return {};
  if (!j.is_string()) throw Error(src, std::string(what) + " must be a relative path string");
  const std::string s = j.get<std::string>();
  const fs::path p(s);
  if (p.is_absolute()) throw Error(src, std::string(what) + " must be relative to the recording folder");
  for (const auto& part : p)
    if (part == "..") throw Error(src, std::string(what) + " may not leave the recording folder ('..')");
  return s;
}

template <class F>
void forEachLine(const std::string& text, const std::string& source, F&& f) {
  io_detail::forEachNonBlankLine(text, [&](std::size_t number, const std::string& line) {
    const std::string src = source + ":" + std::to_string(number);
    json j;
    try {
      j = json::parse(line);
    } catch (const json::exception&) {
      throw Error(src, "not valid JSON");
    }
    if (!j.is_object()) throw Error(src, "each line must be a JSON object");
    try {
      f(j, src);
    } catch (const json::exception& e) {
      throw Error(src, std::string("malformed entry: ") + e.what());
    }
  });
}

// ---- intrinsics in YAML -----------------------------------------------------------------

// A required scalar of a YAML map, with an error naming the key when it is missing or mistyped.
template <class T>
T need(const YAML::Node& map, const char* key, const std::string& src) {
  const YAML::Node n = map[key];
  if (!n) throw Error(src, std::string("missing '") + key + "'");
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    throw Error(src, std::string("'") + key + "' has the wrong type");
  }
}

Intrinsics intrinsicsYaml(const YAML::Node& n, const std::string& src) {
  if (!n || !n.IsMap()) throw Error(src, "intrinsics must be a map with fx, fy, cx, cy, width, height");
  Intrinsics k;
  k.fx = need<double>(n, "fx", src);
  k.fy = need<double>(n, "fy", src);
  k.cx = need<double>(n, "cx", src);
  k.cy = need<double>(n, "cy", src);
  k.width = need<int>(n, "width", src);
  k.height = need<int>(n, "height", src);
  return k;
}

void emitIntrinsics(YAML::Emitter& out, const char* key, const Intrinsics& k) {
  out << YAML::Key << key << YAML::Value << YAML::BeginMap << YAML::Key << "fx" << YAML::Value << k.fx << YAML::Key
      << "fy" << YAML::Value << k.fy << YAML::Key << "cx" << YAML::Value << k.cx << YAML::Key << "cy" << YAML::Value
      << k.cy << YAML::Key << "width" << YAML::Value << k.width << YAML::Key << "height" << YAML::Value << k.height
      << YAML::EndMap;
}

json skeletonJson(const Skeleton& s) {
  json joints = json::array(), orient = json::array();
  bool any_orientation = false;
  for (const Joint& j : s.joints()) {
    json row = vec3Json(j.position);
    row.push_back(static_cast<int>(j.state));
    joints.push_back(row);
    if (j.orientation) {
      any_orientation = true;
      orient.push_back({j.orientation->w(), j.orientation->x(), j.orientation->y(), j.orientation->z()});
    } else {
      orient.push_back(nullptr);
    }
  }
  json out = {{"set", toString(s.jointSet())}, {"person", s.person_id}, {"joints", joints}};
  if (any_orientation) out["orientations"] = orient;
  return out;
}

Skeleton skeletonFrom(const json& j, const std::string& src) {
  if (!j.is_object()) throw Error(src, "skeleton must be an object");
  const std::string set = field(j, "set", src).get<std::string>();
  JointSet js;
  if (set == "kinect20") js = JointSet::Kinect20;
  else if (set == "nite15") js = JointSet::Nite15;
  else throw Error(src, "unknown skeleton joint set '" + set + "' (kinect20 or nite15)");
  Skeleton s(js);
  if (j.contains("person")) s.person_id = integer<int>(field(j, "person", src), src, "person");
  const json& joints = field(j, "joints", src);
  if (!joints.is_array() || joints.size() != s.size())
    throw Error(src, "skeleton " + set + " needs " + std::to_string(s.size()) + " joints");
  for (std::size_t i = 0; i < s.size(); ++i) {
    const json& r = joints[i];
    if (!r.is_array() || r.size() != 4) throw Error(src, "each joint must be [x, y, z, state]");
    s[i].position = {number(r[0], src, "joint"), number(r[1], src, "joint"), number(r[2], src, "joint")};
    const int state = integer<int>(r[3], src, "joint state");
    if (state < 0 || state > 2) throw Error(src, "joint state must be 0 (not tracked), 1 (inferred) or 2 (tracked)");
    s[i].state = static_cast<JointState>(state);
  }
  if (j.contains("orientations")) {
    const json& o = j["orientations"];
    if (!o.is_array() || o.size() != s.size()) throw Error(src, "orientations must have one entry per joint");
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (o[i].is_null()) continue;
      if (!o[i].is_array() || o[i].size() != 4) throw Error(src, "orientation must be [w, x, y, z] or null");
      Eigen::Quaterniond q(finiteNumber(o[i][0], src, "orientation"), finiteNumber(o[i][1], src, "orientation"),
                           finiteNumber(o[i][2], src, "orientation"), finiteNumber(o[i][3], src, "orientation"));
      if (std::abs(q.norm() - 1.0) > 1e-3) throw Error(src, "orientation quaternion is not unit length");
      s[i].orientation = q.normalized();
    }
  }
  return s;
}

}  // namespace

// ---- parsers ------------------------------------------------------------------------------

RecordingInfo parseRecordingInfo(const std::string& yaml, const std::string& source) {
  RecordingInfo info;
  try {
    const YAML::Node root = YAML::Load(yaml);
    if (!root.IsMap()) throw Error(source, "not a recording header (expected a YAML map)");
    if (!root["format"] || root["format"].as<std::string>() != kFormatName)
      throw Error(source, std::string("not a recording header (format must be '") + kFormatName + "')");
    info.version = need<int>(root, "version", source);
    if (info.version != kFormatVersion)
      throw Error(source, "recording format version " + std::to_string(info.version) + " is not supported (this " +
                              "library reads version " + std::to_string(kFormatVersion) + ")");
    if (root["name"]) info.name = root["name"].as<std::string>();
    if (root["created_by"]) info.created_by = root["created_by"].as<std::string>();
    const YAML::Node sensor = root["sensor"];
    if (!sensor || !sensor.IsMap()) throw Error(source, "missing 'sensor' section");
    if (sensor["id"]) info.sensor_id = sensor["id"].as<std::string>();
    if (sensor["frame_id"]) info.frame_id = sensor["frame_id"].as<std::string>();
    info.depth_intrinsics = intrinsicsYaml(sensor["depth_intrinsics"], source + " (sensor.depth_intrinsics)");
    info.depth_intrinsics.validate(source + " (sensor.depth_intrinsics)");
    if (sensor["color_intrinsics"]) {
      info.color_intrinsics = intrinsicsYaml(sensor["color_intrinsics"], source + " (sensor.color_intrinsics)");
      info.color_intrinsics.validate(source + " (sensor.color_intrinsics)");
    }
    info.depth_scale = need<double>(root, "depth_scale", source);
    if (!std::isfinite(info.depth_scale) || info.depth_scale <= 0)
      throw Error(source, "depth_scale must be a positive number of metres per unit");
    if (root["color_format"]) info.color_format = root["color_format"].as<std::string>();
    if (info.color_format != "png" && info.color_format != "jpg")
      throw Error(source, "color_format must be png or jpg");
    const long long count = need<long long>(root, "frame_count", source);
    if (count < 0) throw Error(source, "frame_count is negative");
    info.frame_count = static_cast<std::size_t>(count);
    if (root["has_groundtruth"]) info.has_groundtruth = root["has_groundtruth"].as<bool>();
    if (root["metadata"]) {
      if (!root["metadata"].IsMap()) throw Error(source, "metadata must be a map");
      for (const auto& kv : root["metadata"]) info.metadata[kv.first.as<std::string>()] = kv.second.as<std::string>();
    }
  } catch (const YAML::Exception& e) {
    throw Error(source, std::string("malformed recording header: ") + e.what());
  }
  return info;
}

std::vector<FrameRecord> parseFrameIndex(const std::string& jsonl, const std::string& source) {
  std::vector<FrameRecord> out;
  forEachLine(jsonl, source, [&](const json& j, const std::string& src) {
    FrameRecord r;
    r.index = integer<std::int64_t>(field(j, "index", src), src, "index");
    if (r.index != static_cast<std::int64_t>(out.size()))
      throw Error(src, "frame index " + std::to_string(r.index) + " out of order (expected " +
                           std::to_string(out.size()) + ")");
    r.stamp = finiteNumber(field(j, "stamp", src), src, "stamp");
    if (!out.empty() && r.stamp < out.back().stamp) throw Error(src, "time stamp goes backwards");
    if (j.contains("depth")) r.depth = relativePath(j["depth"], src, "depth");
    if (j.contains("color")) r.color = relativePath(j["color"], src, "color");
    if (r.depth.empty() && r.color.empty()) throw Error(src, "frame has neither depth nor color");
    if (j.contains("sensor_pose") && !j["sensor_pose"].is_null()) r.sensor_pose = pose(j["sensor_pose"], src, "sensor_pose");
    if (j.contains("odometry") && !j["odometry"].is_null()) r.odometry = pose(j["odometry"], src, "odometry");
    out.push_back(std::move(r));
  });
  return out;
}

std::vector<FrameTruth> parseGroundTruth(const std::string& jsonl, const std::string& source) {
  std::vector<FrameTruth> out;
  forEachLine(jsonl, source, [&](const json& j, const std::string& src) {
    FrameTruth t;
    t.index = integer<std::int64_t>(field(j, "index", src), src, "index");
    if (t.index < 0) throw Error(src, "negative frame index");
    t.stamp = finiteNumber(field(j, "stamp", src), src, "stamp");
    if (j.contains("person_mask")) t.person_mask = relativePath(j["person_mask"], src, "person_mask");
    if (j.contains("part_labels")) t.part_labels = relativePath(j["part_labels"], src, "part_labels");
    const json& persons = field(j, "persons", src);
    if (!persons.is_array()) throw Error(src, "persons must be an array");
    for (const json& p : persons) {
      if (!p.is_object()) throw Error(src, "each person must be an object");
      PersonTruth pt;
      pt.id = integer<int>(field(p, "id", src), src, "id");
      pt.head_world = vec3(field(p, "head_world", src), src, "head_world");
      pt.centroid_world = vec3(field(p, "centroid_world", src), src, "centroid_world");
      pt.head_camera = vec3(field(p, "head_camera", src), src, "head_camera");
      pt.centroid_camera = vec3(field(p, "centroid_camera", src), src, "centroid_camera");
      pt.height = finiteNumber(field(p, "height", src), src, "height");
      pt.box = box(field(p, "box", src), src);
      pt.visible_fraction = finiteNumber(field(p, "visible_fraction", src), src, "visible_fraction");
      if (pt.visible_fraction < 0 || pt.visible_fraction > 1) throw Error(src, "visible_fraction must be in [0, 1]");
      pt.occluded = field(p, "occluded", src).get<bool>();
      if (p.contains("skeleton") && !p["skeleton"].is_null()) pt.skeleton = skeletonFrom(p["skeleton"], src);
      if (p.contains("tracker_skeleton") && !p["tracker_skeleton"].is_null())
        pt.tracker_skeleton = skeletonFrom(p["tracker_skeleton"], src);
      t.persons.push_back(std::move(pt));
    }
    out.push_back(std::move(t));
  });
  return out;
}

std::vector<ActionTruth> parseActions(const std::string& jsonl, const std::string& source) {
  std::vector<ActionTruth> out;
  forEachLine(jsonl, source, [&](const json& j, const std::string& src) {
    ActionTruth a;
    a.person = integer<int>(field(j, "person", src), src, "person");
    a.label = field(j, "label", src).get<std::string>();
    if (a.label.empty()) throw Error(src, "empty action label");
    a.start = integer<std::int64_t>(field(j, "start", src), src, "start");
    a.end = integer<std::int64_t>(field(j, "end", src), src, "end");
    if (a.start < 0 || a.end < a.start) throw Error(src, "action needs 0 <= start <= end");
    out.push_back(std::move(a));
  });
  return out;
}

std::string skeletonToJson(const Skeleton& skeleton) { return skeletonJson(skeleton).dump(); }

Skeleton skeletonFromJson(const std::string& text, const std::string& source) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception&) {
    throw Error(source, "not valid JSON");
  }
  try {
    return skeletonFrom(j, source);
  } catch (const json::exception& e) {
    throw Error(source, std::string("malformed skeleton: ") + e.what());
  }
}

// ---- writer -------------------------------------------------------------------------------

struct RecordingWriter::Impl {
  std::string folder;
  std::string temp;
  RecordingInfo info;
  std::ostringstream frames, truth, actions;
  std::ostringstream mot_gt;  ///< gt/gt.txt: the truth in MOTChallenge's 9-column form
  bool committed = false;
  bool any_truth = false;
  /// A recording replaces an earlier recording or an empty folder, never a folder with other things
  /// in it (unless --force: replace_other).
  std::unique_ptr<AtomicFolder> out;
};

RecordingWriter::RecordingWriter(std::string folder, RecordingInfo info, bool replace_other)
    : impl_(std::make_unique<Impl>()) {
  if (folder.empty()) throw Error("recording", "empty output folder");
  while (folder.size() > 1 && folder.back() == '/') folder.pop_back();
  info.depth_intrinsics.validate(folder + " (depth intrinsics)");
  if (info.color_intrinsics.width != 0) info.color_intrinsics.validate(folder + " (colour intrinsics)");
  if (!std::isfinite(info.depth_scale) || info.depth_scale <= 0) throw Error(folder, "depth_scale must be positive");
  if (info.color_format != "png" && info.color_format != "jpg") throw Error(folder, "color_format must be png or jpg");
  impl_->out = std::make_unique<AtomicFolder>(folder, "recording.yaml", "a recording", replace_other);
  impl_->folder = folder;
  impl_->temp = impl_->out->tempPath();
  impl_->info = std::move(info);
  std::error_code ec;
  fs::create_directories(fs::path(impl_->temp) / "depth", ec);
  if (!ec && impl_->info.color_intrinsics.width != 0) fs::create_directories(fs::path(impl_->temp) / "color", ec);
  if (ec) throw Error(folder, "cannot create the recording folder: " + ec.message());
}

RecordingWriter::~RecordingWriter() = default;  // AtomicFolder removes an uncommitted temporary folder

void RecordingWriter::write(const Frame& frame, const FrameTruth* truth, const cv::Mat* person_mask,
                            const cv::Mat* part_labels) {
  Impl& m = *impl_;
  if (m.committed) throw Error(m.folder, "recording already committed");
  frame.validate();
  char name[32];
  std::snprintf(name, sizeof(name), "%06zu", count_);
  json line = {{"index", count_}, {"stamp", frame.stamp}};
  if (frame.hasDepth()) {
    if (frame.depth_intrinsics != m.info.depth_intrinsics)
      throw Error(m.folder, "frame " + std::to_string(count_) + " has other depth intrinsics than the recording");
    cv::Mat d16(frame.depth.size(), CV_16UC1);
    const double inv = 1.0 / m.info.depth_scale;
    for (int v = 0; v < frame.depth.rows; ++v) {
      const float* src = frame.depth.ptr<float>(v);
      std::uint16_t* dst = d16.ptr<std::uint16_t>(v);
      for (int u = 0; u < frame.depth.cols; ++u) {
        const double z = src[u];
        // Missing (NaN, <= 0) and beyond-range depth become 0 = no measurement.
        const double q = std::isfinite(z) && z > 0 ? std::round(z * inv) : 0.0;
        dst[u] = q >= 1 && q <= 65535 ? static_cast<std::uint16_t>(q) : 0;
      }
    }
    const std::string rel = std::string("depth/") + name + ".png";
    if (!cv::imwrite((fs::path(m.temp) / rel).string(), d16)) throw Error(m.folder, "cannot write " + rel);
    line["depth"] = rel;
  }
  if (frame.hasColor()) {
    if (m.info.color_intrinsics.width == 0) throw Error(m.folder, "the recording header declares no colour");
    if (frame.color_intrinsics != m.info.color_intrinsics)
      throw Error(m.folder, "frame " + std::to_string(count_) + " has other colour intrinsics than the recording");
    const std::string rel = std::string("color/") + name + "." + m.info.color_format;
    if (!cv::imwrite((fs::path(m.temp) / rel).string(), frame.color)) throw Error(m.folder, "cannot write " + rel);
    line["color"] = rel;
  }
  if (frame.sensor_pose) line["sensor_pose"] = poseJson(*frame.sensor_pose);
  if (frame.odometry) line["odometry"] = poseJson(*frame.odometry);
  m.frames << line.dump() << '\n';

  if (truth) {
    json t = {{"index", count_}, {"stamp", frame.stamp}, {"persons", json::array()}};
    auto writeImage = [&](const cv::Mat* img, const char* dir, const char* key) {
      if (!img || img->empty()) return;
      fs::create_directories(fs::path(m.temp) / dir);
      const std::string rel = std::string(dir) + "/" + name + ".png";
      if (!cv::imwrite((fs::path(m.temp) / rel).string(), *img)) throw Error(m.folder, "cannot write " + rel);
      t[key] = rel;
    };
    writeImage(person_mask, "mask", "person_mask");
    writeImage(part_labels, "labels", "part_labels");
    for (const PersonTruth& p : truth->persons) {
      json pj = {{"id", p.id},
                 {"head_world", vec3Json(p.head_world)},
                 {"centroid_world", vec3Json(p.centroid_world)},
                 {"head_camera", vec3Json(p.head_camera)},
                 {"centroid_camera", vec3Json(p.centroid_camera)},
                 {"height", p.height},
                 {"box", {p.box.x, p.box.y, p.box.width, p.box.height}},
                 {"visible_fraction", p.visible_fraction},
                 {"occluded", p.occluded}};
      if (p.skeleton) pj["skeleton"] = skeletonJson(*p.skeleton);
      if (p.tracker_skeleton) pj["tracker_skeleton"] = skeletonJson(*p.tracker_skeleton);
      t["persons"].push_back(pj);
      if (p.box.width > 0 && p.box.height > 0 && std::isfinite(p.box.x) && std::isfinite(p.box.y)) {
        MotRow row;
        row.frame = std::int64_t(count_) + 1;
        row.id = p.id;
        row.box = p.box;
        row.ground_truth = true;
        row.consider = p.visible_fraction >= kMotGtMinVisible;
        row.confidence = row.consider ? 1.0 : 0.0;
        row.object_class = 1;
        row.visibility = std::clamp(std::isfinite(p.visible_fraction) ? p.visible_fraction : 0.0, 0.0, 1.0);
        m.mot_gt << toMotLine(row) << '\n';
      }
    }
    m.truth << t.dump() << '\n';
    m.any_truth = true;
  }
  ++count_;
}

void RecordingWriter::addAction(const ActionTruth& a) {
  impl_->actions << json{{"person", a.person}, {"label", a.label}, {"start", a.start}, {"end", a.end}}.dump() << '\n';
  impl_->any_truth = true;
}

void RecordingWriter::commit() {
  Impl& m = *impl_;
  if (m.committed) return;
  if (count_ == 0) throw Error(m.folder, "no frames were written");
  m.info.frame_count = count_;
  m.info.has_groundtruth = m.any_truth;
  YAML::Emitter y;
  y << YAML::BeginMap << YAML::Key << "format" << YAML::Value << kFormatName << YAML::Key << "version" << YAML::Value
    << kFormatVersion << YAML::Key << "name" << YAML::Value << m.info.name << YAML::Key << "created_by"
    << YAML::Value << m.info.created_by << YAML::Key << "frame_count" << YAML::Value << count_ << YAML::Key
    << "depth_scale" << YAML::Value << m.info.depth_scale << YAML::Key << "color_format" << YAML::Value
    << m.info.color_format << YAML::Key << "has_groundtruth" << YAML::Value << m.info.has_groundtruth;
  y << YAML::Key << "sensor" << YAML::Value << YAML::BeginMap << YAML::Key << "id" << YAML::Value << m.info.sensor_id
    << YAML::Key << "frame_id" << YAML::Value << m.info.frame_id;
  emitIntrinsics(y, "depth_intrinsics", m.info.depth_intrinsics);
  if (m.info.color_intrinsics.width != 0) emitIntrinsics(y, "color_intrinsics", m.info.color_intrinsics);
  y << YAML::EndMap;
  if (!m.info.metadata.empty()) {
    y << YAML::Key << "metadata" << YAML::Value << YAML::BeginMap;
    for (const auto& [k, v] : m.info.metadata) y << YAML::Key << k << YAML::Value << v;
    y << YAML::EndMap;
  }
  y << YAML::EndMap;
  const fs::path temp(m.temp);
  writeFileAtomic((temp / "recording.yaml").string(), std::string(y.c_str()) + "\n");
  writeFileAtomic((temp / "frames.jsonl").string(), m.frames.str());
  if (!m.truth.str().empty()) writeFileAtomic((temp / "groundtruth.jsonl").string(), m.truth.str());
  if (!m.actions.str().empty()) writeFileAtomic((temp / "actions.jsonl").string(), m.actions.str());
  if (!m.mot_gt.str().empty()) writeFileAtomic((temp / "gt" / "gt.txt").string(), m.mot_gt.str());
  m.out->commit();  // an existing recording is set aside first and removed once the new one is in
  m.committed = true;
}

// ---- reader -------------------------------------------------------------------------------

bool isRecording(const std::string& folder) {
  std::error_code ec;
  return fs::is_regular_file(fs::path(folder) / "recording.yaml", ec);
}

RecordingSource::RecordingSource(const std::string& folder) : folder_(folder) {
  const fs::path root(folder);
  if (!fs::is_directory(root)) throw Error(folder, "no such recording folder");
  const std::string header = (root / "recording.yaml").string();
  info_ = parseRecordingInfo(readFile(header), header);
  const std::string index = (root / "frames.jsonl").string();
  records_ = parseFrameIndex(readFile(index), index);
  if (records_.size() != info_.frame_count)
    throw Error(index, "holds " + std::to_string(records_.size()) + " frames but recording.yaml says " +
                           std::to_string(info_.frame_count) + " (truncated recording?)");
  if (records_.empty()) throw Error(folder, "recording holds no frames");
  const fs::path gt = root / "groundtruth.jsonl";
  if (fs::exists(gt)) {
    truth_ = parseGroundTruth(readFile(gt.string()), gt.string());
    for (std::size_t i = 0; i < truth_.size(); ++i) {
      if (truth_[i].index >= static_cast<std::int64_t>(records_.size()))
        throw Error(gt.string(), "ground truth for frame " + std::to_string(truth_[i].index) + " beyond the last frame");
      truth_by_index_[truth_[i].index] = i;
    }
  } else if (info_.has_groundtruth && !fs::exists(root / "actions.jsonl")) {
    throw Error(gt.string(), "recording.yaml says it has ground truth but the file is missing");
  }
  const fs::path act = root / "actions.jsonl";
  if (fs::exists(act)) actions_ = parseActions(readFile(act.string()), act.string());
}

RecordingSource::~RecordingSource() = default;

void RecordingSource::seek(std::size_t index) {
  if (index > records_.size())
    throw Error(folder_, "cannot seek to frame " + std::to_string(index) + " of " + std::to_string(records_.size()));
  next_ = index;
}

bool RecordingSource::next(Frame& frame) {
  if (next_ >= records_.size()) return false;
  const FrameRecord& r = records_[next_];
  const fs::path root(folder_);
  Frame f;
  f.index = r.index;
  f.stamp = r.stamp;
  f.frame_id = info_.frame_id;
  f.sensor_pose = r.sensor_pose;
  f.odometry = r.odometry;
  if (!r.depth.empty()) {
    const std::string path = (root / r.depth).string();
    f.source = path;
    if (!fs::exists(path)) throw Error(path, "depth image listed in frames.jsonl is missing");
    const cv::Mat d = cv::imread(path, cv::IMREAD_UNCHANGED);
    if (d.empty()) throw Error(path, "cannot decode the depth image (truncated or not a PNG?)");
    if (d.type() != CV_16UC1) throw Error(path, "depth image must be 16-bit single-channel");
    if (d.cols != info_.depth_intrinsics.width || d.rows != info_.depth_intrinsics.height)
      throw Error(path, "depth image size differs from recording.yaml's depth intrinsics");
    d.convertTo(f.depth, CV_32FC1, info_.depth_scale);
    f.depth.setTo(std::numeric_limits<float>::quiet_NaN(), d == 0);
    f.depth_intrinsics = info_.depth_intrinsics;
  }
  if (!r.color.empty()) {
    const std::string path = (root / r.color).string();
    if (f.source.empty()) f.source = path;
    if (!fs::exists(path)) throw Error(path, "colour image listed in frames.jsonl is missing");
    f.color = cv::imread(path, cv::IMREAD_COLOR);
    if (f.color.empty()) throw Error(path, "cannot decode the colour image (truncated?)");
    if (info_.color_intrinsics.width == 0) throw Error(path, "recording.yaml declares no colour intrinsics");
    if (f.color.cols != info_.color_intrinsics.width || f.color.rows != info_.color_intrinsics.height)
      throw Error(path, "colour image size differs from recording.yaml's colour intrinsics");
    f.color_intrinsics = info_.color_intrinsics;
  }
  ++next_;
  frame = std::move(f);
  return true;
}

const FrameTruth* RecordingSource::truth(std::size_t index) const {
  auto it = truth_by_index_.find(static_cast<std::int64_t>(index));
  return it == truth_by_index_.end() ? nullptr : &truth_[it->second];
}

cv::Mat RecordingSource::loadTruthImage(const std::string& relative) const {
  const std::string path = (fs::path(folder_) / relative).string();
  cv::Mat m = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (m.empty()) throw Error(path, "cannot read the ground-truth image");
  return m;
}

std::vector<FrameTruth> readRecordingTruth(const std::string& folder) {
  RecordingSource source(folder);
  std::vector<FrameTruth> out;
  for (const FrameRecord& r : source.records())
    if (r.index >= 0)
      if (const FrameTruth* t = source.truth(static_cast<std::size_t>(r.index))) out.push_back(*t);
  if (out.empty()) throw Error(folder, "the recording has no ground truth (groundtruth.jsonl)");
  return out;
}

}  // namespace rgbd_people
