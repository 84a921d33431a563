// JSON Lines writers and strict readers for detections and tracks.
#include "rgbd_people/io/jsonl.h"

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <nlohmann/json.hpp>
#include <utility>

#include "rgbd_people/core/error.h"
#include "text_lines.h"
#include "rgbd_people/core/atomic_file.h"

namespace rgbd_people {
namespace {

using Json = nlohmann::ordered_json;

// ---- writing -----------------------------------------------------------------------------------

Json number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

template <class Vec>
Json numbers(const Vec& v) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(number(v[i]));
  return a;
}

Json boxJson(const cv::Rect2d& b) {
  return Json::array({number(b.x), number(b.y), number(b.width), number(b.height)});
}

// A skeleton as the "skeleton" member of a track (docs/output-formats.md): joints by name.
Json skeletonObject(const Skeleton& s) {
  Json o;
  o["joint_set"] = toString(s.jointSet());
  o["frame_id"] = s.frame_id;
  Json joints = Json::object();
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Joint& jt = s[i];
    Json j;
    j["position"] = numbers(jt.position);
    j["state"] = toString(jt.state);
    if (jt.orientation) {
      const Eigen::Quaterniond& q = *jt.orientation;
      j["orientation"] = Json::array({number(q.w()), number(q.x()), number(q.y()), number(q.z())});
    }
    joints[Skeleton::jointName(s.jointSet(), i)] = std::move(j);
  }
  o["joints"] = std::move(joints);
  return o;
}

std::string dumpLine(const Json& j, const char* what, std::int64_t frame) {
  try {
    return j.dump(-1, ' ', false, Json::error_handler_t::strict);
  } catch (const nlohmann::json::exception&) {
    // The only failure of dump() is a string that is not valid UTF-8 (a sensor id).
    throw Error(std::string(what) + " frame " + std::to_string(frame), "a sensor id is not valid UTF-8");
  }
}

// ---- reading -----------------------------------------------------------------------------------


const char* typeName(const Json& j) {
  switch (j.type()) {
    case Json::value_t::null: return "null";
    case Json::value_t::object: return "an object";
    case Json::value_t::array: return "an array";
    case Json::value_t::string: return "a string";
    case Json::value_t::boolean: return "a boolean";
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned: return "an integer";
    case Json::value_t::number_float: return "a number";
    default: return "an unsupported value";
  }
}

/// Reads the members of one line; every problem throws Error(source_line, "<member path>: ...").
class LineReader {
 public:
  explicit LineReader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& where, const std::string& problem) const {
    throw Error(source_, where.empty() ? problem : where + ": " + problem);
  }

  /// Checks `obj` is an object whose members are all in `allowed`.
  void expectObject(const Json& obj, const std::string& where, std::initializer_list<const char*> allowed) const {
    if (!obj.is_object()) fail(where.empty() ? "line" : where, std::string("expected an object, got ") + typeName(obj));
    for (auto it = obj.begin(); it != obj.end(); ++it) {
      bool known = false;
      for (const char* name : allowed) known = known || it.key() == name;
      if (!known) fail(where, "unknown member \"" + printableExcerpt(it.key()) + "\"");
    }
  }

  const Json& member(const Json& obj, const std::string& where, const char* name) const {
    auto it = obj.find(name);
    if (it == obj.end()) fail(where, std::string("missing member \"") + name + "\"");
    return *it;
  }

  static std::string path(const std::string& where, const char* name) {
    return where.empty() ? std::string(name) : where + "." + name;
  }

  /// A number; null reads as NaN.
  double toNumber(const Json& j, const std::string& where) const {
    if (j.is_null()) return std::numeric_limits<double>::quiet_NaN();
    if (!j.is_number()) fail(where, std::string("expected a number or null, got ") + typeName(j));
    return j.get<double>();
  }
  double number(const Json& obj, const std::string& where, const char* name) const {
    return toNumber(member(obj, where, name), path(where, name));
  }

  std::int64_t integer(const Json& obj, const std::string& where, const char* name, std::int64_t lo,
                       std::int64_t hi) const {
    const Json& j = member(obj, where, name);
    const std::string p = path(where, name);
    std::int64_t v = 0;
    if (j.is_number_unsigned()) {
      const auto u = j.get<std::uint64_t>();
      if (u > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) fail(p, "integer out of range");
      v = static_cast<std::int64_t>(u);
    } else if (j.is_number_integer()) {
      v = j.get<std::int64_t>();
    } else {
      fail(p, std::string("expected an integer, got ") + typeName(j));
    }
    if (v < lo || v > hi) fail(p, "integer " + std::to_string(v) + " out of range");
    return v;
  }

  bool boolean(const Json& obj, const std::string& where, const char* name) const {
    const Json& j = member(obj, where, name);
    if (!j.is_boolean()) fail(path(where, name), std::string("expected true or false, got ") + typeName(j));
    return j.get<bool>();
  }

  std::string string(const Json& j, const std::string& where) const {
    if (!j.is_string()) fail(where, std::string("expected a string, got ") + typeName(j));
    return j.get<std::string>();
  }

  /// An array of exactly `n` numbers (null = NaN) into out[0..n).
  void fixedNumbers(const Json& obj, const std::string& where, const char* name, double* out, std::size_t n) const {
    const Json& j = member(obj, where, name);
    const std::string p = path(where, name);
    if (!j.is_array()) fail(p, std::string("expected an array of ") + std::to_string(n) + " numbers, got " + typeName(j));
    if (j.size() != n)
      fail(p, "expected " + std::to_string(n) + " numbers, got " + std::to_string(j.size()));
    for (std::size_t i = 0; i < n; ++i) out[i] = toNumber(j[i], p + "[" + std::to_string(i) + "]");
  }

  Eigen::Vector3d vec3(const Json& obj, const std::string& where, const char* name) const {
    double v[3];
    fixedNumbers(obj, where, name, v, 3);
    return {v[0], v[1], v[2]};
  }

  cv::Rect2d box(const Json& obj, const std::string& where, const char* name) const {
    double v[4];
    fixedNumbers(obj, where, name, v, 4);
    return {v[0], v[1], v[2], v[3]};
  }

  const Json& array(const Json& obj, const std::string& where, const char* name) const {
    const Json& j = member(obj, where, name);
    if (!j.is_array()) fail(path(where, name), std::string("expected an array, got ") + typeName(j));
    return j;
  }

  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

/// Splits `text` into lines and calls fn(json, reader) for each non-blank one.
template <class Fn>
void forEachLine(const std::string& text, const std::string& source, Fn&& fn) {
  io_detail::forEachNonBlankLine(text, [&](std::size_t line_no, const std::string& line) {
    LineReader reader(source + ":" + std::to_string(line_no));
    Json j;
    try {
      j = Json::parse(line);
    } catch (const nlohmann::json::exception& e) {
      std::string msg = e.what();
      const std::size_t pos = msg.find("] ");
      if (pos != std::string::npos) msg = msg.substr(pos + 2);
      reader.fail("", "invalid JSON: " + printableExcerpt(msg, 200));
    }
    fn(j, reader);
  });
}

constexpr std::int64_t kI64Min = std::numeric_limits<std::int64_t>::min();
constexpr std::int64_t kI64Max = std::numeric_limits<std::int64_t>::max();
constexpr std::int64_t kIntMin = std::numeric_limits<int>::min();
constexpr std::int64_t kIntMax = std::numeric_limits<int>::max();

DetectionFrame readDetectionFrame(const Json& j, const LineReader& r) {
  r.expectObject(j, "", {"frame", "stamp", "sensor", "ground", "detections"});
  DetectionFrame f;
  f.frame = r.integer(j, "", "frame", kI64Min, kI64Max);
  f.stamp = r.number(j, "", "stamp");
  if (j.contains("sensor")) f.sensor_id = r.string(j["sensor"], "sensor");
  if (j.contains("ground")) f.ground = r.string(j["ground"], "ground");
  const Json& dets = r.array(j, "", "detections");
  f.detections.reserve(dets.size());
  for (std::size_t i = 0; i < dets.size(); ++i) {
    const std::string w = "detections[" + std::to_string(i) + "]";
    const Json& d = dets[i];
    r.expectObject(d, w,
                   {"confidence", "image_confidence", "camera_xyz", "world_xyz", "box", "height", "occluded", "sensor"});
    Detection det;
    det.confidence = r.number(d, w, "confidence");
    det.has_image_confidence = r.boolean(d, w, "image_confidence");
    det.camera_xyz = r.vec3(d, w, "camera_xyz");
    det.world_xyz = r.vec3(d, w, "world_xyz");
    det.box = r.box(d, w, "box");
    det.height = r.number(d, w, "height");
    det.occluded = r.boolean(d, w, "occluded");
    if (d.contains("sensor")) det.sensor_id = r.string(d["sensor"], w + ".sensor");
    f.detections.push_back(std::move(det));
  }
  return f;
}

Skeleton readSkeleton(const Json& j, const LineReader& r, const std::string& w) {
  r.expectObject(j, w, {"joint_set", "frame_id", "joints"});
  const std::string set_name = r.string(r.member(j, w, "joint_set"), w + ".joint_set");
  JointSet set = JointSet::Kinect20;
  if (set_name == "kinect20") set = JointSet::Kinect20;
  else if (set_name == "nite15") set = JointSet::Nite15;
  else r.fail(w + ".joint_set", "unknown joint set \"" + printableExcerpt(set_name) + "\" (kinect20, nite15)");
  Skeleton s(set);
  if (j.contains("frame_id")) s.frame_id = r.string(j["frame_id"], w + ".frame_id");
  const Json& joints = r.member(j, w, "joints");
  const std::string wj = w + ".joints";
  if (!joints.is_object()) r.fail(wj, std::string("expected an object, got ") + typeName(joints));
  for (auto it = joints.begin(); it != joints.end(); ++it)
    if (Skeleton::jointIndex(set, it.key()) < 0)
      r.fail(wj, "unknown " + set_name + " joint \"" + printableExcerpt(it.key()) + "\"");
  for (std::size_t i = 0; i < s.size(); ++i) {
    const std::string& name = Skeleton::jointName(set, i);
    const std::string wi = wj + "." + name;
    const Json& jt = r.member(joints, wj, name.c_str());
    r.expectObject(jt, wi, {"position", "state", "orientation"});
    Joint& out = s[i];
    out.position = r.vec3(jt, wi, "position");
    const std::string state = r.string(r.member(jt, wi, "state"), wi + ".state");
    if (state == "tracked") out.state = JointState::Tracked;
    else if (state == "inferred") out.state = JointState::Inferred;
    else if (state == "not_tracked") out.state = JointState::NotTracked;
    else r.fail(wi + ".state", "unknown joint state \"" + printableExcerpt(state) + "\" (tracked, inferred, not_tracked)");
    if (jt.contains("orientation")) {
      double q[4];
      r.fixedNumbers(jt, wi, "orientation", q, 4);
      out.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
    }
  }
  return s;
}

TrackFrame readTrackFrame(const Json& j, const LineReader& r) {
  r.expectObject(j, "", {"frame", "stamp", "tracks"});
  TrackFrame f;
  f.frame = r.integer(j, "", "frame", kI64Min, kI64Max);
  f.stamp = r.number(j, "", "stamp");
  const Json& tracks = r.array(j, "", "tracks");
  f.tracks.reserve(tracks.size());
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    const std::string w = "tracks[" + std::to_string(i) + "]";
    const Json& t = tracks[i];
    r.expectObject(t, w,
                   {"id", "state", "world_xyz", "velocity", "box", "height", "confidence", "age", "visible",
                    "distance", "covariance", "skeleton"});
    Track tr;
    tr.id = static_cast<int>(r.integer(t, w, "id", kIntMin, kIntMax));
    const std::string state = r.string(r.member(t, w, "state"), w + ".state");
    if (state == "new") tr.state = TrackState::New;
    else if (state == "validated") tr.state = TrackState::Validated;
    else if (state == "occluded") tr.state = TrackState::Occluded;
    else if (state == "deleted") tr.state = TrackState::Deleted;
    else r.fail(w + ".state", "unknown track state \"" + printableExcerpt(state) + "\" (new, validated, occluded, deleted)");
    tr.world_xyz = r.vec3(t, w, "world_xyz");
    double v[16];
    r.fixedNumbers(t, w, "velocity", v, 2);
    tr.velocity = {v[0], v[1]};
    tr.box = r.box(t, w, "box");
    tr.height = r.number(t, w, "height");
    tr.confidence = r.number(t, w, "confidence");
    tr.age = r.number(t, w, "age");
    tr.visible = r.boolean(t, w, "visible");
    tr.distance = r.number(t, w, "distance");
    r.fixedNumbers(t, w, "covariance", v, 16);
    for (int row = 0; row < 4; ++row)
      for (int col = 0; col < 4; ++col) tr.covariance(row, col) = v[row * 4 + col];
    if (t.contains("skeleton")) {
      tr.skeleton = readSkeleton(t["skeleton"], r, w + ".skeleton");
      tr.skeleton->person_id = tr.id;
      tr.skeleton->stamp = f.stamp;
    }
    f.tracks.push_back(std::move(tr));
  }
  return f;
}

}  // namespace

// ---- public API ----------------------------------------------------------------------------------

std::string toJsonLine(const DetectionFrame& frame) {
  Json j;
  j["frame"] = frame.frame;
  j["stamp"] = number(frame.stamp);
  if (!frame.sensor_id.empty()) j["sensor"] = frame.sensor_id;
  if (!frame.ground.empty()) j["ground"] = frame.ground;
  Json dets = Json::array();
  for (const Detection& d : frame.detections) {
    Json o;
    o["confidence"] = number(d.confidence);
    o["image_confidence"] = d.has_image_confidence;
    o["camera_xyz"] = numbers(d.camera_xyz);
    o["world_xyz"] = numbers(d.world_xyz);
    o["box"] = boxJson(d.box);
    o["height"] = number(d.height);
    o["occluded"] = d.occluded;
    if (!d.sensor_id.empty()) o["sensor"] = d.sensor_id;
    dets.push_back(std::move(o));
  }
  j["detections"] = std::move(dets);
  return dumpLine(j, "detections", frame.frame);
}

std::string toJsonLine(const TrackFrame& frame) {
  Json j;
  j["frame"] = frame.frame;
  j["stamp"] = number(frame.stamp);
  Json tracks = Json::array();
  for (const Track& t : frame.tracks) {
    Json o;
    o["id"] = t.id;
    o["state"] = toString(t.state);
    o["world_xyz"] = numbers(t.world_xyz);
    o["velocity"] = numbers(t.velocity);
    o["box"] = boxJson(t.box);
    o["height"] = number(t.height);
    o["confidence"] = number(t.confidence);
    o["age"] = number(t.age);
    o["visible"] = t.visible;
    o["distance"] = number(t.distance);
    Json cov = Json::array();
    for (int row = 0; row < 4; ++row)
      for (int col = 0; col < 4; ++col) cov.push_back(number(t.covariance(row, col)));
    o["covariance"] = std::move(cov);
    if (t.skeleton) o["skeleton"] = skeletonObject(*t.skeleton);
    tracks.push_back(std::move(o));
  }
  j["tracks"] = std::move(tracks);
  return dumpLine(j, "tracks", frame.frame);
}

std::string skeletonJsonObject(const Skeleton& skeleton) {
  return dumpLine(skeletonObject(skeleton), "skeleton", 0);
}

std::vector<DetectionFrame> parseDetectionsJsonl(const std::string& text, const std::string& source) {
  std::vector<DetectionFrame> frames;
  forEachLine(text, source, [&](const Json& j, const LineReader& r) { frames.push_back(readDetectionFrame(j, r)); });
  return frames;
}

std::vector<DetectionFrame> readDetectionsJsonl(const std::string& path) {
  return parseDetectionsJsonl(readFile(path), path);
}

std::vector<TrackFrame> parseTracksJsonl(const std::string& text, const std::string& source) {
  std::vector<TrackFrame> frames;
  forEachLine(text, source, [&](const Json& j, const LineReader& r) { frames.push_back(readTrackFrame(j, r)); });
  return frames;
}

std::vector<TrackFrame> readTracksJsonl(const std::string& path) { return parseTracksJsonl(readFile(path), path); }

// ---- writer --------------------------------------------------------------------------------------

template <class Frame>
JsonlWriter<Frame>::JsonlWriter() = default;

template <class Frame>
JsonlWriter<Frame>::JsonlWriter(const std::string& path) {
  open(path);
}

template <class Frame>
JsonlWriter<Frame>::~JsonlWriter() = default;

template <class Frame>
JsonlWriter<Frame>::JsonlWriter(JsonlWriter&&) noexcept = default;

template <class Frame>
JsonlWriter<Frame>& JsonlWriter<Frame>::operator=(JsonlWriter&&) noexcept = default;

template <class Frame>
void JsonlWriter<Frame>::open(const std::string& path) {
  file_.reset();  // discards a previous uncommitted file
  count_ = 0;
  path_ = path;
  file_ = std::make_unique<AtomicFile>(path);
  if (!file_->stream()) throw Error(path, "cannot open " + file_->tempPath() + " for writing");
}

template <class Frame>
void JsonlWriter<Frame>::write(const Frame& frame) {
  if (!file_) throw Error(path_.empty() ? "jsonl writer" : path_, "write() on a writer that is not open");
  std::string line;
  try {
    line = toJsonLine(frame);
  } catch (const Error& e) {
    throw Error(path_, e.source() + ": " + e.problem());
  }
  file_->writeLine(line);
  ++count_;
}

template <class Frame>
void JsonlWriter<Frame>::commit() {
  if (!file_) {
    if (path_.empty()) throw Error("jsonl writer", "commit() on a writer that was never opened");
    return;  // already committed
  }
  file_->commit();
  file_.reset();
}

template class JsonlWriter<DetectionFrame>;
template class JsonlWriter<TrackFrame>;

}  // namespace rgbd_people
