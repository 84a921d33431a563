// Long-term re-identification, frame selection (thesis 4.2.7): all joints tracked, the Kinect-like
// tracker's back views dropped (the thesis's face test, or the skeleton's front and feet), impossible
// poses of a NiTE-like tracker rejected (bone lengths, knees bent backwards, legs crossing or
// interpenetrating, hips turned against the shoulders), and frames whose bones disagree with the
// rest of their sequence.
#include <algorithm>
#include <array>
#include <cstdio>
#include <limits>
#include <cmath>
#include <string>
#include <vector>

#include "rgbd_people/core/error.h"
#include "rgbd_people/reid/longterm.h"

namespace rgbd_people {
namespace reid {
namespace {

using Eigen::Vector3d;
using N = NiteJoint;
using K = KinectJoint;

constexpr double kPi = 3.14159265358979323846;

Vector3d at(const Skeleton& s, N j) { return s[j].position; }

// Human ranges of the NiTE bones (Skeleton::bones(Nite15) order is not assumed: looked up by pair).
struct BoneRange {
  N a, b;
  double lo, hi;
};
const std::vector<BoneRange>& boneRanges() {
  // Generous bounds for adults 1.4-2.1 m tall (anthropometric tables, e.g. Drillis & Contini 1966:
  // upper arm 0.186 H, forearm + hand 0.254 H, thigh 0.245 H, shank + foot height 0.285 H), with the
  // trackers' joint offsets and noise (project choice).
  static const std::vector<BoneRange> r{
      {N::Torso, N::Neck, 0.12, 0.60},          {N::Neck, N::Head, 0.08, 0.40},
      {N::Neck, N::LeftShoulder, 0.08, 0.35},   {N::Neck, N::RightShoulder, 0.08, 0.35},
      {N::LeftShoulder, N::LeftElbow, 0.15, 0.50}, {N::RightShoulder, N::RightElbow, 0.15, 0.50},
      {N::LeftElbow, N::LeftHand, 0.15, 0.55},  {N::RightElbow, N::RightHand, 0.15, 0.55},
      {N::Torso, N::LeftHip, 0.08, 0.45},       {N::Torso, N::RightHip, 0.08, 0.45},
      {N::LeftHip, N::LeftKnee, 0.25, 0.70},    {N::RightHip, N::RightKnee, 0.25, 0.70},
      {N::LeftKnee, N::LeftFoot, 0.25, 0.75},   {N::RightKnee, N::RightFoot, 0.25, 0.75}};
  return r;
}

// Distance between segments p0-p1 and q0-q1 (sampled: exact enough for a plausibility test).
double segmentDistance(const Vector3d& p0, const Vector3d& p1, const Vector3d& q0, const Vector3d& q1) {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= 20; ++i) {
    const Vector3d p = p0 + (p1 - p0) * (i / 20.0);
    best = std::min(best, pointSegmentDistance(p, q0, q1));
  }
  return best;
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

}  // namespace

}  // namespace reid

void FrameSelectionOptions::validate() const {
  auto check = [](bool ok, const std::string& key, const std::string& problem) {
    if (!ok) throw Error("reid_frames", key + ": " + problem);
  };
  check(enumName(kinect_view_check)[0] != '?', "kinect_view_check", "must be face or pose");
  check(std::isfinite(max_view_angle_deg) && max_view_angle_deg > 0 && max_view_angle_deg <= 180,
        "max_view_angle_deg", "must be in (0, 180]");
  check(std::isfinite(min_feet_towards_camera_m), "min_feet_towards_camera_m", "must be finite");
  check(std::isfinite(max_knee_hyperextension_deg) && max_knee_hyperextension_deg >= 0 &&
            max_knee_hyperextension_deg <= 90,
        "max_knee_hyperextension_deg", "must be in [0, 90]");
  check(std::isfinite(max_leg_crossing_m) && max_leg_crossing_m >= 0, "max_leg_crossing_m", "must be >= 0");
  check(std::isfinite(min_leg_gap_m) && min_leg_gap_m >= 0, "min_leg_gap_m", "must be >= 0");
  check(std::isfinite(max_limb_asymmetry) && max_limb_asymmetry > 0, "max_limb_asymmetry", "must be > 0");
  check(std::isfinite(max_length_deviation) && max_length_deviation > 0, "max_length_deviation", "must be > 0");
  check(std::isfinite(min_length_tolerance_m) && min_length_tolerance_m >= 0, "min_length_tolerance_m", "must be >= 0");
}

namespace reid {

FrameVerdict frameVerdict(const Skeleton& skeleton, const FrameSelectionOptions& options, FaceCheck face) {
  options.validate();
  if (!skeleton.finite()) return {false, "a joint is not finite"};
  if (options.require_all_tracked && skeleton.trackedCount() != skeleton.size()) {
    return {false, "not all joints tracked (" + std::to_string(skeleton.trackedCount()) + " of " +
                       std::to_string(skeleton.size()) + ")"};
  }
  const Skeleton n = skeleton.jointSet() == JointSet::Nite15 ? skeleton : skeleton.toJointSet(JointSet::Nite15);
  for (const BoneRange& b : boneRanges()) {
    const double len = (at(n, b.b) - at(n, b.a)).norm();
    if (len < b.lo || len > b.hi) {
      return {false, "bone " + Skeleton::jointName(JointSet::Nite15, std::size_t(b.a)) + "-" +
                         Skeleton::jointName(JointSet::Nite15, std::size_t(b.b)) + " of " + fmt(len) +
                         " m outside [" + fmt(b.lo) + ", " + fmt(b.hi) + "]"};
    }
  }
  // Left/right limbs of one person have about the same length.
  const auto limb = [&](N a, N b, N c) { return (at(n, b) - at(n, a)).norm() + (at(n, c) - at(n, b)).norm(); };
  const double arm_l = limb(N::LeftShoulder, N::LeftElbow, N::LeftHand);
  const double arm_r = limb(N::RightShoulder, N::RightElbow, N::RightHand);
  const double leg_l = limb(N::LeftHip, N::LeftKnee, N::LeftFoot);
  const double leg_r = limb(N::RightHip, N::RightKnee, N::RightFoot);
  if (std::abs(arm_l - arm_r) > options.max_limb_asymmetry * std::max(arm_l, arm_r))
    return {false, "arms of " + fmt(arm_l) + " and " + fmt(arm_r) + " m"};
  if (std::abs(leg_l - leg_r) > options.max_limb_asymmetry * std::max(leg_l, leg_r))
    return {false, "legs of " + fmt(leg_l) + " and " + fmt(leg_r) + " m"};

  // The torso's frame: x to the person's left (shoulders), y up, z forward.
  const Vector3d up = (at(n, N::Neck) - at(n, N::Torso)).normalized();
  Vector3d left = at(n, N::LeftShoulder) - at(n, N::RightShoulder);
  left = (left - left.dot(up) * up).normalized();
  const Vector3d front = left.cross(up);
  // Hips turned against the shoulders (a left-right flip of the legs only).
  if ((at(n, N::LeftHip) - at(n, N::RightHip)).dot(left) <= 0) return {false, "hips flipped against the shoulders"};
  // Legs crossing: the left knee / foot more than max_leg_crossing_m to the right of the right one.
  const double knee_side = (at(n, N::LeftKnee) - at(n, N::RightKnee)).dot(left);
  const double foot_side = (at(n, N::LeftFoot) - at(n, N::RightFoot)).dot(left);
  if (knee_side < -options.max_leg_crossing_m || foot_side < -options.max_leg_crossing_m)
    return {false, "legs crossed (knees " + fmt(knee_side) + " m, feet " + fmt(foot_side) + " m apart along the left axis)"};
  // Legs interpenetrating: the two shanks closer than min_leg_gap_m.
  const double gap = segmentDistance(at(n, N::LeftKnee), at(n, N::LeftFoot), at(n, N::RightKnee), at(n, N::RightFoot));
  if (gap < options.min_leg_gap_m) return {false, "shanks " + fmt(gap) + " m apart (interpenetrating)"};
  // Knees bent backwards: the foot in front of the thigh's line by more than the hyperextension.
  const double sin_max = std::sin(options.max_knee_hyperextension_deg * kPi / 180.0);
  for (const auto& [hip, knee, foot] : {std::array<N, 3>{N::LeftHip, N::LeftKnee, N::LeftFoot},
                                        std::array<N, 3>{N::RightHip, N::RightKnee, N::RightFoot}}) {
    const Vector3d thigh = (at(n, knee) - at(n, hip)).normalized();
    const Vector3d shank = at(n, foot) - at(n, knee);
    const Vector3d off = shank - shank.dot(thigh) * thigh;  // the shank's bend off the thigh's line
    if (off.dot(front) > sin_max * shank.norm()) return {false, "knee bent backwards"};
  }

  if (skeleton.jointSet() == JointSet::Kinect20 && options.kinect_view_check == KinectViewCheck::Face && face != FaceCheck::NotSearched) {
    // The Kinect tracker mirrors people seen from the back (thesis A.1); the thesis keeps the frames
    // with a face near the head joint.
    if (face == FaceCheck::Missing) return {false, "no face near the head joint (a back or side view)"};
  } else if (skeleton.jointSet() == JointSet::Kinect20) {
    // Without a face search: the skeleton must face the camera (at the origin) within
    // max_view_angle_deg, and the feet (ankle -> foot, which a mirrored skeleton keeps where they
    // are) must point towards the camera.
    const Skeleton& s = skeleton;
    const Vector3d root = s[K::HipCenter].position;
    Vector3d to_cam = -root;
    to_cam -= to_cam.dot(up) * up;
    if (to_cam.norm() < 1e-6) return {false, "camera straight above the person"};
    to_cam.normalize();
    Vector3d f = front - front.dot(up) * up;
    const double cos_view = f.normalized().dot(to_cam);
    if (cos_view < std::cos(options.max_view_angle_deg * kPi / 180.0))
      return {false, "not facing the camera (" + fmt(std::acos(std::clamp(cos_view, -1.0, 1.0)) * 180 / kPi) + " deg)"};
    const double feet = 0.5 * ((s[K::FootLeft].position - s[K::AnkleLeft].position).dot(to_cam) +
                               (s[K::FootRight].position - s[K::AnkleRight].position).dot(to_cam));
    if (feet < options.min_feet_towards_camera_m)
      return {false, "feet point away from the camera (" + fmt(feet) + " m): seen from the back"};
  }
  return {true, ""};
}

std::vector<FrameVerdict> selectFrames(const std::vector<Skeleton>& sequence, const FrameSelectionOptions& options,
                                       const std::vector<FaceCheck>& faces) {
  options.validate();
  if (!faces.empty() && faces.size() != sequence.size())
    throw Error("reid::selectFrames", std::to_string(faces.size()) + " face checks for " + std::to_string(sequence.size()) + " frames");
  std::vector<FrameVerdict> out;
  out.reserve(sequence.size());
  for (std::size_t i = 0; i < sequence.size(); ++i)
    out.push_back(frameVerdict(sequence[i], options, faces.empty() ? FaceCheck::NotSearched : faces[i]));
  // Bones of the accepted frames against their median over the sequence.
  const auto& bones = Skeleton::bones(JointSet::Nite15);
  std::vector<std::vector<double>> lengths(bones.size());
  std::vector<Skeleton> nite;
  nite.reserve(sequence.size());
  for (std::size_t f = 0; f < sequence.size(); ++f) {
    nite.push_back(sequence[f].jointSet() == JointSet::Nite15 ? sequence[f] : sequence[f].toJointSet(JointSet::Nite15));
    if (!out[f].ok) continue;
    for (std::size_t b = 0; b < bones.size(); ++b)
      lengths[b].push_back((nite[f][std::size_t(bones[b].second)].position - nite[f][std::size_t(bones[b].first)].position).norm());
  }
  if (lengths.front().size() < 3) return out;  // too few frames for a median
  std::vector<double> med(bones.size());
  for (std::size_t b = 0; b < bones.size(); ++b) {
    std::vector<double> v = lengths[b];
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
    med[b] = v[v.size() / 2];
  }
  for (std::size_t f = 0; f < sequence.size(); ++f) {
    if (!out[f].ok) continue;
    for (std::size_t b = 0; b < bones.size(); ++b) {
      const double len = (nite[f][std::size_t(bones[b].second)].position - nite[f][std::size_t(bones[b].first)].position).norm();
      if (std::abs(len - med[b]) > std::max(options.max_length_deviation * med[b], options.min_length_tolerance_m)) {
        out[f] = {false, "bone " + Skeleton::jointName(JointSet::Nite15, std::size_t(bones[b].first)) + "-" +
                             Skeleton::jointName(JointSet::Nite15, std::size_t(bones[b].second)) + " of " + fmt(len) +
                             " m against the sequence's median " + fmt(med[b])};
        break;
      }
    }
  }
  return out;
}

}  // namespace reid
}  // namespace rgbd_people
