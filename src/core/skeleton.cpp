#include "rgbd_people/core/skeleton.h"

#include <stdexcept>

namespace rgbd_people {

namespace {

using K = KinectJoint;
using N = NiteJoint;
constexpr int k(K j) { return static_cast<int>(j); }
constexpr int n(N j) { return static_cast<int>(j); }

const std::vector<std::string>& names(JointSet set) {
  static const std::vector<std::string> kinect = {
      "HipCenter",     "Spine",      "ShoulderCenter", "Head",      "ShoulderLeft", "ElbowLeft", "WristLeft",
      "HandLeft",      "ShoulderRight", "ElbowRight",  "WristRight", "HandRight",   "HipLeft",   "KneeLeft",
      "AnkleLeft",     "FootLeft",   "HipRight",       "KneeRight", "AnkleRight",   "FootRight"};
  static const std::vector<std::string> nite = {
      "Head",      "Neck",     "Torso",    "LeftShoulder", "LeftElbow", "LeftHand",  "RightShoulder", "RightElbow",
      "RightHand", "LeftHip",  "LeftKnee", "LeftFoot",     "RightHip",  "RightKnee", "RightFoot"};
  return set == JointSet::Kinect20 ? kinect : nite;
}

// Kinect20 index -> Nite15 index (-1: none). Documented in docs/conventions.md.
const std::vector<int>& kinectToNite() {
  static const std::vector<int> m = {
      -1,                  n(N::Torso),         n(N::Neck),       n(N::Head),         n(N::LeftShoulder),
      n(N::LeftElbow),     -1,                  n(N::LeftHand),   n(N::RightShoulder), n(N::RightElbow),
      -1,                  n(N::RightHand),     n(N::LeftHip),    n(N::LeftKnee),     -1,
      n(N::LeftFoot),      n(N::RightHip),      n(N::RightKnee),  -1,                 n(N::RightFoot)};
  return m;
}

const std::vector<int>& niteToKinect() {
  static const std::vector<int> m = [] {
    std::vector<int> r(15, -1);
    const auto& f = kinectToNite();
    for (int i = 0; i < static_cast<int>(f.size()); ++i)
      if (f[i] >= 0) r[f[i]] = i;
    return r;
  }();
  return m;
}

JointState atMostInferred(JointState s) { return s == JointState::Tracked ? JointState::Inferred : s; }
JointState weaker(JointState a, JointState b) { return static_cast<int>(a) < static_cast<int>(b) ? a : b; }

}  // namespace

Skeleton::Skeleton(JointSet set) : set_(set), joints_(jointCount(set)) {}

Joint& Skeleton::operator[](KinectJoint j) {
  if (set_ != JointSet::Kinect20) throw std::logic_error("Kinect joint name used on a NiTE skeleton");
  return joints_.at(k(j));
}
const Joint& Skeleton::operator[](KinectJoint j) const { return const_cast<Skeleton&>(*this)[j]; }
Joint& Skeleton::operator[](NiteJoint j) {
  if (set_ != JointSet::Nite15) throw std::logic_error("NiTE joint name used on a Kinect skeleton");
  return joints_.at(n(j));
}
const Joint& Skeleton::operator[](NiteJoint j) const { return const_cast<Skeleton&>(*this)[j]; }

std::size_t Skeleton::trackedCount() const {
  std::size_t c = 0;
  for (const Joint& j : joints_) c += j.state == JointState::Tracked;
  return c;
}

bool Skeleton::finite() const {
  for (const Joint& j : joints_)
    if (!j.position.allFinite()) return false;
  return true;
}

Skeleton Skeleton::toJointSet(JointSet target) const {
  if (target == set_) return *this;
  Skeleton out(target);
  out.person_id = person_id;
  out.stamp = stamp;
  out.frame_id = frame_id;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const int src = correspondingJoint(target, static_cast<int>(i), set_);
    if (src >= 0) out.joints_[i] = joints_[src];
  }
  if (target == JointSet::Kinect20) {
    const Joint& lh = (*this)[N::LeftHip];
    const Joint& rh = (*this)[N::RightHip];
    Joint& hc = out[K::HipCenter];
    hc.position = 0.5 * (lh.position + rh.position);
    hc.state = atMostInferred(weaker(lh.state, rh.state));
    hc.orientation = (*this)[N::Torso].orientation;
    const std::pair<K, N> filled[] = {{K::WristLeft, N::LeftHand},
                                      {K::WristRight, N::RightHand},
                                      {K::AnkleLeft, N::LeftFoot},
                                      {K::AnkleRight, N::RightFoot}};
    for (const auto& [kj, nj] : filled) {
      out[kj] = (*this)[nj];
      out[kj].state = atMostInferred(out[kj].state);
    }
  }
  return out;
}

const std::string& Skeleton::jointName(JointSet set, std::size_t joint) { return names(set).at(joint); }

int Skeleton::jointIndex(JointSet set, const std::string& name) {
  const auto& v = names(set);
  for (std::size_t i = 0; i < v.size(); ++i)
    if (v[i] == name) return static_cast<int>(i);
  return -1;
}

const std::vector<std::pair<int, int>>& Skeleton::bones(JointSet set) {
  static const std::vector<std::pair<int, int>> kinect = {
      {k(K::HipCenter), k(K::Spine)},          {k(K::Spine), k(K::ShoulderCenter)},
      {k(K::ShoulderCenter), k(K::Head)},      {k(K::ShoulderCenter), k(K::ShoulderLeft)},
      {k(K::ShoulderLeft), k(K::ElbowLeft)},   {k(K::ElbowLeft), k(K::WristLeft)},
      {k(K::WristLeft), k(K::HandLeft)},       {k(K::ShoulderCenter), k(K::ShoulderRight)},
      {k(K::ShoulderRight), k(K::ElbowRight)}, {k(K::ElbowRight), k(K::WristRight)},
      {k(K::WristRight), k(K::HandRight)},     {k(K::HipCenter), k(K::HipLeft)},
      {k(K::HipLeft), k(K::KneeLeft)},         {k(K::KneeLeft), k(K::AnkleLeft)},
      {k(K::AnkleLeft), k(K::FootLeft)},       {k(K::HipCenter), k(K::HipRight)},
      {k(K::HipRight), k(K::KneeRight)},       {k(K::KneeRight), k(K::AnkleRight)},
      {k(K::AnkleRight), k(K::FootRight)}};
  static const std::vector<std::pair<int, int>> nite = {
      {n(N::Torso), n(N::Neck)},               {n(N::Neck), n(N::Head)},
      {n(N::Neck), n(N::LeftShoulder)},        {n(N::LeftShoulder), n(N::LeftElbow)},
      {n(N::LeftElbow), n(N::LeftHand)},       {n(N::Neck), n(N::RightShoulder)},
      {n(N::RightShoulder), n(N::RightElbow)}, {n(N::RightElbow), n(N::RightHand)},
      {n(N::Torso), n(N::LeftHip)},            {n(N::LeftHip), n(N::LeftKnee)},
      {n(N::LeftKnee), n(N::LeftFoot)},        {n(N::Torso), n(N::RightHip)},
      {n(N::RightHip), n(N::RightKnee)},       {n(N::RightKnee), n(N::RightFoot)}};
  return set == JointSet::Kinect20 ? kinect : nite;
}

const std::vector<std::pair<int, int>>& Skeleton::symmetricPairs(JointSet set) {
  static const std::vector<std::pair<int, int>> kinect = {
      {k(K::ShoulderLeft), k(K::ShoulderRight)}, {k(K::ElbowLeft), k(K::ElbowRight)},
      {k(K::WristLeft), k(K::WristRight)},       {k(K::HandLeft), k(K::HandRight)},
      {k(K::HipLeft), k(K::HipRight)},           {k(K::KneeLeft), k(K::KneeRight)},
      {k(K::AnkleLeft), k(K::AnkleRight)},       {k(K::FootLeft), k(K::FootRight)}};
  static const std::vector<std::pair<int, int>> nite = {
      {n(N::LeftShoulder), n(N::RightShoulder)}, {n(N::LeftElbow), n(N::RightElbow)},
      {n(N::LeftHand), n(N::RightHand)},         {n(N::LeftHip), n(N::RightHip)},
      {n(N::LeftKnee), n(N::RightKnee)},         {n(N::LeftFoot), n(N::RightFoot)}};
  return set == JointSet::Kinect20 ? kinect : nite;
}

int Skeleton::mirrorJoint(JointSet set, int joint) {
  for (const auto& [l, r] : symmetricPairs(set)) {
    if (joint == l) return r;
    if (joint == r) return l;
  }
  return joint;
}

int correspondingJoint(JointSet from, int joint, JointSet to) {
  if (joint < 0 || joint >= static_cast<int>(Skeleton::jointCount(from))) return -1;
  if (from == to) return joint;
  return from == JointSet::Kinect20 ? kinectToNite()[joint] : niteToKinect()[joint];
}

const char* toString(JointSet set) { return set == JointSet::Kinect20 ? "kinect20" : "nite15"; }

const char* toString(JointState state) {
  switch (state) {
    case JointState::NotTracked: return "not_tracked";
    case JointState::Inferred: return "inferred";
    case JointState::Tracked: return "tracked";
  }
  return "unknown";
}

}  // namespace rgbd_people
