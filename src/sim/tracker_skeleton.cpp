// Simulated depth-based skeletal tracker (docs/simulator-skeleton.md).
#include "rgbd_people/sim/tracker_skeleton.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "rgbd_people/core/error.h"

namespace rgbd_people {
namespace {

void need(bool ok, const std::string& key, const std::string& problem) {
  if (!ok) throw Error("sim_skeleton", key + ": " + problem);
}

}  // namespace

void SimSkeletonOptions::validate() const {
  auto finite = [](double v) { return std::isfinite(v); };
  need(finite(position_noise) && position_noise >= 0, "position_noise", "must not be negative");
  need(finite(noise_reference_distance) && noise_reference_distance > 0, "noise_reference_distance", "must be positive");
  need(finite(noise_distance_exponent) && noise_distance_exponent >= 0 && noise_distance_exponent <= 4,
       "noise_distance_exponent", "must lie in [0, 4]");
  need(finite(extremity_noise_factor) && extremity_noise_factor >= 0, "extremity_noise_factor", "must not be negative");
  need(finite(inferred_noise_factor) && inferred_noise_factor >= 0, "inferred_noise_factor", "must not be negative");
  need(finite(noise_correlation_time) && noise_correlation_time >= 0, "noise_correlation_time", "must not be negative");
  need(finite(bias_noise) && bias_noise >= 0, "bias_noise", "must not be negative");
  need(finite(orientation_noise_deg) && orientation_noise_deg >= 0 && orientation_noise_deg <= 90,
       "orientation_noise_deg", "must lie in [0, 90]");
  need(finite(min_range) && min_range >= 0, "min_range", "must not be negative");
  need(finite(max_range) && max_range > min_range, "max_range", "must be larger than min_range");
  need(finite(min_visible_fraction) && min_visible_fraction >= 0 && min_visible_fraction <= 1, "min_visible_fraction",
       "must lie in [0, 1]");
  need(finite(min_in_view_fraction) && min_in_view_fraction >= 0 && min_in_view_fraction <= 1, "min_in_view_fraction",
       "must lie in [0, 1]");
  need(acquisition_frames >= 0 && acquisition_frames <= 100000, "acquisition_frames", "must lie in [0, 100000]");
  need(nite_acquisition_frames >= 0 && nite_acquisition_frames <= 100000, "nite_acquisition_frames",
       "must lie in [0, 100000]");
  need(finite(nite_partial_noise_factor) && nite_partial_noise_factor >= 0, "nite_partial_noise_factor",
       "must not be negative");
  need(finite(facing_away_angle_deg) && facing_away_angle_deg >= 0 && facing_away_angle_deg <= 180,
       "facing_away_angle_deg", "must lie in [0, 180]");
  need(visibility_radius_px >= 0 && visibility_radius_px <= 50, "visibility_radius_px", "must lie in [0, 50]");
  need(finite(occlusion_margin) && occlusion_margin >= 0, "occlusion_margin", "must not be negative");
}

}  // namespace rgbd_people

namespace rgbd_people::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
const char* const kVisSource = "sim::jointVisibility";
const char* const kTrackerSource = "sim::TrackerSkeletonSimulator";

int rootJoint(JointSet set) {
  return set == JointSet::Kinect20 ? static_cast<int>(KinectJoint::HipCenter) : static_cast<int>(NiteJoint::Torso);
}

bool isExtremity(JointSet set, std::size_t j) {
  const std::string& name = Skeleton::jointName(set, j);
  for (const char* part : {"Hand", "Wrist", "Foot", "Ankle"})
    if (name.find(part) != std::string::npos) return true;
  return false;
}

/// Parent of each joint in the kinematic tree (-1 for the root).
std::vector<int> parents(JointSet set) {
  std::vector<int> parent(Skeleton::jointCount(set), -1);
  for (const auto& [a, b] : Skeleton::bones(set)) parent.at(static_cast<std::size_t>(b)) = a;
  return parent;
}

/// Rotation vector -> quaternion.
Eigen::Quaterniond fromRotationVector(const Eigen::Vector3d& rv) {
  const double angle = rv.norm();
  if (angle < 1e-15) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, rv / angle));
}

}  // namespace

std::vector<JointVisibility> jointVisibility(const Skeleton& true_camera, const Intrinsics& intrinsics,
                                             const cv::Mat& true_depth, const cv::Mat& person_mask, int person_id) {
  return jointVisibility(true_camera, intrinsics, true_depth, person_mask, person_id, SimSkeletonOptions());
}

std::vector<JointVisibility> jointVisibility(const Skeleton& true_camera, const Intrinsics& intrinsics,
                                             const cv::Mat& true_depth, const cv::Mat& person_mask, int person_id,
                                             const SimSkeletonOptions& options) {
  options.validate();
  intrinsics.validate(kVisSource);
  require(true_depth.type() == CV_32FC1 && true_depth.cols == intrinsics.width && true_depth.rows == intrinsics.height,
          kVisSource, "true depth must be CV_32FC1 of the intrinsics' size " + std::to_string(intrinsics.width) + "x" +
                          std::to_string(intrinsics.height));
  require(person_mask.type() == CV_16UC1 && person_mask.size() == true_depth.size(), kVisSource,
          "person mask must be CV_16UC1 of the depth's size");
  require(person_id >= 1 && person_id <= 65535, kVisSource,
          "person id " + std::to_string(person_id) + " outside [1, 65535]");
  require(true_camera.finite(), kVisSource, "skeleton has a non-finite joint position");

  const int r = options.visibility_radius_px;
  const auto id = static_cast<std::uint16_t>(person_id);
  std::vector<JointVisibility> out(true_camera.size());
  for (std::size_t j = 0; j < true_camera.size(); ++j) {
    const Eigen::Vector3d& p = true_camera[j].position;
    if (!(p.z() > 1e-6)) continue;
    const Eigen::Vector2d px = intrinsics.project(p);
    if (!intrinsics.contains(px.x(), px.y())) continue;
    out[j].in_view = true;
    const int u0 = static_cast<int>(std::lround(px.x())), v0 = static_cast<int>(std::lround(px.y()));
    const double limit = p.z() - options.occlusion_margin;
    int own = 0, occluding = 0;
    for (int v = std::max(0, v0 - r); v <= std::min(true_depth.rows - 1, v0 + r); ++v) {
      const float* depth = true_depth.ptr<float>(v);
      const std::uint16_t* mask = person_mask.ptr<std::uint16_t>(v);
      for (int u = std::max(0, u0 - r); u <= std::min(true_depth.cols - 1, u0 + r); ++u) {
        if (mask[u] == id)
          ++own;
        else if (std::isfinite(depth[u]) && depth[u] < limit)
          ++occluding;
      }
    }
    out[j].occluded = occluding > own;
  }
  return out;
}

Skeleton toFrame(const Skeleton& skeleton, const Pose& T_target_source, const std::string& frame_id) {
  Skeleton out = skeleton;
  const Eigen::Quaterniond q(T_target_source.rotation());
  for (std::size_t j = 0; j < out.size(); ++j) {
    out[j].position = T_target_source * skeleton[j].position;
    if (skeleton[j].orientation) out[j].orientation = (q * *skeleton[j].orientation).normalized();
  }
  out.frame_id = frame_id;
  return out;
}

bool facingAway(const Skeleton& s, double angle_deg) {
  Eigen::Vector3d left, up;
  if (s.jointSet() == JointSet::Kinect20) {
    using K = KinectJoint;
    left = (s[K::ShoulderLeft].position - s[K::ShoulderRight].position) + (s[K::HipLeft].position - s[K::HipRight].position);
    up = s[K::ShoulderCenter].position - s[K::HipCenter].position;
  } else {
    using N = NiteJoint;
    left = (s[N::LeftShoulder].position - s[N::RightShoulder].position) + (s[N::LeftHip].position - s[N::RightHip].position);
    up = s[N::Neck].position - s[N::Torso].position;
  }
  const Eigen::Vector3d front = left.cross(up);  // x = y cross z in the body's rest axes
  const Eigen::Vector3d to_camera = -s[static_cast<std::size_t>(rootJoint(s.jointSet()))].position;
  const double n = front.norm() * to_camera.norm();
  if (!(n > 1e-12) || !std::isfinite(n)) return false;
  const double c = std::clamp(front.dot(to_camera) / n, -1.0, 1.0);
  return std::acos(c) > angle_deg * kPi / 180.0;
}

Skeleton flipLeftRight(const Skeleton& in) {
  Skeleton out = in;
  const Eigen::Quaterniond turn(0.0, 0.0, 1.0, 0.0);  // 180 degrees about the link's own y (bone) axis
  for (std::size_t j = 0; j < in.size(); ++j) {
    const Joint& src = in[static_cast<std::size_t>(Skeleton::mirrorJoint(in.jointSet(), static_cast<int>(j)))];
    out[j].position = src.position;
    out[j].state = src.state;
    out[j].orientation = src.orientation ? std::optional<Eigen::Quaterniond>((*src.orientation * turn).normalized())
                                         : std::nullopt;
  }
  return out;
}

TrackerSkeletonSimulator::TrackerSkeletonSimulator(const SimSkeletonOptions& options, std::uint64_t seed)
    : options_(options), rng_(seed), bias_rng_(seed ^ 0x9e3779b97f4a7c15ULL) {
  options_.validate();
}

void TrackerSkeletonSimulator::reset() {
  lose();
  last_stamp_.reset();
  set_.reset();
}

void TrackerSkeletonSimulator::lose() {
  tracking_ = false;
  eligible_streak_ = 0;
  noise_.clear();
  noise_stamp_.reset();
}

double TrackerSkeletonSimulator::distanceScale(double distance) const {
  return std::pow(std::max(distance, 0.0) / options_.noise_reference_distance, options_.noise_distance_exponent);
}

double TrackerSkeletonSimulator::positionNoiseStd(double distance) const {
  return options_.position_noise * distanceScale(distance);
}

void TrackerSkeletonSimulator::advanceNoise(std::size_t joints, double stamp) {
  std::normal_distribution<double> n01(0.0, 1.0);
  auto draw = [&] { return Eigen::Vector3d(n01(rng_), n01(rng_), n01(rng_)); };
  if (!noise_stamp_ || noise_.size() != joints) {
    // A new acquisition: the stationary distribution of the unit-variance AR(1) process.
    noise_.assign(joints, JointNoise());
    for (JointNoise& n : noise_) {
      n.position = draw();
      n.orientation = draw();
    }
    // The bias has its own generator (and draws nothing when off), so that the jitter's sequence is the
    // same with and without it.
    if (options_.bias_noise > 0) {
      for (JointNoise& n : noise_) n.bias = Eigen::Vector3d(n01(bias_rng_), n01(bias_rng_), n01(bias_rng_));
    }
  } else {
    const double dt = stamp - *noise_stamp_;
    const double rho = options_.noise_correlation_time > 0 ? std::exp(-dt / options_.noise_correlation_time) : 0.0;
    const double innovation = std::sqrt(std::max(0.0, 1.0 - rho * rho));
    for (JointNoise& n : noise_) {
      n.position = rho * n.position + innovation * draw();
      n.orientation = rho * n.orientation + innovation * draw();
    }
  }
  noise_stamp_ = stamp;
}

std::optional<Skeleton> TrackerSkeletonSimulator::observe(const Skeleton& true_camera,
                                                          const std::vector<JointVisibility>& visibility,
                                                          double visible_fraction, double stamp) {
  const JointSet set = true_camera.jointSet();
  const std::size_t count = true_camera.size();
  require(visibility.size() == count, kTrackerSource,
          "visibility has " + std::to_string(visibility.size()) + " entries for a skeleton of " + std::to_string(count) +
              " joints");
  require(true_camera.finite(), kTrackerSource, "true skeleton has a non-finite joint position");
  for (std::size_t j = 0; j < count; ++j) {
    const auto& q = true_camera[j].orientation;
    require(!q || (q->coeffs().allFinite() && q->norm() > 1e-9), kTrackerSource,
            "joint " + Skeleton::jointName(set, j) + " has a non-finite or zero orientation");
  }
  require(std::isfinite(visible_fraction) && visible_fraction >= 0 && visible_fraction <= 1, kTrackerSource,
          "visible fraction must lie in [0, 1]");
  require(std::isfinite(stamp), kTrackerSource, "stamp must be finite");
  require(!last_stamp_ || stamp >= *last_stamp_, kTrackerSource,
          "stamp " + std::to_string(stamp) + " is before the previous one " + std::to_string(last_stamp_.value_or(0.0)));
  require(!set_ || *set_ == set, kTrackerSource, "joint set changed from the previous frame (call reset())");
  last_stamp_ = stamp;
  set_ = set;

  // --- dropouts ---
  const double root_depth = true_camera[static_cast<std::size_t>(rootJoint(set))].position.z();
  std::size_t in_view = 0;
  for (const JointVisibility& v : visibility) in_view += v.in_view ? 1 : 0;
  const bool eligible = root_depth >= options_.min_range && root_depth <= options_.max_range &&
                        visible_fraction >= options_.min_visible_fraction &&
                        static_cast<double>(in_view) >= options_.min_in_view_fraction * static_cast<double>(count);
  if (!eligible) {
    lose();
    return std::nullopt;
  }
  const int acquisition = set == JointSet::Kinect20 ? options_.acquisition_frames : options_.nite_acquisition_frames;
  if (eligible_streak_ < acquisition) {
    ++eligible_streak_;
    return std::nullopt;
  }
  tracking_ = true;

  // --- joint states on the true skeleton ---
  Skeleton out = true_camera;
  const std::vector<int> parent = parents(set);
  bool all_visible = true;
  for (std::size_t j = 0; j < count; ++j) {
    JointState state;
    if (visibility[j].visible()) {
      state = JointState::Tracked;
    } else if (visibility[j].in_view) {
      state = JointState::Inferred;  // occluded: extrapolated from the body
    } else {
      const int p = parent[j];
      state = (p >= 0 && visibility[static_cast<std::size_t>(p)].visible()) ? JointState::Inferred
                                                                            : JointState::NotTracked;
    }
    out[j].state = state;
    all_visible = all_visible && state == JointState::Tracked;
  }

  // --- the Kinect tracker assumes a frontal person ---
  if (set == JointSet::Kinect20 && options_.flip_facing_away && facingAway(true_camera, options_.facing_away_angle_deg))
    out = flipLeftRight(out);

  // --- temporally correlated noise ---
  advanceNoise(count, stamp);
  const double scale = distanceScale(root_depth);
  const double nite = (set == JointSet::Nite15 && !all_visible) ? options_.nite_partial_noise_factor : 1.0;
  const double orientation_std = options_.orientation_noise_deg * kPi / 180.0;
  const auto& root_q = true_camera[static_cast<std::size_t>(rootJoint(set))].orientation;
  const Eigen::Matrix3d root_rotation = root_q ? root_q->normalized().toRotationMatrix() : Eigen::Matrix3d::Identity();
  for (std::size_t j = 0; j < count; ++j) {
    double factor = scale * nite;
    if (isExtremity(set, j)) factor *= options_.extremity_noise_factor;
    if (out[j].state != JointState::Tracked) factor *= options_.inferred_noise_factor;
    out[j].position += options_.position_noise * factor * noise_[j].position;
    if (options_.bias_noise > 0) out[j].position += options_.bias_noise * factor * (root_rotation * noise_[j].bias);
    if (out[j].orientation)
      out[j].orientation =
          (fromRotationVector(orientation_std * factor * noise_[j].orientation) * *out[j].orientation).normalized();
  }
  out.person_id = true_camera.person_id;
  out.stamp = true_camera.stamp;
  out.frame_id = true_camera.frame_id;
  return out;
}

}  // namespace rgbd_people::sim
