// Ground plane estimation and tracking (thesis 3.3.1). Algorithm, selection rule and tracking
// fallback: docs/detection-ground.md.
#include "rgbd_people/detect/ground_estimator.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "rgbd_people/core/error.h"

namespace rgbd_people {

namespace {

constexpr double kDegToRad = M_PI / 180.0;

GroundPlane planeOf(const std::array<double, 4>& v) {
  try {
    return GroundPlane(v[0], v[1], v[2], v[3], "ground");
  } catch (const Error& e) {
    throw Error("ground", "coefficients: " + e.problem());
  }
}

GroundPlane planeOf(const std::array<double, 9>& v) {
  try {
    return GroundPlane::fromPoints({v[0], v[1], v[2]}, {v[3], v[4], v[5]}, {v[6], v[7], v[8]}, "ground");
  } catch (const Error& e) {
    throw Error("ground", "points: " + e.problem());
  }
}

void need(bool ok, const char* key, const std::string& problem) {
  if (!ok) throw Error("ground", std::string(key) + ": " + problem);
}

}  // namespace

void GroundOptions::validate() const {
  auto finite = [](double v) { return std::isfinite(v); };
  need(enumName(mode)[0] != '?', "mode", "must be one of " + enumChoices<GroundMode>());
  need(mode != GroundMode::Fixed || coefficients.has_value(), "coefficients", "mode fixed needs a,b,c,d");
  need(mode != GroundMode::Points || points.has_value(), "points", "mode points needs x1,y1,z1,x2,y2,z2,x3,y3,z3");
  if (coefficients) planeOf(*coefficients);
  if (points) planeOf(*points);
  need(ransac_iterations >= 1 && ransac_iterations <= 1000000, "ransac_iterations", "must lie in [1, 1000000]");
  need(finite(inlier_distance) && inlier_distance > 0 && inlier_distance <= 1, "inlier_distance", "must lie in (0, 1]");
  need(finite(up_x) && finite(up_y) && finite(up_z), "up_x", "up_x, up_y, up_z must be finite");
  need(std::sqrt(up_x * up_x + up_y * up_y + up_z * up_z) > 1e-6, "up_x", "up_x, up_y, up_z must not all be zero");
  need(finite(max_tilt_deg) && max_tilt_deg > 0 && max_tilt_deg < 90, "max_tilt_deg", "must lie in (0, 90)");
  need(finite(min_camera_height) && min_camera_height > 0, "min_camera_height", "must be positive");
  need(finite(max_camera_height) && max_camera_height > min_camera_height, "max_camera_height",
       "must be larger than min_camera_height");
  need(min_inliers >= 3, "min_inliers", "must be at least 3");
  need(finite(min_inlier_fraction) && min_inlier_fraction >= 0 && min_inlier_fraction <= 1, "min_inlier_fraction",
       "must lie in [0, 1]");
  need(finite(track_band) && track_band >= inlier_distance, "track_band", "must be at least inlier_distance");
  need(finite(max_change_deg) && max_change_deg > 0 && max_change_deg <= 90, "max_change_deg", "must lie in (0, 90]");
  need(finite(max_change_height) && max_change_height > 0, "max_change_height", "must be positive");
  need(finite(camera_height) && camera_height >= 0 && camera_height <= 10, "camera_height",
       "must lie in [0, 10] m (0: not given)");
  need(mode != GroundMode::Mount || camera_height > 0, "camera_height",
       "mode mount needs the camera height above the floor (--camera-height H)");
  need(finite(camera_pitch_deg) && std::abs(camera_pitch_deg) < 90, "camera_pitch_deg", "must lie in (-90, 90)");
  need(finite(camera_roll_deg) && std::abs(camera_roll_deg) < 90, "camera_roll_deg", "must lie in (-90, 90)");
}

}  // namespace rgbd_people

namespace rgbd_people::detect {

std::string GroundReport::add(const GroundResult& ground, std::int64_t frame) {
  ++counts_[toString(ground.status)];
  if (ground.status != GroundStatus::NotFound || framesWithoutGround() > 1) return "";
  return "frame " + std::to_string(frame) + ": no ground plane (" + ground.reason +
         "); nothing is detected without one: give the camera's height above the floor (--camera-height H "
         "[--camera-pitch DEG], config ground.camera_height) or the floor plane (--ground a,b,c,d); "
         "docs/detection-ground.md";
}

std::size_t GroundReport::frames() const {
  std::size_t n = 0;
  for (const auto& [name, count] : counts_) n += count;
  return n;
}

std::size_t GroundReport::framesWithoutGround() const {
  const auto it = counts_.find(toString(GroundStatus::NotFound));
  return it == counts_.end() ? 0 : it->second;
}

std::string GroundReport::summary() const {
  std::string out;
  for (const auto& [name, n] : counts_) out += (out.empty() ? "" : ", ") + name + " " + std::to_string(n);
  return out;
}

GroundPlane mountPlane(const GroundOptions& o) {
  if (!o.hasMount()) throw Error("ground", "camera_height: no mount given");
  const double pitch = o.camera_pitch_deg * M_PI / 180.0, roll = o.camera_roll_deg * M_PI / 180.0;
  // World up in the camera optical frame (x right, y down, z forward): level, (0, -1, 0); pitched up
  // by p, the optical axis rises (up . z = sin p); rolled clockwise by r, the right side goes down.
  const Eigen::Vector3d up(-std::sin(roll) * std::cos(pitch), -std::cos(roll) * std::cos(pitch), std::sin(pitch));
  return GroundPlane(up.x(), up.y(), up.z(), o.camera_height, "ground");
}

namespace {

// Up to this many points take part in RANSAC (sampling and inlier counting); a fixed stride keeps
// it deterministic. The least-squares refinement always uses the whole cloud.
constexpr std::size_t kRansacSubsample = 2048;
// Distinct candidate planes kept from the RANSAC hypotheses and refined on the whole cloud.
constexpr std::size_t kMaxCandidates = 6;
// Hypotheses closer than this (angle, offset in inlier distances) are the same candidate.
constexpr double kSameAngleDeg = 5.0;
constexpr double kSameOffsetInliers = 3.0;
// "Beneath" test: a point lies clearly beneath a plane when its height is below
// -(max(kBeneathMargin, 3 inlier_distance) + kBeneathRangeGrowth r^2) (Kinect noise grows with r^2).
constexpr double kBeneathMargin = 0.15;
constexpr double kBeneathRangeGrowth = 0.01;
// A candidate with more than this fraction of its support clearly beneath it is not the floor.
constexpr double kBeneathFraction = 0.2;
// A candidate lies above another when this fraction of its inliers is higher than the gap over it.
constexpr double kAboveFraction = 0.8;

struct Plane {  // n . p + d = 0, n unit, oriented towards up
  Eigen::Vector3d n{0, -1, 0};
  double d = 0;
  double height(const Eigen::Vector3f& p) const { return n.x() * p.x() + n.y() * p.y() + n.z() * p.z() + d; }
};

struct Fit {
  Plane plane;
  int inliers = 0;
  double rms = 0;
  int beneath = 0;
};

inline std::uint64_t nextRandom(std::uint64_t& s) {  // xorshift64*
  s ^= s >> 12;
  s ^= s << 25;
  s ^= s >> 27;
  return s * 2685821657736338717ull;
}

// Least squares (total) over the points selected by `take(h)` (h = height over `ref`); false when
// too few or degenerate.
template <class Take>
bool refit(const std::vector<Eigen::Vector3f>& pts, const Plane& ref, const Take& take, const Eigen::Vector3d& up,
           Plane& out, int& used) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sq = Eigen::Matrix3d::Zero();
  used = 0;
  for (const auto& p : pts) {
    const double h = ref.height(p);
    if (!take(h)) continue;  // NaN never passes
    const Eigen::Vector3d q = p.cast<double>();
    sum += q;
    sq.noalias() += q * q.transpose();
    ++used;
  }
  if (used < 3) return false;
  const Eigen::Vector3d mean = sum / used;
  const Eigen::Matrix3d cov = sq / used - mean * mean.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  if (es.info() != Eigen::Success) return false;
  const Eigen::Vector3d ev = es.eigenvalues();
  if (!(ev(1) > 1e-9 * std::max(ev(2), 1e-12))) return false;  // collinear
  Eigen::Vector3d n = es.eigenvectors().col(0);
  if (n.dot(up) < 0) n = -n;
  out.n = n.normalized();
  out.d = -out.n.dot(mean);
  return std::isfinite(out.d);
}

void measure(const std::vector<Eigen::Vector3f>& pts, double tol, Fit& f) {
  double sq = 0;
  int in = 0, beneath = 0;
  const double margin = std::max(kBeneathMargin, 3 * tol);
  for (const auto& p : pts) {
    const double h = f.plane.height(p);
    if (std::abs(h) <= tol) {
      ++in;
      sq += h * h;
    } else if (h < -margin - kBeneathRangeGrowth * double(p.squaredNorm())) {
      ++beneath;
    }
  }
  f.inliers = in;
  f.rms = in > 0 ? std::sqrt(sq / in) : 0.0;
  f.beneath = beneath;
}

std::string fmt(double v, int precision = 3) {
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

GroundPlane toGroundPlane(const Plane& p) { return GroundPlane(p.n.x(), p.n.y(), p.n.z(), p.d, "ground"); }
Plane fromGroundPlane(const GroundPlane& g, const Eigen::Vector3d& up) {
  Plane p;
  p.n = g.normal();
  p.d = g.offset();
  if (p.n.dot(up) < 0) {
    p.n = -p.n;
    p.d = -p.d;
  }
  return p;
}

}  // namespace

const char* toString(GroundStatus s) {
  switch (s) {
    case GroundStatus::Given: return "given";
    case GroundStatus::Initialised: return "initialised";
    case GroundStatus::Tracked: return "tracked";
    case GroundStatus::Kept: return "kept";
    case GroundStatus::Mount: return "mount";
    case GroundStatus::NotFound: return "not_found";
  }
  return "unknown";
}

GroundPlane fitPlane(const std::vector<Eigen::Vector3f>& points, const std::vector<int>& indices,
                     const Eigen::Vector3d& up) {
  if (indices.size() < 3) throw Error("fitPlane", "needs at least 3 points, got " + std::to_string(indices.size()));
  if (!up.allFinite() || up.norm() < 1e-12) throw Error("fitPlane", "the up direction must be finite and non-zero");
  std::vector<Eigen::Vector3f> sel;
  sel.reserve(indices.size());
  for (int i : indices) {
    if (i < 0 || std::size_t(i) >= points.size())
      throw Error("fitPlane", "index " + std::to_string(i) + " out of range (" + std::to_string(points.size()) + " points)");
    if (!points[std::size_t(i)].allFinite()) throw Error("fitPlane", "point " + std::to_string(i) + " is not finite");
    sel.push_back(points[std::size_t(i)]);
  }
  Plane out;
  int used = 0;
  if (!refit(sel, Plane{}, [](double) { return true; }, up.normalized(), out, used))
    throw Error("fitPlane", "the points are degenerate (collinear or coincident)");
  return GroundPlane(out.n.x(), out.n.y(), out.n.z(), out.d, "fitPlane");
}

GroundEstimator::GroundEstimator(const GroundOptions& options) : options_(options) {
  options_.validate();
  if (options_.mode == GroundMode::Fixed) given_ = planeOf(*options_.coefficients);
  if (options_.mode == GroundMode::Points) given_ = planeOf(*options_.points);
  if (options_.hasMount()) mount_ = mountPlane(options_);
}

void GroundEstimator::reset() {
  plane_.reset();
  kept_frames_ = 0;
}

namespace {

struct Context {
  const GroundOptions& o;
  Eigen::Vector3d up;
  double cos_tilt;
  std::size_t finite;  // finite points of the cloud
  int min_support;     // max(min_inliers, fraction * finite)
};

bool admissible(const Context& c, const Plane& p) {
  return p.n.dot(c.up) >= c.cos_tilt && p.d >= c.o.min_camera_height && p.d <= c.o.max_camera_height;
}

// RANSAC + least squares from scratch. Fills `best` and returns true, or returns false with `reason`.
bool initialise(const Context& c, const std::vector<Eigen::Vector3f>& pts, std::uint64_t seed, Fit& best,
                std::string& reason) {
  // Deterministic subsample of the finite points (fixed stride).
  const std::size_t stride = std::max<std::size_t>(1, (c.finite + kRansacSubsample - 1) / kRansacSubsample);
  std::vector<float> xs, ys, zs;
  xs.reserve(kRansacSubsample + 1);
  ys.reserve(kRansacSubsample + 1);
  zs.reserve(kRansacSubsample + 1);
  std::size_t k = 0;
  for (const auto& p : pts) {
    if (!p.allFinite()) continue;
    if (k++ % stride != 0) continue;
    xs.push_back(p.x());
    ys.push_back(p.y());
    zs.push_back(p.z());
  }
  const std::size_t m = xs.size();
  if (m < 3) {
    reason = "too few points for RANSAC";
    return false;
  }
  struct Hyp {
    Plane plane;
    int count;
  };
  std::vector<Hyp> hyps;
  hyps.reserve(std::size_t(c.o.ransac_iterations));
  const float tol = float(c.o.inlier_distance);
  int horizontal = 0;
  std::uint64_t s = seed;
  for (int it = 0; it < c.o.ransac_iterations; ++it) {
    const std::size_t i = nextRandom(s) % m, j = nextRandom(s) % m, l = nextRandom(s) % m;
    const Eigen::Vector3d a(xs[i], ys[i], zs[i]), b(xs[j], ys[j], zs[j]), e(xs[l], ys[l], zs[l]);
    Eigen::Vector3d n = (b - a).cross(e - a);
    const double len = n.norm();
    if (!(len > 1e-4)) continue;  // (nearly) collinear or repeated sample
    n /= len;
    if (n.dot(c.up) < 0) n = -n;
    Plane p{n, -n.dot(a)};
    if (!admissible(c, p)) continue;
    ++horizontal;
    const float nx = float(n.x()), ny = float(n.y()), nz = float(n.z()), d = float(p.d);
    int count = 0;
    for (std::size_t q = 0; q < m; ++q) count += std::abs(nx * xs[q] + ny * ys[q] + nz * zs[q] + d) <= tol;
    hyps.push_back({p, count});
  }
  if (hyps.empty()) {
    reason = "no plane within " + fmt(c.o.max_tilt_deg) + " deg of up with camera height in [" +
             fmt(c.o.min_camera_height) + ", " + fmt(c.o.max_camera_height) +
             "] m among the RANSAC hypotheses (facing a wall, or no floor visible)";
    return false;
  }
  // Distinct candidates: best hypotheses first, near-duplicates dropped.
  std::stable_sort(hyps.begin(), hyps.end(), [](const Hyp& x, const Hyp& y) { return x.count > y.count; });
  const double same_cos = std::cos(kSameAngleDeg * kDegToRad);
  const double same_d = kSameOffsetInliers * c.o.inlier_distance;
  std::vector<Fit> cands;
  auto duplicate = [&](const Plane& p) {
    for (const auto& f : cands)
      if (f.plane.n.dot(p.n) >= same_cos && std::abs(f.plane.d - p.d) <= same_d) return true;
    return false;
  };
  std::vector<Plane> seeds;
  for (const auto& h : hyps) {
    if (seeds.size() >= kMaxCandidates) break;
    bool dup = false;
    for (const auto& q : seeds)
      if (q.n.dot(h.plane.n) >= same_cos && std::abs(q.d - h.plane.d) <= same_d) dup = true;
    if (!dup) seeds.push_back(h.plane);
  }
  // Least squares refinement on the whole cloud, twice (points within inlier_distance).
  const double dtol = c.o.inlier_distance;
  auto within = [dtol](double h) { return std::abs(h) <= dtol; };
  for (const Plane& seed : seeds) {
    Plane p = seed, q;
    int used = 0;
    bool ok = true;
    for (int pass = 0; pass < 2 && ok; ++pass) {
      ok = refit(pts, p, within, c.up, q, used);
      if (ok) p = q;
    }
    if (!ok || !admissible(c, p) || duplicate(p)) continue;
    Fit f;
    f.plane = p;
    measure(pts, dtol, f);
    cands.push_back(f);
  }
  // Selection (docs/detection-ground.md): enough support; not above another accepted candidate;
  // nothing substantial beneath; then the most support.
  int best_support = 0;
  std::vector<const Fit*> accepted;
  for (const auto& f : cands) {
    best_support = std::max(best_support, f.inliers);
    if (f.inliers >= c.min_support) accepted.push_back(&f);
  }
  if (accepted.empty()) {
    reason = "the best horizontal plane has " + std::to_string(best_support) + " inliers of " +
             std::to_string(c.finite) + " points (needs " + std::to_string(c.min_support) +
             "): no floor visible enough";
    if (horizontal == 0 || cands.empty()) reason = "no horizontal plane survives refinement (facing a wall, or no floor visible)";
    return false;
  }
  const double beneath_gap = std::max(kBeneathMargin, 3 * c.o.inlier_distance);
  auto thingsBeneath = [&](const Fit* f) {
    return f->beneath >= c.o.min_inliers && f->beneath > kBeneathFraction * f->inliers;
  };
  // f lies above g when most (kAboveFraction) of f's inliers are higher than beneath_gap over g: a
  // table top over the floor, not a plane that merely crosses f (a tilted plane through far floor).
  auto liesAbove = [&](const Fit& f, const Fit& g) {
    int in = 0, above = 0;
    for (const auto& p : pts) {
      if (!(std::abs(f.plane.height(p)) <= c.o.inlier_distance)) continue;
      ++in;
      above += g.plane.height(p) > beneath_gap;
    }
    return in > 0 && above >= kAboveFraction * in;
  };
  const Fit* chosen = nullptr;
  int rejected_above = 0;
  for (const Fit* f : accepted) {
    bool above_other = thingsBeneath(f);
    for (const Fit* g : accepted)  // a clean, accepted, roughly parallel plane lower down
      if (!above_other && g != f && !thingsBeneath(g) && g->plane.n.dot(f->plane.n) >= std::cos(10.0 * kDegToRad) &&
          g->plane.d > f->plane.d + beneath_gap && liesAbove(*f, *g))
        above_other = true;
    if (above_other) {
      ++rejected_above;
      continue;
    }
    if (!chosen || f->inliers > chosen->inliers) chosen = f;
  }
  if (!chosen) {
    reason = "each of the " + std::to_string(rejected_above) +
             " horizontal planes found has many points beneath it (table top, bed?): the floor is not visible enough";
    return false;
  }
  best = *chosen;
  return true;
}

// One tracking step from `prev`: least squares on the band around it, then on the inliers of the
// result. Returns false with `reason` when support is lost or the change is too large.
bool track(const Context& c, const std::vector<Eigen::Vector3f>& pts, const Plane& prev, Fit& out, std::string& reason) {
  const double band = c.o.track_band, dtol = c.o.inlier_distance;
  Plane p, q;
  int used = 0;
  if (!refit(pts, prev, [band](double h) { return std::abs(h) <= band; }, c.up, p, used)) {
    reason = "tracking: fewer than 3 usable points within track_band of the previous plane";
    return false;
  }
  for (int pass = 0; pass < 2; ++pass) {
    if (!refit(pts, p, [dtol](double h) { return std::abs(h) <= dtol; }, c.up, q, used)) {
      reason = "tracking: the refit lost its support";
      return false;
    }
    p = q;
  }
  out.plane = p;
  measure(pts, dtol, out);
  const double angle = std::acos(std::clamp(p.n.dot(prev.n), -1.0, 1.0)) / kDegToRad;
  const double dh = std::abs(p.d - prev.d);
  if (out.inliers < c.min_support) {
    reason = "tracking: " + std::to_string(out.inliers) + " inliers (needs " + std::to_string(c.min_support) + ")";
    return false;
  }
  if (angle > c.o.max_change_deg) {
    reason = "tracking: plane turned by " + fmt(angle) + " deg (max_change_deg " + fmt(c.o.max_change_deg) + ")";
    return false;
  }
  if (dh > c.o.max_change_height) {
    reason = "tracking: camera height changed by " + fmt(dh) + " m (max_change_height " + fmt(c.o.max_change_height) + ")";
    return false;
  }
  if (!admissible(c, p)) {
    reason = "tracking: the refitted plane leaves the tilt / camera-height limits";
    return false;
  }
  return true;
}

}  // namespace

GroundResult GroundEstimator::update(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3d* measured_up) {
  GroundResult r;
  if (measured_up && (!measured_up->allFinite() || measured_up->norm() < 1e-6))
    throw Error("ground", "measured up direction is not a finite non-zero vector (IMU)");
  // The measured up (gravity) first; else a given mount says where up is; else the configured one.
  // With both, the mount's plane takes its tilt from gravity and its height from camera_height.
  std::optional<GroundPlane> mount = mount_;
  if (measured_up && mount) {
    const Eigen::Vector3d n = measured_up->normalized();
    mount = GroundPlane(n.x(), n.y(), n.z(), options_.camera_height, "ground");
  }
  const Eigen::Vector3d up = measured_up ? measured_up->normalized()
                             : mount_   ? mount_->normal()
                                        : Eigen::Vector3d(options_.up_x, options_.up_y, options_.up_z).normalized();
  Context c{options_, up, std::cos(options_.max_tilt_deg * kDegToRad), 0, 0};
  for (const auto& p : points) c.finite += p.allFinite();
  c.min_support = std::max(options_.min_inliers, int(std::ceil(options_.min_inlier_fraction * double(c.finite))));

  auto fill = [&](const Fit& f, GroundStatus s) {
    r.status = s;
    r.plane = toGroundPlane(f.plane);
    r.inliers = f.inliers;
    r.rms = f.rms;
  };
  auto supportOf = [&](const GroundPlane& g) {
    Fit f;
    f.plane = fromGroundPlane(g, c.up);
    measure(points, options_.inlier_distance, f);
    return f;
  };

  if (given_) {  // fixed / points
    const Fit f = supportOf(*given_);
    r.status = GroundStatus::Given;
    r.plane = *given_;
    r.inliers = f.inliers;
    r.rms = f.rms;
    return r;
  }
  auto mountResult = [&](const std::string& why) {
    const Fit f = supportOf(*mount);
    r = GroundResult{};
    r.status = GroundStatus::Mount;
    r.plane = *mount;
    r.inliers = f.inliers;
    r.rms = f.rms;
    r.reason = why;
    return r;
  };
  if (options_.mode == GroundMode::Mount) return mountResult("");
  if (options_.mode == GroundMode::Locked && plane_) {
    const Fit f = supportOf(*plane_);
    r.status = GroundStatus::Kept;
    r.plane = *plane_;
    r.inliers = f.inliers;
    r.rms = f.rms;
    return r;
  }

  auto notFound = [&](const std::string& why) {
    r = GroundResult{};
    r.status = GroundStatus::NotFound;
    r.reason = why;
    return r;
  };
  auto init = [&](const std::string& prefix) -> GroundResult {
    plane_.reset();
    kept_frames_ = 0;
    if (mount) {  // the mount is the prior: refine it where floor points are visible, else use it
      Fit f;
      std::string why;
      if (!track(c, points, fromGroundPlane(*mount, c.up), f, why))
        return mountResult(prefix + "no floor near the mount's plane (" + why.substr(why.find(':') + 2) + ")");
      fill(f, GroundStatus::Initialised);
      r.reason = prefix + "refined from the mount";
      plane_ = r.plane;
      return r;
    }
    if (points.empty()) return notFound(prefix + "empty cloud");
    if (c.finite == 0) return notFound(prefix + "no finite point (all NaN)");
    if (c.finite < std::size_t(c.min_support))
      return notFound(prefix + "only " + std::to_string(c.finite) + " points (needs " + std::to_string(c.min_support) +
                      " floor points)");
    Fit f;
    std::string why;
    if (!initialise(c, points, rng_state_, f, why)) return notFound(prefix + why);
    fill(f, GroundStatus::Initialised);
    r.reason = prefix.empty() ? "" : prefix.substr(0, prefix.size() - 2);
    plane_ = r.plane;
    return r;
  };

  if (!plane_) return init("");

  Fit f;
  std::string why;
  if (track(c, points, fromGroundPlane(*plane_, c.up), f, why)) {
    kept_frames_ = 0;
    fill(f, GroundStatus::Tracked);
    plane_ = r.plane;
    return r;
  }
  if (kept_frames_ < kMaxKeptFrames) {
    ++kept_frames_;
    const Fit k = supportOf(*plane_);
    r.status = GroundStatus::Kept;
    r.plane = *plane_;
    r.inliers = k.inliers;
    r.rms = k.rms;
    r.reason = why + " (previous plane kept, " + std::to_string(kept_frames_) + "/" + std::to_string(kMaxKeptFrames) + ")";
    return r;
  }
  return init("re-initialised after " + std::to_string(kMaxKeptFrames) + " kept frames: ");
}

}  // namespace rgbd_people::detect
