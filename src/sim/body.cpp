// Articulated body: anthropometric shape, clothing, forward kinematics, skeletons, primitives.
#include "rgbd_people/sim/body.h"

#include "rgbd_people/core/error.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

namespace rgbd_people::sim {
namespace {

using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;
using J = BodyJoint;
using K = KinectJoint;
using N = NiteJoint;

constexpr std::size_t idx(J j) { return static_cast<std::size_t>(j); }

constexpr int kParent[kBodyJointCount] = {
    -1,                                    // Pelvis
    0, 1, 2,                               // Lumbar, Thorax, Neck
    2, 4, 5,                               // ShoulderLeft, ElbowLeft, WristLeft
    2, 7, 8,                               // ShoulderRight, ElbowRight, WristRight
    0, 10, 11,                             // HipLeft, KneeLeft, AnkleLeft
    0, 13, 14};                            // HipRight, KneeRight, AnkleRight

const char* const kNames[kBodyJointCount] = {
    "Pelvis",    "Lumbar",       "Thorax",    "Neck",       "ShoulderLeft", "ElbowLeft",
    "WristLeft", "ShoulderRight", "ElbowRight", "WristRight", "HipLeft",      "KneeLeft",
    "AnkleLeft", "HipRight",     "KneeRight", "AnkleRight"};

/// Rest offsets of each segment origin in its parent's frame.
std::array<Vector3d, kBodyJointCount> restOffsets(const BodyShape& s) {
  std::array<Vector3d, kBodyJointCount> o;
  const double sy = 0.5 * s.shoulderJointSeparation(), hy = 0.5 * s.hipJointSeparation();
  o[idx(J::Pelvis)] = Vector3d::Zero();
  o[idx(J::Lumbar)] = Vector3d::Zero();
  o[idx(J::Thorax)] = Vector3d(0, 0, s.lower_trunk);
  o[idx(J::Neck)] = Vector3d(0, 0, s.upper_trunk);
  o[idx(J::ShoulderLeft)] = Vector3d(0, sy, s.upper_trunk);
  o[idx(J::ElbowLeft)] = Vector3d(0, 0, -s.upper_arm);
  o[idx(J::WristLeft)] = Vector3d(0, 0, -s.forearm);
  o[idx(J::ShoulderRight)] = Vector3d(0, -sy, s.upper_trunk);
  o[idx(J::ElbowRight)] = Vector3d(0, 0, -s.upper_arm);
  o[idx(J::WristRight)] = Vector3d(0, 0, -s.forearm);
  o[idx(J::HipLeft)] = Vector3d(0, hy, -s.pelvis_drop);
  o[idx(J::KneeLeft)] = Vector3d(0, 0, -s.thigh);
  o[idx(J::AnkleLeft)] = Vector3d(0, 0, -s.shank);
  o[idx(J::HipRight)] = Vector3d(0, -hy, -s.pelvis_drop);
  o[idx(J::KneeRight)] = Vector3d(0, 0, -s.thigh);
  o[idx(J::AnkleRight)] = Vector3d(0, 0, -s.shank);
  return o;
}

// End points carried by the terminal segments.
Vector3d headOffset(const BodyShape& s) { return {0, 0, s.neck_head}; }
Vector3d handOffset(const BodyShape& s) { return {0, 0, -0.45 * s.hand}; }
Vector3d footOffset(const BodyShape& s) { return {0.5 * s.foot_length, 0, -0.7 * s.ankle_height}; }

// Shoe box in the foot frame (origin at the ankle): heel 0.22 L behind, toe 0.78 L ahead,
// sole at -ankle_height, top 0.25 ankle_height above the ankle.
void shoeBox(const BodyShape& s, Vector3d& centre, Vector3d& half) {
  const double back = 0.22 * s.foot_length, front = 0.78 * s.foot_length;
  const double bottom = -s.ankle_height, top = 0.25 * s.ankle_height;
  centre = Vector3d(0.5 * (front - back), 0, 0.5 * (top + bottom));
  half = Vector3d(0.5 * (front + back), 0.5 * s.foot_width, 0.5 * (top - bottom));
}

/// Link frame (columns = link axes) for a bone direction d given in some frame: y along d,
/// z towards `front` made orthogonal, x = y cross z.
Matrix3d linkFrame(const Vector3d& d, const Vector3d& front) {
  const Vector3d y = d.normalized();
  Vector3d z = front - front.dot(y) * y;
  z.normalize();
  Matrix3d m;
  m.col(0) = y.cross(z);
  m.col(1) = y;
  m.col(2) = z;
  return m;
}

Quaterniond toQuat(const Matrix3d& m) {
  Quaterniond q(m);
  q.normalize();
  return q;
}

double ratioDraw(std::mt19937& rng, double mean, double rel_sd) {
  std::normal_distribution<double> n(0.0, 1.0);
  const double z = std::clamp(n(rng), -2.5, 2.5);
  return mean * (1.0 + rel_sd * z);
}

cv::Vec3b jitterColour(std::mt19937& rng, cv::Vec3b c, int amount) {
  std::uniform_int_distribution<int> d(-amount, amount);
  const int shift = d(rng);
  cv::Vec3b out;
  for (int i = 0; i < 3; ++i) out[i] = static_cast<unsigned char>(std::clamp(c[i] + shift + d(rng) / 2, 0, 255));
  return out;
}

}  // namespace

int bodyJointParent(BodyJoint j) { return kParent[idx(j)]; }
const char* toString(BodyJoint j) {
  return idx(j) < kBodyJointCount ? kNames[idx(j)] : "Unknown";
}

// ---- shape -----------------------------------------------------------------------------------

BodyShape BodyShape::standard(double h, bool female) {
  BodyShape s;
  s.height = h;
  s.female = female;
  s.upper_arm = 0.186 * h;
  s.forearm = 0.146 * h;
  s.hand = 0.108 * h;
  s.thigh = 0.245 * h;
  s.shank = 0.246 * h;
  s.ankle_height = 0.039 * h;
  s.foot_length = 0.152 * h;
  s.foot_width = 0.055 * h;
  s.pelvis_drop = 0.020 * h;
  s.lower_trunk = 0.080 * h;
  // Shoulder joints at 0.818 H (Winter's shoulder height).
  s.upper_trunk = 0.818 * h - (s.ankle_height + s.shank + s.thigh + s.pelvis_drop + s.lower_trunk);
  s.neck_head = 0.117 * h;   // head centre at 0.935 H: midway between chin (0.870) and vertex
  s.neck_length = 0.052 * h;
  s.head_height = 0.130 * h;
  s.head_width = 0.088 * h;  // ~15.5 cm at 1.75 m
  s.head_depth = 0.111 * h;  // ~19.5 cm
  s.shoulder_width = (female ? 0.250 : 0.259) * h;
  s.hip_width = (female ? 0.200 : 0.191) * h;
  s.chest_width = (female ? 0.170 : 0.180) * h;
  s.chest_depth = (female ? 0.125 : 0.130) * h;
  s.waist_width = (female ? 0.150 : 0.160) * h;
  s.waist_depth = (female ? 0.110 : 0.120) * h;
  s.hip_depth = (female ? 0.130 : 0.125) * h;
  s.neck_radius = 0.033 * h;
  // Limb radii include the clothes over them (loose sleeves and trousers).
  s.upper_arm_radius = 0.029 * h;
  s.forearm_radius = 0.023 * h;
  s.thigh_radius = 0.046 * h;
  s.shank_radius = 0.033 * h;
  return s;
}

BodyShape BodyShape::sample(std::mt19937& rng, double min_height, double max_height,
                            double ratio_jitter) {
  if (!(min_height > 0) || !(max_height >= min_height) || !std::isfinite(max_height) ||
      !(ratio_jitter >= 0 && ratio_jitter < 0.2))
    throw Error("body shape", "sample needs 0 < min_height <= max_height and 0 <= ratio_jitter < 0.2");
  std::bernoulli_distribution sex(0.5);
  const bool female = sex(rng);
  std::normal_distribution<double> stature(female ? 1.629 : 1.757, female ? 0.064 : 0.071);
  double h = stature(rng);
  for (int tries = 0; (h < min_height || h > max_height) && tries < 1000; ++tries) h = stature(rng);
  h = std::clamp(h, min_height, max_height);
  BodyShape s = standard(h, female);
  const double j = ratio_jitter;
  s.upper_arm = ratioDraw(rng, s.upper_arm, j);
  s.forearm = ratioDraw(rng, s.forearm, j);
  s.hand = ratioDraw(rng, s.hand, j);
  // Keep the leg + trunk sum equal to the stature: jitter thigh/shank, absorb in the upper trunk.
  s.thigh = ratioDraw(rng, s.thigh, j);
  s.shank = ratioDraw(rng, s.shank, j);
  s.foot_length = ratioDraw(rng, s.foot_length, j);
  s.head_height = ratioDraw(rng, s.head_height, j);
  s.head_width = ratioDraw(rng, s.head_width, j);
  s.head_depth = ratioDraw(rng, s.head_depth, j);
  s.shoulder_width = ratioDraw(rng, s.shoulder_width, j);
  s.hip_width = ratioDraw(rng, s.hip_width, j);
  const double shoulder_height = 0.818 * h, vertex = h;
  s.upper_trunk = shoulder_height - (s.ankle_height + s.shank + s.thigh + s.pelvis_drop + s.lower_trunk);
  s.neck_head = vertex - 0.5 * s.head_height - shoulder_height;
  s.neck_length = s.neck_head - 0.5 * s.head_height;
  // Body mass: one factor for every girth plus a small individual spread.
  const double mass = std::clamp(ratioDraw(rng, 1.0, 0.10), 0.78, 1.35);
  auto girth = [&](double& v) { v = ratioDraw(rng, v * mass, 0.04); };
  girth(s.chest_width);
  girth(s.chest_depth);
  girth(s.waist_width);
  s.waist_width *= mass;  // the waist grows fastest with mass
  girth(s.waist_depth);
  s.waist_depth *= mass;
  girth(s.hip_depth);
  girth(s.neck_radius);
  girth(s.upper_arm_radius);
  girth(s.forearm_radius);
  girth(s.thigh_radius);
  girth(s.shank_radius);
  s.hip_width *= std::sqrt(mass);
  s.shoulder_width = std::max(s.shoulder_width, s.chest_width + 0.02 * h);
  return s;
}

double BodyShape::boneLength(JointSet set, std::size_t bone) const {
  const auto& bones = Skeleton::bones(set);
  if (bone >= bones.size()) return -1.0;
  const BodyShape& s = *this;
  const double sy = 0.5 * shoulderJointSeparation(), hy = 0.5 * hipJointSeparation();
  const Vector3d foot = footOffset(s);
  const auto [a, b] = bones[bone];
  if (set == JointSet::Kinect20) {
    switch (static_cast<K>(b)) {
      case K::Spine: return lower_trunk;
      case K::ShoulderCenter: return upper_trunk;
      case K::Head: return neck_head;
      case K::ShoulderLeft: case K::ShoulderRight: return sy;
      case K::ElbowLeft: case K::ElbowRight: return upper_arm;
      case K::WristLeft: case K::WristRight: return forearm;
      case K::HandLeft: case K::HandRight: return 0.45 * hand;
      case K::HipLeft: case K::HipRight: return std::hypot(hy, pelvis_drop);
      case K::KneeLeft: case K::KneeRight: return thigh;
      case K::AnkleLeft: case K::AnkleRight: return shank;
      case K::FootLeft: case K::FootRight: return foot.norm();
      default: return -1.0;
    }
  }
  (void)a;
  switch (static_cast<N>(b)) {
    case N::Neck: return upper_trunk;
    case N::Head: return neck_head;
    case N::LeftShoulder: case N::RightShoulder: return sy;
    case N::LeftElbow: case N::RightElbow: return upper_arm;
    case N::LeftHand: case N::RightHand: return -1.0;  // elbow-hand crosses the wrist
    case N::LeftKnee: case N::RightKnee: return thigh;
    default: return -1.0;
  }
}

void BodyShape::validate() const {
  const double v[] = {height, upper_arm, forearm, hand, thigh, shank, ankle_height, foot_length,
                      foot_width, pelvis_drop, lower_trunk, upper_trunk, neck_head, neck_length,
                      head_height, head_width, head_depth, shoulder_width, hip_width, chest_width,
                      chest_depth, waist_width, waist_depth, hip_depth, neck_radius,
                      upper_arm_radius, forearm_radius, thigh_radius, shank_radius};
  for (double x : v)
    if (!std::isfinite(x) || x <= 0)
      throw Error("body shape", "every dimension must be finite and positive (got " + std::to_string(x) + ")");
  if (height < 1.0 || height > 2.5)
    throw Error("body shape", "stature " + std::to_string(height) + " m is outside [1.0, 2.5] m");
  if (shoulderJointSeparation() <= 0)
    throw Error("body shape", "shoulder width must exceed twice the upper-arm radius");
}

// ---- clothing --------------------------------------------------------------------------------

Clothing Clothing::sample(std::mt19937& rng) {
  // BGR palettes.
  static const cv::Vec3b garments[] = {
      {30, 30, 30},   {240, 240, 240}, {110, 60, 20},  {150, 100, 40}, {40, 40, 140},
      {60, 120, 60},  {130, 130, 130}, {40, 90, 160},  {170, 150, 120}, {90, 40, 110},
      {20, 160, 220}, {200, 190, 60},  {60, 60, 80},   {120, 160, 200}, {50, 50, 180}};
  static const cv::Vec3b trousers[] = {{120, 70, 30},  {60, 40, 20},  {30, 30, 30},  {100, 100, 100},
                                       {70, 110, 150}, {160, 150, 140}, {50, 70, 60}};
  static const cv::Vec3b skins[] = {{180, 200, 240}, {150, 180, 225}, {120, 150, 200},
                                    {90, 120, 170},  {60, 85, 125},   {45, 60, 90}};
  static const cv::Vec3b hairs[] = {{20, 20, 25}, {30, 45, 70}, {50, 80, 120}, {90, 150, 200},
                                    {140, 150, 160}, {35, 40, 110}};
  auto pick = [&](const cv::Vec3b* list, int n) {
    std::uniform_int_distribution<int> d(0, n - 1);
    return list[d(rng)];
  };
  // The second colour of a pattern lies halfway between the garment's colour and another palette
  // colour: striped and checked clothes mostly combine related tones (two independent palette
  // colours made every pattern a high-contrast one, like black-and-white stripes).
  auto towards = [](cv::Vec3b base, cv::Vec3b other) {
    cv::Vec3b out;
    for (int i = 0; i < 3; ++i) out[i] = static_cast<unsigned char>((base[i] + other[i] + 1) / 2);
    return out;
  };
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Clothing c;
  c.upper.bgr = jitterColour(rng, pick(garments, 15), 18);
  c.lower.bgr = jitterColour(rng, pick(trousers, 7), 12);
  if (u(rng) < 0.3) {
    std::uniform_int_distribution<int> tex(1, 3);
    c.upper.texture = tex(rng);
    c.upper.texture_scale = 0.02 + 0.06 * u(rng);
    c.upper.bgr2 = towards(c.upper.bgr, jitterColour(rng, pick(garments, 15), 18));
  }
  if (u(rng) < 0.1) {
    c.lower.texture = 2;
    c.lower.texture_scale = 0.03 + 0.03 * u(rng);
    c.lower.bgr2 = towards(c.lower.bgr, jitterColour(rng, pick(trousers, 7), 12));
  }
  // Very dark fabrics reflect little near infrared.
  for (Material* m : {&c.upper, &c.lower}) {
    const int lum = (m->bgr[0] + m->bgr[1] + m->bgr[2]) / 3;
    m->ir_reflectivity = lum < 40 ? 0.35 + 0.01 * lum : 0.9;
  }
  c.skin.bgr = jitterColour(rng, pick(skins, 6), 8);
  c.hair.bgr = jitterColour(rng, pick(hairs, 6), 8);
  c.hair.texture = 3;
  c.hair.texture_scale = 0.01;
  c.hair.bgr2 = jitterColour(rng, c.hair.bgr, 15);
  c.hair.ir_reflectivity = 0.5;
  c.shoes.bgr = jitterColour(rng, u(rng) < 0.7 ? cv::Vec3b(25, 25, 30) : cv::Vec3b(200, 200, 200), 10);
  c.shoes.ir_reflectivity = 0.6;
  c.long_sleeves = u(rng) < 0.7;
  c.long_legs = u(rng) < 0.9;
  const double hs = u(rng);
  c.hair_style = hs < 0.6 ? 0 : (hs < 0.93 ? 1 : 2);
  return c;
}

// ---- pose & kinematics -----------------------------------------------------------------------

BodyPose::BodyPose() { rotation.fill(Quaterniond::Identity()); }

void BodyPose::validate() const {
  if (!position.allFinite() || !std::isfinite(heading) || !std::isfinite(pelvis_offset))
    throw Error("body pose", "position, heading and pelvis offset must be finite");
  for (std::size_t i = 0; i < kBodyJointCount; ++i) {
    const double n = rotation[i].coeffs().squaredNorm();
    if (!rotation[i].coeffs().allFinite() || !(n > 1e-12))
      throw Error("body pose", std::string("rotation of ") + kNames[i] + " is not a finite non-zero quaternion");
  }
}

BodyFrames forwardKinematics(const BodyShape& s, const BodyPose& pose) {
  pose.validate();
  BodyFrames f;
  const auto off = restOffsets(s);
  const Matrix3d yaw = Eigen::AngleAxisd(pose.heading, Vector3d::UnitZ()).toRotationMatrix();
  for (std::size_t i = 0; i < kBodyJointCount; ++i) {
    const Matrix3d local = pose.rotation[i].normalized().toRotationMatrix();
    const int p = kParent[i];
    if (p < 0) {
      f.rotation[i] = yaw * local;
      f.origin[i] = Vector3d(pose.position.x(), pose.position.y(),
                             s.hipCentreHeight() + pose.pelvis_offset);
    } else {
      f.origin[i] = f.origin[p] + f.rotation[p] * off[i];
      f.rotation[i] = f.rotation[p] * local;
    }
  }
  f.hip_centre = f.origin[idx(J::Pelvis)];
  f.spine = f.origin[idx(J::Thorax)];
  f.shoulder_centre = f.origin[idx(J::Neck)];
  f.head = f.origin[idx(J::Neck)] + f.rotation[idx(J::Neck)] * headOffset(s);
  f.hand_left = f.origin[idx(J::WristLeft)] + f.rotation[idx(J::WristLeft)] * handOffset(s);
  f.hand_right = f.origin[idx(J::WristRight)] + f.rotation[idx(J::WristRight)] * handOffset(s);
  f.foot_left = f.origin[idx(J::AnkleLeft)] + f.rotation[idx(J::AnkleLeft)] * footOffset(s);
  f.foot_right = f.origin[idx(J::AnkleRight)] + f.rotation[idx(J::AnkleRight)] * footOffset(s);
  return f;
}

Skeleton bodySkeleton(const BodyShape& s, const BodyPose& pose, JointSet set, int person_id) {
  const BodyFrames f = forwardKinematics(s, pose);
  const auto off = restOffsets(s);
  const Vector3d fwd = Vector3d::UnitX(), up = Vector3d::UnitZ();
  // Orientation of a link: segment rotation times the rest link frame of the bone direction.
  auto orient = [&](J seg, const Vector3d& rest_dir) {
    const bool forwardish = std::abs(rest_dir.normalized().x()) > 0.7;
    return toQuat(f.rotation[idx(seg)] * linkFrame(rest_dir, forwardish ? up : fwd));
  };
  auto put = [](Skeleton& sk, std::size_t i, const Vector3d& p, const Quaterniond& q) {
    sk[i].position = p;
    sk[i].state = JointState::Tracked;
    sk[i].orientation = q;
  };
  const Vector3d down(0, 0, -1);
  const Quaterniond q_pelvis = orient(J::Pelvis, up);
  const Quaterniond q_spine = orient(J::Lumbar, up);
  const Quaterniond q_shc = orient(J::Thorax, up);
  const Quaterniond q_head = orient(J::Neck, up);
  const Quaterniond q_shl = orient(J::Thorax, off[idx(J::ShoulderLeft)] - off[idx(J::Neck)]);
  const Quaterniond q_shr = orient(J::Thorax, off[idx(J::ShoulderRight)] - off[idx(J::Neck)]);
  const Quaterniond q_hipl = orient(J::Pelvis, off[idx(J::HipLeft)]);
  const Quaterniond q_hipr = orient(J::Pelvis, off[idx(J::HipRight)]);
  auto seg = [&](J j) { return orient(j, down); };
  const Vector3d foot_dir = footOffset(s);
  const Vector3d& shl = f.origin[idx(J::ShoulderLeft)];
  const Vector3d& shr = f.origin[idx(J::ShoulderRight)];
  const Vector3d& el = f.origin[idx(J::ElbowLeft)];
  const Vector3d& er = f.origin[idx(J::ElbowRight)];
  const Vector3d& hl = f.origin[idx(J::HipLeft)];
  const Vector3d& hr = f.origin[idx(J::HipRight)];
  const Vector3d& kl = f.origin[idx(J::KneeLeft)];
  const Vector3d& kr = f.origin[idx(J::KneeRight)];

  Skeleton sk(set);
  sk.person_id = person_id;
  sk.frame_id = "world";
  if (set == JointSet::Kinect20) {
    auto k = [](K j) { return static_cast<std::size_t>(j); };
    put(sk, k(K::HipCenter), f.hip_centre, q_pelvis);
    put(sk, k(K::Spine), f.spine, q_spine);
    put(sk, k(K::ShoulderCenter), f.shoulder_centre, q_shc);
    put(sk, k(K::Head), f.head, q_head);
    put(sk, k(K::ShoulderLeft), shl, q_shl);
    put(sk, k(K::ElbowLeft), el, seg(J::ShoulderLeft));
    put(sk, k(K::WristLeft), f.origin[idx(J::WristLeft)], seg(J::ElbowLeft));
    put(sk, k(K::HandLeft), f.hand_left, seg(J::WristLeft));
    put(sk, k(K::ShoulderRight), shr, q_shr);
    put(sk, k(K::ElbowRight), er, seg(J::ShoulderRight));
    put(sk, k(K::WristRight), f.origin[idx(J::WristRight)], seg(J::ElbowRight));
    put(sk, k(K::HandRight), f.hand_right, seg(J::WristRight));
    put(sk, k(K::HipLeft), hl, q_hipl);
    put(sk, k(K::KneeLeft), kl, seg(J::HipLeft));
    put(sk, k(K::AnkleLeft), f.origin[idx(J::AnkleLeft)], seg(J::KneeLeft));
    put(sk, k(K::FootLeft), f.foot_left, orient(J::AnkleLeft, foot_dir));
    put(sk, k(K::HipRight), hr, q_hipr);
    put(sk, k(K::KneeRight), kr, seg(J::HipRight));
    put(sk, k(K::AnkleRight), f.origin[idx(J::AnkleRight)], seg(J::KneeRight));
    put(sk, k(K::FootRight), f.foot_right, orient(J::AnkleRight, foot_dir));
  } else {
    // NiTE names the same points: torso = Kinect spine, neck = shoulder centre, hands and feet
    // the Kinect hand and foot joints (docs/conventions.md).
    auto n = [](N j) { return static_cast<std::size_t>(j); };
    put(sk, n(N::Head), f.head, q_head);
    put(sk, n(N::Neck), f.shoulder_centre, q_shc);
    put(sk, n(N::Torso), f.spine, q_spine);
    put(sk, n(N::LeftShoulder), shl, q_shl);
    put(sk, n(N::LeftElbow), el, seg(J::ShoulderLeft));
    put(sk, n(N::LeftHand), f.hand_left, seg(J::WristLeft));
    put(sk, n(N::RightShoulder), shr, q_shr);
    put(sk, n(N::RightElbow), er, seg(J::ShoulderRight));
    put(sk, n(N::RightHand), f.hand_right, seg(J::WristRight));
    put(sk, n(N::LeftHip), hl, q_hipl);
    put(sk, n(N::LeftKnee), kl, seg(J::HipLeft));
    put(sk, n(N::LeftFoot), f.foot_left, orient(J::AnkleLeft, foot_dir));
    put(sk, n(N::RightHip), hr, q_hipr);
    put(sk, n(N::RightKnee), kr, seg(J::HipRight));
    put(sk, n(N::RightFoot), f.foot_right, orient(J::AnkleRight, foot_dir));
  }
  return sk;
}

// ---- primitives ------------------------------------------------------------------------------

namespace {
constexpr double kGarmentDepth = 0.015;  // m added front and back of the trunk by the clothes
constexpr double kGarmentSide = 0.010;   // m added at each side
}  // namespace

void appendBodyPrimitives(const BodyShape& s, const Clothing& c, const BodyPose& pose, int person_id,
                          std::vector<Primitive>& out) {
  const BodyFrames f = forwardKinematics(s, pose);
  const double H = s.height;
  auto R = [&](J j) -> const Matrix3d& { return f.rotation[idx(j)]; };
  auto O = [&](J j) -> const Vector3d& { return f.origin[idx(j)]; };
  auto at = [&](J j, const Vector3d& local) { return Vector3d(O(j) + R(j) * local); };
  auto ellipsoid = [&](BodyPart part, const Material& m, J j, const Vector3d& centre,
                       const Vector3d& radii) {
    Primitive p;
    p.kind = Primitive::Kind::Ellipsoid;
    p.ellipsoid.centre = at(j, centre);
    p.ellipsoid.rotation = R(j);
    p.ellipsoid.radii = radii;
    p.material = m;
    p.person = person_id;
    p.part = part;
    out.push_back(p);
  };
  auto capsule = [&](BodyPart part, const Material& m, const Vector3d& a, const Vector3d& b,
                     double r) {
    Primitive p;
    p.kind = Primitive::Kind::Capsule;
    p.capsule.a = a;
    p.capsule.b = b;
    p.capsule.radius = r;
    p.material = m;
    p.person = person_id;
    p.part = part;
    out.push_back(p);
  };

  // Trunk. The girths are the body's; the garments over it add their thickness and ease (a shirt
  // or sweater and the loose fit of trousers, about 1.5 cm front and back, 1 cm at the sides), as
  // the limb radii already do.
  const Vector3d ease(2 * kGarmentDepth, 2 * kGarmentSide, 0);
  ellipsoid(BodyPart::Pelvis, c.lower, J::Pelvis, Vector3d(-0.005 * H, 0, -s.pelvis_drop),
            0.5 * (Vector3d(s.hip_depth, s.hip_width, 0.15 * H) + ease));
  ellipsoid(BodyPart::Torso, c.upper, J::Lumbar, Vector3d(0, 0, 0.075 * H),
            0.5 * (Vector3d(s.waist_depth, s.waist_width, 0.21 * H) + ease));
  const double chest_half_height = 0.5 * (s.upper_trunk + 0.03 * H);
  ellipsoid(BodyPart::Torso, c.upper, J::Thorax,
            Vector3d(0, 0, s.upper_trunk + 0.02 * H - chest_half_height),
            Vector3d(0.5 * s.chest_depth + kGarmentDepth, 0.5 * s.chest_width + kGarmentSide, chest_half_height));
  {  // shoulder girdle: a capsule between the shoulder joints, a little below them
    const double drop = 0.012 * H;
    capsule(BodyPart::Torso, c.upper,
            at(J::Thorax, restOffsets(s)[idx(J::ShoulderLeft)] + Vector3d(-0.005 * H, 0, -drop)),
            at(J::Thorax, restOffsets(s)[idx(J::ShoulderRight)] + Vector3d(-0.005 * H, 0, -drop)),
            s.upper_arm_radius * 1.05);
  }
  // Neck and head.
  capsule(BodyPart::Neck, c.skin, O(J::Neck), at(J::Neck, Vector3d(0, 0, s.neck_length + 0.02 * H)),
          s.neck_radius);
  const Vector3d head_radii(0.5 * s.head_depth, 0.5 * s.head_width, 0.5 * s.head_height);
  Material face = c.skin;
  if (c.face) {
    face.texture = 4;
    face.face = faceFeatures(s);
    face.bgr2 = c.hair.bgr;  // brows and eyes dark as the hair (irises a little darker, render.cpp)
  }
  ellipsoid(BodyPart::Head, face, J::Neck, Vector3d(0.005 * H, 0, s.neck_head), head_radii);
  if (c.hair_style == 1) {  // long: falls down the back of the head
    ellipsoid(BodyPart::Head, c.hair, J::Neck, Vector3d(-0.012 * H, 0, s.neck_head - 0.02 * H),
              Vector3d(head_radii.x() * 1.02, head_radii.y() * 1.12, head_radii.z() * 1.12));
  } else {
    // Short hair (or a bald scalp: skin coloured): a cap shifted up and back, about 1 cm thick on
    // the top and over the temples (short hair stands 1-2 cm off the scalp; the vertex of the
    // stature is measured through compressed hair, so the top stays within 1 cm of it).
    ellipsoid(BodyPart::Head, c.hair_style == 2 ? c.skin : c.hair, J::Neck,
              Vector3d(-0.008 * H, 0, s.neck_head + 0.005 * H),
              Vector3d(head_radii.x() * 1.04, head_radii.y() * 1.10, head_radii.z() * 1.0));
  }
  // Arms.
  const Material& forearm_mat = c.long_sleeves ? c.upper : c.skin;
  const Vector3d hand_centre(0, 0, -0.5 * s.hand);
  const Vector3d hand_radii(0.024 * H, 0.010 * H, 0.5 * s.hand);
  capsule(BodyPart::UpperArmLeft, c.upper, O(J::ShoulderLeft), O(J::ElbowLeft), s.upper_arm_radius);
  capsule(BodyPart::ForearmLeft, forearm_mat, O(J::ElbowLeft), O(J::WristLeft), s.forearm_radius);
  ellipsoid(BodyPart::HandLeft, c.skin, J::WristLeft, hand_centre, hand_radii);
  capsule(BodyPart::UpperArmRight, c.upper, O(J::ShoulderRight), O(J::ElbowRight), s.upper_arm_radius);
  capsule(BodyPart::ForearmRight, forearm_mat, O(J::ElbowRight), O(J::WristRight), s.forearm_radius);
  ellipsoid(BodyPart::HandRight, c.skin, J::WristRight, hand_centre, hand_radii);
  // Legs and shoes.
  const Material& shin_mat = c.long_legs ? c.lower : c.skin;
  Vector3d shoe_c, shoe_h;
  shoeBox(s, shoe_c, shoe_h);
  auto shoe = [&](BodyPart part, J ankle) {
    Primitive p;
    p.kind = Primitive::Kind::Box;
    p.box.centre = at(ankle, shoe_c);
    p.box.rotation = R(ankle);
    p.box.half = shoe_h;
    p.material = c.shoes;
    p.person = person_id;
    p.part = part;
    out.push_back(p);
  };
  capsule(BodyPart::ThighLeft, c.lower, O(J::HipLeft), O(J::KneeLeft), s.thigh_radius);
  capsule(BodyPart::ShinLeft, shin_mat, O(J::KneeLeft), O(J::AnkleLeft), s.shank_radius);
  shoe(BodyPart::FootLeft, J::AnkleLeft);
  capsule(BodyPart::ThighRight, c.lower, O(J::HipRight), O(J::KneeRight), s.thigh_radius);
  capsule(BodyPart::ShinRight, shin_mat, O(J::KneeRight), O(J::AnkleRight), s.shank_radius);
  shoe(BodyPart::FootRight, J::AnkleRight);
}

std::array<float, 6> faceFeatures(const BodyShape& shape) {
  // A hash of the dimensions seeds the draws (no random state of the world is consumed).
  std::uint64_t h = 0x9e3779b97f4a7c15ull;
  for (double d : {shape.height, shape.upper_arm, shape.thigh, shape.head_width, shape.head_depth, shape.shoulder_width,
                   shape.hip_width, shape.chest_width}) {
    std::uint64_t bits;
    std::memcpy(&bits, &d, sizeof bits);
    h ^= bits + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
  }
  std::mt19937 rng(static_cast<std::uint32_t>(h ^ (h >> 32)));
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  const Material defaults;
  std::array<float, 6> f = defaults.face;
  const float spread[6] = {0.03f, 0.03f, 0.02f, 0.02f, 0.03f, 0.05f};
  for (int i = 0; i < 6; ++i) f[std::size_t(i)] += spread[i] * u(rng);
  return f;
}

std::vector<Primitive> bodyPrimitives(const BodyShape& shape, const Clothing& clothing,
                                      const BodyPose& pose, int person_id) {
  std::vector<Primitive> out;
  out.reserve(kBodyPrimitiveCount);
  appendBodyPrimitives(shape, clothing, pose, person_id, out);
  return out;
}

std::array<double, 2> soleHeights(const BodyShape& s, const BodyPose& pose) {
  const BodyFrames f = forwardKinematics(s, pose);
  Vector3d c, h;
  shoeBox(s, c, h);
  std::array<double, 2> out{};
  const J ankles[2] = {J::AnkleLeft, J::AnkleRight};
  for (int k = 0; k < 2; ++k) {
    const Matrix3d& r = f.rotation[idx(ankles[k])];
    const Vector3d centre = f.origin[idx(ankles[k])] + r * c;
    // Lowest corner: centre z minus the sum of |r_zi| * half_i.
    out[k] = centre.z() - (std::abs(r(2, 0)) * h.x() + std::abs(r(2, 1)) * h.y() + std::abs(r(2, 2)) * h.z());
  }
  return out;
}

double distanceToPrimitive(const Primitive& p, const Vector3d& x) {
  switch (p.kind) {
    case Primitive::Kind::Capsule: {
      const Vector3d ab = p.capsule.b - p.capsule.a;
      const double len2 = ab.squaredNorm();
      const double t = len2 > 0 ? std::clamp((x - p.capsule.a).dot(ab) / len2, 0.0, 1.0) : 0.0;
      return std::max(0.0, (x - (p.capsule.a + t * ab)).norm() - p.capsule.radius);
    }
    case Primitive::Kind::Ellipsoid: {
      const Ellipsoid& e = p.ellipsoid;
      const Vector3d local = e.rotation.transpose() * (x - e.centre);
      const Vector3d q = local.cwiseQuotient(e.radii);
      const double n = q.norm();
      if (n <= 1.0) return 0.0;
      // Distance to the radial projection onto the surface: an upper bound of the true distance.
      return (local - local / n).norm();
    }
    case Primitive::Kind::Box: {
      const Vector3d local = p.box.rotation.transpose() * (x - p.box.centre);
      const Vector3d d = (local.cwiseAbs() - p.box.half).cwiseMax(0.0);
      return d.norm();
    }
  }
  return 0.0;
}

}  // namespace rgbd_people::sim
