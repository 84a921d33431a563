// Skeleton estimator stages: assembly, link orientations, mirroring, smoothing, front/back
// (include/rgbd_people/pose/skeleton_estimator.h, src/pose/skeleton_assembly.h).
#include "rgbd_people/config/config.h"
#include "rgbd_people/pose/skeleton_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "../../src/pose/skeleton_assembly.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/sim/body.h"
#include "rgbd_people/sim/motion.h"
#include "rgbd_people/sim/tracker_skeleton.h"
#include "rgbd_people/suites/skeleton_data.h"

namespace rgbd_people::pose {
namespace {

using K = KinectJoint;
constexpr std::size_t k(K j) { return static_cast<std::size_t>(j); }

// A camera `distance` m in front of the world origin at 1.2 m height looking along world -x (a person
// with heading 0 at the origin faces it): optical z = world -x, y = world -z, x = y cross z = world +y.
Pose worldToCamera(double distance = 3.0) {
  Eigen::Matrix3d R_wc;  // columns: camera axes in the world
  R_wc.col(1) = Eigen::Vector3d(0, 0, -1);
  R_wc.col(2) = Eigen::Vector3d(-1, 0, 0);
  R_wc.col(0) = R_wc.col(1).cross(R_wc.col(2));
  Pose T_wc = Pose::Identity();
  T_wc.linear() = R_wc;
  T_wc.translation() = Eigen::Vector3d(distance, 0, 1.2);
  return T_wc.inverse();
}

Skeleton trueCamera(const sim::BodyPose& pose, double distance = 3.0) {
  const sim::BodyShape shape = sim::BodyShape::standard();
  return sim::toFrame(sim::bodySkeleton(shape, pose), worldToCamera(distance), "camera_optical");
}

Skeleton positionsOnly(const Skeleton& s) {
  Skeleton out(s.jointSet());
  for (std::size_t j = 0; j < s.size(); ++j) {
    out[j].position = s[j].position;
    out[j].state = s[j].state;
  }
  return out;
}

double angleDeg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b) * 180.0 / M_PI;
}

TEST(SkeletonEstimator, LinkOrientationsReproduceBodySkeleton) {
  const sim::BodyShape shape = sim::BodyShape::standard();
  std::vector<sim::BodyPose> poses;
  sim::BodyPose rest;
  rest.heading = 0.7;
  poses.push_back(rest);
  const sim::Gait gait = sim::Gait::forSpeed(shape, 1.3);
  for (double t : {0.1, 0.35, 0.6, 0.9}) poses.push_back(sim::placePose(sim::locomotionPose(shape, gait, t), {0, 0}, 2.5));
  double worst = 0;
  for (const auto& pose : poses) {
    const Skeleton truth = trueCamera(pose);
    Skeleton s = positionsOnly(truth);
    setLinkOrientations(s);
    for (std::size_t j = 0; j < 20; ++j) {
      ASSERT_TRUE(s[j].orientation.has_value());
      const double a = angleDeg(*s[j].orientation, *truth[j].orientation);
      worst = std::max(worst, a);
      EXPECT_LT(a, 8.0) << Skeleton::jointName(JointSet::Kinect20, j) << " heading " << pose.heading;
    }
  }
  RecordProperty("worst_orientation_error_deg", std::to_string(worst));
}

TEST(SkeletonEstimator, MirrorLeftRightTwiceIsIdentity) {
  const sim::BodyShape shape = sim::BodyShape::standard();
  Skeleton s = positionsOnly(trueCamera(sim::locomotionPose(shape, sim::Gait::forSpeed(shape, 1.3), 0.3)));
  s[k(K::HandLeft)].state = JointState::Inferred;
  s[k(K::FootRight)].state = JointState::NotTracked;
  setLinkOrientations(s);
  const Skeleton m = mirrorLeftRight(s);
  EXPECT_EQ(m[k(K::HandRight)].state, JointState::Inferred);
  EXPECT_EQ(m[k(K::FootLeft)].state, JointState::NotTracked);
  EXPECT_EQ(m[k(K::ElbowLeft)].position, s[k(K::ElbowRight)].position);
  EXPECT_EQ(m[k(K::Head)].position, s[k(K::Head)].position);
  // The mirrored person faces the other way.
  EXPECT_NE(sim::facingAway(s), sim::facingAway(m));
  const Skeleton back = mirrorLeftRight(m);
  for (std::size_t j = 0; j < 20; ++j) {
    EXPECT_EQ(back[j].position, s[j].position);
    EXPECT_EQ(back[j].state, s[j].state);
    ASSERT_TRUE(back[j].orientation && s[j].orientation);
    EXPECT_LT(angleDeg(*back[j].orientation, *s[j].orientation), 1e-6);
  }
}

detail::AssemblyInput inputFor(double height = 1.75) {
  detail::AssemblyInput in;
  in.expected = detail::standardBoneLengths(height);
  return in;
}

std::vector<std::vector<JointProposal>> proposalsAt(const Skeleton& s) {
  std::vector<std::vector<JointProposal>> p(kBodyClasses);
  for (std::size_t j = 0; j < 20; ++j) p[j].push_back({s[j].position, 100.0});
  return p;
}

TEST(SkeletonEstimator, AssemblyPicksTheBoneConsistentMode) {
  const Skeleton truth = trueCamera(sim::BodyPose{});
  auto proposals = proposalsAt(truth);
  // The strongest HandLeft mode lies 0.45 m from the wrist (the forest voting on the other hand).
  const Eigen::Vector3d wrong = truth[k(K::WristLeft)].position + Eigen::Vector3d(0.45, 0.1, 0.0);
  proposals[k(K::HandLeft)].insert(proposals[k(K::HandLeft)].begin(), JointProposal{wrong, 300.0});
  const detail::AssemblyResult r = detail::assembleSkeleton(proposals, inputFor());
  EXPECT_LT((r.skeleton[K::HandLeft].position - truth[k(K::HandLeft)].position).norm(), 1e-9);
  EXPECT_EQ(r.skeleton[K::HandLeft].state, JointState::Tracked);
  for (std::size_t j = 0; j < 20; ++j) {
    EXPECT_LT((r.skeleton[j].position - truth[j].position).norm(), 1e-9) << j;
    EXPECT_TRUE(r.from_mode[j]);
  }
  // Only a wrong mode: the hand is filled from the wrist along the rest direction (down the forearm), Inferred.
  proposals[k(K::HandLeft)].erase(proposals[k(K::HandLeft)].begin() + 1);
  const detail::AssemblyResult f = detail::assembleSkeleton(proposals, inputFor());
  EXPECT_EQ(f.skeleton[K::HandLeft].state, JointState::Inferred);
  EXPECT_FALSE(f.from_mode[k(K::HandLeft)]);
  EXPECT_LT((f.skeleton[K::HandLeft].position - truth[k(K::HandLeft)].position).norm(), 0.02);
  // No proposal at all and no previous frame: NotTracked, still finite.
  proposals[k(K::HandLeft)].clear();
  const detail::AssemblyResult n = detail::assembleSkeleton(proposals, inputFor());
  EXPECT_EQ(n.skeleton[K::HandLeft].state, JointState::NotTracked);
  EXPECT_TRUE(n.skeleton.finite());
  // With a previous frame, the fill follows its bone direction and the joint is Inferred.
  Skeleton previous = truth;
  previous[k(K::HandLeft)].position = truth[k(K::WristLeft)].position + Eigen::Vector3d(0, 0, -0.0851);
  detail::AssemblyInput in = inputFor();
  in.previous = &previous;
  const detail::AssemblyResult pv = detail::assembleSkeleton(proposals, in);
  EXPECT_EQ(pv.skeleton[K::HandLeft].state, JointState::Inferred);
  const Eigen::Vector3d dir = pv.skeleton[K::HandLeft].position - pv.skeleton[K::WristLeft].position;
  EXPECT_NEAR(dir.normalized().z(), -1.0, 1e-9);
}

TEST(SkeletonEstimator, AssemblyWeakModesAreInferred) {
  const Skeleton truth = trueCamera(sim::BodyPose{});
  auto proposals = proposalsAt(truth);
  proposals[k(K::FootRight)][0].weight = 5.0;  // < 0.1 x the median 100
  const detail::AssemblyResult r = detail::assembleSkeleton(proposals, inputFor());
  EXPECT_EQ(r.skeleton[K::FootRight].state, JointState::Inferred);
  EXPECT_EQ(r.skeleton[K::FootLeft].state, JointState::Tracked);
  EXPECT_EQ(r.skeleton.trackedCount(), 19u);
}

TEST(SkeletonEstimator, SmoothingReducesJitterAndFollowsMotion) {
  const SkeletonOptions o;
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.02);
  detail::JointFilter still, moving;
  double raw2 = 0, filtered2 = 0, lag = 0;
  const Eigen::Vector3d p0(0.2, -0.1, 2.5), v(1.0, 0.0, 0.3);
  const int frames = 120;
  for (int i = 0; i < frames; ++i) {
    const double t = i / 30.0, dt = i == 0 ? 0.0 : 1.0 / 30.0;
    const Eigen::Vector3d n(noise(rng), noise(rng), noise(rng));
    const Eigen::Vector3d out =
        still.update(p0 + n, dt, o.smoothing_process_noise, o.smoothing_measurement_noise, o.smoothing_gate_m);
    const Eigen::Vector3d truth_m = p0 + v * t;
    const Eigen::Vector3d out_m = moving.update(truth_m + n, dt, o.smoothing_process_noise,
                                                o.smoothing_measurement_noise, o.smoothing_gate_m);
    if (i >= 30) {
      raw2 += n.squaredNorm();
      filtered2 += (out - p0).squaredNorm();
      lag = std::max(lag, (out_m - truth_m).norm());
    }
  }
  EXPECT_LT(std::sqrt(filtered2), 0.6 * std::sqrt(raw2));
  EXPECT_LT(lag, 0.06);
  EXPECT_NEAR(moving.v.x(), 1.0, 0.25);
  // A jump beyond the gate restarts the joint at the measurement.
  const Eigen::Vector3d jump = still.p + Eigen::Vector3d(0.5, 0, 0);
  EXPECT_EQ(still.update(jump, 1.0 / 30, o.smoothing_process_noise, o.smoothing_measurement_noise, o.smoothing_gate_m),
            jump);
}

TEST(SkeletonEstimator, FacingStageUsesWalkingDirectionWithHysteresis) {
  const sim::BodyShape shape = sim::BodyShape::standard();
  // A person facing away from the camera (heading pi: walking along world -x, away from the camera at +x).
  sim::BodyPose pose = sim::placePose(sim::locomotionPose(shape, sim::Gait::forSpeed(shape, 1.3), 0.2), {0, 0}, M_PI);
  const Skeleton truth = trueCamera(pose);
  ASSERT_TRUE(sim::facingAway(truth));
  const Skeleton kinect_like = mirrorLeftRight(truth);  // sides swapped: it "faces" the camera
  ASSERT_FALSE(sim::facingAway(kinect_like));
  const Eigen::Vector3d away_velocity = worldToCamera().linear() * Eigen::Vector3d(-1.3, 0, 0);

  // Right sides, no other cue: kept.
  detail::FacingFilter a;
  EXPECT_FALSE(a.decide(truth, nullptr, std::nullopt, 5));
  // Swapped sides, walking away: the walking direction wins from the first frame.
  detail::FacingFilter b;
  EXPECT_TRUE(b.decide(kinect_like, nullptr, away_velocity, 5));
  EXPECT_TRUE(b.away);
  // A hypothesis once established switches only after `hysteresis` frames of contrary evidence.
  detail::FacingFilter c;
  for (int i = 0; i < 5; ++i) EXPECT_FALSE(c.decide(kinect_like, nullptr, -away_velocity, 5));
  for (int i = 0; i < 4; ++i) EXPECT_FALSE(c.decide(kinect_like, nullptr, away_velocity, 5)) << i;
  EXPECT_TRUE(c.decide(kinect_like, nullptr, away_velocity, 5));
  // Continuity: a frame whose sides jump against the previous output is mirrored back.
  detail::FacingFilter d;
  Skeleton previous = truth;
  EXPECT_FALSE(d.decide(truth, nullptr, std::nullopt, 5));
  EXPECT_TRUE(d.decide(kinect_like, &previous, std::nullopt, 5));
}

}  // namespace
}  // namespace rgbd_people::pose

// ---- the estimator on generated people (helper E's views) -----------------------------------------

namespace rgbd_people::pose {
namespace {

std::vector<suites::SkeletonView> views(const std::string& suite, int clips, int frames) {
  suites::SkeletonDataOptions o;
  o.suite = suite;
  o.seed = 5;
  o.clips = clips;
  o.frames_per_clip = frames;
  o.jobs = 1;
  return suites::generateSkeletonViews(o, Config{});
}

// One-hot probabilities of the true joint-region labels on every stride-th crop pixel.
PixelProbabilities oracle(const suites::SkeletonView& v, const PersonCrop& crop, int stride) {
  const cv::Mat labels = cropLabels(suites::jointRegionLabels(v), crop);
  PixelProbabilities p;
  std::vector<int> cls;
  for (int y = 0; y < labels.rows; y += stride)
    for (int x = 0; x < labels.cols; x += stride) {
      const int l = labels.at<std::uint8_t>(y, x);
      if (l >= kBodyClasses || !crop.mask.at<std::uint8_t>(y, x)) continue;
      p.pixels.emplace_back(x, y);
      cls.push_back(l);
    }
  p.probs = cv::Mat(static_cast<int>(cls.size()), kBodyClasses, CV_32F, cv::Scalar(0));
  for (std::size_t i = 0; i < cls.size(); ++i) p.probs.at<float>(static_cast<int>(i), cls[i]) = 1.0f;
  return p;
}

// Bounds of the oracle's mean error per joint, from the measured values (frontal / back, seed 5, 6 views
// each) with margin. The modes are the centres of the joints' body regions, a few cm from the joints:
// measured 1.7-7.1 cm on the trunk and head (hips placed from HipCenter), 5.5-9.1 cm on the shoulders,
// 1.5-9.6 cm on the limbs (ankles the worst).
double oracleBound(std::size_t j) {
  switch (static_cast<K>(j)) {
    case K::HipCenter: case K::Spine: case K::ShoulderCenter: case K::Head: case K::HipLeft: case K::HipRight:
      return 0.09;
    case K::ShoulderLeft: case K::ShoulderRight: return 0.12;
    default: return 0.13;
  }
}

TEST(SkeletonEstimator, OracleProbabilitiesGiveTheTrueJoints) {
  SkeletonEstimator est(SkeletonOptions{}, BodyPartForest{});
  for (const std::string suite : {"frontal", "back"}) {
    const auto vs = views(suite, 2, 3);
    ASSERT_GE(vs.size(), 5u);
    std::vector<double> err(20, 0.0);
    std::size_t n = 0;
    for (const auto& v : vs) {
      const PersonCrop crop = makePersonCrop(v.frame.depth, v.mask, v.frame.depth_intrinsics, est.options());
      const PixelProbabilities p = oracle(v, crop, est.options().stride);
      EstimateDebug debug;
      const auto s = est.fromProbabilities(p, crop, v.frame, -1, std::nullopt, v.height, &debug);
      ASSERT_TRUE(s.has_value());
      EXPECT_FALSE(debug.flipped) << suite;  // the oracle knows the person's own sides
      ASSERT_TRUE(s->finite());
      for (std::size_t j = 0; j < 20; ++j) err[j] += ((*s)[j].position - v.truth[j].position).norm();
      ++n;
    }
    std::string line;
    for (std::size_t j = 0; j < 20; ++j) {
      err[j] /= static_cast<double>(n);
      line += Skeleton::jointName(JointSet::Kinect20, j) + "=" + std::to_string(err[j]).substr(0, 5) + " ";
      EXPECT_LT(err[j], oracleBound(j)) << suite << " " << Skeleton::jointName(JointSet::Kinect20, j);
    }
    RecordProperty("oracle_error_m_" + suite, line);
    std::printf("oracle %s (%zu views): %s\n", suite.c_str(), n, line.c_str());
  }
}

TEST(SkeletonEstimator, OutputBonesStayWithinTheirBoundsWhateverTheProposals) {
  // Every hand and foot vote moved to the far corner of the crop: the assembly can only pick an
  // impossible mode or fill, and the last stage must bring every bone within the configured bounds.
  SkeletonEstimator est(SkeletonOptions{}, BodyPartForest{});
  const auto vs = views("frontal", 1, 2);
  ASSERT_FALSE(vs.empty());
  const auto& v = vs.front();
  const PersonCrop crop = makePersonCrop(v.frame.depth, v.mask, v.frame.depth_intrinsics, est.options());
  PixelProbabilities p = oracle(v, crop, est.options().stride);
  const std::vector<int> extremities{int(K::HandLeft), int(K::HandRight), int(K::FootLeft), int(K::FootRight)};
  for (int i = 0; i < p.probs.rows; ++i) {
    // Pixels of the top-left corner region vote for every extremity.
    if (p.pixels[std::size_t(i)].x < crop.depth.cols / 3 && p.pixels[std::size_t(i)].y < crop.depth.rows / 6) {
      p.probs.row(i).setTo(0);
      for (int c : extremities) p.probs.at<float>(i, c) = 0.25f;
    }
  }
  const auto s = est.fromProbabilities(p, crop, v.frame, -1, std::nullopt, v.height);
  ASSERT_TRUE(s.has_value());
  const detail::JointArray standard = detail::standardBoneLengths(v.height);
  for (const auto& [a, b] : Skeleton::bones(JointSet::Kinect20)) {
    const double length = ((*s)[std::size_t(b)].position - (*s)[std::size_t(a)].position).norm();
    EXPECT_GE(length, est.options().min_bone_ratio * standard[std::size_t(b)] - 1e-9) << Skeleton::jointName(JointSet::Kinect20, std::size_t(b));
    EXPECT_LE(length, est.options().max_bone_ratio * standard[std::size_t(b)] + 1e-9) << Skeleton::jointName(JointSet::Kinect20, std::size_t(b));
  }
}

TEST(SkeletonEstimator, EstimateChecksItsInput) {
  SkeletonEstimator est(SkeletonOptions{}, BodyPartForest{});
  Frame f;
  f.source = "walk_0042.png";
  EXPECT_THROW(est.estimate(f, cv::Mat(), -1), Error);  // no depth
  f.depth = cv::Mat(120, 160, CV_32FC1, cv::Scalar(2.0f));
  f.depth_intrinsics.fx = f.depth_intrinsics.fy = 131.25;
  f.depth_intrinsics.cx = 79.5;
  f.depth_intrinsics.cy = 59.5;
  f.depth_intrinsics.width = 160;
  f.depth_intrinsics.height = 120;
  for (const cv::Mat& bad : {cv::Mat(60, 80, CV_8UC1, cv::Scalar(255)), cv::Mat(120, 160, CV_16UC1, cv::Scalar(1))}) {
    try {
      est.estimate(f, bad, 3);
      ADD_FAILURE() << "a bad mask was accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("walk_0042.png"), std::string::npos) << e.what();
    }
  }
  // An empty mask or a handful of pixels: no skeleton (and no classification).
  cv::Mat mask(120, 160, CV_8UC1, cv::Scalar(0));
  EXPECT_FALSE(est.estimate(f, mask, 3).has_value());
  mask(cv::Rect(10, 10, 3, 3)).setTo(255);  // 36 crop pixels < 50
  EXPECT_FALSE(est.estimate(f, mask, 3).has_value());
}

TEST(SkeletonEstimator, TemporalStateIsDeterministicAndPerPerson) {
  const auto vs = views("frontal", 1, 4);
  ASSERT_EQ(vs.size(), 4u);
  auto run = [&](int person) {
    SkeletonEstimator est(SkeletonOptions{}, BodyPartForest{});
    std::vector<Skeleton> out;
    for (const auto& v : vs) {
      const PersonCrop crop = makePersonCrop(v.frame.depth, v.mask, v.frame.depth_intrinsics, est.options());
      const auto s = est.fromProbabilities(oracle(v, crop, 2), crop, v.frame, person, std::nullopt, v.height);
      EXPECT_TRUE(s.has_value());
      if (s) out.push_back(*s);
    }
    return out;
  };
  const auto a = run(7), b = run(7), stateless = run(-1);
  ASSERT_EQ(a.size(), 4u);
  ASSERT_EQ(b.size(), 4u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].person_id, 7);
    EXPECT_EQ(a[i].stamp, vs[i].frame.stamp);
    EXPECT_EQ(a[i].frame_id, vs[i].frame.frame_id);
    for (std::size_t j = 0; j < 20; ++j) {
      EXPECT_EQ(a[i][j].position, b[i][j].position);
      EXPECT_EQ(a[i][j].state, b[i][j].state);
      ASSERT_TRUE(a[i][j].orientation.has_value());
    }
  }
  // The first frame of a person equals the stateless estimate; later ones are smoothed (differ).
  for (std::size_t j = 0; j < 20; ++j) EXPECT_EQ(a[0][j].position, stateless[0][j].position);
  double diff = 0;
  for (std::size_t j = 0; j < 20; ++j) diff += (a[3][j].position - stateless[3][j].position).norm();
  EXPECT_GT(diff, 0.0);
}

// Side-agnostic assembly: each pair's modes come as one merged list (the wrong side strongest); the
// left axis alone decides the sides of shoulders and hips, the bones those of the limbs.
TEST(SkeletonEstimator, SideAgnosticAssemblyTakesItsSidesFromTheLeftAxis) {
  const Skeleton truth = trueCamera(sim::BodyPose{});
  auto proposals = proposalsAt(truth);
  for (const auto& [l, r] : Skeleton::symmetricPairs(JointSet::Kinect20)) {
    const std::vector<JointProposal> merged = {{truth[std::size_t(r)].position, 150.0},
                                               {truth[std::size_t(l)].position, 100.0}};
    proposals[std::size_t(l)] = merged;
    proposals[std::size_t(r)] = merged;
  }
  Eigen::Vector3d left, up;
  ASSERT_TRUE(detail::torsoAxes(truth, left, up));
  detail::AssemblyInput in = inputFor();
  in.left_axis = left.normalized();
  const detail::AssemblyResult r = detail::assembleSkeleton(proposals, in);
  for (std::size_t j = 0; j < 20; ++j) {
    EXPECT_LT((r.skeleton[j].position - truth[j].position).norm(), 1e-9) << Skeleton::jointName(JointSet::Kinect20, j);
    EXPECT_TRUE(r.from_mode[j]);
  }
  // The opposite axis (the person taken to face away): every pair swapped, limbs following their parents.
  in.left_axis = -left.normalized();
  const detail::AssemblyResult m = detail::assembleSkeleton(proposals, in);
  for (std::size_t j = 0; j < 20; ++j) {
    const std::size_t mj = std::size_t(Skeleton::mirrorJoint(JointSet::Kinect20, int(j)));
    EXPECT_LT((m.skeleton[j].position - truth[mj].position).norm(), 1e-9) << Skeleton::jointName(JointSet::Kinect20, j);
  }
  // A limb pair with one mode only (the other arm's hand occluded): it goes to the side whose wrist it
  // fits, the other hand is filled.
  const std::vector<JointProposal> lone = {{truth[k(K::HandRight)].position, 100.0}};
  proposals[k(K::HandLeft)] = lone;
  proposals[k(K::HandRight)] = lone;
  in.left_axis = left.normalized();
  const detail::AssemblyResult o = detail::assembleSkeleton(proposals, in);
  EXPECT_LT((o.skeleton[K::HandRight].position - truth[k(K::HandRight)].position).norm(), 1e-9);
  EXPECT_TRUE(o.from_mode[k(K::HandRight)]);
  EXPECT_FALSE(o.from_mode[k(K::HandLeft)]);
  EXPECT_LT((o.skeleton[K::HandLeft].position - truth[k(K::HandLeft)].position).norm(), 0.03);
}

// The root takes the HipCenter mode at the trunk's length from the ShoulderCenter mode, not a stronger stray
// mode 33 cm lower (frontal suite, seed 1: whole torsos 30 cm low); without a ShoulderCenter mode, the strongest.
TEST(SkeletonEstimator, RootModeFitsTheTrunkLength) {
  const Skeleton truth = trueCamera(sim::BodyPose{});
  auto proposals = proposalsAt(truth);
  const Eigen::Vector3d hc = truth[K::HipCenter].position;
  const Eigen::Vector3d down = (hc - truth[K::ShoulderCenter].position).normalized();
  proposals[k(K::HipCenter)] = {{hc + 0.33 * down, 32.0}, {hc, 13.0}};
  const detail::AssemblyInput in = inputFor();
  const detail::AssemblyResult r = detail::assembleSkeleton(proposals, in);
  EXPECT_LT((r.skeleton[K::HipCenter].position - hc).norm(), 1e-9);
  EXPECT_LT((r.skeleton[K::Spine].position - truth[K::Spine].position).norm(), 1e-9);
  proposals[k(K::ShoulderCenter)].clear();
  const detail::AssemblyResult n = detail::assembleSkeleton(proposals, in);
  EXPECT_LT((n.skeleton[K::HipCenter].position - (hc + 0.33 * down)).norm(), 1e-9);
}

// An ankle mode above its knee (a hand mode at the right distance from the knee) is not taken, nor is the
// fill pointed at it: the ankle goes down the rest pose instead (frontal suite: ankles 50-90 cm too high).
TEST(SkeletonEstimator, AnklesDoNotPointUpFromTheirKnees) {
  const Skeleton truth = trueCamera(sim::BodyPose{});
  auto proposals = proposalsAt(truth);
  const Eigen::Vector3d knee = truth[K::KneeLeft].position;
  const Eigen::Vector3d up = (truth[K::ShoulderCenter].position - truth[K::HipCenter].position).normalized();
  const double shin = (truth[K::AnkleLeft].position - knee).norm();
  proposals[k(K::AnkleLeft)] = {{knee + shin * up, 50.0}};
  const detail::AssemblyInput in = inputFor();
  const detail::AssemblyResult r = detail::assembleSkeleton(proposals, in);
  EXPECT_FALSE(r.from_mode[k(K::AnkleLeft)]);
  EXPECT_LT((r.skeleton[K::AnkleLeft].position - knee).dot(up), 0.0);
  EXPECT_LT((r.skeleton[K::AnkleLeft].position - truth[K::AnkleLeft].position).norm(), 0.08);
  // The same mode below the knee is taken.
  proposals[k(K::AnkleLeft)] = {{truth[K::AnkleLeft].position, 50.0}};
  EXPECT_TRUE(detail::assembleSkeleton(proposals, in).from_mode[k(K::AnkleLeft)]);
}

// The heading evidence of the true labels points along the person's true left axis, from the front and
// from the back; swapping the left and right classes reverses it exactly.
TEST(SkeletonEstimator, HeadingEvidenceFollowsThePersonsLeftAxis) {
  const SkeletonOptions o;
  for (const std::string suite : {"frontal", "back"}) {
    for (const auto& v : views(suite, 2, 1)) {
      const PersonCrop crop = makePersonCrop(v.frame.depth, v.mask, v.frame.depth_intrinsics, o);
      const PixelProbabilities p = oracle(v, crop, 2);
      Eigen::Vector3d left, up;
      ASSERT_TRUE(detail::torsoAxes(v.truth, left, up));
      const Eigen::Vector3d e = detail::headingEvidence(p, crop, up, o.heading_scale_m);
      ASSERT_GT(e.norm(), 0.05) << suite;
      EXPECT_GT(e.normalized().dot((left - left.dot(up.normalized()) * up.normalized()).normalized()), 0.8) << suite;
      EXPECT_LE(e.norm(), 1.0 + 1e-9);
      PixelProbabilities swapped = p;
      swapped.probs = p.probs.clone();
      for (const auto& [l, r] : Skeleton::symmetricPairs(JointSet::Kinect20)) {
        p.probs.col(l).copyTo(swapped.probs.col(r));
        p.probs.col(r).copyTo(swapped.probs.col(l));
      }
      const Eigen::Vector3d es = detail::headingEvidence(swapped, crop, up, o.heading_scale_m);
      EXPECT_LT((es + e).norm(), 1e-9 * (1.0 + e.norm())) << suite;
    }
  }
  EXPECT_EQ(detail::headingEvidence(PixelProbabilities{}, PersonCrop{}, Eigen::Vector3d(0, -1, 0), 0.08),
            Eigen::Vector3d::Zero());
  for (const auto& [key, value] : std::vector<std::pair<std::string, double>>{
           {"heading_scale_m", 0.0}, {"heading_decay", 1.0}, {"heading_velocity_weight", -0.1}}) {
    SkeletonOptions bad;
    if (key == "heading_scale_m") bad.heading_scale_m = value;
    if (key == "heading_decay") bad.heading_decay = value;
    if (key == "heading_velocity_weight") bad.heading_velocity_weight = value;
    try {
      bad.validate();
      ADD_FAILURE() << key << " = " << value << " was accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace rgbd_people::pose
