// The skeletal tracker's estimator (include/rgbd_people/pose/skeleton_estimator.h): crop -> forest ->
// joint proposals -> assembly -> front/back -> per-joint smoothing -> link orientations.
#include "rgbd_people/pose/skeleton_estimator.h"

#include "rgbd_people/pose/person_mask.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <deque>
#include <string>

#include <opencv2/core.hpp>

#include "rgbd_people/core/error.h"
#include "rgbd_people/core/statistics.h"
#include "skeleton_assembly.h"

namespace rgbd_people::pose {

namespace {

using detail::kJoints;
constexpr std::size_t kLengthHistory = 31;  // measured bone lengths kept per bone (running median)
constexpr std::size_t kMinLengthSamples = 5;
constexpr int kMinPixels = 50;               // fewer classified pixels: no skeleton
constexpr double kContinuityMaxGap = 0.5;    // s: older previous outputs do not vote on the sides

// Joint depth behind the visible surface when the model carries none (an empty forest: oracle
// probabilities): about half the segment's thickness of the standard 1.75 m body (sim::BodyShape::
// standard girths), m. Project choice; a trained model's learned z_c replaces it.
const std::vector<float>& fallbackPushBack() {
  static const std::vector<float> z = {0.10f, 0.09f, 0.06f, 0.09f,     // hip centre, spine, shoulder centre, head
                                       0.05f, 0.04f, 0.035f, 0.025f,   // left arm
                                       0.05f, 0.04f, 0.035f, 0.025f,   // right arm
                                       0.09f, 0.055f, 0.04f, 0.03f,    // left leg
                                       0.09f, 0.055f, 0.04f, 0.03f};   // right leg
  return z;
}

// Systematic offsets of the joint proposals: a mode is the centre of its joint's body region seen from
// the camera, not the joint. Mean (true - estimated) position of Tracked joints, measured on the
// frontal, back, side and far suites of seed 2 (the evaluation uses seed 1; docs/skeleton.md):
// along the person's up axis, m (the shoulder regions take the top of the upper arm, the hip centre
// region the lower belly: both centres sit 4-6 cm below their joints; ankles 2 cm above), and farther
// along the viewing ray, m (the learned push-back z_c falls 1-5 cm short). Project choice.
const std::array<double, detail::kJoints>& proposalUpOffset() {
  static const std::array<double, detail::kJoints> up = {0.045, 0.0,  0.02,   0.01,     // hip c., spine, shoulder c., head
                                                         0.055, -0.01, -0.015, 0.0,     // left arm
                                                         0.055, -0.01, -0.015, 0.0,     // right arm
                                                         0.0,   0.0,  -0.02,  -0.01,    // left leg (hips: rigid pelvis)
                                                         0.0,   0.0,  -0.02,  -0.01};   // right leg
  return up;
}
const std::array<double, detail::kJoints>& proposalRayOffset() {
  static const std::array<double, detail::kJoints> ray = {0.015, 0.01, 0.02, 0.02,
                                                          0.04,  0.015, 0.015, 0.02,
                                                          0.04,  0.015, 0.015, 0.02,
                                                          0.02,  0.02,  0.02,  0.03,
                                                          0.02,  0.02,  0.02,  0.03};
  return ray;
}

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

struct SkeletonEstimator::Impl {
  SkeletonOptions options;
  BodyPartForest forest;

  struct Person {
    double last_stamp = 0;
    std::array<detail::JointFilter, kJoints> filters;
    std::array<std::deque<double>, kJoints> lengths;
    detail::FacingFilter facing;
    Eigen::Vector3d heading{0, 0, 0};  // accumulated left-axis evidence (side_agnostic)
    std::optional<Skeleton> previous;  // last output
  };
  std::map<int, Person> persons;
};

SkeletonEstimator::SkeletonEstimator(const SkeletonOptions& options) : impl_(std::make_unique<Impl>()) {
  options.validate();
  impl_->options = options;
  impl_->forest = BodyPartForest::load(options.model.empty() ? defaultModelPath() : options.model);
}

SkeletonEstimator::SkeletonEstimator(const SkeletonOptions& options, BodyPartForest forest)
    : impl_(std::make_unique<Impl>()) {
  options.validate();
  impl_->options = options;
  impl_->forest = std::move(forest);
}

SkeletonEstimator::~SkeletonEstimator() = default;
SkeletonEstimator::SkeletonEstimator(SkeletonEstimator&&) noexcept = default;
SkeletonEstimator& SkeletonEstimator::operator=(SkeletonEstimator&&) noexcept = default;

const SkeletonOptions& SkeletonEstimator::options() const { return impl_->options; }
const BodyPartForest& SkeletonEstimator::forest() const { return impl_->forest; }
void SkeletonEstimator::forget(int person_id) { impl_->persons.erase(person_id); }
void SkeletonEstimator::reset() { impl_->persons.clear(); }

std::optional<Skeleton> SkeletonEstimator::estimate(const Frame& frame, const cv::Mat& mask, int person_id,
                                                    const std::optional<Eigen::Vector3d>& velocity_camera,
                                                    std::optional<double> height, EstimateDebug* debug) {
  const std::string& src = frame.source.empty() ? std::string("frame") : frame.source;
  if (!frame.hasDepth()) throw Error(src, "skeleton estimate: the frame has no depth image");
  if (frame.depth.type() != CV_32FC1) throw Error(src, "skeleton estimate: depth must be CV_32FC1");
  if (mask.empty() || mask.type() != CV_8UC1 || mask.size() != frame.depth.size())
    throw Error(src, "skeleton estimate: person mask must be CV_8UC1 of the depth image's size (" +
                         std::to_string(frame.depth.cols) + "x" + std::to_string(frame.depth.rows) + ")");
  const SkeletonOptions& o = impl_->options;
  auto t0 = std::chrono::steady_clock::now();
  EstimateDebug local;
  EstimateDebug& d = debug ? *debug : local;
  d = EstimateDebug{};
  d.crop = makePersonCrop(frame.depth, mask, frame.depth_intrinsics, o, src);
  if (d.crop.depth.empty() || cv::countNonZero(d.crop.mask) < kMinPixels) {
    d.classify_ms = msSince(t0);
    return std::nullopt;
  }
  impl_->forest.classify(d.crop, o.stride, o.trees, static_cast<float>(o.background_depth), d.probabilities);
  d.classify_ms = msSince(t0);
  return fromProbabilities(d.probabilities, d.crop, frame, person_id, velocity_camera, height, &d);
}

std::optional<Skeleton> SkeletonEstimator::fromProbabilities(const PixelProbabilities& probs, const PersonCrop& crop,
                                                             const Frame& frame, int person_id,
                                                             const std::optional<Eigen::Vector3d>& velocity_camera,
                                                             std::optional<double> height, EstimateDebug* debug) {
  const SkeletonOptions& o = impl_->options;
  const std::string& src = frame.source.empty() ? std::string("frame") : frame.source;
  if (height && (!std::isfinite(*height) || *height < 0.5 || *height > 2.6))
    throw Error(src, "skeleton estimate: person height " + std::to_string(*height) + " m is outside [0.5, 2.6]");
  if (!std::isfinite(frame.stamp)) throw Error(src, "skeleton estimate: frame stamp is not finite");
  EstimateDebug local;
  EstimateDebug& d = debug ? *debug : local;
  if (&d.crop != &crop) d.crop = crop;
  if (&d.probabilities != &probs) d.probabilities = probs;
  d.flipped = false;
  d.proposals.clear();
  if (probs.pixels.size() < static_cast<std::size_t>(kMinPixels) || crop.depth.empty()) return std::nullopt;

  // Temporal state of the person (dropped when unseen for forget_after s or when time runs back).
  const double stamp = frame.stamp;
  for (auto it = impl_->persons.begin(); it != impl_->persons.end();) {
    const double age = stamp - it->second.last_stamp;
    if (age > o.forget_after || age < 0) it = impl_->persons.erase(it);
    else ++it;
  }
  Impl::Person* person = nullptr;
  double dt = 0;
  bool fresh = true;
  if (person_id >= 0) {
    auto [it, inserted] = impl_->persons.try_emplace(person_id);
    person = &it->second;
    fresh = inserted;
    dt = inserted ? 0.0 : stamp - person->last_stamp;
    person->last_stamp = stamp;
  }

  auto t0 = std::chrono::steady_clock::now();
  const std::vector<float>& learned = impl_->forest.pushBack();
  const std::vector<float>& push_back =
      learned.size() == static_cast<std::size_t>(kBodyClasses) ? learned : fallbackPushBack();
  const auto& pairs = Skeleton::symmetricPairs(JointSet::Kinect20);
  d.proposals = jointProposals(probs, crop, push_back, o);
  if (o.side_agnostic) {
    // Left/right pairs merged: the modes of both classes pooled into one list (modes closer than one
    // bandwidth joined: weighted mean position, summed weight), strongest first, given to both joints.
    // (Pooling the modes instead of the pixels keeps the mean shift's cost: merged pixels would give
    // each pair twice the cells and the seeds.)
    const double bw = o.meanshift_bandwidth;
    for (const auto& [l, r] : pairs) {
      std::vector<JointProposal> merged = d.proposals[static_cast<std::size_t>(l)];
      for (const JointProposal& m : d.proposals[static_cast<std::size_t>(r)]) {
        auto near = std::find_if(merged.begin(), merged.end(),
                                 [&](const JointProposal& q) { return (q.position - m.position).norm() < bw; });
        if (near == merged.end()) {
          merged.push_back(m);
        } else {
          const double w = near->weight + m.weight;
          if (w > 0) near->position = (near->weight * near->position + m.weight * m.position) / w;
          near->weight = w;
        }
      }
      std::stable_sort(merged.begin(), merged.end(),
                       [](const JointProposal& x, const JointProposal& y) { return x.weight > y.weight; });
      d.proposals[static_cast<std::size_t>(l)] = merged;
      d.proposals[static_cast<std::size_t>(r)] = std::move(merged);
    }
  }
  {
    // Region centres -> joints (proposalUpOffset / proposalRayOffset), up from the torso modes.
    Eigen::Vector3d up(0, -1, 0);
    const auto& sc = d.proposals[static_cast<std::size_t>(KinectJoint::ShoulderCenter)];
    const auto& hc = d.proposals[static_cast<std::size_t>(KinectJoint::HipCenter)];
    if (!sc.empty() && !hc.empty() && (sc.front().position - hc.front().position).norm() > 0.1)
      up = (sc.front().position - hc.front().position).normalized();
    const auto& up_off = proposalUpOffset();
    const auto& ray_off = proposalRayOffset();
    for (int j = 0; j < kJoints; ++j) {
      for (JointProposal& m : d.proposals[static_cast<std::size_t>(j)]) {
        const double n = m.position.norm();
        if (!(n > 1e-6)) continue;
        const Eigen::Vector3d ray = m.position / n;
        const Eigen::Vector3d u = up - up.dot(ray) * ray;
        const double un = u.norm();
        m.position += ray_off[static_cast<std::size_t>(j)] * ray;
        if (un > 1e-6) m.position += up_off[static_cast<std::size_t>(j)] * (u / un);
      }
    }
  }
  d.proposals_ms = msSince(t0);

  t0 = std::chrono::steady_clock::now();
  // Expected bone lengths: the person's running medians, else the standard body of the given
  // height, else of 1.75 m with a tolerance wide enough for 1.5-2.0 m people.
  detail::AssemblyInput in;
  in.tolerance = o.bone_tolerance;
  in.tracked_min_weight = o.tracked_min_weight;
  in.expected = detail::standardBoneLengths(height ? *height : 1.75);
  if (!height) in.tolerance += 0.15;
  if (person) {
    std::size_t known = 0;
    for (int j = 1; j < kJoints; ++j) {
      const auto& h = person->lengths[static_cast<std::size_t>(j)];
      if (h.size() >= kMinLengthSamples) {
        in.expected[static_cast<std::size_t>(j)] = upperMedian(std::vector<double>(h.begin(), h.end()));
        ++known;
      }
    }
    if (!height && known >= kJoints / 2) in.tolerance = o.bone_tolerance;
    if (person->previous && !fresh) in.previous = &*person->previous;
  }
  {
    // Fallback root: the weighted centroid of the person's pixels.
    Eigen::Vector3d c(0, 0, 0);
    double n = 0;
    for (const auto& px : probs.pixels) {
      const Eigen::Vector3f p = crop.pointAt(px.x, px.y);
      if (!p.allFinite()) continue;
      c += p.cast<double>();
      n += 1;
    }
    if (n > 0) in.fallback_root = c / n;
  }
  if (o.side_agnostic) {
    // Heading: this frame's left/right evidence of the forest, the walking direction (people walk
    // forward: left = up x velocity) and the person's evidence of the previous frames (decayed).
    Eigen::Vector3d up(0, -1, 0);
    const auto& sc = d.proposals[static_cast<std::size_t>(KinectJoint::ShoulderCenter)];
    const auto& hc = d.proposals[static_cast<std::size_t>(KinectJoint::HipCenter)];
    if (!sc.empty() && !hc.empty() && (sc.front().position - hc.front().position).norm() > 0.1)
      up = (sc.front().position - hc.front().position).normalized();
    Eigen::Vector3d evidence = detail::headingEvidence(probs, crop, up, o.heading_scale_m);
    if (velocity_camera && velocity_camera->allFinite()) {
      Eigen::Vector3d v = *velocity_camera - velocity_camera->dot(up) * up;
      if (v.norm() > 0.3) evidence += o.heading_velocity_weight * up.cross(v.normalized());
    }
    if (person && !fresh) {
      const double keep = std::pow(o.heading_decay, std::max(0.0, dt) * 30.0);
      evidence += keep * person->heading;
    }
    evidence -= evidence.dot(up) * up;
    if (person) person->heading = evidence;
    if (evidence.norm() > 1e-9) {
      in.left_axis = evidence.normalized();
    } else {  // no evidence at all: a person facing the camera
      Eigen::Vector3d front = -in.fallback_root;
      front -= front.dot(up) * up;
      in.left_axis = front.norm() > 1e-9 ? Eigen::Vector3d(up.cross(front).normalized()) : up.unitOrthogonal();
    }
  }
  detail::AssemblyResult assembled = detail::assembleSkeleton(d.proposals, in);
  Skeleton s = std::move(assembled.skeleton);

  // Measured bone lengths of bones with both ends Tracked on their own proposals.
  if (person) {
    for (const auto& [p, j] : Skeleton::bones(JointSet::Kinect20)) {
      const auto uj = static_cast<std::size_t>(j), up = static_cast<std::size_t>(p);
      if (!assembled.from_mode[uj] || !assembled.from_mode[up] || s[uj].state != JointState::Tracked ||
          s[up].state != JointState::Tracked)
        continue;
      auto& h = person->lengths[uj];
      h.push_back((s[uj].position - s[up].position).norm());
      if (h.size() > kLengthHistory) h.pop_front();
    }
  }

  // Front/back.
  const Skeleton* recent = (person && person->previous && !fresh && dt <= kContinuityMaxGap) ? &*person->previous
                                                                                             : nullptr;
  bool flip;
  if (o.side_agnostic) {
    flip = false;  // the sides came from the heading
  } else if (person) {
    flip = person->facing.decide(s, recent, velocity_camera, o.facing_hysteresis);
  } else {
    detail::FacingFilter once;
    flip = once.decide(s, nullptr, velocity_camera, 1);
  }
  if (flip) {
    s = mirrorLeftRight(s);
    d.flipped = true;
  }

  // Temporal smoothing per joint.
  if (person && o.smoothing_gate_m > 0) {
    for (int j = 0; j < kJoints; ++j) {
      const auto uj = static_cast<std::size_t>(j);
      const double factor = s[uj].state == JointState::Tracked ? 1.0 : s[uj].state == JointState::Inferred ? 3.0 : 10.0;
      s[uj].position = person->filters[uj].update(s[uj].position, dt, o.smoothing_process_noise,
                                                   o.smoothing_measurement_noise * factor, o.smoothing_gate_m);
    }
  }
  // No impossible pose: bones brought within [min_bone_ratio, max_bone_ratio] x the standard body's
  // (of the given height, else 1.75 m), the limb below a corrected joint moved with it (bones are
  // listed parents first).
  {
    const detail::JointArray standard = detail::standardBoneLengths(height ? *height : 1.75);
    std::array<int, kJoints> parent{};
    parent.fill(-1);
    for (const auto& [p, j] : Skeleton::bones(JointSet::Kinect20)) parent[static_cast<std::size_t>(j)] = p;
    for (const auto& [p, j] : Skeleton::bones(JointSet::Kinect20)) {
      const auto uj = static_cast<std::size_t>(j), up = static_cast<std::size_t>(p);
      const double expected = standard[uj];
      if (!(expected > 0)) continue;
      Eigen::Vector3d bone = s[uj].position - s[up].position;
      const double length = bone.norm();
      const double lo = o.min_bone_ratio * expected, hi = o.max_bone_ratio * expected;
      if (length >= lo && length <= hi) continue;
      if (!(length > 1e-6)) bone = Eigen::Vector3d(0, 1, 0);  // degenerate: straight down (camera y)
      const Eigen::Vector3d target = s[up].position + bone.normalized() * std::min(hi, std::max(lo, length));
      const Eigen::Vector3d delta = target - s[uj].position;
      for (int k = 0; k < kJoints; ++k) {  // j and every joint below it
        int a = k;
        while (a >= 0 && a != j) a = parent[static_cast<std::size_t>(a)];
        if (a == j) s[static_cast<std::size_t>(k)].position += delta;
      }
      if (s[uj].state == JointState::Tracked) s[uj].state = JointState::Inferred;
    }
  }
  setLinkOrientations(s);
  s.frame_id = frame.frame_id;
  s.stamp = stamp;
  s.person_id = person_id;
  if (person) person->previous = s;
  d.assembly_ms = msSince(t0);
  return s;
}

std::vector<std::optional<Skeleton>> detectionSkeletons(const Frame& frame, const std::vector<Detection>& detections,
                                                        const GroundPlane& ground, SkeletonEstimator& estimator,
                                                        const SkeletonOptions& options, std::vector<double>* ms) {
  std::vector<std::optional<Skeleton>> out;
  out.reserve(detections.size());
  for (const Detection& d : detections) {
    const auto t0 = std::chrono::steady_clock::now();
    const cv::Mat mask = personMask(frame, d, ground, options);
    out.push_back(estimator.estimate(frame, mask, -1, std::nullopt, d.height));
    if (ms) ms->push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  return out;
}

}  // namespace rgbd_people::pose
