// ReidOptions::sides: a skeleton facing away from the camera is mirrored before the descriptors are
// computed (viewer-side labels, as the Kinect SDK / NiTE trackers give them), so a frontal view's
// signature and the same image's signature with the left/right-swapped skeleton (what the side-agnostic
// estimator outputs for a person seen from the back) are identical. docs/reid.md, docs/results.md.
#include <gtest/gtest.h>

#include <cmath>

#include "rgbd_people/core/error.h"
#include "rgbd_people/reid/matching.h"
#include "rgbd_people/reid/signature.h"
#include "synthetic_person.h"

namespace rgbd_people {
namespace {

// Left/right swap of positions and states.
Skeleton swapped(const Skeleton& s) {
  Skeleton out = s;
  for (std::size_t j = 0; j < s.size(); ++j) {
    const Joint& src = s[std::size_t(Skeleton::mirrorJoint(s.jointSet(), int(j)))];
    out[j].position = src.position;
    out[j].state = src.state;
  }
  return out;
}

// Texture that differs between the person's two sides: stripes on the image's right half only,
// a plain colour on the left half.
cv::Vec3b asymmetric(const Eigen::Vector3d& p, double zc) {
  if (p.x() < 0) return cv::Vec3b(90, 120, 60);
  return test::stripedColour(p, zc);
}

TEST(ViewerSides, FacesAwayFromTheTorsoFront) {
  const reid::PersonView v = test::cylinderPerson(160, 120, 2.5, [](const Eigen::Vector3d& p) { return asymmetric(p, 2.5); });
  EXPECT_FALSE(reid::facesAway(v.skeleton));  // left shoulder at +x: facing the camera
  EXPECT_TRUE(reid::facesAway(swapped(v.skeleton)));
  const Skeleton nite = v.skeleton.toJointSet(JointSet::Nite15);
  EXPECT_FALSE(reid::facesAway(nite));
  EXPECT_TRUE(reid::facesAway(swapped(nite)));
  Skeleton flat = v.skeleton;  // no left-right extent: undecidable, kept
  for (std::size_t j = 0; j < flat.size(); ++j) flat[j].position.x() = 0;
  EXPECT_FALSE(reid::facesAway(flat));
  Skeleton bad = v.skeleton;
  bad[KinectJoint::ShoulderLeft].position.x() = std::nan("");
  EXPECT_FALSE(reid::facesAway(bad));
}

TEST(ViewerSides, MirrorsOnlySkeletonsFacingAway) {
  reid::PersonView v = test::cylinderPerson(160, 120, 2.5, [](const Eigen::Vector3d& p) { return asymmetric(p, 2.5); });
  v.skeleton[KinectJoint::WristLeft].state = JointState::Inferred;
  v.skeleton[KinectJoint::KneeRight].state = JointState::NotTracked;
  const Skeleton same = reid::viewerSides(v.skeleton);
  const Skeleton back = reid::viewerSides(swapped(v.skeleton));
  for (std::size_t j = 0; j < v.skeleton.size(); ++j) {
    EXPECT_EQ(same[j].position, v.skeleton[j].position) << j;
    EXPECT_EQ(back[j].position, v.skeleton[j].position) << j;
    EXPECT_EQ(back[j].state, v.skeleton[j].state) << j;
  }
}

// The regression of the side-agnostic estimator (rank-1 60.5 % on biwi-like): the same image with
// the left/right-swapped skeleton must give the same signature by default.
TEST(ViewerSides, SignatureEqualsItsMirroredSidesTwin) {
  const double zc = 2.5;
  const reid::PersonView front = test::cylinderPerson(320, 240, zc, [&](const Eigen::Vector3d& p) { return asymmetric(p, zc); });
  reid::PersonView twin = front;
  twin.skeleton = swapped(front.skeleton);
  for (const char* method : {"opponent-sift", "sift", "local-hist"}) {
    ReidOptions viewer;
    viewer.method = method;
    ASSERT_EQ(viewer.sides, JointSides::Viewer);  // the default
    ReidOptions as_given = viewer;
    as_given.sides = JointSides::Skeleton;
    const auto ev = reid::makeExtractor(viewer), es = reid::makeExtractor(as_given);
    const double d_viewer = reid::signatureDistance(ev->compute(twin), ev->compute(front), viewer);
    const double d_given = reid::signatureDistance(es->compute(twin), es->compute(front), as_given);
    EXPECT_EQ(d_viewer, 0.0) << method;
    EXPECT_GT(d_given, 0.0) << method;  // the sides as given pair mismatched patches
    // A frontal skeleton is left alone by "viewer".
    EXPECT_EQ(reid::signatureDistance(ev->compute(front), es->compute(front), viewer), 0.0) << method;
  }
}

TEST(ViewerSides, UnknownValueIsRejected) {
  ReidOptions o;
  o.sides = static_cast<JointSides>(99);
  try {
    o.validate();
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("sides"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rgbd_people
