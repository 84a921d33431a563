// SUMFLOW / MEANFLOW grid descriptors (thesis 5.2.2) and the flow of a rendered body of which only
// the right arm moves.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <set>

#include "rgbd_people/action/cloud.h"
#include "rgbd_people/action/flow_descriptor.h"
#include "rgbd_people/action/motion_flow.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/sim/body.h"
#include "rgbd_people/sim/motion.h"
#include "rgbd_people/sim/render.h"

namespace rgbd_people::action {
namespace {

MotionFlow handMade() {
  MotionFlow f;
  f.dt = 0.1;
  auto add = [&](Eigen::Vector3f p, Eigen::Vector3f v) {
    f.position.push_back(p);
    f.velocity.push_back(v);
  };
  add({0.1f, 0.1f, 3.1f}, {1, 0, 0});     // cube (2, 2, 2) = 42
  add({0.2f, 0.2f, 3.2f}, {0, 2, 0});     // cube 42
  add({-0.9f, -1.0f, 2.2f}, {0, 0, 2});   // cube (0, 0, 0) = 0
  add({5.0f, 0.0f, 3.0f}, {7, 7, 7});     // outside the grid
  return f;
}

TEST(FlowDescriptor, SumAndMeanInTheRightCubes) {
  const ActionOptions o;
  const Eigen::Vector3f centre(0, 0, 3);
  EXPECT_EQ(gridCube({0.1f, 0.1f, 3.1f}, centre, 1.75, o), 42);
  EXPECT_EQ(gridCube({-0.9f, -1.0f, 2.2f}, centre, 1.75, o), 0);
  EXPECT_EQ(gridCube({0.99f, 1.14f, 3.89f}, centre, 1.75, o), 63);
  EXPECT_EQ(gridCube({1.01f, 0.0f, 3.0f}, centre, 1.75, o), -1);
  // The grid scales with the person's height: 0.3 m right of the centre is cube x 2 for 1.75 m, 3 for 0.875 m.
  EXPECT_EQ(gridCube({0.3f, 0.01f, 3.01f}, centre, 1.75, o) % 4, 2);
  EXPECT_EQ(gridCube({0.3f, 0.01f, 3.01f}, centre, 0.875, o) % 4, 3);

  const cv::Mat s = flowDescriptor(handMade(), centre, 1.75, FlowDescriptorKind::SumFlow, o);
  ASSERT_EQ(s.cols, 192);
  ASSERT_EQ(s.type(), CV_32F);
  for (int j = 0; j < 192; ++j) {
    float want = 0;
    if (j == 2) want = 2.f / 3;
    if (j == 126) want = 1.f / 3;
    if (j == 127) want = 2.f / 3;
    EXPECT_FLOAT_EQ(s.at<float>(0, j), want) << j;
  }
  const cv::Mat m = flowDescriptor(handMade(), centre, 1.75, FlowDescriptorKind::MeanFlow, o);
  const float n = std::sqrt(0.25f + 1.f + 4.f);
  EXPECT_FLOAT_EQ(m.at<float>(0, 2), 2.f / n);
  EXPECT_FLOAT_EQ(m.at<float>(0, 126), 0.5f / n);
  EXPECT_FLOAT_EQ(m.at<float>(0, 127), 1.f / n);
  EXPECT_NEAR(cv::norm(m), 1.0, 1e-6);

  const cv::Mat z = flowDescriptor(MotionFlow(), centre, 1.75, FlowDescriptorKind::SumFlow, o);
  EXPECT_EQ(cv::countNonZero(z), 0);
  EXPECT_THROW(flowDescriptor(handMade(), centre, 0.0, FlowDescriptorKind::SumFlow, o), Error);
  EXPECT_THROW(flowDescriptor(handMade(), Eigen::Vector3f(NAN, 0, 0), 1.7, FlowDescriptorKind::SumFlow, o), Error);
  EXPECT_THROW(flowDescriptorKind("maxflow"), Error);
  EXPECT_EQ(flowDescriptorKind("meanflow"), FlowDescriptorKind::MeanFlow);
}

// A body facing a camera 2.5 m away (QVGA), rendered exactly (no sensor noise).
struct Shot {
  ColoredCloud all, arm;
};
Shot shoot(const sim::BodyShape& shape, const sim::Clothing& clothes, double flex, double stamp) {
  sim::JointAngles a;
  a.arm_right.flex = flex;
  sim::BodyPose pose = sim::poseFromAngles(a);
  pose.position = Eigen::Vector2d(2.5, 0.0);
  pose.heading = 3.14159265358979;
  const auto prims = sim::bodyPrimitives(shape, clothes, pose, 1);
  const Intrinsics in = Intrinsics::kinectV1().scaled(0.5);
  Pose T = Pose::Identity();
  T.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // camera x = world -y, y = world -z, z = world x
  T.translation() = Eigen::Vector3d(0, 0, 1.1);
  sim::RenderOutput out;
  sim::render(prims, {}, sim::Light{}, in, T, out);
  Frame f;
  f.stamp = stamp;
  f.depth = out.depth;
  f.color = out.color;
  f.depth_intrinsics = f.color_intrinsics = in;
  cv::Mat person = out.person == 1, arm;
  cv::Mat part8;
  out.part.convertTo(part8, CV_8U);
  arm = (part8 == int(sim::BodyPart::UpperArmRight)) | (part8 == int(sim::BodyPart::ForearmRight)) |
        (part8 == int(sim::BodyPart::HandRight));
  Shot s;
  s.all = voxelize(personCloud(f, person), 0.02);
  s.arm = voxelize(personCloud(f, arm), 0.02);
  return s;
}

TEST(FlowDescriptor, OnlyTheMovingArmHasFlow) {
  std::mt19937 rng(11);
  const sim::BodyShape shape = sim::BodyShape::standard(1.75);
  const sim::Clothing clothes = sim::Clothing::sample(rng);
  const Shot a = shoot(shape, clothes, 60.0, 0.0);
  const Shot b = shoot(shape, clothes, 64.0, 1.0 / 30);
  ASSERT_GT(a.all.size(), 500u);
  ASSERT_GT(b.arm.size(), 30u);
  const ActionOptions o;
  const MotionFlow f = computeMotionFlow(a.all, b.all, o);
  ASSERT_GT(f.size(), 10u);
  // Every surviving vector sits on the arm.
  for (const Eigen::Vector3f& p : f.position) {
    float best = 1e9f;
    for (const Eigen::Vector3f& q : b.arm.xyz) best = std::min(best, (p - q).norm());
    EXPECT_LT(best, 0.03f);
  }
  const Eigen::Vector3f c = cloudCentroid(b.all);
  std::set<int> arm_cubes;
  for (const Eigen::Vector3f& q : b.arm.xyz) arm_cubes.insert(gridCube(q, c, shape.height, o));
  const cv::Mat d = flowDescriptor(f, c, shape.height, FlowDescriptorKind::SumFlow, o);
  int nonzero = 0;
  for (int cube = 0; cube < 64; ++cube) {
    const bool moving = d.at<float>(0, 3 * cube) != 0 || d.at<float>(0, 3 * cube + 1) != 0 || d.at<float>(0, 3 * cube + 2) != 0;
    nonzero += moving;
    if (moving) {
      EXPECT_TRUE(arm_cubes.count(cube)) << "cube " << cube << " has flow but no arm";
    }
  }
  EXPECT_GE(nonzero, 1);
  EXPECT_LT(nonzero, 64 / 4);
}

}  // namespace
}  // namespace rgbd_people::action
