// The synthetic world in motion (docs/simulator.md).
#include "rgbd_people/sim/world.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "rgbd_people/core/error.h"
#include "rgbd_people/sim/motion.h"
#include "rgbd_people/sim/tracker_skeleton.h"
#include "rgbd_people/sim/truth.h"

namespace rgbd_people::sim {

namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
using Kind = ScriptStep::Kind;

/// splitmix64: independent streams from one seed.
std::uint64_t mix(std::uint64_t seed, std::uint64_t a, std::uint64_t b = 0) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ull * (a + 1) + 0xbf58476d1ce4e5b9ull * (b + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}
std::mt19937 rngFor(std::uint64_t seed, std::uint64_t a, std::uint64_t b = 0) {
  const std::uint64_t m = mix(seed, a, b);
  std::seed_seq seq{std::uint32_t(m), std::uint32_t(m >> 32)};
  return std::mt19937(seq);
}

double wrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

/// Triangle wave through 0 with unit slope and amplitude 1 (period 4).
double triangle(double u) {
  const double p = std::fmod(std::fmod(u + 1.0, 4.0) + 4.0, 4.0);  // 0..4, p = 1 at u = 0
  return p < 2.0 ? p - 1.0 : 3.0 - p;
}

constexpr double kQuickTurnRate = 2.5;   // rad/s, turning on the spot before walking off
constexpr double kTurnBeforeWalk = 0.5;  // rad: larger heading changes turn first
constexpr double kRobotRange = 1.5;      // m, Translation/Arc drive back and forth over this distance

void shiftUp(Primitive& p, double dz) {
  switch (p.kind) {
    case Primitive::Kind::Capsule:
      p.capsule.a.z() += dz;
      p.capsule.b.z() += dz;
      break;
    case Primitive::Kind::Ellipsoid: p.ellipsoid.centre.z() += dz; break;
    case Primitive::Kind::Box: p.box.centre.z() += dz; break;
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// PersonAnimator
// ---------------------------------------------------------------------------------------------

struct PersonAnimator::Segment {
  enum class Type { Stand, Turn, Path, Action } type = Type::Stand;
  double t0 = 0, t1 = 0;
  Vector2d position{0, 0};
  double heading = 0, rate = 0;
  std::optional<PathMotion> path;
  Clip clip;
};

PersonAnimator::PersonAnimator(const PersonScript& script, const BodyShape& shape, double scenario_duration,
                               unsigned idle_seed, std::uint64_t action_seed)
    : shape_(shape), enter_(script.enter), exit_(script.exit), idle_seed_(idle_seed) {
  Vector2d pos = script.start;
  double heading = script.start_heading;
  double t = script.enter;
  const double horizon = std::min(script.exit, scenario_duration);
  auto add = [&](Segment s) { segments_.push_back(std::make_shared<const Segment>(std::move(s))); };
  auto turnTo = [&](double target, double max_time) {
    const double delta = wrapAngle(target - heading);
    if (std::abs(delta) < 1e-3) return 0.0;
    const double d = std::min(std::abs(delta) / kQuickTurnRate, max_time);
    Segment s;
    s.type = Segment::Type::Turn;
    s.t0 = t;
    s.t1 = t + d;
    s.position = pos;
    s.heading = heading;
    s.rate = delta > 0 ? kQuickTurnRate : -kQuickTurnRate;
    add(s);
    heading += s.rate * d;
    t += d;
    return d;
  };
  std::mt19937 action_rng = rngFor(action_seed, 0);
  std::size_t steps_done = 0;
  for (std::size_t i = 0; !script.steps.empty() && t < horizon; ++i) {
    if (i == script.steps.size()) {
      if (!script.loop) break;
      i = 0;
    }
    const ScriptStep& st = script.steps[i];
    ++steps_done;
    switch (st.kind) {
      case Kind::Walk:
      case Kind::Run: {
        std::vector<Vector2d> pts{pos};
        for (const Vector2d& w : st.to)
          if ((w - pts.back()).norm() > 1e-6) pts.push_back(w);
        if (pts.size() < 2) break;
        const Vector2d d = pts[1] - pts[0];
        const double dir = std::atan2(d.y(), d.x());
        // A person entering the scene walks straight in; later walks turn on the spot first.
        if (steps_done == 1 && t == script.enter) heading = dir;
        else if (std::abs(wrapAngle(dir - heading)) > kTurnBeforeWalk) turnTo(dir, 10.0);
        const bool run = st.kind == Kind::Run;
        const double speed = st.speed > 0 ? st.speed : (run ? 3.0 : 1.3);
        Segment s;
        s.type = Segment::Type::Path;
        s.path.emplace(shape, pts, speed, run, t);
        s.t0 = t;
        s.t1 = s.path->endTime();
        pos = pts.back();
        heading = s.path->headingAt(s.path->length());
        t = s.t1;
        add(std::move(s));
        break;
      }
      case Kind::Stand: {
        double left = st.duration;
        if (!std::isnan(st.face)) left -= turnTo(st.face, left);
        if (left > 0) {
          Segment s;
          s.type = Segment::Type::Stand;
          s.t0 = t;
          s.t1 = t + left;
          s.position = pos;
          s.heading = heading;
          add(s);
          t += left;
        }
        break;
      }
      case Kind::Turn: {
        Segment s;
        s.type = Segment::Type::Turn;
        s.t0 = t;
        s.t1 = t + st.duration;
        s.position = pos;
        s.heading = heading;
        s.rate = st.rate;
        add(s);
        heading = wrapAngle(heading + st.rate * st.duration);
        t += st.duration;
        break;
      }
      case Kind::Action: {
        Segment s;
        s.type = Segment::Type::Action;
        s.clip = actionClip(st.action, action_rng, shape);
        s.t0 = t;
        s.t1 = t + s.clip.duration();
        s.position = pos;
        s.heading = heading;
        // Where the clip leaves the actor (walk, turn_around move or turn it).
        const BodyPose end = placePose(s.clip.at(shape, s.clip.duration()), pos, heading);
        actions_.push_back({st.action, s.t0, s.t1});
        pos = end.position;
        heading = wrapAngle(end.heading);
        t = s.t1;
        add(std::move(s));
        break;
      }
    }
    if (steps_done > 100000) throw Error("person " + std::to_string(script.id), "script makes no progress in time");
  }
  if (script.leave) exit_ = std::min(exit_, t);
  // Standing at the end, until the scenario ends.
  Segment s;
  s.type = Segment::Type::Stand;
  s.t0 = t;
  s.t1 = std::numeric_limits<double>::infinity();
  s.position = pos;
  s.heading = heading;
  add(s);
}

BodyPose PersonAnimator::at(double t) const {
  // First segment whose end lies after t (segments are contiguous in time).
  auto it = std::lower_bound(segments_.begin(), segments_.end(), t,
                             [](const std::shared_ptr<const Segment>& s, double v) { return s->t1 <= v; });
  if (it == segments_.end()) --it;
  const Segment& s = **it;
  const double local = std::max(0.0, t - s.t0);
  switch (s.type) {
    case Segment::Type::Stand: return placePose(standingPose(shape_, t, idle_seed_), s.position, s.heading);
    case Segment::Type::Turn: return placePose(turningPose(shape_, local, s.rate), s.position, s.heading);
    case Segment::Type::Path: return s.path->at(t);
    case Segment::Type::Action: return placePose(s.clip.at(shape_, local), s.position, s.heading);
  }
  return BodyPose();
}

// ---------------------------------------------------------------------------------------------
// World
// ---------------------------------------------------------------------------------------------

struct World::Impl {
  std::vector<PersonAnimator> animators;
  std::unique_ptr<KinectSensor> sensor;
  std::unique_ptr<OdometrySimulator> odometry;
  std::vector<TrackerSkeletonSimulator> trackers;  // one simulated skeletal tracker per person
  std::vector<Primitive> primitives;
  std::vector<std::pair<std::size_t, std::size_t>> ranges;  // per person: [begin, end) in primitives
};

World::World(Scenario scenario, const WorldOptions& config, std::uint64_t seed, std::size_t frames)
    : impl_(std::make_unique<Impl>()), scenario_(std::move(scenario)), config_(config), seed_(seed) {
  scenario_.validate();
  for (const auto& [key, value] : scenario_.sensor) {
    std::string problem;
    if (!setOptionText(config_.sensor, key, value, &problem))
      throw Error("scenario " + scenario_.name, "sensor." + key + " '" + printableExcerpt(value) + "': " + problem);
  }
  config_.sensor.seed = int(mix(seed, 7) & 0x7fffffff);
  scene_ = sim::scene(scenario_.room);
  if (scenario_.light) scene_.light = *scenario_.light;
  // A floor that returns no depth (issue 27): the floor plane's near-infrared reflectivity; the
  // ceiling (normal pointing down) keeps its own.
  if (scenario_.floor_reflectivity != 1.0)
    for (Plane& p : scene_.planes)
      if (p.normal.dot(scene_.floorNormal()) > 0.99) p.material.ir_reflectivity = scenario_.floor_reflectivity;
  const double fps = config_.sensor.frame_rate;
  if (!(fps > 0) || !std::isfinite(fps)) throw Error("scenario " + scenario_.name, "sensor.frame_rate must be positive");
  frames_ = frames > 0 ? frames : std::size_t(std::floor(scenario_.duration * fps + 1e-9));
  if (frames_ == 0) throw Error("scenario " + scenario_.name, "lasts less than one frame");
  for (const PersonScript& p : scenario_.people) {
    const std::uint64_t body = p.body ? p.body : std::uint64_t(p.id);
    WorldPerson w;
    w.id = p.id;
    std::mt19937 rb = rngFor(seed, 1, body);
    for (int tries = 0;; ++tries) {
      const double h = p.height ? *p.height : 0.0;
      w.shape = p.height ? BodyShape::sample(rb, h, h) : BodyShape::sample(rb);
      if (!p.female || w.shape.female == *p.female || tries > 200) break;
    }
    std::mt19937 rc = rngFor(seed, 2, body * 1009 + std::uint64_t(scenario_.outfit));
    w.clothing = Clothing::sample(rc);
    if (scenario_.faces) {
      // The face, skin and hair are the person's, not the outfit's: those of outfit 0.
      std::mt19937 r0 = rngFor(seed, 2, body * 1009);
      const Clothing own = Clothing::sample(r0);
      w.clothing.skin = own.skin;
      w.clothing.hair = own.hair;
      w.clothing.hair_style = own.hair_style;
      w.clothing.face = true;
    }
    people_.push_back(w);
    impl_->animators.emplace_back(p, w.shape, scenario_.duration, unsigned(mix(seed, 3, body) & 0xffff),
                                  mix(seed, 4, std::uint64_t(p.id)));
  }
  impl_->primitives.reserve(people_.size() * kBodyPrimitiveCount);
  rewind();
}

World::~World() = default;

const Intrinsics& World::intrinsics() const { return impl_->sensor->intrinsics(); }

void World::rewind() {
  impl_->sensor = std::make_unique<KinectSensor>(config_.sensor, config_.io);
  impl_->odometry = std::make_unique<OdometrySimulator>(config_.sensor, robotPose(0.0), mix(seed_, 5));
  impl_->trackers.clear();
  for (const WorldPerson& p : people_) impl_->trackers.emplace_back(config_.sim_skeleton, mix(seed_, 6, std::uint64_t(p.id)));
  next_ = 0;
}

Pose World::robotPose(double t) const {
  const RobotScript& r = scenario_.robot;
  Vector2d p = r.start;
  double yaw = r.start_heading;
  const Vector2d fwd(std::cos(r.start_heading), std::sin(r.start_heading));
  switch (r.motion) {
    case RobotScript::Motion::Still: break;
    case RobotScript::Motion::Translation: {
      // Forward over kRobotRange, back, and again (constant speed).
      const double s = r.speed > 0 ? 0.5 * kRobotRange * (1.0 + triangle(2.0 * r.speed * t / kRobotRange - 1.0)) : 0.0;
      p += fwd * s;
      break;
    }
    case RobotScript::Motion::Rotation:
      if (r.amplitude > 0 && r.turn_rate > 0) yaw += r.amplitude * triangle(r.turn_rate * t / r.amplitude);
      break;
    case RobotScript::Motion::Arc: {
      // Along a circle of radius speed / turn_rate, forward over kRobotRange and back.
      if (r.speed <= 0) break;
      const double s = 0.5 * kRobotRange * (1.0 + triangle(2.0 * r.speed * t / kRobotRange - 1.0));
      const double k = r.turn_rate / r.speed;  // curvature
      const double dyaw = k * s;
      if (std::abs(k) < 1e-9) {
        p += fwd * s;
      } else {
        const Vector2d left(-fwd.y(), fwd.x());
        p += fwd * (std::sin(dyaw) / k) + left * ((1.0 - std::cos(dyaw)) / k);
      }
      yaw += dyaw;
      break;
    }
  }
  // The base stands on the (possibly tilted) floor: its z axis is the floor normal.
  const Vector3d n = scene_.floorNormal();
  Pose T = Pose::Identity();
  T.linear() = Eigen::Quaterniond::FromTwoVectors(Vector3d::UnitZ(), n).toRotationMatrix() *
               Eigen::AngleAxisd(yaw, Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Vector3d(p.x(), p.y(), scene_.floorHeight(p.x(), p.y()));
  return T;
}

std::size_t World::framesWithPeopleInView() const {
  const Intrinsics& K = intrinsics();
  std::size_t count = 0;
  for (std::size_t i = 0; i < frames_; ++i) {
    const double t = double(i) / config_.sensor.frame_rate;
    const Pose T_camera_world = cameraPoseOnRobot(robotPose(t), config_.sensor).inverse();
    bool any = false;
    for (std::size_t k = 0; k < people_.size() && !any; ++k) {
      if (!impl_->animators[k].present(t)) continue;
      const Eigen::Vector2d xy = impl_->animators[k].at(t).position;
      const Vector3d p = T_camera_world * Vector3d(xy.x(), xy.y(), scene_.floorHeight(xy.x(), xy.y()) + 1.0);
      if (!(p.z() > 0.3) || p.norm() > config_.sensor.max_range) continue;
      const Eigen::Vector2d uv = K.project(p);
      any = uv.x() >= 0 && uv.y() >= 0 && uv.x() < K.width && uv.y() < K.height;
    }
    count += any;
  }
  return count;
}

bool World::next(WorldFrame& out) {
  if (next_ >= frames_) return false;
  const double t = double(next_) / config_.sensor.frame_rate;
  Impl& im = *impl_;
  im.primitives.clear();
  im.ranges.assign(people_.size(), {0, 0});
  std::vector<BodyPose> poses(people_.size());
  std::vector<double> lift(people_.size(), 0.0);
  for (std::size_t i = 0; i < people_.size(); ++i) {
    if (!im.animators[i].present(t)) continue;
    poses[i] = im.animators[i].at(t);
    const std::size_t begin = im.primitives.size();
    appendBodyPrimitives(people_[i].shape, people_[i].clothing, poses[i], people_[i].id, im.primitives);
    // People stand vertically on the floor: lift the body to the floor's height below it.
    lift[i] = scene_.floorHeight(poses[i].position.x(), poses[i].position.y());
    if (lift[i] != 0.0)
      for (std::size_t k = begin; k < im.primitives.size(); ++k) shiftUp(im.primitives[k], lift[i]);
    im.ranges[i] = {begin, im.primitives.size()};
  }
  out.robot_pose = robotPose(t);
  const Pose T_world_camera = cameraPoseOnRobot(out.robot_pose, config_.sensor);
  const Pose odom = im.odometry->update(out.robot_pose);
  out.sensor = im.sensor->capture(scene_, im.primitives, T_world_camera, t, odom);

  // Ground truth.
  FrameTruth& truth = out.truth;
  truth = FrameTruth();
  truth.index = out.sensor.frame.index;
  truth.stamp = t;
  const Pose T_camera_world = T_world_camera.inverse();
  const Intrinsics& in = out.sensor.frame.color_intrinsics.valid() ? out.sensor.frame.color_intrinsics
                                                                    : out.sensor.frame.depth_intrinsics;
  for (std::size_t i = 0; i < people_.size(); ++i) {
    if (im.ranges[i].second == im.ranges[i].first) {  // absent: the skeletal tracker loses the person
      im.trackers[i].reset();
      continue;
    }
    const int id = people_[i].id;
    const auto px = std::find_if(out.sensor.people.begin(), out.sensor.people.end(),
                                 [&](const PersonPixels& p) { return p.person == id; });
    const BodyShape& shape = people_[i].shape;
    const Vector3d up(0, 0, lift[i]);
    Skeleton world_sk = bodySkeleton(shape, poses[i], scenario_.skeleton, id);
    for (std::size_t j = 0; j < world_sk.size(); ++j) world_sk[j].position += up;
    Skeleton sk = toFrame(world_sk, T_camera_world, out.sensor.frame.frame_id);
    sk.stamp = t;
    const double visible = px == out.sensor.people.end() ? 0.0 : px->visibleFraction();
    const auto joints = jointVisibility(sk, out.sensor.frame.depth_intrinsics, out.sensor.true_depth,
                                        out.sensor.person, id, config_.sim_skeleton);
    std::optional<Skeleton> reported = im.trackers[i].observe(sk, joints, visible, t);
    if (px == out.sensor.people.end() || px->visible == 0) continue;
    PersonTruth pt;
    pt.id = id;
    pt.head_world = headTop(shape, forwardKinematics(shape, poses[i])) + up;
    const std::vector<Primitive> mine(im.primitives.begin() + long(im.ranges[i].first),
                                      im.primitives.begin() + long(im.ranges[i].second));
    pt.centroid_world = bodyCentroid(mine, id);
    pt.head_camera = T_camera_world * pt.head_world;
    pt.centroid_camera = T_camera_world * pt.centroid_world;
    pt.height = shape.height;
    pt.box = ktpBoxWorld(pt.head_world, scene_.floorNormal(), scene_.floorHeight(pt.head_world.x(), pt.head_world.y()),
                         T_world_camera, in);
    // Visible pixels / unoccluded pixels counts inside the image only; the part of the body outside
    // the image is estimated from the KTP box (clipped area / full area).
    const cv::Rect2d full = ktpBoxWorld(pt.head_world, scene_.floorNormal(),
                                        scene_.floorHeight(pt.head_world.x(), pt.head_world.y()), T_world_camera, in,
                                        false);
    const double in_image = full.area() > 0 ? std::clamp(pt.box.area() / full.area(), 0.0, 1.0) : 0.0;
    pt.visible_fraction = visible * in_image;
    pt.occluded = visible < kOccludedBelow;
    pt.skeleton = std::move(sk);
    pt.tracker_skeleton = std::move(reported);
    truth.persons.push_back(std::move(pt));
  }
  ++next_;
  return true;
}

std::vector<ActionTruth> World::actions() const {
  std::vector<ActionTruth> out;
  const double fps = config_.sensor.frame_rate;
  for (std::size_t i = 0; i < people_.size(); ++i)
    for (const auto& a : impl_->animators[i].actions()) {
      ActionTruth at;
      at.person = people_[i].id;
      at.label = a.label;
      at.start = std::int64_t(std::ceil(a.start * fps - 1e-9));
      at.end = std::int64_t(std::floor(a.end * fps + 1e-9));
      if (at.start >= std::int64_t(frames_)) continue;
      at.end = std::min<std::int64_t>(at.end, std::int64_t(frames_) - 1);
      if (at.end >= at.start) out.push_back(at);
    }
  std::sort(out.begin(), out.end(), [](const ActionTruth& a, const ActionTruth& b) {
    return a.start != b.start ? a.start < b.start : a.person < b.person;
  });
  return out;
}

RecordingInfo World::recordingInfo() const {
  RecordingInfo info;
  info.name = scenario_.name;
  info.created_by = "rgbd-people simulate";
  const Intrinsics& in = impl_->sensor->intrinsics();
  info.depth_intrinsics = in;
  info.color_intrinsics = in;
  info.frame_count = frames_;
  info.has_groundtruth = true;
  info.metadata["scenario"] = scenario_.name;
  info.metadata["seed"] = std::to_string(seed_);
  info.metadata["room"] = scenario_.room;
  info.metadata["people"] = std::to_string(people_.size());
  info.metadata["robot_motion"] = [&] {
    switch (scenario_.robot.motion) {
      case RobotScript::Motion::Still: return "still";
      case RobotScript::Motion::Translation: return "translation";
      case RobotScript::Motion::Rotation: return "rotation";
      case RobotScript::Motion::Arc: return "arc";
    }
    return "?";
  }();
  return info;
}

// ---------------------------------------------------------------------------------------------
// WorldSource, recordings
// ---------------------------------------------------------------------------------------------

WorldSource::WorldSource(Scenario scenario, const WorldOptions& config, std::uint64_t seed, std::size_t frames)
    : world_(std::move(scenario), config, seed, frames) {}

bool WorldSource::next(Frame& frame) {
  if (!world_.next(last_)) return false;
  frame = last_.sensor.frame;
  return true;
}

void WorldSource::seek(std::size_t index) {
  if (index > world_.frameCount())
    throw Error(name(), "cannot seek to frame " + std::to_string(index) + " of " + std::to_string(world_.frameCount()));
  if (index < world_.nextIndex()) world_.rewind();
  while (world_.nextIndex() < index) world_.next(last_);
}

void writeWorldRecording(World& world, const std::string& folder,
                         const std::function<void(std::size_t, std::size_t)>& progress, bool replace_other) {
  world.rewind();
  RecordingWriter writer(folder, world.recordingInfo(), replace_other);
  WorldFrame f;
  const std::size_t total = world.frameCount();
  while (world.next(f)) {
    writer.write(f.sensor.frame, &f.truth, &f.sensor.person, &f.sensor.part);
    if (progress) progress(writer.framesWritten(), total);
  }
  for (const ActionTruth& a : world.actions()) writer.addAction(a);
  writer.commit();
}

}  // namespace rgbd_people::sim
