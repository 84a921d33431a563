// Multi-person tracker (thesis 3.5-3.7). docs/tracking.md describes the states and the cost.
#include "rgbd_people/track/tracker.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "rgbd_people/core/assignment.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/track/ukf.h"

namespace rgbd_people {

namespace {
void requireTracker(bool ok, const std::string& key, const std::string& problem) {
  if (!ok) throw Error("tracker", key + ": " + problem);
}
bool finite(double x) { return std::isfinite(x); }
}  // namespace

void TrackerOptions::validate() const {
  requireTracker(finite(motion_weight) && motion_weight >= 0, "motion_weight", "must be a number >= 0");
  requireTracker(finite(appearance_weight) && appearance_weight >= 0, "appearance_weight", "must be a number >= 0");
  requireTracker(finite(detector_weight) && detector_weight >= 0, "detector_weight", "must be a number >= 0");
  requireTracker(enumName(appearance)[0] != '?', "appearance", "must be online, fixed, bhattacharyya or none");
  requireTracker(gate_probability > 0 && gate_probability < 1, "gate_probability", "must be in (0, 1)");
  requireTracker(finite(acceleration_variance) && acceleration_variance > 0, "acceleration_variance", "must be > 0");
  requireTracker(finite(position_std) && position_std > 0, "position_std", "must be > 0");
  requireTracker(finite(position_std_z2) && position_std_z2 >= 0, "position_std_z2", "must be >= 0");
  requireTracker(finite(min_velocity_std) && min_velocity_std > 0, "min_velocity_std", "must be > 0");
  requireTracker(finite(initial_velocity_std) && initial_velocity_std > 0, "initial_velocity_std", "must be > 0");
  requireTracker(finite(red_offset), "red_offset", "must be a number");
  requireTracker(finite(green_offset) && green_offset >= red_offset, "green_offset", "must be a number >= red_offset");
  requireTracker(finite(red_offset_depth), "red_offset_depth", "must be a number");
  requireTracker(finite(green_offset_depth) && green_offset_depth >= red_offset_depth, "green_offset_depth",
                 "must be a number >= red_offset_depth");
  requireTracker(max_consecutive_red >= 1, "max_consecutive_red", "must be >= 1");
  requireTracker(validation_associations >= 1, "validation_associations", "must be >= 1");
  requireTracker(finite(new_timeout) && new_timeout > 0, "new_timeout", "must be > 0");
  requireTracker(finite(occluded_timeout) && occluded_timeout > 0, "occluded_timeout", "must be > 0");
  requireTracker(finite(occluded_box_time) && occluded_box_time >= 0, "occluded_box_time", "must be >= 0");
  requireTracker(finite(min_new_track_distance) && min_new_track_distance >= 0, "min_new_track_distance", "must be >= 0");
  requireTracker(enumName(world_frame)[0] != '?', "world_frame", "must be auto, odometry, sensor_pose or ground");
  requireTracker(finite(mount_forward), "mount_forward", "must be a number");
  requireTracker(finite(mount_yaw_deg), "mount_yaw_deg", "must be a number");
  requireTracker(finite(max_delay) && max_delay >= 0, "max_delay", "must be >= 0");
  requireTracker(finite(max_gap) && max_gap > 0, "max_gap", "must be > 0");
}

namespace track {

const char* toString(Zone zone) {
  switch (zone) {
    case Zone::Red: return "red";
    case Zone::Yellow: return "yellow";
    case Zone::Green: return "green";
  }
  return "?";
}

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

struct TrackData {
  int id = -1;
  TrackState state = TrackState::New;
  ConstantVelocityUkf ukf;
  double t = 0;               // time of the filter state
  double created = 0;
  double last_assoc = 0;      // stamp of the last association
  Eigen::Vector2d last_assoc_pos{0, 0};  // filtered position right after the last association
  int associations = 0;
  int consecutive_red = 0;
  double confidence = 0;
  double height = 0;
  double z = 0;
  cv::Rect2d box;
  bool visible = true;
  int detection = -1;  // index of the associated detection in the current input, -1 none
  double distance = 0;
};


}  // namespace

cv::Rect2d personBox(const Pose& camera_from_world, const Intrinsics& K, const Eigen::Vector2d& xy, double height,
                     double* distance) {
  const Eigen::Vector3d top = camera_from_world * Eigen::Vector3d(xy.x(), xy.y(), height);
  const Eigen::Vector3d bottom = camera_from_world * Eigen::Vector3d(xy.x(), xy.y(), 0.0);
  if (distance) *distance = (camera_from_world * Eigen::Vector3d(xy.x(), xy.y(), 0.8 * height)).norm();
  if (top.z() < 0.1 || bottom.z() < 0.1) return {};
  const Eigen::Vector2d t = K.project(top), b = K.project(bottom);
  const double h = b.y() - t.y();
  if (!(h > 0) || !std::isfinite(h)) return {};
  return cv::Rect2d(t.x() - 0.25 * h, t.y(), 0.5 * h, h);
}

bool boxCentreInImage(const cv::Rect2d& box, const Intrinsics& K) {
  const double cx = box.x + 0.5 * box.width, cy = box.y + 0.5 * box.height;
  return box.area() > 0 && cx >= 0 && cx < K.width && cy >= 0 && cy < K.height;
}

struct Tracker::Impl {
  TrackerOptions opt;
  ColorClassifierOptions color;
  std::vector<TrackData> tracks;
  struct Term {
    std::unique_ptr<AppearanceTerm> term;
    double weight;
  };
  std::vector<Term> terms;
  int next_id = 1;
  double last_stamp = std::numeric_limits<double>::quiet_NaN();
  TrackerStats stats;
  TrackerProfile profile;
  std::function<void(const std::string&)> log;
  double gate2 = 0, gate4 = 0;

  void warn(const std::string& message) const {
    if (log) log(message);
  }

  Zone zone(const Detection& d, const TrackerInput& in) const {
    const bool image = d.has_image_confidence;
    const double base = image ? in.min_confidence : in.min_confidence_depth;
    const double red = base + (image ? opt.red_offset : opt.red_offset_depth);
    const double green = base + (image ? opt.green_offset : opt.green_offset_depth);
    if (d.confidence >= green) return Zone::Green;
    if (d.confidence < red) return Zone::Red;
    return Zone::Yellow;
  }

  double positionStd(const Detection& d) const {
    const double z = d.camera_xyz.norm();
    return opt.position_std + opt.position_std_z2 * z * z;
  }

  UkfMeasurement measurement(const TrackData& t, const Eigen::Vector2d& pos, double sigma, double stamp) const {
    UkfMeasurement m;
    m.z.head<2>() = pos;
    m.R.setZero();
    m.R(0, 0) = m.R(1, 1) = sigma * sigma;
    const double dt = stamp - t.last_assoc;
    if (opt.use_velocity && t.associations > 0 && dt > 1e-6) {
      m.with_velocity = true;
      m.z.tail<2>() = (pos - t.last_assoc_pos) / dt;
      // Var of (p_k - p_last) / dt, p_last being an estimate of about the same accuracy.
      const double sv = std::max(opt.min_velocity_std, std::sqrt(2.0) * sigma / dt);
      m.R(2, 2) = m.R(3, 3) = sv * sv;
    } else {
      m.R(2, 2) = m.R(3, 3) = 1.0;
    }
    return m;
  }

  Track output(const TrackData& t) const {
    Track o;
    o.id = t.id;
    o.state = t.state;
    o.world_xyz = Eigen::Vector3d(t.ukf.position().x(), t.ukf.position().y(), t.z);
    o.velocity = t.ukf.velocity();
    o.covariance = t.ukf.covariance();
    o.box = t.box;
    o.height = t.height;
    o.confidence = t.confidence;
    o.age = t.t - t.created;
    o.visible = t.visible;
    o.detection = t.detection;
    o.distance = t.distance;
    return o;
  }
};

Tracker::Tracker(const TrackerOptions& options, const ColorClassifierOptions& color) : impl_(std::make_unique<Impl>()) {
  options.validate();
  impl_->opt = options;
  impl_->color = color;
  impl_->gate2 = chiSquareQuantile(2, options.gate_probability);
  impl_->gate4 = chiSquareQuantile(4, options.gate_probability);
  if (options.appearance != AppearanceMode::None)
    impl_->terms.push_back({makeColorAppearance(options.appearance, color, std::uint64_t(options.seed)),
                            options.appearance_weight});
}

Tracker::~Tracker() = default;

void Tracker::addAppearanceTerm(std::unique_ptr<AppearanceTerm> term, double weight) {
  if (!term) throw Error("tracker", "addAppearanceTerm: null term");
  if (!std::isfinite(weight) || weight < 0) throw Error("tracker", "addAppearanceTerm: weight must be a number >= 0");
  impl_->terms.push_back({std::move(term), weight});
}

void Tracker::clearAppearanceTerms() { impl_->terms.clear(); }

const TrackerStats& Tracker::stats() const { return impl_->stats; }
const TrackerProfile& Tracker::profile() const { return impl_->profile; }
const TrackerOptions& Tracker::options() const { return impl_->opt; }
double Tracker::lastStamp() const { return impl_->last_stamp; }
void Tracker::setLogger(std::function<void(const std::string&)> logger) { impl_->log = std::move(logger); }

void Tracker::reset() {
  for (const TrackData& t : impl_->tracks)
    for (auto& term : impl_->terms) term.term->removeTrack(t.id);
  impl_->tracks.clear();
  impl_->last_stamp = std::numeric_limits<double>::quiet_NaN();
}

std::vector<Track> Tracker::tracks() const {
  std::vector<Track> out;
  for (const TrackData& t : impl_->tracks) out.push_back(impl_->output(t));
  return out;
}

TrackFrame Tracker::predicted(double stamp) const {
  TrackFrame out;
  out.stamp = stamp;
  for (TrackData t : impl_->tracks) {
    if (stamp > t.t) t.ukf.predict(stamp - t.t, impl_->opt.acceleration_variance);
    t.t = std::max(t.t, stamp);
    out.tracks.push_back(impl_->output(t));
  }
  return out;
}

TrackFrame Tracker::update(const TrackerInput& input) {
  Impl& im = *impl_;
  const TrackerOptions& opt = im.opt;
  const auto t_start = Clock::now();
  TrackerProfile prof;
  const double stamp = input.detections.stamp;
  const std::string who = (input.detections.sensor_id.empty() ? std::string("frame ") : input.detections.sensor_id + " frame ") +
                          std::to_string(input.detections.frame);
  TrackFrame out;
  out.frame = input.detections.frame;
  out.stamp = stamp;
  if (!std::isfinite(stamp)) {
    ++im.stats.invalid_frames;
    im.warn(who + ": time stamp is not a finite number; frame dropped");
    out.tracks = tracks();
    return out;
  }
  if (std::isfinite(im.last_stamp) && stamp < im.last_stamp - 1e-9) {
    ++im.stats.late_frames;
    std::ostringstream s;
    s << who << ": time stamp " << stamp << " s is older than the last processed " << im.last_stamp
      << " s (stamps went backwards or the frame arrived late); frame dropped";
    im.warn(s.str());
    out.tracks = tracks();
    return out;
  }
  if (std::isfinite(im.last_stamp) && stamp - im.last_stamp > opt.max_gap) {
    ++im.stats.gaps;
    std::ostringstream s;
    s << who << ": no input for " << (stamp - im.last_stamp) << " s (a sensor stopped sending?); tracks predicted across the gap";
    im.warn(s.str());
  }
  im.last_stamp = stamp;
  ++im.stats.frames;

  // Valid detections with their world positions.
  std::vector<Detection> dets;
  std::vector<Eigen::Vector3d> world;
  dets.reserve(input.detections.detections.size());
  for (std::size_t k = 0; k < input.detections.detections.size(); ++k) {
    const Detection& d = input.detections.detections[k];
    const Eigen::Vector3d w = input.positions_in_world ? d.world_xyz : Eigen::Vector3d(input.world_from_camera * d.camera_xyz);
    if (!w.allFinite() || !d.camera_xyz.allFinite() || !std::isfinite(d.confidence)) {
      ++im.stats.invalid_detections;
      im.warn(who + ": detection " + std::to_string(k) + " has a non-finite position or confidence; dropped");
      continue;
    }
    dets.push_back(d);
    world.push_back(w);
  }
  const std::size_t nd = dets.size();

  // Predict every track to this instant.
  auto t0 = Clock::now();
  for (TrackData& t : im.tracks) {
    if (stamp > t.t) t.ukf.predict(stamp - t.t, opt.acceleration_variance);
    t.t = std::max(t.t, stamp);
  }
  prof.predict_ms = msSince(t0);

  // Joint cost (eq. 3.6) with chi-square gating and the red-zone policy.
  t0 = Clock::now();
  for (auto& term : im.terms) term.term->beginFrame(dets);
  std::vector<Zone> zones(nd);
  std::vector<double> sigma(nd);
  for (std::size_t j = 0; j < nd; ++j) {
    zones[j] = im.zone(dets[j], input);
    sigma[j] = im.positionStd(dets[j]);
  }
  const std::size_t nt = im.tracks.size();
  Eigen::MatrixXd cost = Eigen::MatrixXd::Constant(Eigen::Index(nt), Eigen::Index(nd), std::numeric_limits<double>::infinity());
  // One unscented transform per track (h is the identity on the first dim() state components, so
  // the position-only prediction is the top-left block of the full one); a pair's prediction adds
  // its measurement noise. The same prediction serves the gate, the cost and the update.
  std::vector<UkfPrediction> base(nt);
  for (std::size_t i = 0; i < nt; ++i) {
    UkfMeasurement m0;
    m0.R.setZero();
    m0.with_velocity = true;
    base[i] = im.tracks[i].ukf.predictMeasurement(m0);
  }
  auto predictionFor = [&base](std::size_t i, const UkfMeasurement& m) {
    UkfPrediction p = base[i];
    p.dim = m.dim();
    p.S.topLeftCorner(m.dim(), m.dim()) += m.R.topLeftCorner(m.dim(), m.dim());
    return p;
  };
  std::vector<UkfMeasurement> meas(nt * nd);
  for (std::size_t i = 0; i < nt; ++i) {
    const TrackData& t = im.tracks[i];
    for (std::size_t j = 0; j < nd; ++j) {
      if (t.consecutive_red >= opt.max_consecutive_red && zones[j] == Zone::Red) continue;
      UkfMeasurement m = im.measurement(t, world[j].head<2>(), sigma[j], stamp);
      const UkfPrediction p = predictionFor(i, m);
      const double dm = ConstantVelocityUkf::mahalanobis(m, p);
      if (!(dm <= (m.with_velocity ? im.gate4 : im.gate2))) continue;
      double c = opt.motion_weight * dm - opt.detector_weight * dets[j].confidence;
      for (const auto& term : im.terms) c += term.weight * term.term->cost(t.id, j);
      cost(Eigen::Index(i), Eigen::Index(j)) = c;
      meas[i * nd + j] = m;
    }
  }
  prof.cost_ms = msSince(t0);

  t0 = Clock::now();
  const std::vector<int> assignment = solveAssignment(cost);
  prof.assign_ms = msSince(t0);

  // Updates.
  t0 = Clock::now();
  std::vector<int> track_of(nd, -1);
  for (std::size_t i = 0; i < nt; ++i)
    if (assignment[i] >= 0) track_of[std::size_t(assignment[i])] = int(i);
  const Pose camera_from_world = input.world_from_camera.inverse();
  auto othersOf = [&](std::size_t j) {
    std::vector<std::size_t> others;
    for (std::size_t k = 0; k < nd; ++k)
      if (k != j) others.push_back(k);
    return others;
  };
  for (std::size_t i = 0; i < nt; ++i) {
    TrackData& t = im.tracks[i];
    const int j = assignment[i];
    if (j >= 0) {
      const Detection& d = dets[std::size_t(j)];
      const UkfMeasurement& m = meas[i * nd + std::size_t(j)];
      t.ukf.update(m, predictionFor(i, m));
      t.last_assoc = stamp;
      t.last_assoc_pos = t.ukf.position();
      ++t.associations;
      t.consecutive_red = zones[std::size_t(j)] == Zone::Red ? t.consecutive_red + 1 : 0;
      t.confidence = d.confidence;
      t.height = d.height;
      t.z = world[std::size_t(j)].z();
      t.box = d.box;
      t.distance = d.camera_xyz.norm();
      t.visible = true;
      t.detection = j;
      if (t.state == TrackState::Occluded) t.state = TrackState::Validated;
      if (t.state == TrackState::New && t.associations >= opt.validation_associations) t.state = TrackState::Validated;
      for (auto& term : im.terms) term.term->learn(t.id, std::size_t(j), othersOf(std::size_t(j)));
      ++im.stats.associations;
    } else {
      bool in_view = true;
      t.visible = false;  // not associated in this frame
      t.detection = -1;
      if (!input.view && stamp - t.last_assoc > opt.occluded_box_time) t.box = cv::Rect2d();
      if (input.view) {
        double dist = t.distance;
        const cv::Rect2d box = personBox(camera_from_world, *input.view, t.ukf.position(), std::max(t.height, 1.0), &dist);
        in_view = boxCentreInImage(box, *input.view);
        // Out of this sensor's view, or occluded for longer than occluded_box_time: no box (nothing to
        // draw or to evaluate in this image).
        t.box = in_view && stamp - t.last_assoc <= opt.occluded_box_time ? box : cv::Rect2d();
        t.distance = dist;
      }
      if (in_view && t.state == TrackState::Validated) t.state = TrackState::Occluded;
      const double since = stamp - t.last_assoc;
      if (t.state == TrackState::New && since > opt.new_timeout) t.state = TrackState::Deleted;
      if ((t.state == TrackState::Validated || t.state == TrackState::Occluded) && since > opt.occluded_timeout)
        t.state = TrackState::Deleted;
    }
  }

  // New tracks from unassociated green detections away from every existing track.
  for (std::size_t j = 0; j < nd; ++j) {
    if (track_of[j] >= 0 || zones[j] != Zone::Green) continue;
    bool near = false;
    for (const TrackData& t : im.tracks)
      if (t.state != TrackState::Deleted && (t.ukf.position() - world[j].head<2>()).norm() < opt.min_new_track_distance) {
        near = true;
        break;
      }
    if (near) continue;
    const Detection& d = dets[j];
    TrackData t;
    t.id = im.next_id++;
    t.state = opt.validation_associations <= 1 ? TrackState::Validated : TrackState::New;
    const double s = sigma[j];
    t.ukf = ConstantVelocityUkf(world[j].head<2>(), s * s, opt.initial_velocity_std * opt.initial_velocity_std);
    t.t = t.created = t.last_assoc = stamp;
    t.last_assoc_pos = world[j].head<2>();
    t.associations = 1;
    t.consecutive_red = 0;
    t.confidence = d.confidence;
    t.height = d.height;
    t.z = world[j].z();
    t.box = d.box;
    t.distance = d.camera_xyz.norm();
    t.visible = true;
    t.detection = int(j);
    for (auto& term : im.terms) term.term->addTrack(t.id, j);
    im.tracks.push_back(std::move(t));
    ++im.stats.tracks_created;
  }
  prof.update_ms = msSince(t0);

  // Output; deleted tracks are reported once, then forgotten.
  std::vector<TrackData> kept;
  kept.reserve(im.tracks.size());
  for (TrackData& t : im.tracks) {
    out.tracks.push_back(im.output(t));
    if (t.state == TrackState::Deleted) {
      for (auto& term : im.terms) term.term->removeTrack(t.id);
      ++im.stats.tracks_deleted;
    } else {
      kept.push_back(std::move(t));
    }
  }
  im.tracks = std::move(kept);
  prof.total_ms = msSince(t_start);
  im.profile = prof;
  return out;
}

// ---- FrameFuser --------------------------------------------------------------------------------

FrameFuser::FrameFuser(double max_delay)
    : max_delay_(max_delay),
      newest_(-std::numeric_limits<double>::infinity()),
      released_(-std::numeric_limits<double>::infinity()) {
  if (!std::isfinite(max_delay) || max_delay < 0) throw Error("tracker", "max_delay: must be >= 0");
}

std::vector<TrackerInput> FrameFuser::push(TrackerInput input, bool* late) {
  const double stamp = input.detections.stamp;
  if (late) *late = false;
  std::vector<TrackerInput> ready;
  if (!std::isfinite(stamp) || stamp < released_) {
    ++late_;
    if (late) *late = true;
    return ready;
  }
  newest_ = std::max(newest_, stamp);
  // Keep the queue sorted by stamp (stable for equal stamps: arrival order).
  auto pos = std::upper_bound(queue_.begin(), queue_.end(), stamp,
                              [](double s, const TrackerInput& q) { return s < q.detections.stamp; });
  queue_.insert(pos, std::move(input));
  std::size_t n = 0;
  while (n < queue_.size() && queue_[n].detections.stamp <= newest_ - max_delay_) ++n;
  if (n > 0) {
    released_ = queue_[n - 1].detections.stamp;
    ready.assign(std::make_move_iterator(queue_.begin()), std::make_move_iterator(queue_.begin() + std::ptrdiff_t(n)));
    queue_.erase(queue_.begin(), queue_.begin() + std::ptrdiff_t(n));
  }
  return ready;
}

std::vector<TrackerInput> FrameFuser::flush() {
  std::vector<TrackerInput> ready = std::move(queue_);
  queue_.clear();
  if (!ready.empty()) released_ = ready.back().detections.stamp;
  return ready;
}

}  // namespace track
}  // namespace rgbd_people
