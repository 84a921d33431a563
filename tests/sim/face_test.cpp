// Faces on the synthetic heads (Clothing::face, Material texture 4; issue 9 item 6): the features
// are per person and deterministic, and only Clothing::face draws them. That OpenCV's face cascade
// finds them is tests/reid/longterm_face_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "rgbd_people/sim/body.h"

namespace rgbd_people::sim {
namespace {

TEST(SimFace, FeaturesArePerPersonAndDeterministic) {
  std::mt19937 rng(3);
  const BodyShape a = BodyShape::sample(rng), b = BodyShape::sample(rng);
  EXPECT_EQ(faceFeatures(a), faceFeatures(a));
  EXPECT_NE(faceFeatures(a), faceFeatures(b));
  const std::array<float, 6> defaults = Material().face;
  const float spread[6] = {0.03f, 0.03f, 0.02f, 0.02f, 0.03f, 0.05f};
  for (int i = 0; i < 6; ++i) EXPECT_LE(std::abs(faceFeatures(a)[std::size_t(i)] - defaults[std::size_t(i)]), spread[i]);
  // Without Clothing::face the head is plain skin (texture 0): the default renders are unchanged.
  const std::vector<Primitive> p = bodyPrimitives(a, Clothing(), BodyPose(), 1);
  for (const Primitive& q : p) EXPECT_NE(q.material.texture, 4);
  Clothing with;
  with.face = true;
  int faces = 0;
  for (const Primitive& q : bodyPrimitives(a, with, BodyPose(), 1)) faces += q.material.texture == 4;
  EXPECT_EQ(faces, 1);
}

}  // namespace
}  // namespace rgbd_people::sim
