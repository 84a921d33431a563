// Skeleton-based Person Signature helpers (thesis 4.1.2-4.1.6): joint keypoints with the eq. 4.1
// radius, the No-Hands-and-Feet joint subset, the All Joints substitution and the frame filter.
#include "rgbd_people/reid/signature.h"

#include <cmath>
#include <string>

#include <opencv2/imgproc.hpp>

#include "rgbd_people/core/error.h"
#include "rgbd_people/reid/options.h"

namespace rgbd_people::reid {

const char* toString(Metric metric) {
  switch (metric) {
    case Metric::L2: return "l2";
    case Metric::Hamming: return "hamming";
    case Metric::Bhattacharyya: return "bhattacharyya";
    case Metric::KeypointRatio: return "keypoint-ratio";
  }
  return "?";
}

double keypointRadiusPx(double focal_px, double radius_m, double depth_m) {
  if (!(focal_px > 0) || !std::isfinite(focal_px)) throw Error("reid", "focal length must be > 0");
  if (!(radius_m > 0) || !std::isfinite(radius_m)) throw Error("reid", "radius_m must be > 0");
  if (!(depth_m > 0) || !std::isfinite(depth_m)) throw Error("reid", "depth of the target must be > 0");
  return focal_px * radius_m / depth_m;
}

int rootJoint(JointSet set) {
  return set == JointSet::Kinect20 ? int(KinectJoint::HipCenter) : int(NiteJoint::Torso);
}

std::vector<JointKeypoint> jointKeypoints(const PersonView& view, const ReidOptions& options) {
  const Intrinsics& K = view.frame.color_intrinsics;
  if (!(K.fx > 0) || !(K.fy > 0) || K.width <= 0 || K.height <= 0)
    throw Error(view.frame.source.empty() ? "reid" : view.frame.source, "person view has no colour intrinsics");
  const Skeleton& sk = view.skeleton;
  const double f = 0.5 * (K.fx + K.fy);
  const double root_z = sk[std::size_t(rootJoint(sk.jointSet()))].position.z();
  std::vector<JointKeypoint> out(sk.size());
  for (std::size_t i = 0; i < sk.size(); ++i) {
    const Eigen::Vector3d& p = sk[i].position;
    if (!p.allFinite() || !(p.z() > 0)) continue;
    const double z = options.radius_depth == RadiusDepth::Joint ? p.z() : root_z;
    if (!(z > 0) || !std::isfinite(z)) continue;
    const Eigen::Vector2d uv = K.project(p);
    if (!uv.allFinite() || uv.x() < 0 || uv.y() < 0 || uv.x() > K.width - 1 || uv.y() > K.height - 1) continue;
    out[i].pixel = cv::Point2f(float(uv.x()), float(uv.y()));
    out[i].radius_px = float(f * options.radius_m / z);
    out[i].valid = true;
  }
  return out;
}

bool facesAway(const Skeleton& sk) {
  const bool kinect = sk.jointSet() == JointSet::Kinect20;
  const Eigen::Vector3d& root = sk[std::size_t(rootJoint(sk.jointSet()))].position;
  const Eigen::Vector3d up =
      kinect ? Eigen::Vector3d(sk[KinectJoint::ShoulderCenter].position - sk[KinectJoint::HipCenter].position)
             : Eigen::Vector3d(sk[NiteJoint::Neck].position - sk[NiteJoint::Torso].position);
  const Eigen::Vector3d left =
      kinect ? Eigen::Vector3d(sk[KinectJoint::ShoulderLeft].position - sk[KinectJoint::ShoulderRight].position +
                               sk[KinectJoint::HipLeft].position - sk[KinectJoint::HipRight].position)
             : Eigen::Vector3d(sk[NiteJoint::LeftShoulder].position - sk[NiteJoint::RightShoulder].position +
                               sk[NiteJoint::LeftHip].position - sk[NiteJoint::RightHip].position);
  const Eigen::Vector3d front = left.cross(up);
  if (!front.allFinite() || !root.allFinite() || !(front.norm() > 1e-9)) return false;
  return front.dot(-root) < 0;
}

Skeleton viewerSides(const Skeleton& sk) {
  if (!facesAway(sk)) return sk;
  Skeleton out = sk;
  for (std::size_t j = 0; j < sk.size(); ++j) {
    const Joint& src = sk[std::size_t(Skeleton::mirrorJoint(sk.jointSet(), int(j)))];
    out[j].position = src.position;
    out[j].state = src.state;
    out[j].orientation.reset();
  }
  return out;
}

std::vector<int> signatureJoints(JointSet set, bool no_hands_feet) {
  std::vector<int> joints;
  for (int i = 0; i < int(Skeleton::jointCount(set)); ++i) {
    if (no_hands_feet) {
      if (set == JointSet::Kinect20) {
        const auto j = KinectJoint(i);
        if (j == KinectJoint::WristLeft || j == KinectJoint::HandLeft || j == KinectJoint::WristRight ||
            j == KinectJoint::HandRight || j == KinectJoint::AnkleLeft || j == KinectJoint::FootLeft ||
            j == KinectJoint::AnkleRight || j == KinectJoint::FootRight)
          continue;
      } else {
        const auto j = NiteJoint(i);
        if (j == NiteJoint::LeftHand || j == NiteJoint::RightHand || j == NiteJoint::LeftFoot ||
            j == NiteJoint::RightFoot)
          continue;
      }
    }
    joints.push_back(i);
  }
  return joints;
}

Signature allJointsSubstitution(const Signature& s) {
  if (!s.per_joint) return s;
  if (s.state.size() != std::size_t(s.rows.rows) || s.valid.size() != std::size_t(s.rows.rows))
    throw Error("reid", "signature of " + s.method + ": states, validity and rows disagree");
  Signature out = s;
  out.rows = s.rows.clone();
  for (int i = 0; i < s.rows.rows; ++i) {
    if (s.state[std::size_t(i)] == JointState::Tracked) continue;
    const int m = Skeleton::mirrorJoint(s.set, i);
    if (m == i || m < 0 || m >= s.rows.rows) continue;
    if (s.state[std::size_t(m)] != JointState::Tracked || !s.valid[std::size_t(m)]) continue;
    s.rows.row(m).copyTo(out.rows.row(i));
    out.valid[std::size_t(i)] = 1;
    out.state[std::size_t(i)] = JointState::Tracked;
  }
  return out;
}

bool usableView(const PersonView& view, const ReidOptions& options, std::string* why) {
  auto fail = [&](const std::string& reason) {
    if (why) *why = reason;
    return false;
  };
  const Skeleton& sk = view.skeleton;
  if (!sk.finite()) return fail("skeleton has non-finite joints");
  if (int(sk.trackedCount()) < options.min_tracked_joints)
    return fail(std::to_string(sk.trackedCount()) + " tracked joints, fewer than min_tracked_joints");
  const Eigen::Vector3d& root = sk[std::size_t(rootJoint(sk.jointSet()))].position;
  if (!(root.z() > 0)) return fail("root joint is not in front of the camera");
  if (root.norm() > options.max_range) return fail("person farther than max_range");
  if (view.mask.empty()) return fail("no person mask");
  if (view.mask.type() != CV_8UC1) return fail("person mask is not 8-bit single-channel");
  cv::Rect bbox = cv::boundingRect(view.mask);
  if (bbox.area() == 0) return fail("person mask is empty");
  if (bbox.x < options.border_margin || bbox.x + bbox.width > view.mask.cols - options.border_margin)
    return fail("person cut by the left or right image border");
  return true;
}

}  // namespace rgbd_people::reid
