// Skeleton descriptors (thesis 5.3.1) and the project's "body" clip descriptor. docs/actions.md.
#include "rgbd_people/action/skeleton_descriptor.h"

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>

#include "rgbd_people/core/error.h"

namespace rgbd_people::action {
namespace {

using K = KinectJoint;
int ki(K j) { return static_cast<int>(j); }

Eigen::Vector3d pos(const Skeleton& s, int j) { return s[static_cast<std::size_t>(j)].position; }

void checkFrames(const std::vector<Skeleton>& frames, const std::string& source) {
  if (frames.empty()) throw Error(source, "clip has no skeleton frames");
  const JointSet set = frames.front().jointSet();
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (frames[i].jointSet() != set) throw Error(source, "frame " + std::to_string(i) + ": mixed joint sets");
    if (!frames[i].finite()) throw Error(source, "frame " + std::to_string(i) + ": non-finite joint position");
  }
}

/// Body frame of one skeleton as the columns (right, down, forward) in the skeleton's coordinates.
/// right = the person's left hip -> right hip (and shoulders) made orthogonal to the spine direction.
Eigen::Matrix3d bodyAxes(const Skeleton& k20) {
  Eigen::Vector3d down = pos(k20, ki(K::HipCenter)) - pos(k20, ki(K::ShoulderCenter));
  if (down.norm() < 1e-9) down = Eigen::Vector3d(0, 1, 0);
  down.normalize();
  Eigen::Vector3d right = (pos(k20, ki(K::HipRight)) - pos(k20, ki(K::HipLeft))) +
                          (pos(k20, ki(K::ShoulderRight)) - pos(k20, ki(K::ShoulderLeft)));
  right -= right.dot(down) * down;
  if (right.norm() < 1e-9) right = down.unitOrthogonal();
  right.normalize();
  const Eigen::Vector3d forward = right.cross(down);
  Eigen::Matrix3d axes;
  axes.col(0) = right;
  axes.col(1) = down;
  axes.col(2) = forward;
  return axes;
}

Eigen::Quaterniond canonical(Eigen::Quaterniond q) {
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  return q;
}

// Joint angles per frame in the body descriptor (see bodyClipDescriptor).
constexpr int kBodyAngles = 9;

// Joints whose pairwise distances enter the body descriptor: head, hands, elbows, feet, knees, hip centre.
const int kDistanceJoints[] = {ki(K::Head),      ki(K::HandLeft), ki(K::HandRight), ki(K::ElbowLeft),
                               ki(K::ElbowRight), ki(K::FootLeft), ki(K::FootRight), ki(K::KneeLeft),
                               ki(K::KneeRight),  ki(K::HipCenter)};

/// The clip's frames as Kinect20 (NiTE's 15 joints mapped, Skeleton::toJointSet).
std::vector<Skeleton> asKinect20(const std::vector<Skeleton>& frames) {
  std::vector<Skeleton> out;
  out.reserve(frames.size());
  for (const Skeleton& s : frames) out.push_back(s.jointSet() == JointSet::Kinect20 ? s : s.toJointSet(JointSet::Kinect20));
  return out;
}

/// Rows [a, b) of segment `s` of `parts` equal segments of `n` rows (at least one row each).
std::pair<int, int> segmentBounds(int s, int parts, int n) {
  int a = static_cast<int>(std::floor(static_cast<double>(s) * n / parts));
  int b = std::max(a + 1, static_cast<int>(std::floor(static_cast<double>(s + 1) * n / parts)));
  a = std::min(a, n - 1);
  b = std::min(b, n);
  return {a, b};
}

/// The clip's body frame: the body axes averaged over the first quarter of the clip (x right, y down
/// the spine, z = x cross y), as a rotation taking camera vectors into it.
Eigen::Matrix3d clipBodyFrame(const std::vector<Skeleton>& frames) {
  Eigen::Vector3d right = Eigen::Vector3d::Zero(), down = Eigen::Vector3d::Zero();
  const int n = static_cast<int>(frames.size());
  for (int i = 0; i < std::max(1, n / 4); ++i) {
    const Eigen::Matrix3d a = bodyAxes(frames[static_cast<std::size_t>(i)]);
    right += a.col(0);
    down += a.col(1);
  }
  Eigen::Matrix3d axes = bodyAxes(frames.front());
  if (down.norm() > 1e-9) {
    down.normalize();
    right -= right.dot(down) * down;
    if (right.norm() > 1e-9) {
      right.normalize();
      axes.col(0) = right;
      axes.col(1) = down;
      axes.col(2) = right.cross(down);
    }
  }
  return axes.transpose();
}

}  // namespace

const std::vector<std::string>& skeletonMethods() {
  static const std::vector<std::string> names = {"dP", "dO", "dTOT", "body", "ftp"};
  return names;
}
bool isSkeletonMethod(const std::string& method) {
  const auto& n = skeletonMethods();
  return std::find(n.begin(), n.end(), method) != n.end();
}
bool isClipLevelMethod(const std::string& method) { return method == "body" || method == "ftp"; }

int rootJoint(JointSet set) {
  return set == JointSet::Kinect20 ? ki(K::HipCenter) : static_cast<int>(NiteJoint::Torso);
}

double skeletonHeight(const Skeleton& skeleton) {
  if (!skeleton.finite()) return 0;
  const Skeleton s = skeleton.jointSet() == JointSet::Kinect20 ? skeleton : skeleton.toJointSet(JointSet::Kinect20);
  auto len = [&](K a, K b) { return (pos(s, ki(a)) - pos(s, ki(b))).norm(); };
  const double trunk = len(K::Head, K::ShoulderCenter) + len(K::ShoulderCenter, K::Spine) + len(K::Spine, K::HipCenter);
  const double left = len(K::HipLeft, K::KneeLeft) + len(K::KneeLeft, K::AnkleLeft);
  const double right = len(K::HipRight, K::KneeRight) + len(K::KneeRight, K::AnkleRight);
  const double chain = trunk + 0.5 * (left + right);
  if (!(chain > 0.2) || !std::isfinite(chain)) return 0;
  // Head top above the head joint and ankle to sole: about 0.1 and 0.08 m for a 1.75 m person.
  return chain * (1.0 + 0.18 / 1.57);
}

double clipScale(const std::vector<Skeleton>& frames, double standard_height) {
  std::vector<double> h;
  for (const Skeleton& s : frames) {
    const double v = skeletonHeight(s);
    if (v > 0) h.push_back(v);
  }
  if (h.empty()) return 1.0;
  std::nth_element(h.begin(), h.begin() + h.size() / 2, h.end());
  return standard_height / h[h.size() / 2];
}

Eigen::Quaterniond linkOrientation(const Skeleton& skeleton, int joint) {
  if (joint < 0 || static_cast<std::size_t>(joint) >= skeleton.size())
    throw Error("action", "joint index " + std::to_string(joint) + " out of range");
  const Joint& j = skeleton[static_cast<std::size_t>(joint)];
  if (j.orientation) return canonical(*j.orientation);
  const JointSet set = skeleton.jointSet();
  if (joint == rootJoint(set)) {
    const Skeleton k20 = set == JointSet::Kinect20 ? skeleton : skeleton.toJointSet(JointSet::Kinect20);
    return canonical(Eigen::Quaterniond(bodyAxes(k20)));
  }
  for (const auto& [parent, child] : Skeleton::bones(set)) {
    if (child != joint) continue;
    const Eigen::Vector3d bone = pos(skeleton, child) - pos(skeleton, parent);
    if (bone.norm() < 1e-9) return Eigen::Quaterniond::Identity();
    return canonical(Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d(0, -1, 0), bone));
  }
  return Eigen::Quaterniond::Identity();
}

Skeleton mirrorSkeleton(const Skeleton& skeleton) {
  Skeleton out = skeleton;  // person id, stamp, frame id
  const JointSet set = skeleton.jointSet();
  for (std::size_t j = 0; j < skeleton.size(); ++j) {
    const int twin = Skeleton::mirrorJoint(set, static_cast<int>(j));
    Joint m = skeleton[static_cast<std::size_t>(twin)];
    m.position.x() = -m.position.x();
    if (m.orientation) {
      // Reflection S = diag(-1, 1, 1) of both the frame and the link: R -> S R S, i.e. (w, x, -y, -z).
      const Eigen::Quaterniond q = *m.orientation;
      m.orientation = Eigen::Quaterniond(q.w(), q.x(), -q.y(), -q.z());
    }
    out[j] = m;
  }
  return out;
}

std::vector<Skeleton> mirrorClip(const std::vector<Skeleton>& frames) {
  std::vector<Skeleton> out;
  out.reserve(frames.size());
  for (const Skeleton& s : frames) out.push_back(mirrorSkeleton(s));
  return out;
}

cv::Mat jointPositionDescriptor(const Skeleton& skeleton, double scale) {
  const Eigen::Vector3d root = pos(skeleton, rootJoint(skeleton.jointSet()));
  cv::Mat row(1, static_cast<int>(3 * skeleton.size()), CV_32F);
  for (std::size_t j = 0; j < skeleton.size(); ++j) {
    const Eigen::Vector3d p = (skeleton[j].position - root) * scale;
    for (int a = 0; a < 3; ++a) row.at<float>(0, static_cast<int>(3 * j) + a) = static_cast<float>(p[a]);
  }
  return row;
}

cv::Mat linkOrientationDescriptor(const Skeleton& skeleton) {
  cv::Mat row(1, static_cast<int>(4 * skeleton.size()), CV_32F);
  for (std::size_t j = 0; j < skeleton.size(); ++j) {
    const Eigen::Quaterniond q = linkOrientation(skeleton, static_cast<int>(j));
    const double v[4] = {q.w(), q.x(), q.y(), q.z()};
    for (int a = 0; a < 4; ++a) row.at<float>(0, static_cast<int>(4 * j) + a) = static_cast<float>(v[a]);
  }
  return row;
}

cv::Mat combinedDescriptor(const Skeleton& skeleton, double scale) {
  const cv::Mat p = jointPositionDescriptor(skeleton, scale), o = linkOrientationDescriptor(skeleton);
  cv::Mat row(1, static_cast<int>(7 * skeleton.size()), CV_32F);
  for (int j = 0; j < static_cast<int>(skeleton.size()); ++j) {
    for (int a = 0; a < 3; ++a) row.at<float>(0, 7 * j + a) = p.at<float>(0, 3 * j + a);
    for (int a = 0; a < 4; ++a) row.at<float>(0, 7 * j + 3 + a) = o.at<float>(0, 4 * j + a);
  }
  return row;
}

cv::Mat bodyClipDescriptor(const std::vector<Skeleton>& frames_in, double standard_height, int levels) {
  checkFrames(frames_in, "action");
  if (levels < 1 || levels > 6)
    throw Error("action", "body descriptor pyramid levels must be in 1..6 (got " + std::to_string(levels) + ")");
  const std::vector<Skeleton> frames = asKinect20(frames_in);
  const double scale = clipScale(frames, standard_height);
  const int n = static_cast<int>(frames.size());
  const int joints = static_cast<int>(frames.front().size());
  const int root = ki(K::HipCenter);

  // Clip frame: the body axes averaged over the first quarter of the clip (at least one frame), origin
  // at the first frame's root. Expressing everything in it removes the camera's viewpoint.
  const Eigen::Matrix3d to_body = clipBodyFrame(frames);
  const Eigen::Vector3d origin = pos(frames.front(), root);

  // Per-frame pose features: joints relative to the current root (joints x 3), root trajectory (3),
  // pairwise distances of the distance joints.
  const int n_dist = static_cast<int>(std::size(kDistanceJoints));
  const int pose_dim = 3 * joints + 3 + n_dist * (n_dist - 1) / 2 + kBodyAngles;
  cv::Mat pose(n, pose_dim, CV_32F);
  for (int i = 0; i < n; ++i) {
    const Skeleton& s = frames[static_cast<std::size_t>(i)];
    const Eigen::Vector3d r = pos(s, root);
    int c = 0;
    for (int j = 0; j < joints; ++j) {
      const Eigen::Vector3d p = to_body * (pos(s, j) - r) * scale;
      for (int a = 0; a < 3; ++a) pose.at<float>(i, c++) = static_cast<float>(p[a]);
    }
    const Eigen::Vector3d t = to_body * (r - origin) * scale;
    for (int a = 0; a < 3; ++a) pose.at<float>(i, c++) = static_cast<float>(t[a]);
    for (int a = 0; a < n_dist; ++a)
      for (int b = a + 1; b < n_dist; ++b)
        pose.at<float>(i, c++) = static_cast<float>((pos(s, kDistanceJoints[a]) - pos(s, kDistanceJoints[b])).norm() * scale);
    {
      // Joint angles (radians): elbows (upper arm vs forearm), upper arms vs the trunk, knees, thighs
      // vs the trunk, trunk lean from the clip frame's up. Invariant to bone-length noise and scale.
      auto angle = [&](int centre, int a, int b) {
        const Eigen::Vector3d u = pos(s, a) - pos(s, centre), v = pos(s, b) - pos(s, centre);
        if (u.norm() < 1e-9 || v.norm() < 1e-9) return 0.0;
        return std::atan2(u.cross(v).norm(), u.dot(v));
      };
      const Eigen::Vector3d up_body = pos(s, ki(K::ShoulderCenter)) - r;
      auto bone_vs_trunk = [&](int from, int to) {
        const Eigen::Vector3d b = pos(s, to) - pos(s, from);
        if (b.norm() < 1e-9 || up_body.norm() < 1e-9) return 0.0;
        return std::atan2(b.cross(up_body).norm(), b.dot(up_body));
      };
      pose.at<float>(i, c++) = static_cast<float>(angle(ki(K::ElbowLeft), ki(K::ShoulderLeft), ki(K::HandLeft)));
      pose.at<float>(i, c++) = static_cast<float>(angle(ki(K::ElbowRight), ki(K::ShoulderRight), ki(K::HandRight)));
      pose.at<float>(i, c++) = static_cast<float>(bone_vs_trunk(ki(K::ShoulderLeft), ki(K::ElbowLeft)));
      pose.at<float>(i, c++) = static_cast<float>(bone_vs_trunk(ki(K::ShoulderRight), ki(K::ElbowRight)));
      pose.at<float>(i, c++) = static_cast<float>(angle(ki(K::KneeLeft), ki(K::HipLeft), ki(K::AnkleLeft)));
      pose.at<float>(i, c++) = static_cast<float>(angle(ki(K::KneeRight), ki(K::HipRight), ki(K::AnkleRight)));
      pose.at<float>(i, c++) = static_cast<float>(bone_vs_trunk(ki(K::HipLeft), ki(K::KneeLeft)));
      pose.at<float>(i, c++) = static_cast<float>(bone_vs_trunk(ki(K::HipRight), ki(K::KneeRight)));
      // Trunk lean: the spine against the clip frame's up (-down axis).
      const Eigen::Vector3d spine = to_body * up_body;
      pose.at<float>(i, c++) = static_cast<float>(spine.norm() > 1e-9 ? std::atan2(std::hypot(spine.x(), spine.z()), -spine.y()) : 0.0);
    }
  }
  // Velocities: central differences over +-2 frames, in units per frame span of the clip (so that a
  // slow and a fast execution of an action look alike: divided by the clip length in frames).
  cv::Mat vel(n, pose_dim, CV_32F);
  for (int i = 0; i < n; ++i) {
    const int a = std::max(0, i - 2), b = std::min(n - 1, i + 2);
    if (b == a) {
      vel.row(i).setTo(0);
      continue;
    }
    cv::Mat d = (pose.row(b) - pose.row(a)) * (static_cast<double>(n) / (b - a));
    d.copyTo(vel.row(i));
  }
  cv::Mat feat;
  cv::hconcat(pose, vel, feat);
  const int dim = feat.cols;

  // Temporal pyramid of means (1, 2, 4, ... segments) and the standard deviation over the clip.
  const int total_segments = (1 << levels) - 1;
  cv::Mat out(1, dim * (total_segments + 1), CV_32F);
  int col = 0;
  for (int level = 0; level < levels; ++level) {
    const int parts = 1 << level;
    for (int s = 0; s < parts; ++s) {
      const auto [a, b] = segmentBounds(s, parts, n);
      cv::Mat mean;
      cv::reduce(feat.rowRange(a, b), mean, 0, cv::REDUCE_AVG, CV_32F);
      mean.copyTo(out.colRange(col, col + dim));
      col += dim;
    }
  }
  for (int c = 0; c < dim; ++c) {
    cv::Scalar mu, sd;
    cv::meanStdDev(feat.col(c), mu, sd);
    out.at<float>(0, col++) = static_cast<float>(sd[0]);
  }
  return out;
}


cv::Mat ftpClipDescriptor(const std::vector<Skeleton>& frames_in, const ActionOptions& o) {
  checkFrames(frames_in, "action");
  const std::vector<Skeleton> frames = asKinect20(frames_in);
  const double scale = clipScale(frames, o.standard_height);
  const Eigen::Matrix3d to_body = clipBodyFrame(frames);
  const int n = static_cast<int>(frames.size());
  const int joints = static_cast<int>(frames.front().size());
  // Joints in the body frame, scaled, smoothed over time (Gaussian, std ftp_smooth frames).
  std::vector<std::vector<Eigen::Vector3d>> p(static_cast<std::size_t>(n), std::vector<Eigen::Vector3d>(static_cast<std::size_t>(joints)));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < joints; ++j) p[std::size_t(i)][std::size_t(j)] = to_body * pos(frames[std::size_t(i)], j) * scale;
  if (o.ftp_smooth > 0) {
    const int r = static_cast<int>(std::ceil(3 * o.ftp_smooth));
    std::vector<double> w(static_cast<std::size_t>(2 * r + 1));
    for (int k = -r; k <= r; ++k) w[std::size_t(k + r)] = std::exp(-0.5 * k * k / (o.ftp_smooth * o.ftp_smooth));
    auto q = p;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < joints; ++j) {
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        double ws = 0;
        for (int k = -r; k <= r; ++k) {
          const int t = i + k;
          if (t < 0 || t >= n) continue;
          sum += w[std::size_t(k + r)] * q[std::size_t(t)][std::size_t(j)];
          ws += w[std::size_t(k + r)];
        }
        p[std::size_t(i)][std::size_t(j)] = sum / ws;
      }
  }
  // Per frame: every pair's relative position p_a - p_b (a < b): the relative geometry of the body;
  // with ftp_rotations also, for every pair of bones, the rotation taking one's direction onto the
  // other's (axis x angle, body frame): the rotation part of Vemulapalli et al.'s bone-pair geometry.
  const auto bones = Skeleton::bones(frames.front().jointSet());
  const int nb = static_cast<int>(bones.size());
  const int pair_dim = 3 * joints * (joints - 1) / 2;
  const int dim = pair_dim + (o.ftp_rotations ? 3 * nb * (nb - 1) / 2 : 0);
  cv::Mat feat(n, dim, CV_32F);
  std::vector<Eigen::Vector3d> dir(static_cast<std::size_t>(nb));
  for (int i = 0; i < n; ++i) {
    float* row = feat.ptr<float>(i);
    const auto& q = p[std::size_t(i)];
    int c = 0;
    for (int a = 0; a < joints; ++a)
      for (int b = a + 1; b < joints; ++b) {
        const Eigen::Vector3d d = q[std::size_t(a)] - q[std::size_t(b)];
        row[c++] = static_cast<float>(d.x());
        row[c++] = static_cast<float>(d.y());
        row[c++] = static_cast<float>(d.z());
      }
    if (!o.ftp_rotations) continue;
    for (int k = 0; k < nb; ++k) {
      const Eigen::Vector3d v = q[std::size_t(bones[std::size_t(k)].second)] - q[std::size_t(bones[std::size_t(k)].first)];
      dir[std::size_t(k)] = v.norm() > 1e-9 ? Eigen::Vector3d(v.normalized()) : Eigen::Vector3d::UnitY();
    }
    for (int a = 0; a < nb; ++a)
      for (int b = a + 1; b < nb; ++b) {
        const Eigen::Vector3d axis = dir[std::size_t(a)].cross(dir[std::size_t(b)]);
        const double sn = axis.norm(), cs = dir[std::size_t(a)].dot(dir[std::size_t(b)]);
        const Eigen::Vector3d r = sn > 1e-12 ? Eigen::Vector3d(axis / sn * std::atan2(sn, cs)) : Eigen::Vector3d::Zero();
        row[c++] = static_cast<float>(r.x());
        row[c++] = static_cast<float>(r.y());
        row[c++] = static_cast<float>(r.z());
      }
  }
  // Fourier temporal pyramid: per segment (1, 2, 4, ...) the first ftp_coefficients DFT
  // coefficients of each feature over the segment, divided by its length: the mean (signed) and the
  // magnitudes of the next ones (invariant to a shift in time).
  const int K = o.ftp_coefficients;
  const int segments = (1 << o.ftp_levels) - 1;
  cv::Mat out(1, dim * K * segments, CV_32F);
  float* dst = out.ptr<float>(0);
  std::vector<double> re(static_cast<std::size_t>(dim)), im(static_cast<std::size_t>(dim));
  for (int level = 0; level < o.ftp_levels; ++level) {
    const int parts = 1 << level;
    for (int s = 0; s < parts; ++s) {
      const auto [a, b] = segmentBounds(s, parts, n);
      const int m = b - a;
      for (int k = 0; k < K; ++k) {
        std::fill(re.begin(), re.end(), 0.0);
        std::fill(im.begin(), im.end(), 0.0);
        for (int t = 0; t < m; ++t) {
          const double phase = -2.0 * M_PI * k * t / m;
          const double cr = std::cos(phase), ci = std::sin(phase);
          const float* row = feat.ptr<float>(a + t);
          for (int c = 0; c < dim; ++c) {
            re[std::size_t(c)] += cr * row[c];
            im[std::size_t(c)] += ci * row[c];
          }
        }
        // Coefficient 0 is the segment's mean: kept signed (which side of the body a hand is on).
        for (int c = 0; c < dim; ++c)
          *dst++ = static_cast<float>((k == 0 ? re[std::size_t(c)] : std::hypot(re[std::size_t(c)], im[std::size_t(c)])) / m);
      }
    }
  }
  return out;
}

ClipFeatures skeletonClipFeatures(const std::vector<Skeleton>& frames, const std::string& method,
                                  const ActionOptions& options, const std::string& source) {
  if (!isSkeletonMethod(method))
    throw Error(source, "unknown skeleton method '" + method + "' (names: dP, dO, dTOT, body, ftp)");
  checkFrames(frames, source);
  ClipFeatures clip;
  clip.name = source;
  const bool mirror = options.mirror_train || options.mirror_test;
  if (method == "ftp") {
    clip.frames = ftpClipDescriptor(frames, options);
    if (mirror) clip.mirrored = ftpClipDescriptor(mirrorClip(frames), options);
    return clip;
  }
  if (method == "body") {
    clip.frames = bodyClipDescriptor(frames, options.standard_height, options.body_levels);
    if (mirror) clip.mirrored = bodyClipDescriptor(mirrorClip(frames), options.standard_height, options.body_levels);
    return clip;
  }
  const double scale = clipScale(frames, options.standard_height);  // mirroring keeps bone lengths
  auto row = [&](const Skeleton& s) {
    return method == "dP"   ? jointPositionDescriptor(s, scale)
           : method == "dO" ? linkOrientationDescriptor(s)
                            : combinedDescriptor(s, scale);
  };
  for (const Skeleton& s : frames) {
    clip.frames.push_back(row(s));
    clip.stamps.push_back(s.stamp);
    if (mirror) clip.mirrored.push_back(row(mirrorSkeleton(s)));
  }
  return clip;
}

ActionOptions skeletonMethodOptions(const ActionOptions& base, const std::string& method) {
  ActionOptions o = base;
  o.method = method;
  o.zscore = true;
  if (isClipLevelMethod(method)) {
    o.frames = 1;
    o.classifier = base.body_classifier;
    o.pca_variance = base.body_pca_variance;
  }
  return o;
}

FeatureScaling fitFeatureScaling(const std::vector<ClipFeatures>& clips) {
  if (clips.empty()) throw Error("action", "no clips to fit the feature scaling on");
  const int width = clips.front().frames.cols;
  std::vector<double> sum(static_cast<std::size_t>(width), 0.0), sq(static_cast<std::size_t>(width), 0.0);
  double count = 0;
  for (const ClipFeatures& c : clips) {
    if (c.frames.cols != width || c.frames.type() != CV_32F)
      throw Error(c.name.empty() ? "action" : c.name, "frame width differs from the first clip's");
    for (int r = 0; r < c.frames.rows; ++r) {
      const float* p = c.frames.ptr<float>(r);
      for (int k = 0; k < width; ++k) {
        sum[static_cast<std::size_t>(k)] += p[k];
        sq[static_cast<std::size_t>(k)] += static_cast<double>(p[k]) * p[k];
      }
    }
    count += c.frames.rows;
  }
  if (count < 1) throw Error("action", "no frames to fit the feature scaling on");
  FeatureScaling f;
  f.mean.create(1, width, CV_32F);
  f.inv_std.create(1, width, CV_32F);
  for (int k = 0; k < width; ++k) {
    const double m = sum[static_cast<std::size_t>(k)] / count;
    const double var = std::max(0.0, sq[static_cast<std::size_t>(k)] / count - m * m);
    const double sd = std::sqrt(var);
    f.mean.at<float>(0, k) = static_cast<float>(m);
    f.inv_std.at<float>(0, k) = sd > 1e-6 * std::max(1.0, std::abs(m)) ? static_cast<float>(1.0 / sd) : 1.0f;
  }
  return f;
}

cv::Mat applyFeatureScaling(const FeatureScaling& scaling, const cv::Mat& frames) {
  if (scaling.empty()) return frames;
  if (frames.cols != scaling.mean.cols || frames.type() != CV_32F)
    throw Error("action", "feature scaling fitted on width " + std::to_string(scaling.mean.cols) +
                              ", applied to width " + std::to_string(frames.cols));
  cv::Mat out(frames.size(), CV_32F);
  for (int r = 0; r < frames.rows; ++r) {
    const float* p = frames.ptr<float>(r);
    float* o = out.ptr<float>(r);
    const float* m = scaling.mean.ptr<float>(0);
    const float* s = scaling.inv_std.ptr<float>(0);
    for (int k = 0; k < frames.cols; ++k) o[k] = (p[k] - m[k]) * s[k];
  }
  return out;
}

}  // namespace rgbd_people::action
