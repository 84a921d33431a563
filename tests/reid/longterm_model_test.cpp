// Long-term re-identification: body models of moving people (thesis 4.2.3): merging, voxel grid,
// per-part local ICP, MLS smoothing, PCD files; radius queries of the model index.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <random>
#include <vector>

#include "longterm_fixture.h"
#include "rgbd_people/core/error.h"
#include "support/test_support.h"

namespace rgbd_people::reid {
namespace {

struct Warped {
  Cloud points;
  std::vector<int> labels;
};
Warped warpedView(const sim::BodyShape& shape, const sim::JointAngles& a, double heading, const StandardPose* sp,
                  const LongTermReidOptions& o, StandardPose* made = nullptr) {
  const auto v = test::renderBody(shape, test::placed(a, 2.4, 0.0, heading));
  const StandardPose own = sp ? *sp : StandardPose::fromSkeleton(v.skeleton, o);
  if (made) *made = own;
  Warped w;
  w.points = toStandardPose(v.points, segmentBody(v.points, v.skeleton, o), v.skeleton, own, o, &w.labels);
  return w;
}

Cloud partOf(const Cloud& p, const std::vector<int>& l, int link) {
  Cloud out;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (l[i] == link) out.push_back(p[i]);
  }
  return out;
}

TEST(LongTermCloudModel, WithinRadiusEqualsBruteForce) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  Cloud pts;
  for (int i = 0; i < 2000; ++i) pts.emplace_back(u(rng), u(rng), u(rng));
  const CloudModel m(pts, 0.03);
  std::vector<std::size_t> got;
  for (int q = 0; q < 100; ++q) {
    const Eigen::Vector3f x(u(rng) * 1.3f, u(rng) * 1.3f, u(rng) * 1.3f);
    m.withinRadius(x, 0.08f, got);
    std::size_t want = 0;
    for (const auto& p : pts) want += (p - x).norm() <= 0.08f ? 1 : 0;
    EXPECT_EQ(got.size(), want);
    for (std::size_t i : got) EXPECT_LE((pts[i] - x).norm(), 0.08f + 1e-6f);
  }
}

TEST(LongTermBodyModel, LocalIcpPullsAMisplacedPartBack) {
  const sim::BodyShape shape = sim::BodyShape::standard(1.75);
  const int forearm = 5;  // ElbowLeft-WristLeft
  ASSERT_EQ(bodyLinks(JointSet::Kinect20)[forearm].child, static_cast<int>(KinectJoint::WristLeft));
  double error[2] = {0, 0};
  for (int with_icp = 0; with_icp < 2; ++with_icp) {
    LongTermReidOptions o;
    o.model_part_icp_iterations = with_icp ? 10 : 0;
    const Warped a = warpedView(shape, test::bentAngles(0.3), test::kPi, nullptr, o);
    Warped b = a;  // the same frame with the forearm misplaced by 1.4 cm (a noisy skeleton)
    for (std::size_t i = 0; i < b.points.size(); ++i) {
      if (b.labels[i] == forearm) b.points[i] += Eigen::Vector3f(0.012f, 0.0f, 0.008f);
    }
    BodyModelBuilder builder(JointSet::Kinect20, o);
    builder.add(a.points, a.labels);
    const std::size_t after_one = builder.points().size();
    builder.add(b.points, b.labels);
    EXPECT_EQ(builder.frames(), 2u);
    EXPECT_LT(builder.points().size(), after_one * 3 / 2);
    const CloudModel truth(partOf(a.points, a.labels, forearm), 0.02);
    error[with_icp] = fitness(partOf(builder.points(), builder.labels(), forearm), truth);
  }
  std::cout << "forearm of the model vs its true place: " << error[0] << " m without the local ICP, " << error[1]
            << " m with it\n";
  EXPECT_LT(error[1], 0.6 * error[0]);
}

TEST(LongTermBodyModel, MoreFramesCoverMoreOfAPerson) {
  const LongTermReidOptions o;
  const sim::BodyShape shape = sim::BodyShape::standard(1.7);
  StandardPose sp;
  const Warped first = warpedView(shape, test::standardAngles(o), test::kPi, nullptr, o, &sp);
  BodyModelBuilder builder(JointSet::Kinect20, o);
  builder.add(first.points, first.labels);
  const Warped held_out = warpedView(shape, test::bentAngles(2.2), test::kPi - 0.9, &sp, o);
  const double one = fitness(held_out.points, CloudModel(builder.finish(), o.grid_cell_m));
  for (double h : {test::kPi + 0.8, test::kPi - 0.8, test::kPi + 1.4}) {
    const Warped w = warpedView(shape, test::bentAngles(h), h, &sp, o);
    builder.add(w.points, w.labels);
  }
  const Cloud model = builder.finish();
  const double four = fitness(held_out.points, CloudModel(model, o.grid_cell_m));
  std::cout << "held-out frame vs a model of 1 frame: " << one << " m, of 4 frames: " << four << " m (" << model.size()
            << " points)\n";
  EXPECT_LT(four, 0.7 * one);
  EXPECT_THROW(BodyModelBuilder(JointSet::Kinect20, o).finish(), Error);
  EXPECT_THROW(builder.add(first.points, std::vector<int>(3, 0)), Error);
  EXPECT_THROW(builder.add({Eigen::Vector3f(0, 0, 0)}, {99}), Error);
}

TEST(LongTermBodyModel, MlsSmoothsANoisyPlane) {
  std::mt19937 rng(4);
  std::normal_distribution<float> noise(0.0f, 0.003f);
  Cloud plane;
  for (int i = 0; i < 40; ++i) {
    for (int j = 0; j < 40; ++j) plane.emplace_back(0.01f * i, 0.01f * j, noise(rng));
  }
  auto rms = [](const Cloud& c) {
    double s = 0;
    for (const auto& p : c) s += double(p.z()) * p.z();
    return std::sqrt(s / double(c.size()));
  };
  const Cloud smooth = smoothMls(plane, 0.03);
  ASSERT_EQ(smooth.size(), plane.size());
  std::cout << "MLS on a plane with 3 mm noise: rms " << rms(plane) << " -> " << rms(smooth) << " m\n";
  EXPECT_LT(rms(smooth), 0.4 * rms(plane));
  const Cloud same = smoothMls(plane, 0.0);
  EXPECT_EQ(same[17], plane[17]);
  EXPECT_THROW(smoothMls(plane, -1.0), Error);
}

TEST(LongTermBodyModel, PcdRoundTrip) {
  const Cloud c = {{0.1f, -0.2f, 0.3f}, {1e-3f, 2.5f, -0.75f}, {0.0f, 0.0f, 1.0f}};
  const std::string path = rgbd_people::test::tempDir() + "/longterm_model.pcd";
  saveCloudPcd(path, c);
  const Cloud back = loadCloudPcd(path);
  ASSERT_EQ(back.size(), c.size());
  for (std::size_t i = 0; i < c.size(); ++i) EXPECT_EQ(back[i], c[i]);
  EXPECT_THROW(saveCloudPcd(path, Cloud{}), Error);
  EXPECT_THROW(loadCloudPcd(rgbd_people::test::tempDir() + "/no_such_model.pcd"), Error);
}

}  // namespace
}  // namespace rgbd_people::reid
