// Long-term re-identification, part 1 (thesis 4.2.3): body links, segmentation from the skeleton,
// link orientations, the standard pose and the transformation to it (eqs. 4.9-4.10).
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "rgbd_people/core/error.h"
#include "rgbd_people/reid/longterm.h"

namespace rgbd_people::reid {
namespace {

using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;
using K = KinectJoint;
using N = NiteJoint;

constexpr int k(K j) { return static_cast<int>(j); }
constexpr int n(N j) { return static_cast<int>(j); }
constexpr double kPi = 3.14159265358979323846;

std::vector<BodyLink> makeLinks(JointSet set) {
  std::vector<BodyLink> links;
  const int root = rootJoint(set);
  // Joints of the torso: a bone between two of them is a torso link.
  std::vector<int> torso;
  if (set == JointSet::Kinect20) {
    torso = {k(K::HipCenter), k(K::Spine), k(K::ShoulderCenter), k(K::ShoulderLeft), k(K::ShoulderRight),
             k(K::HipLeft), k(K::HipRight)};
  } else {
    torso = {n(N::Torso), n(N::Neck), n(N::LeftShoulder), n(N::RightShoulder), n(N::LeftHip), n(N::RightHip)};
  }
  auto isTorso = [&](int j) { return std::find(torso.begin(), torso.end(), j) != torso.end(); };
  for (const auto& [a, b] : Skeleton::bones(set)) {
    BodyLink l;
    l.parent = a;
    l.child = b;
    l.torso = isTorso(a) && isTorso(b);
    links.push_back(l);
  }
  (void)root;
  BodyLink left, right;
  left.torso = right.torso = left.fictitious = right.fictitious = true;
  if (set == JointSet::Kinect20) {
    left.parent = k(K::HipLeft), left.child = k(K::ShoulderLeft);
    right.parent = k(K::HipRight), right.child = k(K::ShoulderRight);
  } else {
    left.parent = n(N::LeftHip), left.child = n(N::LeftShoulder);
    right.parent = n(N::RightHip), right.child = n(N::RightShoulder);
  }
  links.push_back(left);
  links.push_back(right);
  return links;
}

bool finiteVec(const Vector3d& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

/// Columns: x = y cross z, y along d, z towards `front` made orthogonal (the trackers' link frame).
Matrix3d linkFrame(const Vector3d& d, const Vector3d& front, const Vector3d& fallback) {
  const Vector3d y = d.normalized();
  Vector3d f = std::abs(y.dot(front.normalized())) > 0.95 ? fallback : front;
  Vector3d z = f - f.dot(y) * y;
  z.normalize();
  Matrix3d m;
  m.col(0) = y.cross(z);
  m.col(1) = y;
  m.col(2) = z;
  return m;
}

/// Joints whose link (ending there) is a foot: its frame's z points up, not forward.
bool isFootJoint(JointSet set, int j) {
  return set == JointSet::Kinect20 && (j == k(K::FootLeft) || j == k(K::FootRight));
}

int neckJoint(JointSet set) { return set == JointSet::Kinect20 ? k(K::ShoulderCenter) : n(N::Neck); }
int hipLeftJoint(JointSet set) { return set == JointSet::Kinect20 ? k(K::HipLeft) : n(N::LeftHip); }
int hipRightJoint(JointSet set) { return set == JointSet::Kinect20 ? k(K::HipRight) : n(N::RightHip); }

/// Is `j` on the left / right side (arms and legs); 0 for the mid line.
int side(JointSet set, int j) {
  const int m = Skeleton::mirrorJoint(set, j);
  if (m == j) return 0;
  const std::string& name = Skeleton::jointName(set, j);
  return name.find("Left") != std::string::npos ? +1 : -1;
}

bool isArmJoint(JointSet set, int j) {
  if (set == JointSet::Kinect20) {
    return j == k(K::ElbowLeft) || j == k(K::WristLeft) || j == k(K::HandLeft) || j == k(K::ElbowRight) ||
           j == k(K::WristRight) || j == k(K::HandRight);
  }
  return j == n(N::LeftElbow) || j == n(N::LeftHand) || j == n(N::RightElbow) || j == n(N::RightHand);
}
bool isLegJoint(JointSet set, int j) {
  if (set == JointSet::Kinect20) {
    return j == k(K::KneeLeft) || j == k(K::AnkleLeft) || j == k(K::KneeRight) || j == k(K::AnkleRight);
  }
  return j == n(N::LeftKnee) || j == n(N::LeftFoot) || j == n(N::RightKnee) || j == n(N::RightFoot);
}

std::vector<int> parentsOf(JointSet set) {
  std::vector<int> parent(Skeleton::jointCount(set), -1);
  for (const auto& [a, b] : Skeleton::bones(set)) parent[static_cast<std::size_t>(b)] = a;
  return parent;
}

void requireFinite(const Skeleton& s, const char* source) {
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!finiteVec(s[i].position)) {
      throw Error(source, "joint " + Skeleton::jointName(s.jointSet(), i) + " is not finite");
    }
  }
}

Quaterniond orientationOf(const Skeleton& s, int j) {
  const auto& o = s[static_cast<std::size_t>(j)].orientation;
  if (!o) throw Error("reid::linkTransform", "joint " + Skeleton::jointName(s.jointSet(), j) + " has no orientation");
  return o->normalized();
}

}  // namespace

const std::vector<BodyLink>& bodyLinks(JointSet set) {
  static const std::vector<BodyLink> kinect = makeLinks(JointSet::Kinect20);
  static const std::vector<BodyLink> nite = makeLinks(JointSet::Nite15);
  return set == JointSet::Kinect20 ? kinect : nite;
}


double pointSegmentDistance(const Vector3d& p, const Vector3d& a, const Vector3d& b) {
  const Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  double t = len2 > 0 ? (p - a).dot(ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

std::vector<int> segmentBody(const Cloud& points, const Skeleton& skeleton, const LongTermReidOptions& options) {
  options.validate();
  const JointSet set = skeleton.jointSet();
  const auto& links = bodyLinks(set);
  if (!finiteVec(skeleton[static_cast<std::size_t>(rootJoint(set))].position)) {
    throw Error("reid::segmentBody", "the skeleton's root joint is not finite");
  }
  struct Seg {
    Eigen::Vector3f a, ab;
    float inv_len2;
    int link;
  };
  std::vector<Seg> segs;
  for (std::size_t i = 0; i < links.size(); ++i) {
    const Joint& ja = skeleton[static_cast<std::size_t>(links[i].parent)];
    const Joint& jb = skeleton[static_cast<std::size_t>(links[i].child)];
    if (!finiteVec(ja.position) || !finiteVec(jb.position)) continue;
    if (ja.state == JointState::NotTracked || jb.state == JointState::NotTracked) continue;
    Seg s;
    s.a = ja.position.cast<float>();
    s.ab = (jb.position - ja.position).cast<float>();
    const float l2 = s.ab.squaredNorm();
    s.inv_len2 = l2 > 0 ? 1.0f / l2 : 0.0f;
    s.link = static_cast<int>(i);
    segs.push_back(s);
  }
  if (segs.empty()) throw Error("reid::segmentBody", "the skeleton has no usable link (tracked, finite joints)");
  const float max2 = static_cast<float>(options.max_link_distance_m * options.max_link_distance_m);
  std::vector<int> labels(points.size(), -1);
  for (std::size_t p = 0; p < points.size(); ++p) {
    const Eigen::Vector3f& x = points[p];
    if (!x.allFinite()) continue;
    float best = max2;
    int label = -1;
    for (const Seg& s : segs) {
      const Eigen::Vector3f ax = x - s.a;
      const float t = std::clamp(ax.dot(s.ab) * s.inv_len2, 0.0f, 1.0f);
      const float d2 = (ax - t * s.ab).squaredNorm();
      if (d2 < best) {
        best = d2;
        label = s.link;
      }
    }
    labels[p] = label;
  }
  return labels;
}

Skeleton withLinkOrientations(const Skeleton& skeleton, const LongTermReidOptions& options) {
  requireFinite(skeleton, "reid::withLinkOrientations");
  const JointSet set = skeleton.jointSet();
  const bool keep = options.orientations != LinkOrientations::Bones;
  const auto pos = [&](int j) -> const Vector3d& { return skeleton[static_cast<std::size_t>(j)].position; };
  const int root = rootJoint(set);
  // The root's frame: y up (root -> neck), x left (right hip -> left hip), z = x cross y forward.
  Vector3d up = pos(neckJoint(set)) - pos(root);
  Vector3d left = pos(hipLeftJoint(set)) - pos(hipRightJoint(set));
  if (up.norm() < 1e-6 || left.norm() < 1e-6) {
    throw Error("reid::withLinkOrientations", "the torso joints coincide: no orientation can be computed");
  }
  up.normalize();
  left -= left.dot(up) * up;
  if (left.norm() < 1e-6) throw Error("reid::withLinkOrientations", "the hips are aligned with the spine");
  left.normalize();
  const Vector3d forward = left.cross(up);
  Matrix3d root_frame;
  root_frame.col(0) = left;
  root_frame.col(1) = up;
  root_frame.col(2) = forward;

  Skeleton out = skeleton;
  const auto parent = parentsOf(set);
  const double cos_max = std::cos(options.max_orientation_error_deg * kPi / 180.0);
  for (std::size_t j = 0; j < out.size(); ++j) {
    if (keep && out[j].orientation) {
      const int pj = parent[j];
      if (static_cast<int>(j) == root || pj < 0) continue;
      const Vector3d bone = out[j].position - pos(pj);
      const Vector3d y = out[j].orientation->normalized() * Vector3d::UnitY();
      if (bone.norm() > 1e-9 && y.dot(bone.normalized()) >= cos_max) continue;
    }
    Matrix3d m;
    if (static_cast<int>(j) == root || parent[j] < 0) {
      m = root_frame;
    } else {
      Vector3d d = out[j].position - pos(parent[j]);
      if (d.norm() < 1e-9) d = -up;
      m = isFootJoint(set, static_cast<int>(j)) ? linkFrame(d, up, forward) : linkFrame(d, forward, up);
    }
    Quaterniond q(m);
    q.normalize();
    out[j].orientation = q;
  }
  return out;
}

std::vector<Quaterniond> standardLinkOrientations(JointSet set, const LongTermReidOptions& options) {
  const Vector3d left(1, 0, 0), up(0, 1, 0), forward(0, 0, 1);
  const double arm = options.arm_abduction_deg * kPi / 180.0;
  const double leg = options.leg_abduction_deg * kPi / 180.0;
  const double foot = options.foot_pitch_deg * kPi / 180.0;
  const auto parent = parentsOf(set);
  const std::size_t count = Skeleton::jointCount(set);
  std::vector<Quaterniond> q(count, Quaterniond::Identity());
  for (std::size_t j = 0; j < count; ++j) {
    const int ji = static_cast<int>(j);
    const int s = side(set, ji);
    Matrix3d m = Matrix3d::Identity();
    if (isArmJoint(set, ji)) {
      m = linkFrame(Vector3d(s * std::sin(arm), -std::cos(arm), 0), forward, up);
    } else if (isLegJoint(set, ji)) {
      m = linkFrame(Vector3d(s * std::sin(leg), -std::cos(leg), 0), forward, up);
    } else if (isFootJoint(set, ji)) {
      m = linkFrame(Vector3d(0, -std::sin(foot), std::cos(foot)), up, forward);
    } else if (s != 0) {
      // shoulders and hips (torso links: they move with the root; the frame is for completeness)
      m = linkFrame(Vector3d(s, 0, 0), forward, up);
    }
    (void)left;
    Quaterniond qq(m);
    qq.normalize();
    q[j] = qq;
  }
  return q;
}

StandardPose StandardPose::fromSkeleton(const Skeleton& reference, const LongTermReidOptions& options) {
  options.validate();
  const JointSet set = reference.jointSet();
  const Skeleton ref = withLinkOrientations(reference, options);
  const int root = rootJoint(set);
  const Quaterniond q_root = ref[static_cast<std::size_t>(root)].orientation->normalized();
  const Vector3d p_root = ref[static_cast<std::size_t>(root)].position;
  StandardPose sp;
  sp.set = set;
  sp.links = standardLinkOrientations(set, options);
  sp.joints.assign(ref.size(), Vector3d::Zero());
  std::vector<bool> placed(ref.size(), false);
  for (const BodyLink& l : bodyLinks(set)) {
    if (!l.torso) continue;
    for (int j : {l.parent, l.child}) {
      sp.joints[static_cast<std::size_t>(j)] = q_root.conjugate() * (ref[static_cast<std::size_t>(j)].position - p_root);
      placed[static_cast<std::size_t>(j)] = true;
    }
  }
  sp.joints[static_cast<std::size_t>(root)] = Vector3d::Zero();
  placed[static_cast<std::size_t>(root)] = true;
  // Limbs and head: down the kinematic tree (bones are listed parents first) with the reference's
  // bone lengths along the standard link directions (y of each link frame).
  for (const auto& [a, b] : Skeleton::bones(set)) {
    const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
    if (placed[ub]) continue;
    const double length = (ref[ub].position - ref[ua].position).norm();
    if (!(length >= 0.01)) {
      throw Error("reid::StandardPose", "bone " + Skeleton::jointName(set, ua) + "-" + Skeleton::jointName(set, ub) +
                                            " is shorter than 1 cm in the reference frame");
    }
    sp.joints[ub] = sp.joints[ua] + sp.links[ub] * Vector3d(0, length, 0);
    placed[ub] = true;
  }
  return sp;
}

Eigen::Isometry3d linkTransform(const Skeleton& current, const StandardPose& standard, std::size_t link) {
  const JointSet set = current.jointSet();
  const auto& links = bodyLinks(set);
  if (link >= links.size()) throw Error("reid::linkTransform", "link index out of range");
  const BodyLink& l = links[link];
  const int root = rootJoint(set);
  const int joint = l.torso ? root : l.child;   // whose orientation
  const int anchor = l.torso ? root : l.parent;  // whose position (T_Vc, T_Vs)
  const Quaterniond q_c = orientationOf(current, joint);
  const Quaterniond q_s = standard.links[static_cast<std::size_t>(joint)];
  const Matrix3d r = (q_s * q_c.conjugate()).toRotationMatrix();  // eq. 4.9
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();               // eq. 4.10
  t.linear() = r;
  t.translation() = standard.joints[static_cast<std::size_t>(anchor)] - r * current[static_cast<std::size_t>(anchor)].position;
  return t;
}

Cloud toStandardPose(const Cloud& points, const std::vector<int>& labels, const Skeleton& current,
                     const StandardPose& standard, const LongTermReidOptions& options, std::vector<int>* kept_labels) {
  if (labels.size() != points.size()) {
    throw Error("reid::toStandardPose", std::to_string(points.size()) + " points but " + std::to_string(labels.size()) +
                                            " labels");
  }
  if (current.jointSet() != standard.set || standard.joints.size() != current.size() ||
      standard.links.size() != current.size()) {
    throw Error("reid::toStandardPose", "the skeleton and the standard pose are of different joint sets");
  }
  const Skeleton cur = withLinkOrientations(current, options);
  const auto& links = bodyLinks(cur.jointSet());
  std::vector<Eigen::Matrix3f> rot(links.size());
  std::vector<Eigen::Vector3f> trans(links.size());
  for (std::size_t i = 0; i < links.size(); ++i) {
    const Eigen::Isometry3d t = linkTransform(cur, standard, i);
    rot[i] = t.linear().cast<float>();
    trans[i] = t.translation().cast<float>();
  }
  Cloud out;
  out.reserve(points.size());
  if (kept_labels) kept_labels->clear();
  for (std::size_t p = 0; p < points.size(); ++p) {
    const int l = labels[p];
    if (l < 0) continue;
    if (static_cast<std::size_t>(l) >= links.size()) throw Error("reid::toStandardPose", "label out of range");
    out.push_back(rot[static_cast<std::size_t>(l)] * points[p] + trans[static_cast<std::size_t>(l)]);
    if (kept_labels) kept_labels->push_back(l);
  }
  return out;
}

Cloud toRootFrame(const Cloud& points, const Skeleton& current, const LongTermReidOptions& options) {
  const Skeleton cur = withLinkOrientations(current, options);
  const auto root = static_cast<std::size_t>(rootJoint(cur.jointSet()));
  const Eigen::Matrix3f r = cur[root].orientation->normalized().conjugate().toRotationMatrix().cast<float>();
  const Eigen::Vector3f t = cur[root].position.cast<float>();
  Cloud out;
  out.reserve(points.size());
  for (const auto& p : points) {
    if (p.allFinite()) out.push_back(r * (p - t));
  }
  return out;
}

}  // namespace rgbd_people::reid
