// PCL 3D descriptors at the joints (src/reid3d/descriptors3d.cpp) on a synthetic cylinder person.
// Skipped in builds without PCL (the methods are then absent from methodNames()).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "rgbd_people/reid/options.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/reid/signature.h"
#include "synthetic_person.h"

namespace rgbd_people::reid {
namespace {

bool have3d() {
  const auto names = methodNames();
  return std::find(names.begin(), names.end(), "pfh") != names.end();
}

constexpr double kZ3d = 2.0;

PersonView striped() {
  return test::cylinderPerson(320, 240, kZ3d, [](const Eigen::Vector3d& p) { return test::stripedColour(p, kZ3d); });
}
/// The same shape in other colours (the stripes' colours swapped and shifted).
PersonView recoloured() {
  return test::cylinderPerson(320, 240, kZ3d, [](const Eigen::Vector3d& p) {
    const cv::Vec3b c = test::stripedColour(p, kZ3d);
    return cv::Vec3b(c[2], c[0], std::uint8_t(255 - c[1]));
  });
}

/// The view moved rigidly by t: organized cloud (Frame::points) shifted, skeleton shifted.
PersonView translated(const PersonView& v, const Eigen::Vector3f& t) {
  PersonView out = v;
  out.frame.points = depthToPoints(v.frame.depth, v.frame.depth_intrinsics);
  for (int r = 0; r < out.frame.points.rows; ++r)
    for (int c = 0; c < out.frame.points.cols; ++c) {
      cv::Vec3f& p = out.frame.points.at<cv::Vec3f>(r, c);
      p += cv::Vec3f(t.x(), t.y(), t.z());
    }
  std::vector<cv::Mat> ch;
  cv::split(out.frame.points, ch);
  out.frame.depth = ch[2];
  for (std::size_t i = 0; i < out.skeleton.size(); ++i) out.skeleton[i].position += t.cast<double>();
  return out;
}

Signature run3d(const std::string& method, const PersonView& v, bool nhf = true) {
  ReidOptions o;
  o.method = method;
  o.no_hands_feet = nhf;
  return makeExtractor(o)->compute(v);
}

/// Signatures of the striped view, computed once per method (3D descriptors are the slow part of the tests).
const Signature& stripedSignature(const std::string& method) {
  static std::map<std::string, Signature> cache;
  auto it = cache.find(method);
  if (it == cache.end()) it = cache.emplace(method, run3d(method, striped())).first;
  return it->second;
}

const std::vector<std::pair<std::string, int>>& methods() {
  static const std::vector<std::pair<std::string, int>> m{
      {"pfh", 125}, {"pfhrgb", 250}, {"fpfh", 33}, {"shot", 352}, {"shotrgb", 1344}};
  return m;
}

TEST(Descriptors3d, FiniteRowsAtTheJointsOfTheSignature) {
  if (!have3d()) GTEST_SKIP() << "built without PCL: no 3D descriptors";
  const std::vector<int> nhf = signatureJoints(JointSet::Kinect20, true);
  for (const auto& [name, dims] : methods()) {
    ReidOptions o;
    o.method = name;
    auto e = makeExtractor(o);
    EXPECT_EQ(e->dims(), dims) << name;
    EXPECT_EQ(e->metric(), Metric::L2);
    const Signature& s = stripedSignature(name);
    ASSERT_EQ(s.rows.rows, 20) << name;
    ASSERT_EQ(s.rows.cols, dims) << name;
    int valid = 0;
    for (int i = 0; i < 20; ++i) {
      const bool in_set = std::find(nhf.begin(), nhf.end(), i) != nhf.end();
      if (!in_set) {
        EXPECT_EQ(s.valid[std::size_t(i)], 0) << name << " joint " << i;
      }
      if (!s.valid[std::size_t(i)]) {
        EXPECT_EQ(cv::norm(s.rows.row(i)), 0.0);
        continue;
      }
      ++valid;
      EXPECT_TRUE(cv::checkRange(s.rows.row(i))) << name;
      EXPECT_GT(cv::norm(s.rows.row(i)), 0.0) << name;
    }
    EXPECT_EQ(valid, int(nhf.size())) << name;  // every NHF joint is within 2R of the surface
  }
}

TEST(Descriptors3d, TranslatedPersonGivesTheSameDescriptors) {
  if (!have3d()) GTEST_SKIP() << "built without PCL: no 3D descriptors";
  const PersonView v = striped();
  const PersonView w = translated(v, Eigen::Vector3f(0.31f, -0.17f, 0.43f));
  for (const auto& [name, dims] : methods()) {
    const Signature& a = stripedSignature(name);
    const Signature b = run3d(name, w);
    // SHOT's local reference frame fixes the signs of its axes by counting neighbours on either
    // side; on the cylinder (mirror-symmetric about every plane through its axis) a keypoint on the
    // mid line ties, and float rounding of the moved cloud may flip an axis. PFH/FPFH have no frame.
    const bool shot = name == "shot" || name == "shotrgb";
    int compared = 0, same = 0;
    for (int i = 0; i < 20; ++i) {
      ASSERT_EQ(a.valid[std::size_t(i)], b.valid[std::size_t(i)]) << name << " " << i;
      if (!a.valid[std::size_t(i)]) continue;
      ++compared;
      const bool close = cv::norm(a.rows.row(i), b.rows.row(i)) < 0.05 * cv::norm(a.rows.row(i));
      same += close;
      if (!shot) {
        EXPECT_TRUE(close) << name << " " << i;
      }
    }
    EXPECT_EQ(compared, 12) << name;
    EXPECT_GE(same, shot ? compared - 2 : compared) << name;
  }
}

TEST(Descriptors3d, ColourChangesOnlyTheColourDescriptors) {
  if (!have3d()) GTEST_SKIP() << "built without PCL: no 3D descriptors";
  const PersonView w = recoloured();
  for (const auto& [name, dims] : methods()) {
    const Signature& a = stripedSignature(name);
    const Signature b = run3d(name, w);
    double diff = 0;
    for (int i = 0; i < 20; ++i) {
      ASSERT_EQ(a.valid[std::size_t(i)], b.valid[std::size_t(i)]) << name;
      if (a.valid[std::size_t(i)]) diff = std::max(diff, cv::norm(a.rows.row(i), b.rows.row(i)) / cv::norm(a.rows.row(i)));
    }
    if (name == "pfhrgb" || name == "shotrgb") {
      EXPECT_GT(diff, 0.05) << name;
    } else {
      EXPECT_EQ(diff, 0.0) << name;
    }
  }
}

TEST(Descriptors3d, JointsFarFromThePersonAndMalformedViews) {
  if (!have3d()) GTEST_SKIP() << "built without PCL: no 3D descriptors";
  PersonView v = striped();
  v.skeleton[KinectJoint::Head].position.x() += 1.0;  // 1 m beside the person: no surface within 2R
  v.skeleton[KinectJoint::Spine].position = Eigen::Vector3d(NAN, 0, 2);
  const Signature s = run3d("fpfh", v);
  EXPECT_EQ(s.valid[std::size_t(KinectJoint::Head)], 0);
  EXPECT_EQ(s.valid[std::size_t(KinectJoint::Spine)], 0);
  EXPECT_EQ(s.valid[std::size_t(KinectJoint::HipCenter)], 1);
  PersonView no_colour = v;
  no_colour.frame.color = cv::Mat();
  EXPECT_NO_THROW(run3d("pfh", no_colour));
  EXPECT_THROW(run3d("pfhrgb", no_colour), Error);
  PersonView bad = v;
  bad.mask = cv::Mat(5, 5, CV_8U, cv::Scalar(255));
  EXPECT_THROW(run3d("shot", bad), Error);
  PersonView empty = v;
  empty.mask.setTo(0);
  const Signature e = run3d("shot", empty);
  EXPECT_EQ(std::count(e.valid.begin(), e.valid.end(), 1), 0);
}

}  // namespace
}  // namespace rgbd_people::reid
