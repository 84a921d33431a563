// Long-term re-identification: the skeleton descriptor of 4.2.4, its classifiers (4.2.6) and the
// combination with Point Cloud Matching (eq. 4.11).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>
#include <vector>

#include "longterm_fixture.h"
#include "rgbd_people/core/error.h"

namespace rgbd_people::reid {
namespace {

TEST(LongTermSkeletonDescriptor, ThirteenFeaturesEqualTheirAnalyticValues) {
  const sim::BodyShape s = sim::BodyShape::standard(1.75);
  const Skeleton sk = sim::bodySkeleton(s, test::placed(sim::JointAngles{}, 0.5, -1.0, 0.8), JointSet::Kinect20);
  // rest pose with JointAngles' defaults: arms 5 deg out, elbows 8 deg bent
  sim::JointAngles straight;
  straight.arm_left = {0, 0, 0, 0, 0};
  straight.arm_right = {0, 0, 0, 0, 0};
  const Skeleton rest = sim::bodySkeleton(s, test::placed(straight, 0.5, -1.0, 0.8), JointSet::Kinect20);
  const SkeletonDescriptor d = skeletonDescriptor(rest, Eigen::Vector3d::UnitZ(), 0.0);
  const double sy = 0.5 * s.shoulderJointSeparation(), hy = 0.5 * s.hipJointSeparation();
  const double neck = s.hipCentreHeight() + s.lower_trunk + s.upper_trunk;
  const double torso_len = s.lower_trunk + s.upper_trunk + s.pelvis_drop;
  const double arm = s.upper_arm + s.forearm + 0.45 * s.hand;
  const double want[13] = {neck + s.neck_head,
                           neck,
                           sy,
                           sy,
                           std::hypot(sy, s.upper_trunk),
                           arm,
                           arm,
                           s.thigh,
                           s.thigh,
                           torso_len,
                           2 * hy,
                           torso_len / s.thigh,
                           torso_len / s.thigh};
  for (int f = 0; f < 13; ++f) EXPECT_NEAR(d[static_cast<std::size_t>(f)], want[f], 1e-9) << "feature " << char('a' + f);
  // Lengths do not depend on the pose; the NiTE skeleton gives the same descriptor.
  const Skeleton bent = sim::bodySkeleton(s, test::placed(test::bentAngles(), 3, 1, -2), JointSet::Kinect20);
  const SkeletonDescriptor db = skeletonDescriptor(bent, Eigen::Vector3d::UnitZ(), 0.0);
  for (int f : {2, 3, 4, 7, 8, 10}) EXPECT_NEAR(db[static_cast<std::size_t>(f)], want[f], 1e-9) << char('a' + f);
  const SkeletonDescriptor dn = skeletonDescriptor(sim::bodySkeleton(s, test::placed(straight, 0.5, -1.0, 0.8), JointSet::Nite15),
                                                   Eigen::Vector3d::UnitZ(), 0.0);
  for (int f = 0; f < 13; ++f) EXPECT_NEAR(dn[static_cast<std::size_t>(f)], d[static_cast<std::size_t>(f)], 1e-12);
  // In the camera frame with the ground plane of the camera's height: same heights.
  const Pose T = test::testCamera();
  const Skeleton cam = sim::toFrame(rest, T.inverse(), "camera_optical");
  const Eigen::Vector3d up = T.linear().transpose() * Eigen::Vector3d::UnitZ();
  const GroundPlane ground(up.x(), up.y(), up.z(), T.translation().z());
  const SkeletonDescriptor dc = skeletonDescriptor(cam, ground);
  for (int f = 0; f < 13; ++f) EXPECT_NEAR(dc[static_cast<std::size_t>(f)], d[static_cast<std::size_t>(f)], 1e-9);
  Skeleton bad = rest;
  bad[KinectJoint::Head].position.z() = std::nan("");
  EXPECT_THROW(skeletonDescriptor(bad, Eigen::Vector3d::UnitZ(), 0.0), Error);
  EXPECT_THROW(skeletonDescriptor(rest, Eigen::Vector3d(0, 0, 2), 0.0), Error);
}

// Descriptors of generated people in several poses, with tracker-like joint noise (1 cm per axis).
struct Data {
  std::vector<SkeletonDescriptor> train, test;
  std::vector<int> train_label, test_label;
};
Data people(int count, int frames, unsigned seed, double noise_m = 0.01) {
  Data d;
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_m);
  for (int p = 0; p < count; ++p) {
    const sim::BodyShape shape = sim::BodyShape::sample(rng);
    for (int f = 0; f < 2 * frames; ++f) {
      Skeleton sk = sim::bodySkeleton(shape, test::placed(test::bentAngles(0.4 * f), 0, 0, 0.3 * f), JointSet::Kinect20);
      for (std::size_t j = 0; j < sk.size(); ++j) sk[j].position += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      const SkeletonDescriptor x = skeletonDescriptor(sk, Eigen::Vector3d::UnitZ(), 0.0);
      (f % 2 ? d.test : d.train).push_back(x);
      (f % 2 ? d.test_label : d.train_label).push_back(100 + p);
    }
  }
  return d;
}

double rank1(const SkeletonClassifier& c, const Data& d) {
  int right = 0;
  for (std::size_t i = 0; i < d.test.size(); ++i) {
    const int best = argmin(c.distances(d.test[i]));
    right += c.subjects()[static_cast<std::size_t>(best)] == d.test_label[i] ? 1 : 0;
  }
  return double(right) / double(d.test.size());
}

TEST(LongTermSkeletonClassifiers, NearestNeighbourOneVsAllAndGenericSvm) {
  const LongTermReidOptions o;
  const Data d = people(6, 12, 5);
  const SkeletonNearestNeighbour nn(d.train, d.train_label);
  ASSERT_EQ(nn.subjects().size(), 6u);
  EXPECT_EQ(nn.subjects().front(), 100);
  const SkeletonOneVsAllSvm ova(d.train, d.train_label, o);
  const SkeletonGenericSvm generic(d.train, d.train_label, o);
  const double r_nn = rank1(nn, d), r_ova = rank1(ova, d), r_gen = rank1(generic, d);
  std::cout << "rank-1 on 6 generated people (1 cm joint noise): nn " << r_nn << ", one-vs-all " << r_ova
            << ", generic " << r_gen << "\n";
  // Measured: nn 0.65, one-vs-all 0.76, generic 0.63 (chance: 0.17).
  EXPECT_GT(r_nn, 0.5);
  EXPECT_GT(r_ova, 0.6);
  EXPECT_GT(r_gen, 0.5);
  // A training descriptor is its own nearest neighbour at distance 0.
  EXPECT_EQ(nn.distances(d.train[3])[0], 0.0);
  // The generic SVM: same-person pairs score higher than different-person pairs on average.
  double same = 0, diff = 0;
  for (std::size_t i = 0; i + 1 < d.test.size(); i += 2) {
    same += generic.sameness(d.test[i], d.train[i]);
    diff += generic.sameness(d.test[i], d.train[(i + 24) % d.train.size()]);
  }
  EXPECT_GT(same, diff);
}

TEST(LongTermSkeletonClassifiers, GenericSvmAdmitsNewPeopleWithoutRetraining) {
  const LongTermReidOptions o;
  const Data train = people(5, 10, 21);
  SkeletonGenericSvm generic(train.train, train.train_label, o);
  const Data fresh = people(3, 10, 99);  // other bodies, labels 100-102 -> shift to 200-202
  std::vector<int> labels;
  for (int l : fresh.train_label) labels.push_back(l + 100);
  generic.add(fresh.train, labels);
  ASSERT_EQ(generic.subjects().size(), 8u);
  int right = 0;
  for (std::size_t i = 0; i < fresh.test.size(); ++i) {
    const int best = argmin(generic.distances(fresh.test[i]));
    right += generic.subjects()[static_cast<std::size_t>(best)] == fresh.test_label[i] + 100 ? 1 : 0;
  }
  const double r = double(right) / double(fresh.test.size());
  std::cout << "generic SVM, 3 people added without retraining (8 in the gallery): rank-1 " << r << "\n";
  EXPECT_GT(r, 0.5);
}

TEST(LongTermSkeletonClassifiers, RejectBadInput) {
  const LongTermReidOptions o;
  const Data d = people(2, 3, 1);
  EXPECT_THROW(SkeletonNearestNeighbour({}, {}), Error);
  EXPECT_THROW(SkeletonNearestNeighbour(d.train, {1}), Error);
  std::vector<int> one(d.train.size(), 7);
  EXPECT_THROW(SkeletonOneVsAllSvm(d.train, one, o), Error);
  EXPECT_THROW(SkeletonGenericSvm(d.train, one, o), Error);
  const SkeletonNearestNeighbour nn(d.train, d.train_label);
  SkeletonDescriptor nan = d.test[0];
  nan[4] = std::nan("");
  EXPECT_THROW(nn.distances(nan), Error);
  RbfSvm svm;
  EXPECT_THROW(svm.train({{1.0}, {2.0}}, {1, 1}, 1.0, 1.0), Error);
  EXPECT_THROW(svm.train({{1.0}, {2.0}}, {1, 0}, 1.0, 1.0), Error);
  EXPECT_THROW(svm.train({{1.0}, {2.0}}, {1, -1}, 0.0, 1.0), Error);
}

TEST(LongTermSkeletonClassifiers, RbfSvmSeparatesARing) {
  // Inside a circle vs outside: not linearly separable, the RBF machine separates it.
  std::vector<std::vector<double>> x;
  std::vector<int> y;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int i = 0; i < 300; ++i) {
    const double a = u(rng), b = u(rng);
    const double r = std::hypot(a, b);
    if (std::abs(r - 1.2) < 0.15) continue;
    x.push_back({a, b});
    y.push_back(r < 1.2 ? 1 : -1);
  }
  RbfSvm svm;
  svm.train(x, y, 10.0, 1.0);
  int right = 0;
  for (std::size_t i = 0; i < x.size(); ++i) right += (svm.decision(x[i]) > 0) == (y[i] > 0) ? 1 : 0;
  EXPECT_GT(double(right) / double(x.size()), 0.97);
  EXPECT_GT(svm.decision({0.0, 0.0}), 0.0);
  EXPECT_LT(svm.decision({1.9, 1.9}), 0.0);
  EXPECT_GT(svm.supportVectors(), 0u);
}

TEST(LongTermCombination, FitnessTimesSkeletonDistance) {
  const std::vector<double> f = {0.02, 0.01, 0.03}, s = {0.1, 0.5, 0.05};
  const auto d = combineDistances(f, s);
  ASSERT_EQ(d.size(), 3u);
  EXPECT_DOUBLE_EQ(d[0], 0.002);
  EXPECT_DOUBLE_EQ(d[1], 0.005);
  EXPECT_DOUBLE_EQ(d[2], 0.0015);
  EXPECT_EQ(argmin(d), 2);
  EXPECT_EQ(argmin(f), 1);
  EXPECT_EQ(argmin({}), -1);
  EXPECT_THROW(combineDistances(f, {1.0}), Error);
}

}  // namespace
}  // namespace rgbd_people::reid
