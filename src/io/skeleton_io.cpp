// Skeleton sequence readers: MSR Action3D (aXX_sYY_eZZ_skeleton3D.txt), UTKinect-Action3D
// (joints_sNN_eMM.txt) and the UTKinect action label files. Formats and the evidence for the
// coordinate conversions: docs/formats-skeletons.md.
#include "rgbd_people/io/skeleton_io.h"
#include "rgbd_people/io/options.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "rgbd_people/core/error.h"
#include "text_lines.h"

namespace rgbd_people {

namespace {

namespace fs = std::filesystem;

// A plausible skeleton position in metres (sensor range of a Kinect-class camera with margin).
// Values beyond these are screen coordinates (pixels / millimetres) or garbage.
constexpr double kMaxLateral = 10.0;
constexpr double kMaxDepth = 20.0;
constexpr std::size_t kJoints = 20;

std::string lineTag(std::size_t line) { return "line " + std::to_string(line) + ": "; }

// Splits `text` into lines (LF, with an optional CR before it); calls f(line_number, tokens)
// for every line that holds at least one token.
template <class F>
void forEachLine(const std::string& text, F&& f) {
  std::size_t pos = 0, number = 0;
  std::vector<std::string_view> tokens;
  const std::string_view all(text);
  while (pos < all.size()) {
    std::size_t end = all.find('\n', pos);
    if (end == std::string_view::npos) end = all.size();
    ++number;
    const std::string_view line = all.substr(pos, end - pos);
    io_detail::splitWords(line, tokens);
    if (!tokens.empty()) f(number, line, tokens);
    pos = end + 1;
  }
}

std::string quoted(std::string_view token) { return "'" + printableExcerpt(token, 24) + "'"; }

double parseNumber(std::string_view token, const std::string& source, std::size_t line, const char* what) {
  double v = 0.0;
  const char* first = token.data();
  const char* last = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(first, last, v);
  if (ec == std::errc::result_out_of_range)
    throw Error(source, lineTag(line) + what + " " + quoted(token) + " is out of range");
  if (ec != std::errc() || ptr != last)
    throw Error(source, lineTag(line) + what + " " + quoted(token) + " is not a number");
  if (!std::isfinite(v)) throw Error(source, lineTag(line) + what + " " + quoted(token) + " is not finite");
  return v;
}

// A non-negative decimal integer of at most 12 digits (no sign, no fraction).
std::int64_t parseCount(std::string_view token, const std::string& source, std::size_t line, const char* what) {
  const bool digits = !token.empty() && token.size() <= 12 &&
                      std::all_of(token.begin(), token.end(), [](char c) { return c >= '0' && c <= '9'; });
  if (!digits)
    throw Error(source, lineTag(line) + what + " " + quoted(token) + " is not a non-negative integer");
  std::int64_t v = 0;
  for (char c : token) v = v * 10 + (c - '0');
  return v;
}

void checkPeriod(const IoOptions& io) {
  if (!std::isfinite(io.default_frame_period) || io.default_frame_period <= 0.0)
    throw Error("io.default_frame_period", "must be a positive finite number of seconds, got " +
                                               std::to_string(io.default_frame_period));
}

// Stores an SDK-space position into `joint` (camera optical frame); (0,0,0) -> NotTracked.
// Returns true when the joint is a zero joint.
bool setJoint(Joint& joint, const Eigen::Vector3d& sdk, const std::string& source, std::size_t line,
              int kinect_index) {
  if (sdk.x() == 0.0 && sdk.y() == 0.0 && sdk.z() == 0.0) {
    joint.position = Eigen::Vector3d::Zero();
    joint.state = JointState::NotTracked;
    return true;
  }
  if (std::abs(sdk.x()) > kMaxLateral || std::abs(sdk.y()) > kMaxLateral || !(sdk.z() > 0.0) ||
      sdk.z() > kMaxDepth) {
    std::ostringstream os;
    os << lineTag(line) << "joint " << Skeleton::jointName(JointSet::Kinect20, kinect_index) << " at ("
       << sdk.x() << ", " << sdk.y() << ", " << sdk.z()
       << ") is not a position in metres (need |x|,|y| <= 10 and 0 < z <= 20; screen coordinates?)";
    throw Error(source, os.str());
  }
  joint.position = kinectSkeletonToOptical(sdk);
  joint.state = JointState::Tracked;
  return false;
}

std::string baseName(const std::string& path) { return fs::path(path).filename().string(); }

// A small scanner for the file-name schemes (no std::regex: its recursive matcher overflows the
// stack on long inputs, and names come from untrusted text too).
struct Scan {
  std::string_view s;
  std::size_t at = 0;
  bool lit(std::string_view w) {
    if (s.substr(at, w.size()) != w) return false;
    at += w.size();
    return true;
  }
  // 1..3 decimal digits
  std::optional<int> num() {
    std::size_t n = 0;
    int v = 0;
    while (at + n < s.size() && n < 4 && s[at + n] >= '0' && s[at + n] <= '9') v = v * 10 + (s[at + n++] - '0');
    if (n == 0 || n > 3) return std::nullopt;
    at += n;
    return v;
  }
  bool end() const { return at == s.size(); }
};

// "<prefix>NN_<second>MM" at the start of `name`: the two numbers, and how far the match went.
std::optional<std::pair<int, int>> twoNumbers(Scan& sc, char first, char second) {
  if (!sc.lit(std::string_view(&first, 1))) return std::nullopt;
  const auto a = sc.num();
  if (!a || !sc.lit("_") || !sc.lit(std::string_view(&second, 1))) return std::nullopt;
  const auto b = sc.num();
  if (!b) return std::nullopt;
  return std::pair{*a, *b};
}

bool isSequenceName(std::string_view name) {  // sNN_eMM
  Scan sc{name};
  return twoNumbers(sc, 's', 'e') && sc.end();
}

bool isLabelName(std::string_view name) {  // [A-Za-z0-9_]+
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
  });
}

// joints_sNN_eMM.txt -> (subject, execution)
std::optional<std::pair<int, int>> parseUtkinectFileName(std::string_view base) {
  Scan sc{base};
  if (!sc.lit("joints_")) return std::nullopt;
  const auto se = twoNumbers(sc, 's', 'e');
  if (!se || !sc.lit(".txt") || !sc.end()) return std::nullopt;
  return se;
}

std::string readWholeFile(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(path, "no such file");
  if (!fs::is_regular_file(path, ec)) throw Error(path, "not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path, "cannot open for reading");
  std::ostringstream os;
  os << in.rdbuf();
  if (in.bad()) throw Error(path, "read error");
  return os.str();
}

void finishSequence(SkeletonSequence& seq) {
  seq.all_zero = !seq.frames.empty() && seq.zero_frames == seq.frames.size();
}

// MSR Action3D row r (0-based) -> KinectJoint index.
constexpr int kMsrToKinect[kJoints] = {
    static_cast<int>(KinectJoint::ShoulderLeft),   static_cast<int>(KinectJoint::ShoulderRight),
    static_cast<int>(KinectJoint::ShoulderCenter), static_cast<int>(KinectJoint::Spine),
    static_cast<int>(KinectJoint::HipLeft),        static_cast<int>(KinectJoint::HipRight),
    static_cast<int>(KinectJoint::HipCenter),      static_cast<int>(KinectJoint::ElbowLeft),
    static_cast<int>(KinectJoint::ElbowRight),     static_cast<int>(KinectJoint::WristLeft),
    static_cast<int>(KinectJoint::WristRight),     static_cast<int>(KinectJoint::HandLeft),
    static_cast<int>(KinectJoint::HandRight),      static_cast<int>(KinectJoint::KneeLeft),
    static_cast<int>(KinectJoint::KneeRight),      static_cast<int>(KinectJoint::AnkleLeft),
    static_cast<int>(KinectJoint::AnkleRight),     static_cast<int>(KinectJoint::FootLeft),
    static_cast<int>(KinectJoint::FootRight),      static_cast<int>(KinectJoint::Head)};

}  // namespace

Eigen::Vector3d kinectSkeletonToOptical(const Eigen::Vector3d& p) { return {-p.x(), -p.y(), p.z()}; }

// ---- MSR Action3D ----------------------------------------------------------------------------

const std::vector<std::string>& msrAction3dActions() {
  static const std::vector<std::string> names = {
      "high arm wave", "horizontal arm wave", "hammer",       "hand catch",     "forward punch",
      "high throw",    "draw x",              "draw tick",    "draw circle",    "hand clap",
      "two hand wave", "side-boxing",         "bend",         "forward kick",   "side kick",
      "jogging",       "tennis swing",        "tennis serve", "golf swing",     "pick up & throw"};
  return names;
}

int msrAction3dToKinect(int msr_row) {
  if (msr_row < 0 || msr_row >= static_cast<int>(kJoints)) return -1;
  return kMsrToKinect[msr_row];
}

std::optional<MsrSequenceName> parseMsrAction3dName(const std::string& path) {
  // aXX_sYY_eZZ, then the end of the name, or '_' or '.' and anything
  const std::string base = baseName(path);
  Scan sc{base};
  const auto a = twoNumbers(sc, 'a', 's');
  if (!a || !sc.lit("_")) return std::nullopt;
  MsrSequenceName out;
  out.action = a->first;
  out.subject = a->second;
  if (!sc.lit("e")) return std::nullopt;
  const auto e = sc.num();
  if (!e) return std::nullopt;
  out.execution = *e;
  out.name = base.substr(0, sc.at);
  if (!sc.end() && base[sc.at] != '_' && base[sc.at] != '.') return std::nullopt;
  return out;
}

SkeletonSequence parseMsrAction3dSkeleton(const std::string& text, const std::string& source,
                                          const IoOptions& io) {
  checkPeriod(io);
  SkeletonSequence seq;
  seq.source = source;
  seq.joint_set = JointSet::Kinect20;
  if (const auto n = parseMsrAction3dName(source)) {
    // Any positive action number: MSR Action3D's own 1..20 have names; a dataset laid out the same way
    // with more actions names them in a classes.txt beside its files (pipeline readMsrAction3dClips).
    if (n->action < 1 || n->action > 999)
      throw Error(source, "action number " + std::to_string(n->action) + " in the file name is outside 1..999");
    seq.name = n->name;
    seq.action_index = n->action;
    seq.action = n->action <= static_cast<int>(msrAction3dActions().size()) ? msrAction3dActions()[n->action - 1]
                                                                            : "a" + std::to_string(n->action);
    seq.subject = n->subject;
    seq.execution = n->execution;
  } else {
    seq.name = fs::path(source).stem().string();
  }

  std::size_t row = 0, zero_joints = 0, last_line = 0;
  SkeletonFrame* frame = nullptr;
  forEachLine(text, [&](std::size_t line, std::string_view, const std::vector<std::string_view>& tok) {
    last_line = line;
    if (tok.size() != 4)
      throw Error(source, lineTag(line) + std::to_string(tok.size()) + " columns, expected 4 (x y z c)");
    Eigen::Vector3d p;
    for (int a = 0; a < 3; ++a) p[a] = parseNumber(tok[a], source, line, "coordinate");
    parseNumber(tok[3], source, line, "confidence");
    const std::size_t r = row % kJoints;
    if (r == 0) {
      const auto index = static_cast<std::int64_t>(seq.frames.size());
      seq.frames.emplace_back();
      frame = &seq.frames.back();
      frame->frame = index;
      frame->stamp = static_cast<double>(index) * io.default_frame_period;
      frame->skeletons.emplace_back(JointSet::Kinect20);
      frame->skeletons.back().stamp = frame->stamp;
      zero_joints = 0;
    }
    const int kj = kMsrToKinect[r];
    zero_joints += setJoint(frame->skeletons.back()[static_cast<std::size_t>(kj)], p, source, line, kj);
    if (r + 1 == kJoints && zero_joints == kJoints) ++seq.zero_frames;
    ++row;
  });
  if (row == 0) throw Error(source, "no skeleton rows (empty file)");
  if (row % kJoints != 0)
    throw Error(source, lineTag(last_line) + "truncated last frame: " + std::to_string(row) +
                            " rows is not a multiple of 20 (" + std::to_string(row % kJoints) +
                            " rows in the last frame)");
  finishSequence(seq);
  return seq;
}

SkeletonSequence readMsrAction3dSkeleton(const std::string& path, const IoOptions& io) {
  return parseMsrAction3dSkeleton(readWholeFile(path), path, io);
}

namespace {

template <class Match>
std::vector<std::string> listFolder(const std::string& folder, Match&& match) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) throw Error(folder, "no such folder");
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    const std::string name = e.path().filename().string();
    if (match(name) && e.is_regular_file(ec)) out.push_back(e.path().string());
  }
  if (ec) throw Error(folder, "cannot list the folder: " + ec.message());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

std::vector<SkeletonSequence> readMsrAction3dDataset(const std::string& folder, const IoOptions& io) {
  const auto files = listFolder(folder, [](const std::string& name) {
    const auto n = parseMsrAction3dName(name);
    return n && name == n->name + "_skeleton3D.txt";
  });
  if (files.empty()) throw Error(folder, "no aXX_sYY_eZZ_skeleton3D.txt files");
  std::vector<SkeletonSequence> out;
  out.reserve(files.size());
  for (const auto& f : files) out.push_back(readMsrAction3dSkeleton(f, io));
  return out;
}

// ---- UTKinect-Action3D -------------------------------------------------------------------------

const std::vector<std::string>& utkinectActions() {
  static const std::vector<std::string> names = {"walk",  "sitDown", "standUp", "pickUp",    "carry",
                                                 "throw", "push",    "pull",    "waveHands", "clapHands"};
  return names;
}

SkeletonSequence parseUtkinectJoints(const std::string& text, const std::string& source, const IoOptions& io) {
  checkPeriod(io);
  SkeletonSequence seq;
  seq.source = source;
  seq.joint_set = JointSet::Kinect20;
  const std::string base = baseName(source);
  if (const auto se = parseUtkinectFileName(base)) {
    seq.name = base.substr(7, base.size() - 7 - 4);  // strip "joints_" and ".txt"
    seq.subject = se->first;
    seq.execution = se->second;
  } else {
    seq.name = fs::path(source).stem().string();
  }

  // The joint set from the first row's width: Kinect20 (61 columns) or NiTE's 15 joints (46).
  const std::size_t nite = static_cast<std::size_t>(Skeleton::jointCount(JointSet::Nite15));
  std::size_t joints = 0;
  std::size_t rows = 0;
  forEachLine(text, [&](std::size_t line, std::string_view, const std::vector<std::string_view>& tok) {
    ++rows;
    if (joints == 0) {
      if (tok.size() == 1 + 3 * nite) {
        joints = nite;
        seq.joint_set = JointSet::Nite15;
      } else {
        joints = kJoints;
      }
    }
    if (tok.size() != 1 + 3 * joints)
      throw Error(source, lineTag(line) + std::to_string(tok.size()) + " columns, expected " +
                              (joints == kJoints ? "61 (frame number and 20 x y z)" : "46 (frame number and 15 x y z)"));
    const std::int64_t number = parseCount(tok[0], source, line, "frame number");
    Eigen::Vector3d p[kJoints];
    for (std::size_t j = 0; j < joints; ++j)
      for (int a = 0; a < 3; ++a) p[j][a] = parseNumber(tok[1 + 3 * j + a], source, line, "coordinate");
    if (!seq.frames.empty()) {
      const std::int64_t previous = seq.frames.back().frame;
      if (number < previous)
        throw Error(source, lineTag(line) + "frame number " + std::to_string(number) + " after " +
                                std::to_string(previous) + " (frame numbers must not decrease)");
      if (number == previous) {  // a second skeleton for the same frame: keep the first
        for (std::size_t j = 0; j < joints; ++j) {  // still validate it
          Joint scratch;
          setJoint(scratch, p[j], source, line, static_cast<int>(j));
        }
        ++seq.dropped_duplicates;
        return;
      }
    }
    SkeletonFrame frame;
    frame.frame = number;
    frame.stamp = static_cast<double>(number) * io.default_frame_period;
    Skeleton s(seq.joint_set);
    s.stamp = frame.stamp;
    std::size_t zeros = 0;
    for (std::size_t j = 0; j < joints; ++j) zeros += setJoint(s[j], p[j], source, line, static_cast<int>(j));
    if (zeros == joints) ++seq.zero_frames;
    frame.skeletons.push_back(std::move(s));
    seq.frames.push_back(std::move(frame));
  });
  if (rows == 0) throw Error(source, "no skeleton rows (empty file)");
  finishSequence(seq);
  return seq;
}

SkeletonSequence readUtkinectJoints(const std::string& path, const IoOptions& io) {
  return parseUtkinectJoints(readWholeFile(path), path, io);
}

UtkinectLabels parseUtkinectLabels(const std::string& text, const std::string& source) {
  UtkinectLabels out;
  std::vector<ActionSegment>* current = nullptr;
  std::set<std::string> seen_labels;
  forEachLine(text, [&](std::size_t line, std::string_view raw, const std::vector<std::string_view>& tok) {
    const std::size_t colon = raw.find(':');
    if (colon == std::string_view::npos) {
      const std::string name(tok[0]);
      if (tok.size() != 1 || !isSequenceName(name))
        throw Error(source, lineTag(line) + "expected a sequence name sNN_eMM or 'action: start end', got " +
                                quoted(raw));
      if (out.count(name)) throw Error(source, lineTag(line) + "sequence " + name + " listed twice");
      current = &out[name];
      seen_labels.clear();
      return;
    }
    if (!current) throw Error(source, lineTag(line) + "action segment before any sequence name");
    std::string_view label = raw.substr(0, colon);
    while (!label.empty() && (label.front() == ' ' || label.front() == '\t')) label.remove_prefix(1);
    while (!label.empty() && (label.back() == ' ' || label.back() == '\t')) label.remove_suffix(1);
    const std::string name(label);
    if (!isLabelName(name))
      throw Error(source, lineTag(line) + "bad action label " + quoted(label));
    if (!seen_labels.insert(name).second)
      throw Error(source, lineTag(line) + "action " + name + " listed twice for this sequence");
    std::vector<std::string> values;
    std::istringstream is{std::string(raw.substr(colon + 1))};
    for (std::string v; is >> v;) values.push_back(v);
    if (values.size() != 2)
      throw Error(source, lineTag(line) + "expected 'action: start end', got " + quoted(raw));
    if (values[0] == "NaN" && values[1] == "NaN") return;  // action absent from this sequence
    ActionSegment seg;
    seg.label = name;
    seg.start = parseCount(values[0], source, line, "start frame");
    seg.end = parseCount(values[1], source, line, "end frame");
    if (seg.start > seg.end)
      throw Error(source, lineTag(line) + "start frame " + values[0] + " after end frame " + values[1]);
    current->push_back(std::move(seg));
  });
  if (out.empty()) throw Error(source, "no sequence in the label file");
  return out;
}

UtkinectLabels readUtkinectLabels(const std::string& path) { return parseUtkinectLabels(readWholeFile(path), path); }

std::vector<SkeletonSequence> readUtkinectDataset(const std::string& folder, const std::string& label_file,
                                                  const IoOptions& io) {
  const auto files =
      listFolder(folder, [](const std::string& name) { return parseUtkinectFileName(name).has_value(); });
  if (files.empty()) throw Error(folder, "no joints_sNN_eMM.txt files");
  UtkinectLabels labels;
  std::string label_path;
  if (!label_file.empty()) {
    const fs::path lp(label_file);
    label_path = lp.is_absolute() ? lp.string() : (fs::path(folder) / lp).string();
    labels = readUtkinectLabels(label_path);
  }
  std::vector<SkeletonSequence> out;
  out.reserve(files.size());
  for (const auto& f : files) {
    SkeletonSequence seq = readUtkinectJoints(f, io);
    if (!label_file.empty()) {
      const auto it = labels.find(seq.name);
      if (it == labels.end()) throw Error(label_path, "no entry for sequence " + seq.name);
      seq.segments = it->second;
    }
    out.push_back(std::move(seq));
  }
  return out;
}

// Without options: the defaults of IoOptions.
SkeletonSequence parseMsrAction3dSkeleton(const std::string& text, const std::string& source) {
  return parseMsrAction3dSkeleton(text, source, IoOptions());
}
SkeletonSequence readMsrAction3dSkeleton(const std::string& path) { return readMsrAction3dSkeleton(path, IoOptions()); }
std::vector<SkeletonSequence> readMsrAction3dDataset(const std::string& folder) {
  return readMsrAction3dDataset(folder, IoOptions());
}
SkeletonSequence parseUtkinectJoints(const std::string& text, const std::string& source) {
  return parseUtkinectJoints(text, source, IoOptions());
}
SkeletonSequence readUtkinectJoints(const std::string& path) { return readUtkinectJoints(path, IoOptions()); }
std::vector<SkeletonSequence> readUtkinectDataset(const std::string& folder, const std::string& label_file) {
  return readUtkinectDataset(folder, label_file, IoOptions());
}
}  // namespace rgbd_people
