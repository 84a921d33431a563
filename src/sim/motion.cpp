// Gait, standing, turning, path following and keyframe clips (docs/simulator-body.md).
#include "rgbd_people/sim/motion.h"

#include "rgbd_people/core/error.h"

#include <algorithm>
#include <cmath>
#include <functional>

namespace rgbd_people::sim {
namespace {

using Eigen::AngleAxisd;
using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector2d;
using Eigen::Vector3d;
using J = BodyJoint;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

constexpr std::size_t idx(J j) { return static_cast<std::size_t>(j); }

Quaterniond rx(double a) { return Quaterniond(AngleAxisd(a, Vector3d::UnitX())); }
Quaterniond ry(double a) { return Quaterniond(AngleAxisd(a, Vector3d::UnitY())); }
Quaterniond rz(double a) { return Quaterniond(AngleAxisd(a, Vector3d::UnitZ())); }

double smoothstep(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * (3.0 - 2.0 * u);
}
double frac(double x) { return x - std::floor(x); }

/// Where a foot must be: ankle centre, and the foot's yaw and pitch (pitch > 0: toes down).
struct FootTarget {
  Vector3d ankle;
  double yaw = 0, pitch = 0;
};

/// Lowest sole point of a foot whose ankle is at height z with a pitch (shoe box of body.cpp).
double soleLowest(const BodyShape& s, double ankle_z, double pitch) {
  const double xs[2] = {-0.22 * s.foot_length, 0.78 * s.foot_length};
  const double zs[2] = {-s.ankle_height, 0.25 * s.ankle_height};
  double lowest = 1e9;
  for (double x : xs)
    for (double z : zs) lowest = std::min(lowest, ankle_z - std::sin(pitch) * x + std::cos(pitch) * z);
  return lowest;
}

/// Two-link leg inverse kinematics: sets hip, knee and ankle rotations so that the ankle reaches the
/// target (or the nearest reachable point) with the knee bending forward, and the foot takes the
/// target's yaw and pitch. `hip` is the hip joint in the person's frame, `pelvis` the pelvis
/// rotation in that frame.
void solveLeg(const BodyShape& s, const Matrix3d& pelvis, const Vector3d& hip, const FootTarget& t,
              J hip_joint, BodyPose& pose) {
  const double a = s.thigh, b = s.shank;
  Vector3d d = t.ankle - hip;
  double len = d.norm();
  const Vector3d dir = len > 1e-9 ? Vector3d(d / len) : Vector3d(0, 0, -1);
  len = std::clamp(len, std::abs(a - b) + 1e-6, (a + b) * (1.0 - 1e-9));
  const double cos_alpha = std::clamp((a * a + len * len - b * b) / (2.0 * a * len), -1.0, 1.0);
  const double cos_inner = std::clamp((a * a + b * b - len * len) / (2.0 * a * b), -1.0, 1.0);
  const double knee = kPi - std::acos(cos_inner);  // 0 = straight
  const double alpha = std::acos(cos_alpha);
  // Knee direction: the mean of the pelvis and the foot forward directions.
  Vector3d front = pelvis.col(0) + Vector3d(std::cos(t.yaw), std::sin(t.yaw), 0);
  Vector3d fperp = front - front.dot(dir) * dir;
  if (fperp.norm() < 1e-6) fperp = Vector3d(0, 0, 1) - dir.z() * dir;
  fperp.normalize();
  const Vector3d thigh_dir = std::cos(alpha) * dir + std::sin(alpha) * fperp;
  Vector3d x = fperp - fperp.dot(thigh_dir) * thigh_dir;
  x.normalize();
  const Vector3d z = -thigh_dir;
  Matrix3d thigh;
  thigh.col(0) = x;
  thigh.col(1) = z.cross(x);
  thigh.col(2) = z;
  const Matrix3d shank = thigh * ry(knee).toRotationMatrix();
  const Matrix3d foot = (rz(t.yaw) * ry(t.pitch)).toRotationMatrix();
  const std::size_t h = idx(hip_joint);
  pose.rotation[h] = Quaterniond(pelvis.transpose() * thigh).normalized();
  pose.rotation[h + 1] = ry(knee);
  pose.rotation[h + 2] = Quaterniond(shank.transpose() * foot).normalized();
}

/// Hip joint positions in the person's frame for a pelvis at `root` (HipCenter) with rotation R.
Vector3d hipJoint(const BodyShape& s, const Vector3d& root, const Matrix3d& pelvis, bool left) {
  const double hy = 0.5 * s.hipJointSeparation();
  return root + pelvis * Vector3d(0, left ? hy : -hy, -s.pelvis_drop);
}

Matrix3d pelvisRotation(const BodyPose& p) { return p[J::Pelvis].toRotationMatrix(); }

/// Foot half-spacing (ankle y) while walking and standing.
double footY(const BodyShape& s) { return 0.5 * s.hipJointSeparation() * 0.9; }

}  // namespace

// ---- angles -> pose --------------------------------------------------------------------------

BodyPose poseFromAngles(const JointAngles& a) {
  BodyPose p;
  p[J::Pelvis] = rz(a.pelvis_yaw * kDeg) * rx(a.pelvis_roll * kDeg) * ry(a.pelvis_flex * kDeg);
  auto trunk = [&](double share) {
    return rz(a.trunk_twist * share * kDeg) * rx(-a.trunk_side * share * kDeg) * ry(a.trunk * share * kDeg);
  };
  p[J::Lumbar] = trunk(0.4);
  p[J::Thorax] = trunk(0.6);
  p[J::Neck] = rz(a.neck_yaw * kDeg) * rx(-a.neck_side * kDeg) * ry(a.neck * kDeg);
  auto arm = [&](const JointAngles::Arm& m, double side, J shoulder) {
    const std::size_t i = idx(shoulder);
    p.rotation[i] = rx(side * m.abd * kDeg) * ry(-m.flex * kDeg) * rz(side * m.twist * kDeg);
    p.rotation[i + 1] = ry(-m.elbow * kDeg);
    p.rotation[i + 2] = ry(-m.wrist * kDeg);
  };
  arm(a.arm_left, 1.0, J::ShoulderLeft);
  arm(a.arm_right, -1.0, J::ShoulderRight);
  auto leg = [&](const JointAngles::Leg& l, double side, J hip) {
    const std::size_t i = idx(hip);
    p.rotation[i] = rx(side * l.abd * kDeg) * ry(-l.flex * kDeg);
    p.rotation[i + 1] = ry(l.knee * kDeg);
    p.rotation[i + 2] = ry(l.ankle * kDeg);
  };
  leg(a.leg_left, 1.0, J::HipLeft);
  leg(a.leg_right, -1.0, J::HipRight);
  return p;
}

// ---- gait ------------------------------------------------------------------------------------

Gait Gait::forSpeed(const BodyShape& shape, double speed, bool running) {
  if (!std::isfinite(speed) || speed <= 0)
    throw Error("gait", "speed must be finite and positive (got " + std::to_string(speed) + ")");
  Gait g;
  g.speed = speed;
  g.running = running;
  const double h = shape.height;
  if (running) {
    g.step_length = std::clamp(0.55 * h * std::sqrt(speed / 3.0), 0.35 * h, 0.9 * h);
    g.duty = 0.38;
  } else {
    g.step_length = std::clamp(0.415 * h * std::sqrt(speed / 1.4), 0.12 * h, 0.5 * h);
    g.duty = std::clamp(0.62 - 0.03 * (speed - 1.0), 0.56, 0.66);
  }
  g.cadence = speed / g.step_length;
  return g;
}

BodyPose locomotionPose(const BodyShape& s, const Gait& g, double t) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!std::isfinite(t)) throw Error("gait", "time must be finite");
  if (!positive(g.speed) || !positive(g.step_length) || !positive(g.cadence) || !(g.duty > 0.2 && g.duty < 0.9) ||
      !std::isfinite(g.arm_swing))
    throw Error("gait", "speed, step length and cadence must be finite and positive, duty in (0.2, 0.9)");
  const double T = g.stridePeriod();
  const double stride = 2.0 * g.step_length;
  const double beta = g.duty;
  const double v = g.speed;
  const double phase_left = frac(t / T);
  const double speed_norm = std::min(v / 1.4, 2.5);

  // Upper body and pelvis angles.
  JointAngles a;
  const double c = std::cos(2 * kPi * phase_left);
  const double sway = std::cos(2 * kPi * (phase_left - 0.5 * beta));  // +1: left mid-stance
  a.pelvis_yaw = -(g.running ? 6.0 : 4.0) * speed_norm * c;
  a.pelvis_roll = (g.running ? 2.0 : 3.0) * sway;
  a.trunk = g.running ? 8.0 : 2.0 + 2.0 * speed_norm;
  a.trunk_twist = -1.4 * a.pelvis_yaw;  // shoulders counter-rotate
  a.neck = -0.6 * a.trunk;
  a.neck_yaw = 0.3 * a.pelvis_yaw;
  const double swing = g.arm_swing * (g.running ? 35.0 : 18.0 * std::min(speed_norm, 1.6));
  const double elbow0 = g.running ? 80.0 : 12.0;
  // Left arm forward when the right leg is forward (phase_left = 0.5).
  a.arm_left.flex = -swing * c;
  a.arm_right.flex = swing * c;
  a.arm_left.elbow = elbow0 + (g.running ? 15.0 : 12.0) * std::max(0.0, -c);
  a.arm_right.elbow = elbow0 + (g.running ? 15.0 : 12.0) * std::max(0.0, c);
  a.arm_left.abd = a.arm_right.abd = g.running ? 10.0 : 6.0;
  BodyPose pose = poseFromAngles(a);
  const Matrix3d pelvis = pelvisRotation(pose);

  const double lateral = (g.running ? 0.008 : 0.02) * sway / std::max(1.0, speed_norm);
  Vector3d root(v * t, lateral, 0.0);

  // Feet.
  const double foot_y = footY(s);
  const double d_front = g.running ? 0.30 * beta * stride
                                   : std::min(0.34 * beta * stride, 0.19 * s.height);
  const double flat_end = g.running ? 0.15 : 0.45;     // fraction of stance with the foot flat
  const double toe_off_pitch = (g.running ? 45.0 : 50.0) * kDeg * std::min(1.0, 0.5 + 0.5 * speed_norm);
  const double clearance = g.running ? 0.10 : 0.04 + 0.02 * speed_norm;
  const double ball = 0.78 * s.foot_length;  // the foot rolls about the tip of the shoe

  auto heelOff = [&](double contact_x, double pitch, double y) {
    // Ankle when the heel is off and the foot rolls about the toe (front edge of the sole).
    const Vector3d b(contact_x + ball, y, 0.0);
    return FootTarget{b + Vector3d(-ball * std::cos(pitch) + s.ankle_height * std::sin(pitch), 0,
                                   ball * std::sin(pitch) + s.ankle_height * std::cos(pitch)),
                      0.0, pitch};
  };
  FootTarget feet[2];
  bool stance[2];
  for (int k = 0; k < 2; ++k) {
    const double phi = frac(t / T + (k == 0 ? 0.0 : 0.5));
    const double y = k == 0 ? foot_y : -foot_y;
    const double t_contact = t - phi * T;  // heel strike of the current (or last) contact
    const double contact_x = v * t_contact + d_front;
    if (phi < beta) {
      stance[k] = true;
      const double u = phi / beta;
      if (u <= flat_end) {
        feet[k] = FootTarget{Vector3d(contact_x, y, s.ankle_height), 0.0, 0.0};
      } else {
        const double w = (u - flat_end) / (1.0 - flat_end);
        feet[k] = heelOff(contact_x, toe_off_pitch * smoothstep(w), y);
      }
    } else {
      stance[k] = false;
      const double u = (phi - beta) / (1.0 - beta);
      const FootTarget from = heelOff(contact_x, toe_off_pitch, y);
      const Vector3d to(contact_x + stride, y, s.ankle_height);
      const double m = smoothstep(u);
      FootTarget f;
      f.ankle = from.ankle + m * (to - from.ankle);
      f.ankle.z() += clearance * std::sin(kPi * u);
      f.pitch = toe_off_pitch * (1.0 - smoothstep(std::min(1.0, 2.0 * u))) -
                (g.running ? 0.0 : 10.0 * kDeg) * std::sin(kPi * u);
      const double lowest = soleLowest(s, f.ankle.z(), f.pitch);
      if (lowest < 0.0) f.ankle.z() -= lowest;
      feet[k] = f;
    }
  }

  // Pelvis height: as high as the stance legs allow (slightly bent knees), a ballistic arc in flight.
  const double reach = (s.thigh + s.shank) * (g.running ? 0.97 : 0.995);
  const double standing = s.hipCentreHeight();
  double z = standing - (g.running ? 0.04 * s.height : 0.003 * s.height);
  bool any_stance = false;
  for (int k = 0; k < 2; ++k) {
    // Every leg must reach its target (the swing leg near heel strike too).
    any_stance = any_stance || stance[k];
    const Vector3d hip0 = hipJoint(s, root, pelvis, k == 0);  // with root z = 0
    const Vector3d d = feet[k].ankle - hip0;
    const double horiz2 = d.x() * d.x() + d.y() * d.y();
    const double zk = feet[k].ankle.z() + std::sqrt(std::max(0.0, reach * reach - horiz2)) - hip0.z();
    z = std::min(z, zk);
  }
  if (g.running) {
    // Heights at touch-down and toe-off bound the flight arc.
    const double touch = s.ankle_height + std::sqrt(std::max(0.0, reach * reach - d_front * d_front)) +
                         s.pelvis_drop;
    const double flight = (0.5 - beta) * T;
    const double phi_flight = frac(t / T - beta);  // time since the left toe-off, in strides
    const double tau = std::fmod(phi_flight * T, 0.5 * T);
    if (!any_stance || tau < flight) {
      const double tt = std::clamp(tau, 0.0, flight);
      z = touch + 0.5 * 9.81 * tt * (flight - tt) * 0.5;
    } else {
      z = std::min(z, touch);
    }
  }
  root.z() = z;
  pose.pelvis_offset = z - standing;
  pose.position = Vector2d(root.x(), root.y());
  for (int k = 0; k < 2; ++k)
    solveLeg(s, pelvis, hipJoint(s, root, pelvis, k == 0), feet[k], k == 0 ? J::HipLeft : J::HipRight, pose);
  return pose;
}

BodyPose standingPose(const BodyShape& s, double t, unsigned seed) {
  if (!std::isfinite(t)) throw Error("standing", "time must be finite");
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 2 * kPi);
  const double p1 = u(rng), p2 = u(rng), p3 = u(rng);
  JointAngles a;
  a.trunk_side = 0.8 * std::sin(0.9 * t + p2);
  a.trunk = 1.0 + 0.8 * std::sin(0.6 * t + p3);
  a.neck_yaw = 5.0 * std::sin(0.35 * t + p1);
  a.arm_left.flex = 3.0 * std::sin(0.7 * t + p3);
  a.arm_right.flex = 3.0 * std::sin(0.75 * t + p1);
  BodyPose pose = poseFromAngles(a);
  const Matrix3d pelvis = pelvisRotation(pose);
  const Vector3d root(0.0, 0.012 * std::sin(1.3 * t + p1), s.hipCentreHeight() - 0.004 * s.height);
  pose.position = Vector2d(root.x(), root.y());
  pose.pelvis_offset = root.z() - s.hipCentreHeight();
  const double y = footY(s);
  solveLeg(s, pelvis, hipJoint(s, root, pelvis, true), FootTarget{Vector3d(0, y, s.ankle_height), 0, 0},
           J::HipLeft, pose);
  solveLeg(s, pelvis, hipJoint(s, root, pelvis, false),
           FootTarget{Vector3d(0, -y, s.ankle_height), 0, 0}, J::HipRight, pose);
  return pose;
}

BodyPose turningPose(const BodyShape& s, double t, double rate) {
  if (!std::isfinite(t) || !std::isfinite(rate)) throw Error("turning", "time and rate must be finite");
  const double step_time = 0.45;  // each foot steps once per 2 step_time
  const double heading = rate * t;
  const double y = footY(s);
  BodyPose pose = poseFromAngles(JointAngles{});
  const Matrix3d pelvis = pelvisRotation(pose);  // identity: turning is carried by the heading
  const Vector3d root(0, 0, s.hipCentreHeight() - 0.01 * s.height);
  pose.pelvis_offset = root.z() - s.hipCentreHeight();
  pose.heading = 0.0;  // feet are placed in the world; heading applied at the end
  const Matrix3d yaw = rz(heading).toRotationMatrix();
  for (int k = 0; k < 2; ++k) {
    // Foot k steps during [n + k/2, n + k/2 + 1/2) * 2 step_time; placed 1/2 cycle ahead of the body.
    const double cyc = t / (2 * step_time) + (k == 0 ? 0.0 : 0.5);
    const double phi = frac(cyc);
    const double n = std::floor(cyc);
    const double cycle = 2 * step_time;
    const double t_land = (n + 0.5 - (k == 0 ? 0.0 : 0.5)) * cycle;  // end of this cycle's swing
    const double t_prev = t_land - cycle;
    double foot_heading;
    double lift = 0;
    if (phi < 0.5) {  // swing from the previous placement to the next one
      const double w = smoothstep(phi / 0.5);
      foot_heading = rate * (t_prev + 0.25 * cycle) * (1 - w) + rate * (t_land + 0.25 * cycle) * w;
      lift = 0.04 * std::sin(kPi * phi / 0.5) * std::min(1.0, std::abs(rate) / 0.5);
    } else {
      foot_heading = rate * (t_land + 0.25 * cycle);
    }
    const double side = k == 0 ? y : -y;
    // In the person's (heading-rotated) frame: world placement rotated back by the heading.
    const Vector3d world(-std::sin(foot_heading) * side, std::cos(foot_heading) * side,
                         s.ankle_height + lift);
    FootTarget f{yaw.transpose() * world, foot_heading - heading, 0.0};
    solveLeg(s, pelvis, hipJoint(s, root, pelvis, k == 0), f, k == 0 ? J::HipLeft : J::HipRight, pose);
  }
  pose.heading = heading;
  return pose;
}

BodyPose placePose(const BodyPose& local, const Vector2d& position, double heading) {
  if (!position.allFinite() || !std::isfinite(heading)) throw Error("body pose", "placement must be finite");
  BodyPose p = local;
  const double c = std::cos(heading), s = std::sin(heading);
  p.position = position + Vector2d(c * local.position.x() - s * local.position.y(),
                                   s * local.position.x() + c * local.position.y());
  p.heading = local.heading + heading;
  return p;
}

// ---- path ------------------------------------------------------------------------------------

PathMotion::PathMotion(const BodyShape& shape, std::vector<Vector2d> waypoints, double speed,
                       bool running, double start_time)
    : shape_(shape), points_(std::move(waypoints)), start_(start_time) {
  if (points_.size() < 2) throw Error("path", "needs at least two waypoints");
  if (!std::isfinite(start_time)) throw Error("path", "start time must be finite");
  for (const auto& p : points_)
    if (!p.allFinite()) throw Error("path", "waypoint coordinates must be finite");
  // Drop repeated points.
  std::vector<Vector2d> kept{points_.front()};
  for (std::size_t i = 1; i < points_.size(); ++i)
    if ((points_[i] - kept.back()).norm() > 1e-6) kept.push_back(points_[i]);
  points_ = kept;
  if (points_.size() < 2) throw Error("path", "has zero length");
  cumulative_.assign(1, 0.0);
  for (std::size_t i = 1; i < points_.size(); ++i)
    cumulative_.push_back(cumulative_.back() + (points_[i] - points_[i - 1]).norm());
  length_ = cumulative_.back();
  gait_ = Gait::forSpeed(shape_, speed, running);
}

Vector2d PathMotion::pointAt(double s) const {
  s = std::clamp(s, 0.0, length_);
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), s);
  const std::size_t i = std::min<std::size_t>(std::max<std::ptrdiff_t>(it - cumulative_.begin(), 1), points_.size() - 1);
  const double seg = cumulative_[i] - cumulative_[i - 1];
  const double u = seg > 0 ? (s - cumulative_[i - 1]) / seg : 0.0;
  return points_[i - 1] + u * (points_[i] - points_[i - 1]);
}

double PathMotion::headingAt(double s) const {
  s = std::clamp(s, 0.0, length_);
  auto segHeading = [&](std::size_t i) {  // heading of segment i (points i -> i+1)
    const Vector2d d = points_[i + 1] - points_[i];
    return std::atan2(d.y(), d.x());
  };
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), s);
  std::size_t i = static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - cumulative_.begin(), 1)) - 1;
  i = std::min(i, points_.size() - 2);
  double h = segHeading(i);
  const double blend = 0.35;  // metres each side of a corner
  auto wrap = [](double a) { return std::atan2(std::sin(a), std::cos(a)); };
  // Across a corner at arc length c the heading turns with smoothstep((s - c + blend) / 2 blend).
  if (i + 2 < points_.size() && cumulative_[i + 1] - s < blend) {
    const double w = smoothstep((s - (cumulative_[i + 1] - blend)) / (2 * blend));
    h += w * wrap(segHeading(i + 1) - h);
  } else if (i > 0 && s - cumulative_[i] < blend) {
    const double w = 1.0 - smoothstep((s - cumulative_[i] + blend) / (2 * blend));
    h += w * wrap(segHeading(i - 1) - h);
  }
  return h;
}

BodyPose PathMotion::at(double t) const {
  const double tl = t - start_;
  if (tl <= 0.0) return placePose(standingPose(shape_, t), points_.front(), headingAt(0.0));
  const double s = gait_.speed * tl;
  if (s >= length_) return placePose(standingPose(shape_, t), points_.back(), headingAt(length_));
  BodyPose local = locomotionPose(shape_, gait_, tl);
  // The gait advances along local x; map that distance onto the path, keep the lateral sway.
  const double along = local.position.x();
  local.position.x() = 0.0;
  return placePose(local, pointAt(along), headingAt(along));
}

// ---- clips -----------------------------------------------------------------------------------

BodyPose Clip::at(const BodyShape& shape, double t) const {
  if (keys.empty()) throw Error("clip " + name, "has no keyframes");
  if (!std::isfinite(t)) throw Error("clip " + name, "time must be finite");
  for (std::size_t i = 1; i < keys.size(); ++i)
    if (!(keys[i].time >= keys[i - 1].time)) throw Error("clip " + name, "keyframes out of time order");
  auto interpolate = [&](double tt) {
    if (tt <= keys.front().time) return keys.front().pose;
    if (tt >= keys.back().time) return keys.back().pose;
    std::size_t i = 1;
    while (keys[i].time < tt) ++i;
    const Keyframe& k0 = keys[i - 1];
    const Keyframe& k1 = keys[i];
    const double span = k1.time - k0.time;
    double u = span > 0 ? (tt - k0.time) / span : 1.0;
    if (ease) u = smoothstep(u);
    BodyPose p;
    for (std::size_t j = 0; j < kBodyJointCount; ++j)
      p.rotation[j] = k0.pose.rotation[j].slerp(u, k1.pose.rotation[j]);
    p.position = (1 - u) * k0.pose.position + u * k1.pose.position;
    p.pelvis_offset = (1 - u) * k0.pose.pelvis_offset + u * k1.pose.pelvis_offset;
    p.heading = (1 - u) * k0.pose.heading + u * k1.pose.heading;
    return p;
  };
  BodyPose p = interpolate(t);
  if (anchor == Anchor::None) return p;
  auto anchorPoint = [&](const BodyPose& q) {
    const BodyFrames f = forwardKinematics(shape, q);
    const Vector3d l = f.foot_left, r = f.foot_right;
    const Vector3d m = anchor == Anchor::Left ? l : anchor == Anchor::Right ? r : Vector3d(0.5 * (l + r));
    return Vector2d(m.x(), m.y());
  };
  auto ground = [&](BodyPose& q) {
    const auto soles = soleHeights(shape, q);
    const double low = anchor == Anchor::Left ? soles[0]
                       : anchor == Anchor::Right ? soles[1]
                                                 : std::min(soles[0], soles[1]);
    q.pelvis_offset -= low;
  };
  BodyPose first = keys.front().pose;
  ground(first);
  ground(p);
  p.position += anchorPoint(first) - anchorPoint(p);
  return p;
}

const std::vector<std::string>& actionNames() {
  static const std::vector<std::string> names = {
      "check_watch", "cross_arms", "get_up",   "kick",     "pick_up",
      "point",       "punch",      "scratch_head", "sit_down", "standing",
      "throw_from_bottom_up", "throw_over_head", "turn_around", "walk", "wave"};
  return names;
}

Clip actionClip(const std::string& name, std::mt19937& rng, const BodyShape& shape) {
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const double speed = 0.8 + 0.45 * uni(rng);   // duration factor
  const double amp = 0.85 + 0.30 * uni(rng);    // gesture amplitude
  const double jitter = 0.06;                   // inner key timing, fraction of a gap
  const unsigned sub_seed = static_cast<unsigned>(rng());

  Clip clip;
  clip.name = name;
  std::vector<std::pair<double, JointAngles>> keys;
  const JointAngles rest;
  auto key = [&](double time, const JointAngles& a) { keys.emplace_back(time, a); };
  auto scaled = [&](JointAngles a) {
    // Amplitude applies to the deviation from the rest angles.
    auto sc = [&](double& v, double r) { v = r + amp * (v - r); };
    sc(a.trunk, 0); sc(a.trunk_side, 0); sc(a.trunk_twist, 0); sc(a.neck, 0); sc(a.neck_yaw, 0);
    for (auto* m : {&a.arm_left, &a.arm_right}) {
      sc(m->flex, 0); sc(m->abd, 5); sc(m->twist, 0); sc(m->elbow, 8); sc(m->wrist, 0);
    }
    for (auto* l : {&a.leg_left, &a.leg_right}) { sc(l->flex, 0); sc(l->abd, 0); sc(l->knee, 0); sc(l->ankle, 0); }
    return a;
  };
  JointAngles sit;
  sit.leg_left.flex = sit.leg_right.flex = 88;
  sit.leg_left.knee = sit.leg_right.knee = 88;
  sit.trunk = 8;
  sit.arm_left.flex = sit.arm_right.flex = 25;
  sit.arm_left.elbow = sit.arm_right.elbow = 50;
  JointAngles lean = sit;  // leaning forward over the feet to stand up / sit down
  lean.trunk = 40;
  lean.leg_left.flex = lean.leg_right.flex = 80;
  lean.leg_left.knee = lean.leg_right.knee = 80;
  lean.neck = -20;
  JointAngles half = rest;
  half.trunk = 28;
  half.leg_left.flex = half.leg_right.flex = 45;
  half.leg_left.knee = half.leg_right.knee = 50;
  half.leg_left.ankle = half.leg_right.ankle = -10;

  if (name == "check_watch") {
    JointAngles w = rest;
    w.arm_left.flex = 45; w.arm_left.abd = 15; w.arm_left.twist = -60; w.arm_left.elbow = 110;
    w.neck = 30; w.neck_yaw = 10;
    key(0, rest); key(0.8, w); key(2.0, w); key(2.8, rest);
  } else if (name == "cross_arms") {
    JointAngles c = rest;
    for (auto* m : {&c.arm_left, &c.arm_right}) { m->flex = 30; m->abd = 12; m->twist = -75; m->elbow = 105; }
    key(0, rest); key(1.0, c); key(2.6, c); key(3.6, rest);
  } else if (name == "get_up") {
    key(0, sit); key(0.5, sit); key(1.1, lean); key(1.8, half); key(2.5, rest);
  } else if (name == "sit_down") {
    key(0, rest); key(0.7, half); key(1.4, lean); key(2.0, sit); key(2.5, sit);
  } else if (name == "kick") {
    clip.anchor = Clip::Anchor::Left;
    // Knee and ankle follow the hip so the foot stays level until it is off the floor.
    JointAngles lift = rest, back = rest, hit = rest, down = rest;
    lift.leg_right.flex = 25; lift.leg_right.knee = 50; lift.leg_right.ankle = -25;
    back.leg_right.flex = -20; back.leg_right.knee = 70; back.arm_left.flex = 20; back.trunk = -4;
    hit.leg_right.flex = 70; hit.leg_right.knee = 8; hit.leg_right.ankle = 20; hit.trunk = -10;
    hit.arm_left.flex = -20; hit.arm_right.flex = 25; hit.arm_left.abd = hit.arm_right.abd = 25;
    back.leg_right.ankle = -10;
    down.leg_right.flex = 20; down.leg_right.knee = 40; down.leg_right.ankle = -20;
    JointAngles through = hit;  // the shank trails while the thigh swings through
    through.leg_right.flex = 25; through.leg_right.knee = 65; through.leg_right.ankle = -20;
    key(0, rest); key(0.25, lift); key(0.55, back); key(0.68, through); key(0.85, hit); key(1.2, down);
    key(1.7, rest);
  } else if (name == "pick_up") {
    JointAngles b = rest;
    // The pelvis tilts forward with the trunk; hips, knees and ankles keep the feet flat.
    b.pelvis_flex = 30; b.trunk = 45; b.neck = -25;
    b.leg_left.flex = b.leg_right.flex = 60; b.leg_left.knee = b.leg_right.knee = 60;
    b.leg_left.ankle = b.leg_right.ankle = -30;
    b.arm_right.flex = 75; b.arm_right.elbow = 10; b.arm_left.flex = 60;
    key(0, rest); key(1.0, b); key(1.5, b); key(2.6, rest);
  } else if (name == "point") {
    JointAngles p = rest;
    p.arm_right.flex = 88; p.arm_right.abd = 12; p.arm_right.elbow = 2; p.neck_yaw = -10;
    key(0, rest); key(0.8, p); key(2.0, p); key(2.8, rest);
  } else if (name == "punch") {
    JointAngles guard = rest, hit = rest;
    for (auto* m : {&guard.arm_left, &guard.arm_right, &hit.arm_left}) { m->flex = 50; m->elbow = 115; m->twist = -20; }
    hit.arm_right.flex = 88; hit.arm_right.elbow = 3; hit.arm_right.abd = 8; hit.trunk_twist = 22;
    key(0, rest); key(0.5, guard); key(0.7, hit); key(0.95, guard); key(1.15, hit); key(1.4, guard);
    key(2.0, rest);
  } else if (name == "scratch_head") {
    JointAngles s1 = rest, s2 = rest;
    s1.arm_right.abd = 140; s1.arm_right.twist = 75; s1.arm_right.elbow = 120; s1.arm_right.flex = -15;
    s1.neck_side = 8;
    s2 = s1; s2.arm_right.elbow = 128; s2.arm_right.abd = 134;
    key(0, rest); key(0.9, s1); key(1.15, s2); key(1.4, s1); key(1.65, s2); key(1.9, s1); key(2.8, rest);
  } else if (name == "standing") {
    std::mt19937 r(sub_seed);
    std::uniform_real_distribution<double> d(-1.0, 1.0);
    key(0, rest);
    for (int i = 1; i <= 4; ++i) {
      JointAngles a = rest;
      a.trunk_side = 1.5 * d(r); a.trunk = 1.5 * d(r); a.neck_yaw = 8.0 * d(r);
      a.arm_left.flex = 4.0 * d(r); a.arm_right.flex = 4.0 * d(r);
      key(1.0 * i, a);
    }
  } else if (name == "throw_from_bottom_up") {
    JointAngles wind = rest, rel = rest;
    wind.arm_right.flex = -45; wind.arm_right.elbow = 20; wind.trunk = 30;
    wind.leg_left.knee = wind.leg_right.knee = 30; wind.leg_left.flex = wind.leg_right.flex = 15;
    rel.arm_right.flex = 125; rel.arm_right.elbow = 10; rel.trunk = -5;
    key(0, rest); key(0.8, wind); key(1.05, rel); key(1.35, rel); key(2.0, rest);
  } else if (name == "throw_over_head") {
    JointAngles wind = rest, rel = rest;
    for (auto* m : {&wind.arm_left, &wind.arm_right}) { m->flex = 165; m->elbow = 100; m->abd = 15; }
    wind.trunk = -12;
    for (auto* m : {&rel.arm_left, &rel.arm_right}) { m->flex = 100; m->elbow = 5; m->abd = 10; }
    rel.trunk = 20;
    key(0, rest); key(0.9, wind); key(1.3, wind); key(1.55, rel); key(2.3, rest);
  } else if (name == "wave") {
    JointAngles up = rest, side = rest;
    up.arm_right.abd = 85; up.arm_right.twist = 90; up.arm_right.elbow = 60;
    side = up; side.arm_right.elbow = 105;
    key(0, rest); key(0.6, up);
    for (int i = 0; i < 3; ++i) { key(0.85 + 0.5 * i, side); key(1.1 + 0.5 * i, up); }
    key(2.4, rest);
  } else if (name == "turn_around" || name == "walk") {
    clip.anchor = Clip::Anchor::None;
    clip.ease = false;
    const bool walk = name == "walk";
    const double dur = (walk ? 3.0 : 2.2) * speed;
    const int n = static_cast<int>(std::ceil(dur * 15.0));  // keys at >= 15 Hz
    const Gait g = Gait::forSpeed(shape, 1.1 + 0.35 * uni(rng) * amp);
    const double rate = kPi / dur;
    for (int i = 0; i <= n; ++i) {
      const double t = dur * i / n;
      clip.keys.push_back({t, walk ? locomotionPose(shape, g, t) : turningPose(shape, t, rate)});
    }
    return clip;
  } else {
    std::string list;
    for (const auto& n : actionNames()) list += (list.empty() ? "" : ", ") + n;
    throw Error("action " + name, "unknown action (known: " + list + ")");
  }
  // Timing variation: scale by the actor's speed, jitter the inner keys (keeping their order).
  std::mt19937 r(sub_seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<double> times;
  for (const auto& k : keys) times.push_back(k.first * speed);
  for (std::size_t i = 1; i + 1 < times.size(); ++i) {
    const double gap = std::min(times[i] - times[i - 1], times[i + 1] - times[i]);
    times[i] += std::clamp(jitter * n(r), -0.4, 0.4) * gap;
  }
  for (std::size_t i = 0; i < keys.size(); ++i)
    clip.keys.push_back({times[i], poseFromAngles(scaled(keys[i].second))});
  return clip;
}

}  // namespace rgbd_people::sim
