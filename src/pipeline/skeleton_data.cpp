// Generated people for the skeletal tracker (issue 10; docs/skeleton.md, "Data" and "Labels"):
// every clip is its own little world (one person, a floor, a wall, maybe an occluder) seen by the
// Kinect sensor model, deterministic from (seed, suite, body id), rendered in parallel.
#include "rgbd_people/config/config.h"
#include "rgbd_people/pipeline/skeleton_data.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <mutex>
#include <random>

#include "rgbd_people/core/error.h"
#include "rgbd_people/pose/person_crop.h"
#include "rgbd_people/pose/skeleton_estimator.h"
#include "rgbd_people/sim/body.h"
#include "rgbd_people/sim/motion.h"
#include "rgbd_people/sim/render.h"
#include "rgbd_people/sim/scene.h"
#include "rgbd_people/sim/sensor.h"
#include "rgbd_people/sim/tracker_skeleton.h"
#include "skeleton_internal.h"
#include "rgbd_people/core/parallel.h"
#include "rgbd_people/core/statistics.h"

namespace rgbd_people::pose {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kFps = 30.0;
constexpr int kPersonId = 1;    // the person of every view
constexpr int kOccluderId = 2;  // a person standing in front

using Eigen::Vector2d;
using Eigen::Vector3d;
using KJ = KinectJoint;

void require(bool ok, const std::string& problem) {
  if (!ok) throw Error("skeleton data", problem);
}

// splitmix64 streams from one seed (independent of the thread that renders a clip).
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

double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

// ---- suites ---------------------------------------------------------------------------------------

enum class Angles { Any, Frontal, Back, Side };

struct SuiteDef {
  std::string name, description;
  int stream = 0;  // rng stream of the suite
  int clips = 30, frames = 10;
  Angles angles = Angles::Any;
  double min_distance = 1.0, max_distance = 5.0;
  double occluded = 0.0;       // fraction of clips with an occluder
  double border_crop = 0.0;    // fraction of clips cut by the image border
  double min_in_view = 0.9;    // fraction of the true joints inside the image in every frame
  bool train = false;
  bool hidden = false;         // not listed by skeletonSuites() (train, bench)
};

const std::vector<SuiteDef>& suiteDefs() {
  static const std::vector<SuiteDef> defs = [] {
    std::vector<SuiteDef> d;
    auto add = [&](SuiteDef s) { d.push_back(std::move(s)); };
    add({"frontal", "people facing the camera (view angle < 45 deg), 1.2-4.5 m, 150 clips x 10 frames", 11, 150, 10,
         Angles::Frontal, 1.2, 4.5, 0.0, 0.0, 0.9, false});
    add({"back", "people showing their back (view angle > 135 deg), 1.2-4.5 m, 150 clips x 10 frames", 12, 150, 10,
         Angles::Back, 1.2, 4.5, 0.0, 0.0, 0.9, false});
    add({"side", "people seen from the side (view angle 45-135 deg), 1.2-4.5 m, 150 clips x 10 frames", 13, 150, 10,
         Angles::Side, 1.2, 4.5, 0.0, 0.0, 0.9, false});
    add({"occluded", "a box or another person in front of the person, any view angle, 1.5-4.5 m, 150 clips x 10 frames",
         14, 150, 10, Angles::Any, 1.5, 4.5, 1.0, 0.0, 0.9, false});
    add({"far", "people 3.5-5 m away, any view angle, 150 clips x 10 frames", 15, 150, 10, Angles::Any, 3.5, 5.0, 0.0,
         0.0, 0.9, false});
    add({"all", "a mix: any view angle, 1-5 m, 20 % occluded, 10 % cut by the image border, 200 clips x 10 frames", 16,
         200, 10, Angles::Any, 1.0, 5.0, 0.2, 0.1, 0.5, false});
    add({"train", "training views: one frame per clip, any view angle, 1-5 m, 30 % occluded or cut, joint jitter", 17,
         1000, 1, Angles::Any, 1.0, 5.0, 0.2, 0.1, 0.0, true, true});
    add({"bench", "one person at about 2 m, any view angle, one frame per clip (skeleton bench)", 18, 50, 1,
         Angles::Any, 1.8, 2.2, 0.0, 0.0, 0.9, false, true});
    return d;
  }();
  return defs;
}

std::string suiteList() {
  std::string list;
  for (const SuiteDef& d : suiteDefs())
    if (!d.hidden) list += (list.empty() ? "" : ", ") + d.name;
  return list;
}

const SuiteDef& suiteDef(const std::string& name) {
  for (const SuiteDef& d : suiteDefs())
    if (d.name == name) return d;
  throw Error("skeleton data", "unknown suite '" + name + "' (suites: " + suiteList() + "; train, bench)");
}

bool angleOk(Angles a, double deg) {
  switch (a) {
    case Angles::Frontal: return deg < 45.0;
    case Angles::Back: return deg > 135.0;
    case Angles::Side: return deg >= 45.0 && deg <= 135.0;
    case Angles::Any: return true;
  }
  return true;
}

// ---- one clip ---------------------------------------------------------------------------------------

enum class Motion { Walk, Run, Stand, Turn, Action };

struct ClipSpec {
  int body_id = 0;
  sim::BodyShape shape;
  sim::Clothing clothing;
  Motion motion = Motion::Stand;
  sim::Gait gait;
  double turn_rate = 0;
  unsigned stand_seed = 0;
  sim::Clip action;
  double t0 = 0;  // motion time of the clip's first frame
  Vector2d offset{0, 0};
  double place_heading = 0;
  std::array<Eigen::Quaterniond, sim::kBodyJointCount> jitter;
  bool jittered = false;
  double camera_height = 1.1, tilt_deg = 0;
  // Occluder: 0 none, 1 box, 2 person.
  int occluder = 0;
  sim::Primitive box;
  sim::BodyShape other_shape;
  sim::Clothing other_clothing;
  sim::BodyPose other_pose;
  double wall_x = 8.0;
  sim::Material floor_material, wall_material;
};

sim::BodyPose localPose(const ClipSpec& c, double t) {
  switch (c.motion) {
    case Motion::Walk:
    case Motion::Run: return sim::locomotionPose(c.shape, c.gait, c.t0 + t);
    case Motion::Stand: return sim::standingPose(c.shape, c.t0 + t, c.stand_seed);
    case Motion::Turn: return sim::turningPose(c.shape, c.t0 + t, c.turn_rate);
    case Motion::Action: return c.action.at(c.shape, c.t0 + t);
  }
  return sim::BodyPose();
}

sim::BodyPose worldPose(const ClipSpec& c, double t) {
  sim::BodyPose p = sim::placePose(localPose(c, t), c.offset, c.place_heading);
  if (c.jittered) {
    for (std::size_t j = 0; j < sim::kBodyJointCount; ++j) p.rotation[j] = (p.rotation[j] * c.jitter[j]).normalized();
    // Keep the lower sole on the floor.
    const auto soles = sim::soleHeights(c.shape, p);
    p.pelvis_offset -= std::min(soles[0], soles[1]);
  }
  return p;
}

// Angle between the torso's front and the horizontal direction to the camera, degrees in [0, 180].
double viewAngleDeg(const Skeleton& world, const Vector3d& camera) {
  const Vector3d lr = (world[KJ::ShoulderLeft].position - world[KJ::ShoulderRight].position) +
                      (world[KJ::HipLeft].position - world[KJ::HipRight].position);
  const Vector3d up = world[KJ::ShoulderCenter].position - world[KJ::HipCenter].position;
  Vector3d front = lr.cross(up);
  Vector3d to_cam = camera - world[KJ::HipCenter].position;
  front.z() = 0;
  to_cam.z() = 0;
  if (front.norm() < 1e-9 || to_cam.norm() < 1e-9) return 0.0;
  const double c = std::clamp(front.normalized().dot(to_cam.normalized()), -1.0, 1.0);
  return std::acos(c) / kDeg;
}

SensorOptions clipSensor(const ClipSpec& c, const SkeletonDataOptions& o, const Config& config, std::uint64_t seed) {
  SensorOptions s = config.sensor;
  if (o.resolution_scale > 0) s.resolution_scale = o.resolution_scale;
  s.mount_height = c.camera_height;
  s.mount_forward = 0.0;
  s.mount_tilt_deg = c.tilt_deg;
  s.seed = int(seed & 0x7fffffff);
  return s;
}

sim::Material greyMaterial(std::mt19937& rng) {
  std::uniform_int_distribution<int> g(70, 200);
  sim::Material m;
  const int v = g(rng);
  m.bgr = cv::Vec3b(cv::saturate_cast<uchar>(v), cv::saturate_cast<uchar>(v + 5), cv::saturate_cast<uchar>(v + 10));
  return m;
}

struct ClipContext {
  const SuiteDef* def = nullptr;
  std::uint64_t seed = 1;
  int frames = 1;
  int warmup = 0;
};

// Draws a clip; returns false when the drawn clip breaks the suite's constraints (caller redraws).
bool drawClip(const ClipContext& cx, const SkeletonDataOptions& o, const Config& config, std::mt19937& rng,
              ClipSpec& c) {
  const SuiteDef& def = *cx.def;
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  auto U = [&](double a, double b) { return a + (b - a) * u01(rng); };

  // Motion.
  const double m = u01(rng);
  const bool restricted = def.angles != Angles::Any;
  if (m < 0.30) {
    c.motion = Motion::Walk;
    c.gait = sim::Gait::forSpeed(c.shape, U(0.8, 1.6));
  } else if (m < 0.38) {
    c.motion = Motion::Run;
    c.gait = sim::Gait::forSpeed(c.shape, U(2.2, 3.5), true);
  } else if (m < 0.55) {
    c.motion = Motion::Stand;
    c.stand_seed = unsigned(rng());
  } else if (m < 0.68) {
    c.motion = Motion::Turn;
    c.turn_rate = (restricted ? U(0.3, 0.8) : U(0.5, 2.0)) * (u01(rng) < 0.5 ? -1 : 1);
  } else {
    c.motion = Motion::Action;
    const auto& names = sim::actionNames();
    std::string name;
    do {
      name = names[std::size_t(rng() % names.size())];
    } while (restricted && name == "turn_around");
    c.action = sim::actionClip(name, rng, c.shape);
  }
  const double clip_time = double(cx.frames + cx.warmup) / kFps;
  switch (c.motion) {
    case Motion::Walk:
    case Motion::Run: c.t0 = U(0.0, 2.0 * c.gait.stridePeriod()); break;
    case Motion::Stand: c.t0 = U(0.0, 10.0); break;
    case Motion::Turn: c.t0 = U(0.0, 3.0); break;
    case Motion::Action: c.t0 = U(0.0, std::max(0.0, c.action.duration() - clip_time)); break;
  }

  // Camera and placement.
  c.camera_height = U(0.8, 1.6);
  c.tilt_deg = U(0.0, 20.0);
  const double distance = U(def.min_distance, def.max_distance);
  const bool border = u01(rng) < def.border_crop;
  const SensorOptions sensor = clipSensor(c, o, config, 0);
  Intrinsics in = kinectIntrinsics(config.io);
  if (sensor.resolution_scale != 1.0) in = in.scaled(sensor.resolution_scale);
  const double half_fov = std::atan2(0.5 * in.width, in.fx);
  double bearing = U(-0.6, 0.6) * half_fov;
  if (border) bearing = (u01(rng) < 0.5 ? -1 : 1) * U(0.85, 1.1) * half_fov;
  const Vector2d position(distance * std::cos(bearing), distance * std::sin(bearing));
  const double to_camera = std::atan2(-position.y(), -position.x());
  double view = 0;  // signed angle of the heading from "facing the camera"
  switch (def.angles) {
    case Angles::Frontal: view = U(-35.0, 35.0); break;
    case Angles::Back: view = 180.0 + U(-35.0, 35.0); break;
    case Angles::Side: view = (u01(rng) < 0.5 ? -1 : 1) * U(55.0, 125.0); break;
    case Angles::Any: view = U(-180.0, 180.0); break;
  }
  const double heading = wrap(to_camera + view * kDeg);
  const sim::BodyPose p0 = localPose(c, 0.0);
  c.place_heading = heading - p0.heading;
  const double ch = std::cos(c.place_heading), sh = std::sin(c.place_heading);
  c.offset = position - Vector2d(ch * p0.position.x() - sh * p0.position.y(), sh * p0.position.x() + ch * p0.position.y());

  // Joint jitter (training).
  c.jittered = def.train;
  if (c.jittered) {
    std::normal_distribution<double> n01(0.0, 1.0);
    for (std::size_t j = 0; j < sim::kBodyJointCount; ++j) {
      Vector3d axis(n01(rng), n01(rng), n01(rng));
      if (axis.norm() < 1e-9) axis = Vector3d::UnitZ();
      const double amplitude = j == std::size_t(sim::BodyJoint::Pelvis) ? 6.0 : 18.0;
      c.jitter[j] = Eigen::Quaterniond(Eigen::AngleAxisd(U(-amplitude, amplitude) * kDeg, axis.normalized()));
    }
  }

  // Scene: floor and a wall behind the person.
  c.floor_material = greyMaterial(rng);
  c.wall_material = greyMaterial(rng);
  c.wall_x = position.x() + U(1.0, 4.0);

  // Occluder.
  c.occluder = 0;
  if (!border && u01(rng) < def.occluded) {
    const double along = U(0.4, 0.7) * distance;
    const double ahead = std::min(along, distance - 0.6);
    const Vector2d dir = position.normalized();
    const Vector2d side(-dir.y(), dir.x());
    if (u01(rng) < 0.6) {
      c.occluder = 1;
      sim::Primitive& b = c.box;
      b.kind = sim::Primitive::Kind::Box;
      const bool pillar = u01(rng) < 0.3;
      const double w = pillar ? U(0.15, 0.35) : U(0.3, 0.9);
      const double h = pillar ? 2.2 : U(0.4, 1.2);
      const double lateral = pillar ? U(-0.3, 0.3) : U(-0.3, 0.3);
      const Vector2d centre = dir * ahead + side * lateral;
      b.box.centre = Vector3d(centre.x(), centre.y(), 0.5 * h);
      b.box.rotation = Eigen::AngleAxisd(std::atan2(dir.y(), dir.x()) + U(-0.3, 0.3), Vector3d::UnitZ()).toRotationMatrix();
      b.box.half = Vector3d(U(0.05, 0.2), 0.5 * w, 0.5 * h);
      b.material = greyMaterial(rng);
      b.person = 0;
    } else {
      c.occluder = 2;
      std::mt19937 rs = rngFor(cx.seed, 3, std::uint64_t(c.body_id));
      c.other_shape = sim::BodyShape::sample(rs);
      c.other_clothing = sim::Clothing::sample(rs);
      const double lateral = (u01(rng) < 0.5 ? -1 : 1) * U(0.15, 0.45);
      const Vector2d at = dir * ahead + side * lateral;
      c.other_pose = sim::placePose(sim::standingPose(c.other_shape, U(0.0, 10.0), unsigned(rng())), at, U(-kPi, kPi));
    }
  }

  // Constraints on every frame: view angle, distance (root depth), joints in view.
  const Pose T_world_camera = sim::baseToCamera(sensor);
  const Pose T_camera_world = T_world_camera.inverse();
  for (int k = -cx.warmup; k < cx.frames; ++k) {
    const sim::BodyPose pose = worldPose(c, double(k) / kFps);
    const Skeleton world = sim::bodySkeleton(c.shape, pose, JointSet::Kinect20);
    if (k < 0) continue;
    if (!angleOk(def.angles, viewAngleDeg(world, T_world_camera.translation()))) return false;
    const Skeleton cam = sim::toFrame(world, T_camera_world, "camera_optical");
    const double z = cam[KJ::HipCenter].position.z();
    if (!def.train && (z < def.min_distance - 0.3 || z > def.max_distance + 0.3)) return false;
    int inside = 0;
    for (std::size_t j = 0; j < cam.size(); ++j) {
      const Vector3d& q = cam[j].position;
      if (q.z() <= 0.1) continue;
      const Eigen::Vector2d px = in.project(q);
      if (in.contains(px.x(), px.y())) ++inside;
    }
    if (inside < def.min_in_view * double(cam.size())) return false;
  }
  return true;
}

std::vector<sim::Primitive> clipPrimitives(const ClipSpec& c, const sim::BodyPose& pose) {
  std::vector<sim::Primitive> prims = sim::bodyPrimitives(c.shape, c.clothing, pose, kPersonId);
  if (c.occluder == 1) prims.push_back(c.box);
  if (c.occluder == 2) sim::appendBodyPrimitives(c.other_shape, c.other_clothing, c.other_pose, kOccluderId, prims);
  return prims;
}

sim::Scene clipScene(const ClipSpec& c) {
  sim::Scene s;
  s.name = "skeleton-clip";
  sim::Plane floor;
  floor.normal = Vector3d(0, 0, 1);
  floor.offset = 0;
  floor.material = c.floor_material;
  sim::Plane wall;
  wall.normal = Vector3d(-1, 0, 0);
  wall.offset = -c.wall_x;
  wall.material = c.wall_material;
  s.planes = {floor, wall};
  return s;
}

int minMaskPixels(double scale) { return std::max(20, int(std::lround(150.0 * (scale / 0.5) * (scale / 0.5)))); }

}  // namespace

SensorPool::SensorPool(const SkeletonDataOptions& o, const Config& config) : options_(config.sensor), io_(config.io) {
  if (o.resolution_scale > 0) options_.resolution_scale = o.resolution_scale;
  seed_ = o.seed;
}

const sim::KinectSensor& SensorPool::get(std::size_t k) {
  std::call_once(once_[k], [&] {
    SensorOptions s = options_;
    s.seed = int(mix(seed_, 300, k) & 0x7fffffff);
    sensors_[k].emplace(s, io_);
  });
  return *sensors_[k];
}

void renderSkeletonClip(const SkeletonDataOptions& o, const Config& config, std::size_t index,
                        std::vector<SkeletonView>& views, SensorPool* pool) {
  const SuiteDef& def = suiteDef(o.suite);
  ClipContext cx;
  cx.def = &def;
  cx.seed = o.seed;
  cx.frames = o.frames_per_clip > 0 ? o.frames_per_clip : def.frames;
  cx.warmup = def.train ? 0 : std::max(0, config.sim_skeleton.acquisition_frames);

  ClipSpec c;
  c.body_id = o.first_body_id + int(index);
  {
    std::mt19937 rb = rngFor(o.seed, 1, std::uint64_t(c.body_id));
    c.shape = sim::BodyShape::sample(rb);
    std::mt19937 rc = rngFor(o.seed, 2, std::uint64_t(c.body_id));
    c.clothing = sim::Clothing::sample(rc);
  }
  std::mt19937 rng = rngFor(o.seed, std::uint64_t(def.stream), std::uint64_t(c.body_id));
  const int min_pixels = minMaskPixels(o.resolution_scale > 0 ? o.resolution_scale : config.sensor.resolution_scale);

  for (int attempt = 0;; ++attempt) {
    const bool last = attempt >= 60;
    if (!drawClip(cx, o, config, rng, c) && !last) continue;

    const SensorOptions sensor_options = clipSensor(c, o, config, mix(o.seed, 100 + def.stream, c.body_id));
    // A copy of one of a few prepared sensors (building the sensor's noise tables costs more than a
    // render); the pool depends on the seed alone, the choice on the body. The pool's sensors never
    // capture, so their image buffers are empty and copies share nothing across threads.
    std::optional<SensorPool> own_pool;
    if (!pool) pool = &own_pool.emplace(o, config);
    sim::KinectSensor sensor = pool->get(std::size_t(mix(o.seed, 400 + def.stream, c.body_id) % kSensorPool));
    const Pose T_world_camera = sim::baseToCamera(sensor_options);
    const Pose T_camera_world = T_world_camera.inverse();
    const sim::Scene scene = clipScene(c);
    std::optional<sim::TrackerSkeletonSimulator> tracker;
    if (!def.train) tracker.emplace(config.sim_skeleton, mix(o.seed, 200 + def.stream, c.body_id));

    std::vector<SkeletonView> out;
    bool ok = true;
    for (int k = -cx.warmup; k < cx.frames && ok; ++k) {
      const double t = double(k) / kFps;
      const double stamp = double(k + cx.warmup) / kFps;
      const sim::BodyPose pose = worldPose(c, t);
      const std::vector<sim::Primitive> prims = clipPrimitives(c, pose);
      sim::SimulatedFrame sf = sensor.capture(scene, prims, T_world_camera, stamp);
      const Skeleton world = sim::bodySkeleton(c.shape, pose, JointSet::Kinect20, kPersonId);
      Skeleton truth = sim::toFrame(world, T_camera_world, sf.frame.frame_id);
      truth.stamp = stamp;
      std::optional<Skeleton> reference;
      if (tracker) {
        double visible = 0.0;
        for (const sim::PersonPixels& pp : sf.people)
          if (pp.person == kPersonId) visible = pp.visibleFraction();
        const auto vis = sim::jointVisibility(truth, sf.frame.depth_intrinsics, sf.true_depth, sf.person, kPersonId,
                                              config.sim_skeleton);
        reference = tracker->observe(truth, vis, visible, stamp);
      }
      if (k < 0) continue;

      SkeletonView v;
      cv::Mat own;
      cv::compare(sf.person, cv::Scalar(kPersonId), own, cv::CMP_EQ);
      cv::Mat valid;
      cv::compare(sf.frame.depth, sf.frame.depth, valid, cv::CMP_EQ);  // false for NaN
      cv::bitwise_and(own, valid, v.mask);
      if (cv::countNonZero(v.mask) < min_pixels && !last) {
        ok = false;
        break;
      }
      v.part = cv::Mat::zeros(sf.part.size(), CV_8UC1);
      sf.part.copyTo(v.part, own);
      v.true_depth = sf.true_depth;
      v.frame = std::move(sf.frame);
      v.frame.source = "skeleton " + def.name + " clip " + std::to_string(index);
      v.truth = std::move(truth);
      v.reference = std::move(reference);
      v.distance = v.truth[KJ::HipCenter].position.z();
      v.view_angle_deg = viewAngleDeg(world, T_world_camera.translation());
      v.occluded = c.occluder != 0;
      v.body_id = c.body_id;
      v.clip = int(index);
      v.height = c.shape.height;
      out.push_back(std::move(v));
    }
    if (!ok) continue;
    views = std::move(out);
    return;
  }
}

std::vector<std::pair<std::string, std::string>> skeletonSuites() {
  std::vector<std::pair<std::string, std::string>> out;
  for (const SuiteDef& d : suiteDefs())
    if (!d.hidden) out.emplace_back(d.name, d.description);
  return out;
}

void SkeletonDataOptions::validate() const {
  suiteDef(suite);
  require(clips >= 0 && clips <= 10000000, "clips must lie in [0, 10000000] (0 = the suite's)");
  require(frames_per_clip >= 0 && frames_per_clip <= 10000, "frames_per_clip must lie in [0, 10000] (0 = the suite's)");
  require(first_body_id >= 1 && first_body_id <= 1000000000, "first_body_id must lie in [1, 1e9]");
  require(jobs >= 1 && jobs <= 64, "jobs must lie in [1, 64]");
  require(std::isfinite(resolution_scale) && resolution_scale >= 0.0 && resolution_scale <= 1.0,
          "resolution_scale must lie in [0, 1] (0 = config.sensor.resolution_scale)");
  require(resolution_scale == 0.0 || resolution_scale >= 0.1, "resolution_scale below 0.1 leaves too few pixels");
}

std::size_t skeletonClipCount(const SkeletonDataOptions& o) {
  return std::size_t(o.clips > 0 ? o.clips : suiteDef(o.suite).clips);
}

void forEachSkeletonClip(const SkeletonDataOptions& o, const Config& config,
                         const std::function<void(std::size_t, std::vector<SkeletonView>&)>& sink) {
  o.validate();
  const std::size_t n = skeletonClipCount(o);
  std::mutex m;
  std::size_t done = 0;
  SensorPool pool(o, config);
  parallelFor(n, o.jobs, [&](std::size_t i) {
    std::vector<SkeletonView> views;
    renderSkeletonClip(o, config, i, views, &pool);
    sink(i, views);
    if (o.progress) {
      std::lock_guard<std::mutex> lock(m);
      o.progress(++done, n);
    }
  });
}

std::vector<SkeletonView> generateSkeletonViews(const SkeletonDataOptions& options, const Config& config) {
  options.validate();
  std::vector<std::vector<SkeletonView>> clips(skeletonClipCount(options));
  forEachSkeletonClip(options, config, [&](std::size_t i, std::vector<SkeletonView>& v) { clips[i] = std::move(v); });
  std::vector<SkeletonView> out;
  for (auto& c : clips)
    for (auto& v : c) out.push_back(std::move(v));
  return out;
}

// ---- labels ---------------------------------------------------------------------------------------

const std::vector<int>& partJoints(sim::BodyPart part) {
  using P = sim::BodyPart;
  auto j = [](KJ k) { return int(k); };
  static const std::vector<std::vector<int>> table = [&] {
    std::vector<std::vector<int>> t(std::size_t(P::Count));
    t[std::size_t(P::Head)] = {j(KJ::Head)};
    t[std::size_t(P::Neck)] = {j(KJ::ShoulderCenter)};
    t[std::size_t(P::Torso)] = {j(KJ::Spine), j(KJ::ShoulderCenter), j(KJ::ShoulderLeft), j(KJ::ShoulderRight)};
    t[std::size_t(P::Pelvis)] = {j(KJ::HipCenter), j(KJ::HipLeft), j(KJ::HipRight)};
    t[std::size_t(P::UpperArmLeft)] = {j(KJ::ShoulderLeft), j(KJ::ElbowLeft)};
    t[std::size_t(P::ForearmLeft)] = {j(KJ::ElbowLeft), j(KJ::WristLeft)};
    t[std::size_t(P::HandLeft)] = {j(KJ::HandLeft)};
    t[std::size_t(P::UpperArmRight)] = {j(KJ::ShoulderRight), j(KJ::ElbowRight)};
    t[std::size_t(P::ForearmRight)] = {j(KJ::ElbowRight), j(KJ::WristRight)};
    t[std::size_t(P::HandRight)] = {j(KJ::HandRight)};
    t[std::size_t(P::ThighLeft)] = {j(KJ::HipLeft), j(KJ::KneeLeft)};
    t[std::size_t(P::ShinLeft)] = {j(KJ::KneeLeft), j(KJ::AnkleLeft)};
    t[std::size_t(P::FootLeft)] = {j(KJ::AnkleLeft), j(KJ::FootLeft)};
    t[std::size_t(P::ThighRight)] = {j(KJ::HipRight), j(KJ::KneeRight)};
    t[std::size_t(P::ShinRight)] = {j(KJ::KneeRight), j(KJ::AnkleRight)};
    t[std::size_t(P::FootRight)] = {j(KJ::AnkleRight), j(KJ::FootRight)};
    return t;
  }();
  static const std::vector<int> none;
  const std::size_t i = std::size_t(part);
  return i < table.size() ? table[i] : none;
}

cv::Mat jointRegionLabels(const SkeletonView& view) {
  const cv::Mat& depth = view.true_depth.empty() ? view.frame.depth : view.true_depth;
  const std::string source = view.frame.source.empty() ? "skeleton view" : view.frame.source;
  if (view.part.type() != CV_8UC1 || depth.type() != CV_32FC1 || view.part.size() != depth.size())
    throw Error(source, "part labels and depth must be CV_8UC1 / CV_32FC1 of the same size");
  if (view.truth.jointSet() != JointSet::Kinect20) throw Error(source, "the truth must be a Kinect20 skeleton");
  const Intrinsics& in = view.frame.depth_intrinsics;
  if (!in.valid()) throw Error(source, "the view has no depth intrinsics");
  cv::Mat labels(depth.size(), CV_8UC1, cv::Scalar(pose::kNoLabel));
  std::array<Vector3d, 20> joints;
  for (std::size_t j = 0; j < 20; ++j) joints[j] = view.truth[j].position;
  for (int y = 0; y < depth.rows; ++y) {
    const std::uint8_t* pr = view.part.ptr<std::uint8_t>(y);
    const float* dr = depth.ptr<float>(y);
    std::uint8_t* lr = labels.ptr<std::uint8_t>(y);
    for (int x = 0; x < depth.cols; ++x) {
      if (pr[x] == 0 || pr[x] >= std::uint8_t(sim::BodyPart::Count) || !std::isfinite(dr[x])) continue;
      const auto& cand = partJoints(sim::BodyPart(pr[x]));
      const Vector3d p = in.backproject(x, y, dr[x]);
      int best = -1;
      double best_d = 0;
      for (int j : cand) {
        const double d = (joints[std::size_t(j)] - p).squaredNorm();
        if (best < 0 || d < best_d) {
          best = j;
          best_d = d;
        }
      }
      if (best >= 0) lr[x] = std::uint8_t(best);
    }
  }
  return labels;
}

// ---- training set ---------------------------------------------------------------------------------

pose::TrainingSet generateTrainingSet(const SkeletonTrainOptions& options, const Config& config, std::uint64_t seed,
                                      const std::function<void(std::size_t, std::size_t)>& progress) {
  require(options.images >= 1, "skeleton_train.images must be at least 1");
  require(options.first_body_id >= 1, "skeleton_train.first_body_id must be at least 1");
  SkeletonDataOptions o;
  o.suite = "train";
  o.seed = seed;
  o.clips = options.images;
  o.frames_per_clip = 1;
  o.first_body_id = options.first_body_id;
  o.jobs = std::clamp(options.threads, 1, 64);
  o.progress = progress;
  const std::size_t n = std::size_t(options.images);
  pose::TrainingSet set;
  set.crops.resize(n);
  set.labels.resize(n);
  set.joints.resize(n);
  forEachSkeletonClip(o, config, [&](std::size_t i, std::vector<SkeletonView>& views) {
    if (views.empty()) return;
    const SkeletonView& v = views.front();
    pose::PersonCrop crop = pose::makePersonCrop(v.frame.depth, v.mask, v.frame.depth_intrinsics, config.skeleton,
                                                 v.frame.source);
    if (crop.depth.empty()) return;
    set.labels[i] = pose::cropLabels(jointRegionLabels(v), crop);
    std::vector<Eigen::Vector3f> joints(v.truth.size());
    for (std::size_t j = 0; j < v.truth.size(); ++j) joints[j] = v.truth[j].position.cast<float>();
    set.joints[i] = std::move(joints);
    set.crops[i] = std::move(crop);
  });
  // Drop the (rare) views whose person left no pixel, keeping the order.
  std::size_t w = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (set.crops[i].depth.empty()) continue;
    if (w != i) {
      set.crops[w] = std::move(set.crops[i]);
      set.labels[w] = std::move(set.labels[i]);
      set.joints[w] = std::move(set.joints[i]);
    }
    ++w;
  }
  set.crops.resize(w);
  set.labels.resize(w);
  set.joints.resize(w);
  require(w > 0, "no training view holds a person");
  return set;
}

}  // namespace rgbd_people::pose
