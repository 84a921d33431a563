// Scenarios: validation, YAML files and the built-in scenarios (docs/simulator.md, "Scenarios").
#include "rgbd_people/sim/scenario.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <sstream>

#include "rgbd_people/core/error.h"
#include "rgbd_people/sim/motion.h"
#include "yaml_reader.h"

namespace rgbd_people::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;
double deg(double rad) { return rad * 180.0 / kPi; }
double rad(double deg) { return deg * kPi / 180.0; }

using detail::Reader;
using Eigen::Vector2d;
using Kind = ScriptStep::Kind;

const std::map<std::string, Kind>& stepKinds() {
  static const std::map<std::string, Kind> k{
      {"walk", Kind::Walk}, {"run", Kind::Run}, {"stand", Kind::Stand}, {"turn", Kind::Turn}, {"action", Kind::Action}};
  return k;
}
const char* stepName(Kind k) {
  switch (k) {
    case Kind::Walk: return "walk";
    case Kind::Run: return "run";
    case Kind::Stand: return "stand";
    case Kind::Turn: return "turn";
    case Kind::Action: return "action";
  }
  return "?";
}
const std::vector<std::pair<std::string, RobotScript::Motion>>& robotMotions() {
  static const std::vector<std::pair<std::string, RobotScript::Motion>> m{{"still", RobotScript::Motion::Still},
                                                            {"translation", RobotScript::Motion::Translation},
                                                            {"rotation", RobotScript::Motion::Rotation},
                                                            {"arc", RobotScript::Motion::Arc}};
  return m;
}
std::string motionName(RobotScript::Motion m) {
  for (const auto& [name, v] : robotMotions())
    if (v == m) return name;
  return "?";
}

bool finite2(const Vector2d& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }

}  // namespace

void Scenario::validate() const {
  const std::string src = name.empty() ? std::string("scenario") : "scenario " + name;
  auto fail = [&](const std::string& what) { throw Error(src, what); };
  if (!(duration > 0) || !std::isfinite(duration)) fail("duration must be positive and finite");
  if (room.empty()) fail("room is empty");
  if (!(floor_reflectivity >= 0 && floor_reflectivity <= 1)) fail("floor_reflectivity must lie in [0, 1]");
  const RobotScript& r = robot;
  if (!finite2(r.start) || !std::isfinite(r.start_heading) || !std::isfinite(r.speed) ||
      !std::isfinite(r.turn_rate) || !std::isfinite(r.amplitude))
    fail("robot: values must be finite");
  if (r.speed < 0 || r.turn_rate < 0 || r.amplitude < 0) fail("robot: speed, turn_rate and amplitude must not be negative");
  std::set<int> ids;
  const auto& names = actionNames();
  for (const PersonScript& p : people) {
    const std::string who = "person " + std::to_string(p.id);
    if (p.id <= 0 || p.id > 65535) fail(who + ": id must lie in [1, 65535]");
    if (!ids.insert(p.id).second) fail(who + ": duplicate id");
    if (p.height && (!(*p.height >= 1.0) || !(*p.height <= 2.5))) fail(who + ": height must lie in [1.0, 2.5] m");
    if (!finite2(p.start) || !std::isfinite(p.start_heading)) fail(who + ": start must be finite");
    if (!std::isfinite(p.enter) || std::isnan(p.exit) || !(p.exit > p.enter)) fail(who + ": exit must come after enter");
    for (std::size_t i = 0; i < p.steps.size(); ++i) {
      const ScriptStep& s = p.steps[i];
      const std::string at = who + ": step " + std::to_string(i + 1) + " (" + stepName(s.kind) + ")";
      switch (s.kind) {
        case Kind::Walk:
        case Kind::Run:
          if (s.to.empty()) fail(at + ": needs at least one waypoint");
          for (const auto& w : s.to)
            if (!finite2(w)) fail(at + ": waypoints must be finite");
          if (!std::isfinite(s.speed) || s.speed < 0 || s.speed > 8) fail(at + ": speed must lie in [0, 8] m/s (0 = default)");
          break;
        case Kind::Stand:
          if (!(s.duration > 0) || !std::isfinite(s.duration)) fail(at + ": duration must be positive");
          if (std::isinf(s.face)) fail(at + ": face must be finite");
          break;
        case Kind::Turn:
          if (!(s.duration > 0) || !std::isfinite(s.duration)) fail(at + ": duration must be positive");
          if (!std::isfinite(s.rate) || s.rate == 0 || std::abs(s.rate) > 6) fail(at + ": rate must be non-zero, |rate| <= 6 rad/s");
          break;
        case Kind::Action:
          if (std::find(names.begin(), names.end(), s.action) == names.end())
            fail(at + ": unknown action '" + s.action + "'");
          break;
      }
    }
    if (p.loop && p.steps.empty()) fail(who + ": loop needs steps");
    if (p.loop && p.leave) fail(who + ": loop and leave exclude each other");
  }
}

// ---------------------------------------------------------------------------------------------
// YAML
// ---------------------------------------------------------------------------------------------

namespace {

Vector2d startPose(const Reader& r, const YAML::Node& n, const std::string& key, double& heading) {
  if (!n.IsSequence() || (n.size() != 2 && n.size() != 3)) r.fail(key, "expected [x, y] or [x, y, heading_deg]");
  const Vector2d p(r.number(n[0], key + "[0]"), r.number(n[1], key + "[1]"));
  heading = n.size() == 3 ? rad(r.number(n[2], key + "[2]")) : 0.0;
  return p;
}

ScriptStep readStep(const Reader& r, const YAML::Node& n, const std::string& key) {
  if (!n.IsMap()) r.fail(key, "expected a mapping such as {walk: [[x, y]]}, {stand: 2}, {turn: 3, rate: 1}, {action: wave}");
  ScriptStep s;
  int kinds = 0;
  for (const auto& kv : n) {
    if (!kv.first.IsScalar()) r.fail(key, "keys must be plain names");
    const auto it = stepKinds().find(kv.first.Scalar());
    if (it != stepKinds().end()) {
      s.kind = it->second;
      ++kinds;
    }
  }
  if (kinds != 1) r.fail(key, "needs exactly one of walk, run, stand, turn, action");
  const std::string name = stepName(s.kind);
  const std::string k = Reader::join(key, name);
  switch (s.kind) {
    case Kind::Walk:
    case Kind::Run: {
      r.keys(n, key, {name, "speed"});
      const YAML::Node w = n[name];
      if (!w.IsSequence() || w.size() == 0) r.fail(k, "expected a list of [x, y] waypoints");
      for (std::size_t i = 0; i < w.size(); ++i) {
        const Eigen::VectorXd v = r.vec(w[i], k + "[" + std::to_string(i) + "]", 2);
        s.to.emplace_back(v[0], v[1]);
      }
      s.speed = r.number(n, key, "speed", 0.0);
      break;
    }
    case Kind::Stand:
      r.keys(n, key, {name, "face"});
      s.duration = r.number(n[name], k);
      if (n["face"]) s.face = rad(r.number(n["face"], Reader::join(key, "face")));
      break;
    case Kind::Turn:
      r.keys(n, key, {name, "rate"});
      s.duration = r.number(n[name], k);
      s.rate = r.number(n, key, "rate", 1.0);
      break;
    case Kind::Action:
      r.keys(n, key, {name});
      s.action = r.text(n[name], k);
      break;
  }
  return s;
}

PersonScript readPerson(const Reader& r, const YAML::Node& n, const std::string& key, int default_id) {
  r.keys(n, key, {"id", "height", "female", "body", "start", "enter", "exit", "leave", "loop", "script"});
  PersonScript p;
  p.id = default_id;
  if (n["id"]) {
    const double id = r.number(n["id"], Reader::join(key, "id"));
    if (id != std::floor(id) || id < 1 || id > 65535) r.fail(Reader::join(key, "id"), "must be an integer in [1, 65535]");
    p.id = int(id);
  }
  if (n["height"]) p.height = r.number(n["height"], Reader::join(key, "height"));
  auto boolean = [&](const YAML::Node& b, const std::string& k) {
    bool v = false;
    if (!b.IsScalar() || !YAML::convert<bool>::decode(b, v)) r.fail(k, "expected true or false");
    return v;
  };
  if (n["female"]) p.female = boolean(n["female"], Reader::join(key, "female"));
  if (n["body"]) {
    const double b = r.number(n["body"], Reader::join(key, "body"));
    if (b != std::floor(b) || b < 0 || b > 1e15) r.fail(Reader::join(key, "body"), "must be a non-negative integer");
    p.body = std::uint64_t(b);
  }
  if (n["start"]) p.start = startPose(r, n["start"], Reader::join(key, "start"), p.start_heading);
  p.enter = r.number(n, key, "enter", 0.0);
  if (n["exit"]) p.exit = r.number(n["exit"], Reader::join(key, "exit"));
  if (n["loop"]) p.loop = boolean(n["loop"], Reader::join(key, "loop"));
  if (n["leave"]) p.leave = boolean(n["leave"], Reader::join(key, "leave"));
  if (const YAML::Node sc = n["script"]) {
    const std::string k = Reader::join(key, "script");
    if (!sc.IsSequence()) r.fail(k, "expected a list of steps");
    for (std::size_t i = 0; i < sc.size(); ++i) p.steps.push_back(readStep(r, sc[i], k + "[" + std::to_string(i) + "]"));
  }
  return p;
}

Scenario buildScenario(const YAML::Node& root, const std::string& source, const std::string& base_dir) {
  const Reader r(source);
  if (!root.IsMap()) r.fail("", "a scenario file must be a YAML mapping");
  r.keys(root, "", {"name", "description", "room", "light", "duration", "outfit", "faces", "skeleton", "floor_reflectivity",
                    "sensor", "robot", "people"});
  Scenario s;
  s.name = root["name"] ? r.text(root["name"], "name") : std::string("scenario");
  if (root["description"]) s.description = r.text(root["description"], "description");
  if (root["room"]) {
    s.room = r.text(root["room"], "room");
    const bool file = s.room.size() > 5 && (s.room.rfind(".yaml") == s.room.size() - 5 || s.room.rfind(".yml") == s.room.size() - 4);
    if (file && !base_dir.empty() && s.room.front() != '/') s.room = base_dir + "/" + s.room;
  }
  if (root["light"]) s.light = detail::readLight(r, root["light"], "light", Light());
  s.duration = r.positive(root, "", "duration", s.duration);
  if (root["outfit"]) {
    const double o = r.number(root["outfit"], "outfit");
    if (o != std::floor(o) || o < 0 || o > 1000) r.fail("outfit", "must be an integer in [0, 1000]");
    s.outfit = int(o);
  }
  if (const YAML::Node f = root["faces"]) {
    if (!f.IsScalar() || !YAML::convert<bool>::decode(f, s.faces)) r.fail("faces", "expected true or false");
  }
  if (root["floor_reflectivity"]) {
    s.floor_reflectivity = r.number(root["floor_reflectivity"], "floor_reflectivity");
    if (!(s.floor_reflectivity >= 0 && s.floor_reflectivity <= 1)) r.fail("floor_reflectivity", "must lie in [0, 1]");
  }
  if (root["skeleton"]) {
    const std::string k = r.text(root["skeleton"], "skeleton");
    if (k == "kinect20") s.skeleton = JointSet::Kinect20;
    else if (k == "nite15") s.skeleton = JointSet::Nite15;
    else r.fail("skeleton", "expected kinect20 or nite15, got '" + k + "'");
  }
  if (const YAML::Node sn = root["sensor"]) {
    if (!sn.IsMap()) r.fail("sensor", "expected a mapping of sensor parameters");
    for (const auto& kv : sn) {
      if (!kv.first.IsScalar() || !kv.second.IsScalar()) r.fail("sensor", "expected name: value pairs");
      s.sensor.emplace_back(kv.first.Scalar(), kv.second.Scalar());
    }
  }
  if (const YAML::Node rn = root["robot"]) {
    r.keys(rn, "robot", {"start", "motion", "speed", "turn_rate", "amplitude_deg"});
    if (rn["start"]) s.robot.start = startPose(r, rn["start"], "robot.start", s.robot.start_heading);
    if (rn["motion"]) {
      const std::string m = r.text(rn["motion"], "robot.motion");
      const auto it = std::find_if(robotMotions().begin(), robotMotions().end(),
                                   [&](const auto& kv) { return kv.first == m; });
      if (it == robotMotions().end()) r.fail("robot.motion", "expected still, translation, rotation or arc, got '" + m + "'");
      s.robot.motion = it->second;
    }
    s.robot.speed = r.number(rn, "robot", "speed", s.robot.speed);
    s.robot.turn_rate = r.number(rn, "robot", "turn_rate", s.robot.turn_rate);
    s.robot.amplitude = rad(r.number(rn, "robot", "amplitude_deg", deg(s.robot.amplitude)));
  }
  if (const YAML::Node ps = root["people"]) {
    if (!ps.IsSequence()) r.fail("people", "expected a list");
    for (std::size_t i = 0; i < ps.size(); ++i)
      s.people.push_back(readPerson(r, ps[i], "people[" + std::to_string(i) + "]", int(i) + 1));
  }
  try {
    s.validate();
  } catch (const Error& e) {  // validate() names the scenario; name the file instead
    std::string what = e.what();
    const std::string prefix = (s.name.empty() ? std::string("scenario") : "scenario " + s.name) + ": ";
    if (what.rfind(prefix, 0) == 0) what = what.substr(prefix.size());
    r.fail("", what);
  }
  return s;
}

}  // namespace

Scenario parseScenario(const std::string& yaml, const std::string& source, const std::string& base_dir) {
  const YAML::Node root = detail::loadYaml(yaml, source);
  try {
    return buildScenario(root, source, base_dir);
  } catch (const YAML::Exception& e) {
    throw Error(source, "malformed scenario (line " + std::to_string(e.mark.line + 1) + "): " + e.msg);
  }
}

Scenario loadScenario(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path, "cannot open scenario file");
  std::ostringstream text;
  text << in.rdbuf();
  if (text.str().empty()) throw Error(path, "scenario file is empty");
  const auto slash = path.find_last_of('/');
  return parseScenario(text.str(), path, slash == std::string::npos ? std::string(".") : path.substr(0, slash));
}

std::string scenarioToYaml(const Scenario& s) {
  YAML::Emitter e;
  e.SetDoublePrecision(10);
  auto xy = [&](const Vector2d& p) { e << YAML::Flow << YAML::BeginSeq << p.x() << p.y() << YAML::EndSeq; };
  auto xyh = [&](const Vector2d& p, double h) {
    e << YAML::Flow << YAML::BeginSeq << p.x() << p.y() << deg(h) << YAML::EndSeq;
  };
  e << YAML::BeginMap;
  e << YAML::Key << "name" << YAML::Value << s.name;
  if (!s.description.empty()) e << YAML::Key << "description" << YAML::Value << s.description;
  e << YAML::Key << "room" << YAML::Value << s.room;
  if (s.light) {
    e << YAML::Key << "light" << YAML::Value << YAML::Flow << YAML::BeginMap;
    e << YAML::Key << "direction" << YAML::Value << YAML::Flow << YAML::BeginSeq << s.light->direction.x()
      << s.light->direction.y() << s.light->direction.z() << YAML::EndSeq;
    e << YAML::Key << "ambient" << YAML::Value << s.light->ambient;
    e << YAML::Key << "diffuse" << YAML::Value << s.light->diffuse << YAML::EndMap;
  }
  e << YAML::Key << "duration" << YAML::Value << s.duration;
  e << YAML::Key << "outfit" << YAML::Value << s.outfit;
  if (s.faces) e << YAML::Key << "faces" << YAML::Value << true;
  e << YAML::Key << "skeleton" << YAML::Value << (s.skeleton == JointSet::Kinect20 ? "kinect20" : "nite15");
  if (s.floor_reflectivity != 1.0) e << YAML::Key << "floor_reflectivity" << YAML::Value << s.floor_reflectivity;
  if (!s.sensor.empty()) {
    e << YAML::Key << "sensor" << YAML::Value << YAML::Flow << YAML::BeginMap;
    for (const auto& [k, v] : s.sensor) e << YAML::Key << k << YAML::Value << v;
    e << YAML::EndMap;
  }
  e << YAML::Key << "robot" << YAML::Value << YAML::Flow << YAML::BeginMap;
  e << YAML::Key << "start" << YAML::Value;
  xyh(s.robot.start, s.robot.start_heading);
  e << YAML::Key << "motion" << YAML::Value << motionName(s.robot.motion);
  e << YAML::Key << "speed" << YAML::Value << s.robot.speed;
  e << YAML::Key << "turn_rate" << YAML::Value << s.robot.turn_rate;
  e << YAML::Key << "amplitude_deg" << YAML::Value << deg(s.robot.amplitude) << YAML::EndMap;
  e << YAML::Key << "people" << YAML::Value << YAML::BeginSeq;
  for (const PersonScript& p : s.people) {
    e << YAML::BeginMap;
    e << YAML::Key << "id" << YAML::Value << p.id;
    if (p.height) e << YAML::Key << "height" << YAML::Value << *p.height;
    if (p.female) e << YAML::Key << "female" << YAML::Value << *p.female;
    if (p.body) e << YAML::Key << "body" << YAML::Value << p.body;
    e << YAML::Key << "start" << YAML::Value;
    xyh(p.start, p.start_heading);
    if (p.enter != 0) e << YAML::Key << "enter" << YAML::Value << p.enter;
    if (std::isfinite(p.exit)) e << YAML::Key << "exit" << YAML::Value << p.exit;
    if (p.loop) e << YAML::Key << "loop" << YAML::Value << true;
    if (p.leave) e << YAML::Key << "leave" << YAML::Value << true;
    e << YAML::Key << "script" << YAML::Value << YAML::BeginSeq;
    for (const ScriptStep& st : p.steps) {
      e << YAML::Flow << YAML::BeginMap << YAML::Key << stepName(st.kind) << YAML::Value;
      switch (st.kind) {
        case Kind::Walk:
        case Kind::Run:
          e << YAML::Flow << YAML::BeginSeq;
          for (const auto& w : st.to) xy(w);
          e << YAML::EndSeq;
          if (st.speed > 0) e << YAML::Key << "speed" << YAML::Value << st.speed;
          break;
        case Kind::Stand:
          e << st.duration;
          if (!std::isnan(st.face)) e << YAML::Key << "face" << YAML::Value << deg(st.face);
          break;
        case Kind::Turn:
          e << st.duration << YAML::Key << "rate" << YAML::Value << st.rate;
          break;
        case Kind::Action:
          e << st.action;
          break;
      }
      e << YAML::EndMap;
    }
    e << YAML::EndSeq << YAML::EndMap;
  }
  e << YAML::EndSeq << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

// ---------------------------------------------------------------------------------------------
// Built-in scenarios
// ---------------------------------------------------------------------------------------------

namespace {

ScriptStep walk(std::vector<Vector2d> to, double speed = 0.0, bool run = false) {
  ScriptStep s;
  s.kind = run ? Kind::Run : Kind::Walk;
  s.to = std::move(to);
  s.speed = speed;
  return s;
}
ScriptStep stand(double duration, double face = std::numeric_limits<double>::quiet_NaN()) {
  ScriptStep s;
  s.kind = Kind::Stand;
  s.duration = duration;
  s.face = face;
  return s;
}
ScriptStep turn(double duration, double rate) {
  ScriptStep s;
  s.kind = Kind::Turn;
  s.duration = duration;
  s.rate = rate;
  return s;
}
ScriptStep action(const std::string& name) {
  ScriptStep s;
  s.kind = Kind::Action;
  s.action = name;
  return s;
}
PersonScript person(int id, Vector2d start, double heading, double enter) {
  PersonScript p;
  p.id = id;
  p.start = start;
  p.start_heading = heading;
  p.enter = enter;
  return p;
}

// Where people of the "lab" scenarios come from and go to: out of the camera's view for every
// robot motion (the robot starts at (0.5, 0) looking along +x), or beyond the 8 m depth range.
const Vector2d kBackDoor(8.9, -1.5);     // outside the door in the far wall
const Vector2d kLeftDoor(1.5, 3.9);      // outside the door in the left wall
const Vector2d kRightWing(0.8, -3.0);    // next to the robot, right of its view
const Vector2d kRobotStart(0.5, 0.0);

double pathLength(const Vector2d& from, const std::vector<Vector2d>& to) {
  double len = 0;
  Vector2d p = from;
  for (const auto& q : to) {
    len += (q - p).norm();
    p = q;
  }
  return len;
}

/// Adds a walk that ends by leaving the scene; returns the arrival time (turns not counted).
double leave(PersonScript& p, double t_now, const Vector2d& from, std::vector<Vector2d> to, double speed) {
  p.leave = true;
  const double t = t_now + pathLength(from, to) / speed;
  p.steps.push_back(walk(std::move(to), speed));
  return t;
}

using Situation = std::function<double(std::vector<PersonScript>&, int first_id, double t0, std::mt19937&)>;

// KTP situations (thesis B.2): each appends its people (ids from first_id, entering at t0) and
// returns its duration.
double backAndForth(std::vector<PersonScript>& out, int id, double t0, std::mt19937&) {
  PersonScript p = person(id, kBackDoor, kPi, t0);
  const double v = 1.1;
  const std::vector<Vector2d> there{{7.5, -0.6}, {3.2, -0.4}, {7.5, -0.2}};
  p.steps.push_back(walk(there, v));
  const double t = t0 + pathLength(kBackDoor, there) / v;
  const double end = leave(p, t, there.back(), {kBackDoor}, v);
  out.push_back(p);
  return end - t0;
}

double randomWalk(std::vector<PersonScript>& out, int id, double t0, std::mt19937& rng, int count) {
  const Vector2d wings[3] = {kBackDoor, kLeftDoor, kRightWing};
  std::uniform_real_distribution<double> ux(3.2, 7.2), uy(-1.6, 0.5), uv(0.8, 1.4), upause(0.0, 1.0);
  const double active = 20.0;  // "about 20 seconds"
  // Each person: enter from a wing, wander through random waypoints, leave through the same wing.
  // Waypoints are redrawn when two people would come closer than 0.7 m at the same time.
  struct Track { std::vector<std::pair<double, Vector2d>> samples; };
  std::vector<Track> planned;
  double end = 0;
  for (int k = 0; k < count; ++k) {
    PersonScript best;
    Track best_track;
    double best_end = 0;
    for (int attempt = 0; attempt < 60; ++attempt) {
      const Vector2d wing = wings[k % 3];
      PersonScript p = person(id + k, wing, 0.0, t0 + 0.8 * k);
      const double v = uv(rng);
      double t = p.enter;
      Vector2d at = wing;
      Track track;
      auto sample = [&](const Vector2d& a, const Vector2d& b, double ta, double tb) {
        for (double s = ta; s < tb; s += 0.1) track.samples.emplace_back(s, a + (b - a) * ((s - ta) / (tb - ta)));
      };
      while (t < t0 + active) {
        const Vector2d q(ux(rng), uy(rng));
        if ((q - at).norm() < 1.0) continue;
        const double dt = (q - at).norm() / v;
        sample(at, q, t, t + dt);
        p.steps.push_back(walk({q}, v));
        t += dt;
        at = q;
        if (upause(rng) < 0.25) {
          const double d = 0.5 + 1.5 * upause(rng);
          sample(at, at, t, t + d);
          p.steps.push_back(stand(d));
          t += d;
        }
      }
      sample(at, wing, t, t + (wing - at).norm() / v);
      const double arrival = leave(p, t, at, {wing}, v);
      // Collision check against the people planned so far (inside the room only).
      bool ok = true;
      for (const Track& other : planned)
        for (const auto& [ta, pa] : track.samples)
          for (const auto& [tb, pb] : other.samples)
            if (std::abs(ta - tb) < 0.05 && (pa - pb).norm() < 0.7 && pa.x() < 8.4 && pa.x() > 1.0 && std::abs(pa.y()) < 3.4) ok = false;
      best = p;
      best_track = track;
      best_end = arrival;
      if (ok) break;
    }
    planned.push_back(best_track);
    end = std::max(end, best_end);
    out.push_back(best);
  }
  return end - t0;
}

double sideBySide(std::vector<PersonScript>& out, int id, double t0, std::mt19937&) {
  // Two people enter next to the far door (beyond the depth range) and walk side by side, 0.7 m
  // apart, straight towards the robot, then leave to its right.
  const double v = 1.15;
  double end = 0;
  for (int k = 0; k < 2; ++k) {
    const double y = -1.3 + 0.7 * k;
    PersonScript p = person(id + k, Vector2d(8.1, y), kPi, t0);
    const std::vector<Vector2d> line{{3.4, y}};
    p.steps.push_back(walk(line, v));
    const double t = t0 + pathLength(p.start, line) / v;
    end = std::max(end, leave(p, t, line.back(), {Vector2d(2.4 + 0.6 * k, -2.4), kRightWing + Vector2d(0.6 * k, 0)}, v));
    out.push_back(p);
  }
  return end - t0;
}

double running(std::vector<PersonScript>& out, int id, double t0, std::mt19937&) {
  // One person runs across the room and back (at the edge of the view on both sides).
  PersonScript p = person(id, Vector2d(5.2, -3.1), kPi / 2, t0);
  const double v = 3.0;
  p.steps.push_back(stand(0.5));
  p.steps.push_back(walk({{4.6, 3.0}}, v, true));
  p.steps.push_back(stand(0.8));
  p.steps.push_back(walk({{5.2, -3.1}}, v, true));
  p.leave = true;
  out.push_back(p);
  return 0.5 + 2 * (Vector2d(4.6, 3.0) - Vector2d(5.2, -3.1)).norm() / v + 0.8;
}

double group(std::vector<PersonScript>& out, int id, double t0, std::mt19937& rng, int count) {
  // People gather in a circle around a meeting point, talk, and leave the room; the first ones come
  // from close to the robot, so they are only partly visible for a while (thesis 3.9.1).
  const Vector2d meet(4.6, -0.6);
  const Vector2d sources[5] = {kRightWing, Vector2d(-0.3, 2.6), kRightWing + Vector2d(0.7, -0.2), kBackDoor, kLeftDoor};
  const Vector2d sinks[5] = {kBackDoor, kLeftDoor, kRightWing, kRightWing + Vector2d(0.7, -0.2), Vector2d(-0.3, 2.6)};
  std::uniform_real_distribution<double> uv(0.95, 1.3), udelay(0.0, 1.5);
  const double v_all = 1.1;
  // Everybody arrives by the same time, then stays 6 s.
  double arrive = 0;
  std::vector<Vector2d> spot(count);
  for (int k = 0; k < count; ++k) {
    const double a = 2 * kPi * k / count + 0.3;
    spot[k] = meet + 0.6 * Vector2d(std::cos(a), std::sin(a));
    arrive = std::max(arrive, (spot[k] - sources[k % 5]).norm() / v_all);
  }
  const double talk_end = t0 + arrive + 1.5 + 6.0;
  double end = 0;
  for (int k = 0; k < count; ++k) {
    const Vector2d src = sources[k % 5] + Vector2d(0, 0.5 * (k / 5));
    const double walk_time = (spot[k] - src).norm() / v_all;
    PersonScript p = person(id + k, src, 0.0, t0 + (arrive - walk_time) + 0.3 * k / count);
    p.steps.push_back(walk({spot[k]}, v_all));
    const Vector2d to_centre = meet - spot[k];
    const double t_arrived = p.enter + walk_time;
    p.steps.push_back(stand(talk_end - t_arrived + udelay(rng), std::atan2(to_centre.y(), to_centre.x())));
    const Vector2d sink = sinks[k % 5] + Vector2d(0, 0.5 * (k / 5));
    const double v = uv(rng);
    end = std::max(end, leave(p, talk_end + 1.5, spot[k], {sink}, v));
    out.push_back(p);
  }
  return end - t0;
}

void setRobot(Scenario& s, RobotScript::Motion motion) {
  s.robot.motion = motion;
  s.robot.start = kRobotStart;
  s.robot.start_heading = 0.0;
}

const std::vector<std::string>& situationNames() {
  static const std::vector<std::string> n{"back-and-forth", "random-walk", "side-by-side", "running", "group"};
  return n;
}

double situation(const std::string& name, std::vector<PersonScript>& out, int id, double t0, std::mt19937& rng, int people) {
  if (name == "back-and-forth") return backAndForth(out, id, t0, rng);
  if (name == "random-walk") return randomWalk(out, id, t0, rng, people > 0 ? people : 3);
  if (name == "side-by-side") return sideBySide(out, id, t0, rng);
  if (name == "running") return running(out, id, t0, rng);
  return group(out, id, t0, rng, people > 0 ? people : 5);
}

Scenario reidSession(char session, std::uint64_t, int people) {
  // Each person walks towards the robot, turns on the spot once (every view), walks away and leaves;
  // one person at a time. Session a: lab; b: another room and light; c: b with other clothes.
  Scenario s;
  s.name = std::string("reid-") + session;
  const int n = people > 0 ? people : 10;
  const bool lab = session == 'a';
  s.room = lab ? "lab" : "office";
  if (!lab) s.light = Light{Eigen::Vector3d(-0.6, -0.2, 1.0), 0.5, 0.45};
  s.outfit = session == 'c' ? 1 : 0;
  s.faces = true;  // faces for the long-term face baseline and its Kinect frame selection
  s.robot.start = lab ? kRobotStart : Vector2d(-0.5, 0.0);
  const Vector2d in = lab ? Vector2d(6.5, -1.0) : Vector2d(5.0, -1.6);
  const Vector2d near = lab ? Vector2d(3.0, -0.3) : Vector2d(1.8, -0.9);
  const Vector2d out = lab ? Vector2d(6.5, -1.3) : Vector2d(4.4, -1.95);
  const double v = 1.1, turn_rate = 1.5, turn_time = 2 * kPi / turn_rate;
  const double each = ((near - in).norm() + (out - near).norm()) / v + turn_time + 2.0;
  for (int k = 0; k < n; ++k) {
    PersonScript p = person(k + 1, in, kPi, k * each);
    p.steps.push_back(walk({near}, v));
    p.steps.push_back(turn(turn_time, turn_rate));
    p.steps.push_back(walk({out}, v));
    p.leave = true;
    s.people.push_back(p);
  }
  s.duration = n * each;
  s.description = std::string("re-identification session ") + session + ": " + std::to_string(n) +
                  " people one at a time, " + (lab ? "lab" : "office, other light") +
                  (session == 'c' ? ", other clothes" : "");
  return s;
}

Scenario actionsScenario(std::uint64_t seed, int people) {
  // Actors in a row facing the robot, each performing all 15 actions in its own random order with a
  // short pause between them (IAS-Lab Action: 15 actions, several actors).
  Scenario s;
  const int n = people > 0 ? people : 1;
  if (n > 6) throw Error("scenario actions", "at most 6 actors fit in front of the robot");
  s.name = "actions";
  s.room = "lab";
  s.robot.start = kRobotStart;
  std::mt19937 rng(static_cast<std::mt19937::result_type>(seed * 7919 + 17));
  double longest = 0;
  for (int k = 0; k < n; ++k) {
    const double y = (k - 0.5 * (n - 1)) * 1.1;
    PersonScript p = person(k + 1, Vector2d(3.4, y), kPi, 0.0);
    std::vector<std::string> order = actionNames();
    std::shuffle(order.begin(), order.end(), rng);
    double t = 0;
    std::mt19937 timing(rng());
    for (const std::string& a : order) {
      p.steps.push_back(stand(1.0, kPi));
      p.steps.push_back(action(a));
      t += 1.0 + actionClip(a, timing).duration();
    }
    p.steps.push_back(stand(1.0, kPi));
    longest = std::max(longest, t + 1.0);
    s.people.push_back(p);
  }
  s.duration = longest + 2.0;  // action durations vary per actor: generous
  s.description = std::to_string(n) + " actor(s) performing the 15 IAS-Lab actions";
  return s;
}

/// The camera mounts of the "mount-" family (issue 27): height above the floor (m) and pitch
/// (degrees, positive looking up; the sensor's mount_tilt_deg is positive looking down).
struct MountCase {
  const char* name;
  double height, pitch;
};
const std::vector<MountCase>& mountCases() {
  static const std::vector<MountCase> m{{"mount-h0.5-up15", 0.5, 15.0},
                                        {"mount-h0.8-level", 0.8, 0.0},
                                        {"mount-h1.2-down10", 1.2, -10.0},
                                        {"mount-h1.8-down30", 1.8, -30.0}};
  return m;
}

Scenario mountScenario(const MountCase& m, std::uint64_t seed) {
  // A service robot in a hall whose floor returns no depth: one person stands 1.8 m in front of
  // the camera (feet below the image for most mounts), another walks across at 3-4 m, and a third
  // stands further back. Robot still; the camera's height and pitch are the case's.
  Scenario s;
  s.name = m.name;
  s.room = "lab";
  s.floor_reflectivity = 0.0;
  s.robot.start = kRobotStart;
  s.sensor = {{"mount_height", std::to_string(m.height)}, {"mount_tilt_deg", std::to_string(-m.pitch)}};
  std::mt19937 rng(static_cast<std::mt19937::result_type>(seed * 40503u + 7));
  std::uniform_real_distribution<double> jitter(-0.15, 0.15);
  PersonScript near = person(1, kRobotStart + Vector2d(1.8 + jitter(rng), 0.1 + jitter(rng)), kPi, 0.0);
  near.steps.push_back(stand(8.0, kPi));
  PersonScript walker = person(2, kRobotStart + Vector2d(3.5, 2.2), -kPi / 2, 0.5);
  walker.steps.push_back(walk({kRobotStart + Vector2d(3.6 + jitter(rng), -2.2)}, 1.0));
  walker.leave = true;
  PersonScript back = person(3, kRobotStart + Vector2d(4.6 + jitter(rng), -0.9), kPi, 0.0);
  back.steps.push_back(stand(8.0, kPi + 0.3));
  s.people = {near, walker, back};
  s.duration = 6.0;
  s.description = "robot camera " + std::to_string(m.height).substr(0, 3) + " m above a floor that returns no depth, pitch " +
                  std::to_string(int(m.pitch)) + " deg; people 1.8-4.6 m away (--camera-height " +
                  std::to_string(m.height).substr(0, 3) + " --camera-pitch " + std::to_string(int(m.pitch)) + ")";
  return s;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> builtinScenarios() {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& [motion, m] : robotMotions()) {
    (void)m;
    out.emplace_back("ktp-" + motion, "the five KTP situations one after another, robot " + motion);
  }
  for (const std::string& sit : situationNames())
    for (const auto& [motion, m] : robotMotions()) {
      (void)m;
      out.emplace_back("ktp-" + sit + "-" + motion, "KTP situation " + sit + ", robot " + motion);
    }
  out.emplace_back("reid-a", "re-identification session a: people one at a time in the lab");
  out.emplace_back("reid-b", "re-identification session b: the same people in the office, other light");
  out.emplace_back("reid-c", "re-identification session c: as b, other clothes");
  out.emplace_back("actions", "actors performing the 15 IAS-Lab actions (--people N actors)");
  for (const MountCase& m : mountCases()) out.emplace_back(m.name, mountScenario(m, 1).description);
  return out;
}

Scenario builtinScenario(const std::string& name, std::uint64_t seed, int people) {
  if (people < 0 || people > 50) throw Error("scenario " + name, "people must lie in [1, 50]");
  if (name == "reid-a" || name == "reid-b" || name == "reid-c") {
    Scenario s = reidSession(name.back(), seed, people);
    s.validate();
    return s;
  }
  if (name == "actions") {
    Scenario s = actionsScenario(seed, people);
    s.validate();
    return s;
  }
  for (const MountCase& m : mountCases())
    if (name == m.name) {
      if (people > 0) throw Error("scenario " + name, "the number of people is fixed in this scenario");
      Scenario s = mountScenario(m, seed);
      s.validate();
      return s;
    }
  if (name.rfind("ktp-", 0) == 0) {
    const std::string rest = name.substr(4);
    for (const auto& [motion, m] : robotMotions()) {
      const std::string suffix = motion;
      if (rest.size() < suffix.size() || rest.compare(rest.size() - suffix.size(), suffix.size(), suffix) != 0) continue;
      const std::string sit = rest.size() == suffix.size() ? "" : rest.substr(0, rest.size() - suffix.size() - 1);
      const bool all = sit.empty();
      if (!all && std::find(situationNames().begin(), situationNames().end(), sit) == situationNames().end()) break;
      if (people > 0 && sit != "random-walk" && sit != "group")
        throw Error("scenario " + name, "the number of people is fixed in this scenario (free in random-walk and group)");
      Scenario s;
      s.name = name;
      setRobot(s, m);
      std::mt19937 rng(static_cast<std::mt19937::result_type>(seed * 2654435761u + 11));
      double t = 0.5;
      int id = 1;
      for (const std::string& each : situationNames()) {
        if (!all && each != sit) continue;
        const std::size_t before = s.people.size();
        t += situation(each, s.people, id, t, rng, people) + 1.0;
        id += int(s.people.size() - before);
      }
      s.duration = t;
      s.description = all ? "KTP-like video: the five situations, robot " + motion
                          : "KTP situation " + sit + ", robot " + motion;
      s.validate();
      return s;
    }
  }
  std::string names;
  for (const auto& [n, d] : builtinScenarios()) names += (names.empty() ? "" : ", ") + n;
  throw Error("scenario " + name, "unknown built-in scenario (known: " + names + ")");
}

Scenario scenario(const std::string& name_or_path, std::uint64_t seed, int people) {
  auto ends = [&](const std::string& suf) {
    return name_or_path.size() >= suf.size() &&
           name_or_path.compare(name_or_path.size() - suf.size(), suf.size(), suf) == 0;
  };
  if (ends(".yaml") || ends(".yml")) {
    if (people > 0) throw Error(name_or_path, "the number of people of a scenario file is set in the file");
    return loadScenario(name_or_path);
  }
  return builtinScenario(name_or_path, seed, people);
}

}  // namespace rgbd_people::sim
