// Skeleton assembly, link orientations, mirroring, per-joint smoothing and the front/back stage of the
// skeleton estimator (src/pose/skeleton_assembly.h, include/rgbd_people/pose/skeleton_estimator.h).
#include "skeleton_assembly.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "rgbd_people/pose/skeleton_estimator.h"

namespace rgbd_people::pose {

namespace detail {

namespace {

using K = KinectJoint;
using Eigen::Vector3d;
constexpr int k(K j) { return static_cast<int>(j); }

int parentOf(int joint) {
  for (const auto& [p, c] : Skeleton::bones(JointSet::Kinect20))
    if (c == joint) return p;
  return -1;
}

const std::array<int, kJoints>& parents() {
  static const std::array<int, kJoints> table = [] {
    std::array<int, kJoints> t{};
    for (int j = 0; j < kJoints; ++j) t[static_cast<std::size_t>(j)] = parentOf(j);
    return t;
  }();
  return table;
}

bool finiteVec(const Vector3d& v) { return v.allFinite(); }

// Slack of a bone check: the relative tolerance plus the position noise of two modes (a mode sits a few
// cm off its joint: the centre of its body region is not the joint), m.
constexpr double kModeNoise = 0.06;

// Side-agnostic limb pairs (project choices, measured on the frontal / back suites, seed 1): a mode's
// score loses kDevWeight x its relative bone deviation; the left mode lying farther along the left axis
// than the right one adds kLateralWeight x tanh(offset / kLateralScale); keeping each side near its
// previous output adds kContinuityWeight x tanh(gain / 0.1 m).
constexpr double kDevWeight = 0.5;
constexpr double kLateralWeight = 0.5;
constexpr double kLateralScale = 0.05;
constexpr double kContinuityWeight = 0.3;
constexpr double kShinUp = 0.3;

}  // namespace

JointArray standardBoneLengths(double h) {
  // Ratios of sim::BodyShape::standard (Drillis & Contini via Winter), male.
  JointArray L{};
  auto set = [&](K j, double ratio) { L[static_cast<std::size_t>(k(j))] = ratio * h; };
  set(K::Spine, 0.080);
  set(K::ShoulderCenter, 0.818 - (0.039 + 0.246 + 0.245 + 0.020 + 0.080));  // upper trunk 0.188
  set(K::Head, 0.117);
  const double shoulder = 0.5 * (0.259 - 2.0 * 0.029);                   // half joint separation
  set(K::ShoulderLeft, shoulder);
  set(K::ShoulderRight, shoulder);
  for (K j : {K::ElbowLeft, K::ElbowRight}) set(j, 0.186);
  for (K j : {K::WristLeft, K::WristRight}) set(j, 0.146);
  for (K j : {K::HandLeft, K::HandRight}) set(j, 0.45 * 0.108);
  const double hip = std::hypot(0.5 * 0.55 * 0.191, 0.020);
  set(K::HipLeft, hip);
  set(K::HipRight, hip);
  for (K j : {K::KneeLeft, K::KneeRight}) set(j, 0.245);
  for (K j : {K::AnkleLeft, K::AnkleRight}) set(j, 0.246);
  for (K j : {K::FootLeft, K::FootRight}) set(j, std::hypot(0.5 * 0.152, 0.7 * 0.039));
  return L;
}

Eigen::Vector3d restDirection(int joint) {
  switch (static_cast<K>(joint)) {
    case K::HipCenter: case K::Spine: case K::ShoulderCenter: case K::Head: return Vector3d::UnitZ();
    case K::ShoulderLeft: return Vector3d::UnitY();
    case K::ShoulderRight: return -Vector3d::UnitY();
    case K::HipLeft: return Vector3d(0, 0.5 * 0.55 * 0.191, -0.020).normalized();
    case K::HipRight: return Vector3d(0, -0.5 * 0.55 * 0.191, -0.020).normalized();
    case K::FootLeft: case K::FootRight: return Vector3d(0.5 * 0.152, 0, -0.7 * 0.039).normalized();
    default: return -Vector3d::UnitZ();
  }
}

Eigen::Vector3d headingEvidence(const PixelProbabilities& probs, const PersonCrop& crop, const Eigen::Vector3d& up_in,
                                double scale) {
  const Vector3d up = up_in.normalized();
  const int n = static_cast<int>(probs.pixels.size());
  if (n == 0 || probs.probs.rows != n || probs.probs.cols != kBodyClasses || !up.allFinite()) return Vector3d::Zero();
  std::vector<Vector3d> points;
  std::vector<double> vote;  // (left - right probability) x z^2
  points.reserve(static_cast<std::size_t>(n));
  vote.reserve(static_cast<std::size_t>(n));
  Vector3d centre(0, 0, 0);
  double area_sum = 0, norm = 0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3f p = crop.pointAt(probs.pixels[static_cast<std::size_t>(i)].x,
                                           probs.pixels[static_cast<std::size_t>(i)].y);
    if (!p.allFinite()) continue;
    const float* row = probs.probs.ptr<float>(i);
    double d = 0;
    for (const auto& [l, r] : Skeleton::symmetricPairs(JointSet::Kinect20)) d += double(row[l]) - double(row[r]);
    const double area = double(p.z()) * double(p.z());
    points.push_back(p.cast<double>());
    vote.push_back(d * area);
    centre += area * points.back();
    area_sum += area;
    norm += std::abs(d) * area;
  }
  if (!(area_sum > 0) || !(norm > 0)) return Vector3d::Zero();
  centre /= area_sum;
  // Candidate left axes: around `up`, starting from the one of a person facing the camera.
  Vector3d front0 = -centre;
  front0 -= front0.dot(up) * up;
  if (front0.norm() < 1e-9) front0 = up.unitOrthogonal();
  front0.normalize();
  const Vector3d left0 = up.cross(front0), left90 = up.cross(left0);
  std::vector<double> a(points.size()), b(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    a[i] = (points[i] - centre).dot(left0) / scale;
    b[i] = (points[i] - centre).dot(left90) / scale;
  }
  Vector3d sum(0, 0, 0);
  constexpr int kAngles = 16;
  for (int t = 0; t < kAngles / 2; ++t) {  // E(l + pi) = -E(l): half the circle suffices
    const double angle = t * 2.0 * M_PI / kAngles, c = std::cos(angle), sn = std::sin(angle);
    double e = 0;
    for (std::size_t i = 0; i < points.size(); ++i) e += vote[i] * std::tanh(c * a[i] + sn * b[i]);
    sum += 2.0 * (e / norm) * (c * left0 + sn * left90);
  }
  return sum / (kAngles / 2);
}

bool torsoAxes(const Skeleton& s, Eigen::Vector3d& left, Eigen::Vector3d& up) {
  left = (s[K::ShoulderLeft].position - s[K::ShoulderRight].position) +
         (s[K::HipLeft].position - s[K::HipRight].position);
  up = s[K::ShoulderCenter].position - s[K::HipCenter].position;
  return finiteVec(left) && finiteVec(up) && left.norm() > 1e-6 && up.norm() > 1e-6;
}

AssemblyResult assembleSkeleton(const std::vector<std::vector<JointProposal>>& proposals, const AssemblyInput& in) {
  AssemblyResult r;
  Skeleton& s = r.skeleton;
  const auto& par = parents();
  // Working copy: side-agnostic pairs get their per-side lists below.
  std::vector<std::vector<JointProposal>> props(proposals.begin(), proposals.end());
  props.resize(kJoints);
  auto modes = [&](int j) -> const std::vector<JointProposal>& { return props[static_cast<std::size_t>(j)]; };
  auto strongest = [&](int j) -> std::optional<Vector3d> {
    if (modes(j).empty()) return std::nullopt;
    return modes(j).front().position;
  };

  // Root mode: the strongest HipCenter mode at the trunk's length (spine + upper trunk, within its slack)
  // from the strongest ShoulderCenter mode, else the strongest. The hip centre's region borders the
  // hands and the thighs: a stray mode there can outweigh the true one (frontal suite: whole torsos
  // 30 cm low when the head leaves the image top). Moved to the front of its list.
  {
    auto& hc = props[static_cast<std::size_t>(k(K::HipCenter))];
    const auto sc = strongest(k(K::ShoulderCenter));
    if (sc && hc.size() > 1) {
      const double trunk = in.expected[static_cast<std::size_t>(k(K::Spine))] +
                           in.expected[static_cast<std::size_t>(k(K::ShoulderCenter))];
      const double tol = in.tolerance * trunk + kModeNoise;
      for (std::size_t m = 0; m < hc.size(); ++m) {
        if (std::abs((hc[m].position - *sc).norm() - trunk) > tol) continue;
        if (m > 0) std::rotate(hc.begin(), hc.begin() + static_cast<long>(m), hc.begin() + static_cast<long>(m) + 1);
        break;
      }
    }
  }

  // Body axes in the camera frame from the strongest torso proposals (for rest-pose fills).
  Vector3d up(0, -1, 0), left(1, 0, 0);  // a person upright, facing the camera
  {
    const auto hc = strongest(k(K::HipCenter)), sc = strongest(k(K::ShoulderCenter));
    if (hc && sc && (*sc - *hc).norm() > 0.1) up = (*sc - *hc).normalized();
    Vector3d l(0, 0, 0);
    const auto sl = strongest(k(K::ShoulderLeft)), sr = strongest(k(K::ShoulderRight));
    const auto hl = strongest(k(K::HipLeft)), hr = strongest(k(K::HipRight));
    if (sl && sr) l += *sl - *sr;
    if (hl && hr) l += *hl - *hr;
    if (in.left_axis) l = *in.left_axis;
    l -= l.dot(up) * up;
    if (l.norm() > 0.05 * (in.left_axis ? 0.0 : 1.0) && l.norm() > 1e-9) left = l.normalized();
    else left = (left - left.dot(up) * up).normalized();
  }
  const Vector3d forward = left.cross(up);
  Eigen::Matrix3d body;  // body axes (x forward, y left, z up) -> camera
  body.col(0) = forward;
  body.col(1) = left;
  body.col(2) = up;

  auto slack = [&](double length) { return in.tolerance * length + kModeNoise; };
  // Shins do not point up: an ankle more than kShinUp x its bone length above its knee (along the body's
  // up) is not taken from a mode nor filled that way (frontal suite: hand modes taken as ankles 50-90 cm
  // too high). Kicks keep the shin near horizontal at most.
  auto implausible = [&](int j, const Vector3d& bone) {
    if (j != k(K::AnkleLeft) && j != k(K::AnkleRight)) return false;
    return bone.dot(up) > kShinUp * in.expected[static_cast<std::size_t>(j)];
  };

  // Side-agnostic: the shoulders' and hips' merged modes take their sides from the left axis: the two
  // strongest modes at least 40 % of the expected separation apart, the one farther along the axis on
  // the left; a lone mode by its side of the centre joint. Weaker modes stay as fallbacks of their side.
  if (in.left_axis) {
    const std::pair<K, K> torso_pairs[] = {{K::ShoulderLeft, K::ShoulderRight}, {K::HipLeft, K::HipRight}};
    for (const auto& [jl, jr] : torso_pairs) {
      const std::vector<JointProposal> merged = modes(k(jl));
      auto& pl = props[static_cast<std::size_t>(k(jl))];
      auto& pr = props[static_cast<std::size_t>(k(jr))];
      pl.clear();
      pr.clear();
      if (merged.empty()) continue;
      const auto centre_mode = strongest(k(jl == K::ShoulderLeft ? K::ShoulderCenter : K::HipCenter));
      const Vector3d centre = centre_mode ? *centre_mode : in.fallback_root;
      const double min_sep = 0.4 * 2.0 * in.expected[static_cast<std::size_t>(k(jl))];
      std::size_t second = merged.size();
      for (std::size_t m = 1; m < merged.size() && second == merged.size(); ++m)
        if ((merged[m].position - merged[0].position).norm() >= min_sep) second = m;
      std::vector<bool> is_left(merged.size());
      for (std::size_t m = 0; m < merged.size(); ++m) is_left[m] = (merged[m].position - centre).dot(left) > 0;
      if (second < merged.size()) {
        const bool first_left = (merged[0].position - merged[second].position).dot(left) > 0;
        is_left[0] = first_left;
        is_left[second] = !first_left;
        (first_left ? pl : pr).push_back(merged[0]);
        (first_left ? pr : pl).push_back(merged[second]);
      }
      for (std::size_t m = 0; m < merged.size(); ++m) {
        if (second < merged.size() && (m == 0 || m == second)) continue;
        (is_left[m] ? pl : pr).push_back(merged[m]);
      }
    }
  }

  // Root.
  {
    const int root = k(K::HipCenter);
    if (!modes(root).empty()) {
      s[K::HipCenter].position = modes(root).front().position;
      r.from_mode[0] = true;
      r.weight[0] = modes(root).front().weight;
    } else {
      const auto hl = strongest(k(K::HipLeft)), hr = strongest(k(K::HipRight)), sp = strongest(k(K::Spine));
      if (hl && hr) s[K::HipCenter].position = 0.5 * (*hl + *hr);
      else if (sp) s[K::HipCenter].position = *sp - in.expected[static_cast<std::size_t>(k(K::Spine))] * up;
      else s[K::HipCenter].position = in.fallback_root;
      s[K::HipCenter].state = (in.previous || hl || hr || sp) ? JointState::Inferred : JointState::NotTracked;
    }
  }

  // Rigid pelvis: the hip joints sit at fixed offsets from HipCenter (sideways along the hip axis, a
  // little below). The hip regions' centres lie well below their joints (they take the upper thigh), so
  // with HipCenter and both hips on proposals the hips are placed at those offsets, the hip proposals
  // giving only the axis.
  std::optional<Vector3d> rigid_hip[2];
  if (r.from_mode[0] && !modes(k(K::HipLeft)).empty() && !modes(k(K::HipRight)).empty()) {
    Vector3d axis = modes(k(K::HipLeft)).front().position - modes(k(K::HipRight)).front().position;
    const double L = in.expected[static_cast<std::size_t>(k(K::HipLeft))];
    const double half = L * 0.5 * 0.55 * 0.191 / std::hypot(0.5 * 0.55 * 0.191, 0.020);
    const double drop = L * 0.020 / std::hypot(0.5 * 0.55 * 0.191, 0.020);
    axis -= axis.dot(up) * up;
    const double sep = axis.norm();
    if (sep >= 0.5 * half && sep <= 4.0 * half + kModeNoise) {
      axis /= sep;
      const Vector3d& hc = s[K::HipCenter].position;
      rigid_hip[0] = hc + half * axis - drop * up;
      rigid_hip[1] = hc - half * axis - drop * up;
    }
  }

  // Whether joint j (parent p placed) may sit on mode position m: the bone to an anchored parent within
  // its slack, else within the chain length of the nearest anchored ancestor; with its bone deviation.
  auto acceptable = [&](int p, int j, const Vector3d& m, double* deviation) {
    const double L = in.expected[static_cast<std::size_t>(j)];
    int anchor = p;
    double chain = L;
    while (anchor > 0 && !r.from_mode[static_cast<std::size_t>(anchor)]) {
      chain += in.expected[static_cast<std::size_t>(anchor)];
      anchor = par[static_cast<std::size_t>(anchor)];
    }
    *deviation = 0;
    if (implausible(j, m - s[static_cast<std::size_t>(p)].position)) return false;
    if (r.from_mode[static_cast<std::size_t>(p)]) {
      *deviation = std::abs((m - s[static_cast<std::size_t>(p)].position).norm() - L) / slack(L);
      return *deviation <= 1.0;
    }
    if (r.from_mode[static_cast<std::size_t>(anchor)])
      return (m - s[static_cast<std::size_t>(anchor)].position).norm() <= chain + slack(chain);
    return true;
  };
  // Side-agnostic limb pair (both parents placed): the merged modes are shared out between the two sides
  // (each mode at most once, a side may stay empty) maximizing the summed score of the assigned modes,
  // weight / strongest weight x (1 - kDevWeight x the relative bone deviation), plus the lateral term
  // (both sides assigned: left minus right along the left axis; one side: its mode against the parents'
  // midpoint, half weight) and the continuity term with the previous output. Modes assigned to neither
  // side stay as (rejected) fallbacks of both.
  auto assignLimbPair = [&](int pl, int jl, int pr, int jr) {
    const std::vector<JointProposal> merged = modes(jl);
    const std::size_t n = merged.size();
    auto& out_l = props[static_cast<std::size_t>(jl)];
    auto& out_r = props[static_cast<std::size_t>(jr)];
    out_l.clear();
    out_r.clear();
    if (n == 0) return;
    const double wmax = std::max(merged.front().weight, 1e-12);
    std::vector<double> score_l(n, -1), score_r(n, -1);  // -1: not acceptable
    for (std::size_t m = 0; m < n; ++m) {
      double dev;
      if (acceptable(pl, jl, merged[m].position, &dev)) score_l[m] = merged[m].weight / wmax * (1.0 - kDevWeight * dev);
      if (acceptable(pr, jr, merged[m].position, &dev)) score_r[m] = merged[m].weight / wmax * (1.0 - kDevWeight * dev);
    }
    int best_a = -1, best_b = -1;
    double best = 0;
    for (int a = -1; a < static_cast<int>(n); ++a) {
      if (a >= 0 && score_l[static_cast<std::size_t>(a)] < 0) continue;
      for (int b = -1; b < static_cast<int>(n); ++b) {
        if (b >= 0 && (b == a || score_r[static_cast<std::size_t>(b)] < 0)) continue;
        double total = (a >= 0 ? score_l[static_cast<std::size_t>(a)] : 0.0) +
                       (b >= 0 ? score_r[static_cast<std::size_t>(b)] : 0.0);
        if (a >= 0 && b >= 0) {
          total += kLateralWeight * std::tanh((merged[static_cast<std::size_t>(a)].position -
                                               merged[static_cast<std::size_t>(b)].position).dot(left) / kLateralScale);
        } else if (a >= 0 || b >= 0) {
          const Vector3d mid = 0.5 * (s[static_cast<std::size_t>(pl)].position + s[static_cast<std::size_t>(pr)].position);
          const double off = (merged[static_cast<std::size_t>(a >= 0 ? a : b)].position - mid).dot(left);
          total += 0.5 * kLateralWeight * std::tanh((a >= 0 ? off : -off) / kLateralScale);
        }
        if (in.previous && a >= 0 && b >= 0) {
          const Skeleton& prev = *in.previous;
          const Vector3d& ma = merged[static_cast<std::size_t>(a)].position;
          const Vector3d& mb = merged[static_cast<std::size_t>(b)].position;
          const double keep = (ma - prev[static_cast<std::size_t>(jl)].position).norm() +
                              (mb - prev[static_cast<std::size_t>(jr)].position).norm();
          const double swap = (ma - prev[static_cast<std::size_t>(jr)].position).norm() +
                              (mb - prev[static_cast<std::size_t>(jl)].position).norm();
          if (std::isfinite(keep) && std::isfinite(swap)) total += kContinuityWeight * std::tanh((swap - keep) / 0.1);
        }
        if (total > best) {
          best = total;
          best_a = a;
          best_b = b;
        }
      }
    }
    if (best_a >= 0) out_l.push_back(merged[static_cast<std::size_t>(best_a)]);
    if (best_b >= 0) out_r.push_back(merged[static_cast<std::size_t>(best_b)]);
    for (int m = 0; m < static_cast<int>(n); ++m) {
      if (m == best_a || m == best_b) continue;
      out_l.push_back(merged[static_cast<std::size_t>(m)]);
      out_r.push_back(merged[static_cast<std::size_t>(m)]);
    }
  };

  // Bones parents first, the two sides of each pair next to each other (any such order places the
  // same joints: a joint depends on its ancestors only).
  static const std::vector<std::pair<int, int>> order = [] {
    std::vector<std::pair<int, int>> o = {{k(K::HipCenter), k(K::Spine)}, {k(K::Spine), k(K::ShoulderCenter)},
                                          {k(K::ShoulderCenter), k(K::Head)}};
    const K chains[2][4] = {{K::ShoulderLeft, K::ElbowLeft, K::WristLeft, K::HandLeft},
                            {K::HipLeft, K::KneeLeft, K::AnkleLeft, K::FootLeft}};
    for (const auto& chain : chains) {
      for (int i = 0; i < 4; ++i) {
        for (int side = 0; side < 2; ++side) {
          const int j = side == 0 ? k(chain[i]) : Skeleton::mirrorJoint(JointSet::Kinect20, k(chain[i]));
          o.emplace_back(parentOf(j), j);
        }
      }
    }
    return o;
  }();
  const std::vector<int> limb_left = {k(K::ElbowLeft), k(K::WristLeft), k(K::HandLeft),
                                      k(K::KneeLeft),  k(K::AnkleLeft), k(K::FootLeft)};

  for (const auto& [p, j] : order) {
    const std::size_t uj = static_cast<std::size_t>(j), up_ = static_cast<std::size_t>(p);
    if (in.left_axis && std::find(limb_left.begin(), limb_left.end(), j) != limb_left.end()) {
      const int jr = Skeleton::mirrorJoint(JointSet::Kinect20, j);
      assignLimbPair(p, j, parentOf(jr), jr);
    }
    if ((j == k(K::HipLeft) || j == k(K::HipRight)) && rigid_hip[j == k(K::HipLeft) ? 0 : 1]) {
      s[uj].position = *rigid_hip[j == k(K::HipLeft) ? 0 : 1];
      r.from_mode[uj] = true;
      r.weight[uj] = modes(j).front().weight;
      continue;
    }
    const double L = in.expected[uj];
    const Vector3d& parent = s[static_cast<std::size_t>(p)].position;
    // Nearest ancestor placed on its own proposal, and the chain length to it.
    int anchor = p;
    double chain = L;
    while (anchor > 0 && !r.from_mode[static_cast<std::size_t>(anchor)]) {
      chain += in.expected[static_cast<std::size_t>(anchor)];
      anchor = par[static_cast<std::size_t>(anchor)];
    }
    const bool anchored_parent = r.from_mode[up_];
    const Vector3d& anchor_pos = s[static_cast<std::size_t>(anchor)].position;
    const bool anchor_known = r.from_mode[static_cast<std::size_t>(anchor)];
    for (const auto& m : modes(j)) {
      bool ok;
      if (implausible(j, m.position - parent)) ok = false;
      else if (anchored_parent) ok = std::abs((m.position - parent).norm() - L) <= slack(L);
      else if (anchor_known) ok = (m.position - anchor_pos).norm() <= chain + slack(chain);
      else ok = true;  // nothing placed to check against
      if (ok) {
        s[uj].position = m.position;
        r.from_mode[uj] = true;
        r.weight[uj] = m.weight;
        break;
      }
    }
    if (!r.from_mode[uj]) {
      // Direction: towards the strongest rejected mode when only its length is off (within half to twice
      // the expected length), else the previous frame's bone, else the rest pose in the body axes.
      Vector3d dir = body * restDirection(j);
      bool have_dir = false;
      if (!modes(j).empty()) {
        const Vector3d d = modes(j).front().position - parent;
        const double len = d.norm();
        if (len >= 0.5 * L && len <= 2.0 * L + kModeNoise && !implausible(j, d)) {
          dir = d / len;
          have_dir = true;
        }
      }
      if (!have_dir && in.previous) {
        const Vector3d d = (*in.previous)[uj].position - (*in.previous)[up_].position;
        if (finiteVec(d) && d.norm() > 1e-6 && !implausible(j, d.normalized() * L)) dir = d.normalized();
      }
      s[uj].position = parent + L * dir;
      s[uj].state = (in.previous || !modes(j).empty()) ? JointState::Inferred : JointState::NotTracked;
    }
  }

  // Tracked / Inferred of the joints on a proposal: against the median chosen weight.
  std::vector<double> w;
  for (int j = 0; j < kJoints; ++j)
    if (r.from_mode[static_cast<std::size_t>(j)]) w.push_back(r.weight[static_cast<std::size_t>(j)]);
  double median = 0;
  if (!w.empty()) {
    std::nth_element(w.begin(), w.begin() + static_cast<long>(w.size() / 2), w.end());
    median = w[w.size() / 2];
  }
  for (int j = 0; j < kJoints; ++j) {
    const std::size_t uj = static_cast<std::size_t>(j);
    if (!r.from_mode[uj]) continue;
    s[uj].state = r.weight[uj] >= in.tracked_min_weight * median ? JointState::Tracked : JointState::Inferred;
  }
  return r;
}

Eigen::Vector3d JointFilter::update(const Eigen::Vector3d& z, double dt, double accel_std, double r, double gate) {
  const double r2 = r * r;
  if (!initialised || !(dt >= 0) || !std::isfinite(dt)) {
    initialised = true;
    p = z;
    v.setZero();
    P00 = r2;
    P01 = 0;
    P11 = 1.0;  // (1 m/s)^2: a joint starts with unknown velocity
    return p;
  }
  const double q = accel_std * accel_std;
  p += v * dt;
  P00 += dt * (2.0 * P01 + dt * P11) + q * dt * dt * dt * dt / 4.0;
  P01 += dt * P11 + q * dt * dt * dt / 2.0;
  P11 += q * dt * dt;
  const Vector3d y = z - p;
  if (gate > 0 && y.norm() > gate) {
    initialised = false;
    return update(z, dt, accel_std, r, gate);
  }
  const double S = P00 + r2;
  const double K0 = P00 / S, K1 = P01 / S;
  p += K0 * y;
  v += K1 * y;
  const double p00 = (1 - K0) * P00, p01 = (1 - K0) * P01, p11 = P11 - K1 * P01;
  P00 = p00;
  P01 = p01;
  P11 = p11;
  return p;
}

bool FacingFilter::decide(const Skeleton& raw, const Skeleton* previous,
                          const std::optional<Eigen::Vector3d>& velocity, int hysteresis) {
  Vector3d left, up;
  if (!torsoAxes(raw, left, up)) return false;
  const Vector3d u = up.normalized();
  auto perp = [&](const Vector3d& a) { return Vector3d(a - a.dot(u) * u); };
  auto cosine = [](const Vector3d& a, const Vector3d& b) {
    const double n = a.norm() * b.norm();
    return n > 1e-12 ? a.dot(b) / n : 0.0;
  };
  const Vector3d front = perp(left.cross(up));
  const Vector3d to_camera = perp(-raw[K::HipCenter].position);
  const double c_self = cosine(front, to_camera);
  const bool decisive = std::abs(c_self) > 0.3;  // not a side view
  const bool raw_away = c_self < 0;

  double vote = 0;  // > 0: faces away
  if (decisive) vote += raw_away ? 1.0 : -1.0;
  if (velocity && velocity->allFinite()) {
    const Vector3d v = perp(*velocity);
    if (v.norm() > 0.3) {  // people walk forward
      const double c_v = cosine(v, to_camera);
      if (std::abs(c_v) > 0.3) vote += c_v < 0 ? 2.0 : -2.0;
    }
  }
  std::optional<double> c_cont;
  if (previous) {
    Vector3d pl, pu;
    if (torsoAxes(*previous, pl, pu)) {
      const double c = cosine(perp(left), perp(pl));
      if (std::abs(c) > 0.5) c_cont = c;
    }
  }
  if (c_cont && decisive) vote += ((*c_cont > 0) == raw_away) ? 1.5 : -1.5;

  if (vote != 0) {
    const bool d = vote > 0;
    if (!initialised) {
      initialised = true;
      away = d;
      contrary = 0;
    } else if (d != away) {
      if (++contrary >= std::max(1, hysteresis)) {
        away = d;
        contrary = 0;
      }
    } else {
      contrary = 0;
    }
  }
  if (decisive && initialised) return raw_away != away;
  if (c_cont) return *c_cont < 0;  // side view: keep the sides of the previous frame
  return false;
}

}  // namespace detail

namespace {

using K = KinectJoint;
using Eigen::Vector3d;

Vector3d unitOr(const Vector3d& v, const Vector3d& fallback) {
  const double n = v.norm();
  return (n > 1e-9 && std::isfinite(n)) ? Vector3d(v / n) : fallback;
}

Vector3d orthoUnit(const Vector3d& a, const Vector3d& y, const Vector3d& fallback) {
  return unitOr(a - a.dot(y) * y, fallback);
}

Eigen::Quaterniond frameQuat(const Vector3d& y, const Vector3d& z) {
  Eigen::Matrix3d m;
  m.col(0) = y.cross(z);
  m.col(1) = y;
  m.col(2) = z;
  return Eigen::Quaterniond(m).normalized();
}

}  // namespace

void setLinkOrientations(Skeleton& s) {
  if (s.jointSet() != JointSet::Kinect20 || !s.finite()) {
    for (std::size_t j = 0; j < s.size(); ++j) s[j].orientation.reset();
    return;
  }
  auto P = [&](K j) -> const Vector3d& { return s[j].position; };
  const Vector3d up = unitOr(P(K::ShoulderCenter) - P(K::HipCenter), Vector3d(0, -1, 0));
  const Vector3d shoulder_left = P(K::ShoulderLeft) - P(K::ShoulderRight);
  const Vector3d hip_left = P(K::HipLeft) - P(K::HipRight);
  const Vector3d any_left = orthoUnit(shoulder_left + hip_left, up, orthoUnit(Vector3d(1, 0, 0), up, Vector3d(0, 0, 1)));
  const Vector3d thorax_left = orthoUnit(shoulder_left, up, any_left);
  const Vector3d pelvis_left = orthoUnit(hip_left, up, any_left);
  const Vector3d thorax_front = thorax_left.cross(up).normalized();
  const Vector3d pelvis_front = pelvis_left.cross(up).normalized();
  const Vector3d lumbar_front = unitOr(thorax_front + pelvis_front, pelvis_front);

  // Torso links: y along the bone, z the segment's front made orthogonal.
  auto torso = [&](K joint, K parent, const Vector3d& front, const Vector3d& fallback_dir) {
    const Vector3d y = unitOr(P(joint) - P(parent), fallback_dir);
    const Vector3d z = orthoUnit(front, y, orthoUnit(up, y, Vector3d::UnitZ()));
    s[joint].orientation = frameQuat(y, z);
    return y.cross(z);  // the link's x
  };
  // HipCenter: the pelvis frame, y up, z forward.
  {
    const Vector3d z = pelvis_front;
    const Vector3d y = z.cross(pelvis_left).normalized();
    s[K::HipCenter].orientation = frameQuat(y, z);
  }
  torso(K::Spine, K::HipCenter, lumbar_front, up);
  torso(K::ShoulderCenter, K::Spine, thorax_front, up);
  torso(K::Head, K::ShoulderCenter, thorax_front, up);
  torso(K::ShoulderLeft, K::ShoulderCenter, thorax_front, thorax_left);
  torso(K::ShoulderRight, K::ShoulderCenter, thorax_front, -thorax_left);
  torso(K::HipLeft, K::HipCenter, pelvis_front, pelvis_left);
  torso(K::HipRight, K::HipCenter, pelvis_front, -pelvis_left);

  // Limb links: hinge-like chains. The first link's z is y x (segment's left axis) (the front at rest,
  // it turns with flexion); each further link's z is (parent link's x) x y. Near a degenerate axis the
  // segment's front fills in.
  auto limb = [&](K joint, K parent, const Vector3d& hinge_x, const Vector3d& front) {
    const Vector3d y = unitOr(P(joint) - P(parent), -up);
    Vector3d z = hinge_x.cross(y);
    const double n = z.norm();
    if (n < 0.5) z += (0.5 - n) * orthoUnit(front, y, Vector3d::Zero());
    z = orthoUnit(z, y, orthoUnit(front, y, orthoUnit(up, y, Vector3d::UnitX())));
    s[joint].orientation = frameQuat(y, z);
    return Vector3d(y.cross(z));
  };
  for (int side = 0; side < 2; ++side) {
    const bool L = side == 0;
    Vector3d x = limb(L ? K::ElbowLeft : K::ElbowRight, L ? K::ShoulderLeft : K::ShoulderRight, -thorax_left,
                      thorax_front);
    x = limb(L ? K::WristLeft : K::WristRight, L ? K::ElbowLeft : K::ElbowRight, x, thorax_front);
    limb(L ? K::HandLeft : K::HandRight, L ? K::WristLeft : K::WristRight, x, thorax_front);
    x = limb(L ? K::KneeLeft : K::KneeRight, L ? K::HipLeft : K::HipRight, -pelvis_left, pelvis_front);
    x = limb(L ? K::AnkleLeft : K::AnkleRight, L ? K::KneeLeft : K::KneeRight, x, pelvis_front);
    limb(L ? K::FootLeft : K::FootRight, L ? K::AnkleLeft : K::AnkleRight, x, up);
  }
}

Skeleton mirrorLeftRight(const Skeleton& in) {
  Skeleton out = in;
  for (std::size_t j = 0; j < in.size(); ++j) {
    const Joint& src = in[static_cast<std::size_t>(Skeleton::mirrorJoint(in.jointSet(), static_cast<int>(j)))];
    out[j].position = src.position;
    out[j].state = src.state;
    out[j].orientation.reset();
  }
  if (out.jointSet() == JointSet::Kinect20) setLinkOrientations(out);
  return out;
}

}  // namespace rgbd_people::pose
