// The 2D descriptors at the skeleton joints (src/reid/descriptors2d.cpp, brief.cpp, freak.cpp):
// sizes and metrics, which rows are valid, scale behaviour through eq. 4.1, rotation behaviour,
// known answers on uniform patches, the support of the patterns, determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "../../src/reid/box_sampler.h"
#include "../../src/reid/brief.h"
#include "../../src/reid/factories.h"
#include "../../src/reid/freak.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/reid/signature.h"

namespace rgbd_people::reid {
namespace {

const std::vector<std::string> kMethods{"sift", "orb", "brisk", "akaze", "brief", "freak"};

// Smooth random texture, grey in all three channels (so the grey image is the texture itself).
cv::Mat texture(int width, int height, int seed, double blur) {
  cv::RNG rng(static_cast<std::uint64_t>(seed));
  cv::Mat noise(height, width, CV_32F);
  rng.fill(noise, cv::RNG::UNIFORM, 0.0, 1.0);
  cv::GaussianBlur(noise, noise, cv::Size(0, 0), blur);
  cv::normalize(noise, noise, 10, 245, cv::NORM_MINMAX);
  cv::Mat grey, bgr;
  noise.convertTo(grey, CV_8U);
  cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
  return bgr;
}

// Kinect20 skeleton whose joint i projects (through K) to pixels[i], all at depth z, all Tracked.
Skeleton skeletonAt(const Intrinsics& K, const std::vector<cv::Point2f>& pixels, double z, JointSet set = JointSet::Kinect20) {
  Skeleton sk(set);
  for (std::size_t i = 0; i < sk.size(); ++i) {
    sk[i].position = K.backproject(pixels[i].x, pixels[i].y, z);
    sk[i].state = JointState::Tracked;
  }
  return sk;
}

PersonView viewOf(const cv::Mat& colour, const Intrinsics& K, const Skeleton& sk) {
  PersonView v;
  v.frame.color = colour;
  v.frame.color_intrinsics = K;
  v.frame.index = 42;
  v.frame.stamp = 3.25;
  v.mask = cv::Mat(colour.size(), CV_8U, cv::Scalar(255));
  v.skeleton = sk;
  v.person = 7;
  v.sequence = 2;
  return v;
}

// 20 joints on a 5 x 4 grid of a 320 x 240 image, 60 x 53 px apart (discs of r = 13 px never overlap).
std::vector<cv::Point2f> gridPixels() {
  std::vector<cv::Point2f> p;
  for (int i = 0; i < 20; ++i) p.emplace_back(40.0f + 60.0f * float(i % 5), 40.0f + 53.0f * float(i / 5));
  return p;
}

const Intrinsics kBaseK = Intrinsics::kinectV1().scaled(0.5);  // 320 x 240, f = 262.5: r = 13.1 px at 2 m
constexpr double kZ = 2.0;

Signature run2d(const std::string& method, const PersonView& v, bool nhf = false) {
  ReidOptions o;
  o.method = method;
  o.no_hands_feet = nhf;
  o.sides = JointSides::Skeleton;  // grid skeletons are no people: their sides as given (viewer sides: viewer_sides_test)
  return makeExtractor(o)->compute(v);
}

double rowDistance(const Signature& a, int i, const Signature& b, int j) {
  return cv::norm(a.rows.row(i), b.rows.row(j), a.metric == Metric::Hamming ? cv::NORM_HAMMING : cv::NORM_L2);
}

// Mean distance of the same joint in a and b, and of joint i in a to joint i + 1 in a (other patches).
std::pair<double, double> sameVsOther(const Signature& a, const Signature& b) {
  double same = 0, other = 0;
  int ns = 0, no = 0;
  for (int i = 0; i < a.rows.rows; ++i) {
    if (!a.valid[std::size_t(i)]) continue;
    if (b.valid[std::size_t(i)]) same += rowDistance(a, i, b, i), ++ns;
    const int j = (i + 1) % a.rows.rows;
    if (a.valid[std::size_t(j)]) other += rowDistance(a, i, a, j), ++no;
  }
  EXPECT_GT(ns, 10);
  EXPECT_GT(no, 10);
  return {same / std::max(ns, 1), other / std::max(no, 1)};
}

TEST(Descriptors2d, SizesMetricsAndTypes) {
  const std::vector<int> dims{128, 32, 64, 61, 32, 64};
  const PersonView v = viewOf(texture(320, 240, 1, 2.0), kBaseK, skeletonAt(kBaseK, gridPixels(), kZ));
  for (std::size_t m = 0; m < kMethods.size(); ++m) {
    ReidOptions o;
    o.method = kMethods[m];
    const auto e = makeExtractor(o);
    EXPECT_EQ(e->name(), kMethods[m]);
    EXPECT_TRUE(e->perJoint());
    EXPECT_EQ(e->dims(), dims[m]) << kMethods[m];
    const Signature s = e->compute(v);
    EXPECT_EQ(s.method, kMethods[m]);
    EXPECT_EQ(s.metric, kMethods[m] == "sift" ? Metric::L2 : Metric::Hamming);
    EXPECT_EQ(s.rows.type(), kMethods[m] == "sift" ? CV_32F : CV_8U);
    EXPECT_EQ(s.rows.rows, 20);
    EXPECT_EQ(s.rows.cols, dims[m]);
    EXPECT_EQ(s.valid.size(), 20u);
    EXPECT_EQ(s.state.size(), 20u);
    EXPECT_EQ(std::count(s.valid.begin(), s.valid.end(), 1), 20) << kMethods[m];
    EXPECT_EQ(s.person, 7);
    EXPECT_EQ(s.sequence, 2);
    EXPECT_EQ(s.frame, 42);
    EXPECT_EQ(s.stamp, 3.25);
    EXPECT_EQ(s.set, JointSet::Kinect20);
    for (int i = 0; i < 20; ++i) EXPECT_GT(cv::countNonZero(s.rows.row(i)), 0) << kMethods[m] << " joint " << i;
  }
  for (const char* other : {"surf", "pfh", "global-hist", "sift-keypoints", "SIFT", ""}) {
    ReidOptions o;
    o.method = other;
    EXPECT_EQ(detail::make2dExtractor(o), nullptr) << other;
  }
}

// The same scene at twice the resolution (image, intrinsics and so the joints' pixels and eq. 4.1
// radius doubled): descriptors of a joint stay close, far closer than those of another joint.
TEST(Descriptors2d, ScaleThroughTheEq41Radius) {
  const cv::Mat fine = texture(640, 480, 2, 5.0);
  cv::Mat coarse;
  cv::resize(fine, coarse, cv::Size(320, 240), 0, 0, cv::INTER_AREA);
  const Skeleton sk = skeletonAt(kBaseK, gridPixels(), kZ);
  const PersonView v1 = viewOf(coarse, kBaseK, sk), v2 = viewOf(fine, kBaseK.scaled(2.0), sk);
  const ReidOptions defaults;
  EXPECT_NEAR(jointKeypoints(v2, defaults)[3].radius_px, 2 * jointKeypoints(v1, defaults)[3].radius_px, 1e-3);
  for (const std::string& m : kMethods) {
    const auto [same, other] = sameVsOther(run2d(m, v1), run2d(m, v2));
    // Measured: SIFT 0.06, ORB 0.17, BRISK 0.02, AKAZE 0.06, BRIEF 0.007, FREAK 0.012.
    EXPECT_LT(same, 0.3 * other) << m << ": same joint " << same << ", other joint " << other;
  }
}

// Turned by 90 degrees about the image: upright descriptors (SIFT, ORB, AKAZE, BRIEF, FREAK as the
// extractor runs it) change as much as for another patch; BRISK (OpenCV always orients it) does not.
TEST(Descriptors2d, RotationByNinetyDegrees) {
  const cv::Mat img = texture(320, 240, 3, 2.0);
  cv::Mat turned;
  cv::rotate(img, turned, cv::ROTATE_90_CLOCKWISE);  // (u, v) -> (239 - v, u)
  Intrinsics K2 = kBaseK;
  K2.width = 240;
  K2.height = 320;
  K2.cx = 239 - kBaseK.cy;
  K2.cy = kBaseK.cx;
  std::vector<cv::Point2f> px = gridPixels(), px2;
  for (const auto& p : px) px2.emplace_back(239.0f - p.y, p.x);
  const PersonView a = viewOf(img, kBaseK, skeletonAt(kBaseK, px, kZ));
  const PersonView b = viewOf(turned, K2, skeletonAt(K2, px2, kZ));
  for (const std::string& m : kMethods) {
    const auto [same, other] = sameVsOther(run2d(m, a), run2d(m, b));
    if (m == "brisk") {
      EXPECT_LT(same, 0.5 * other) << m << ": " << same << " vs " << other;
    } else {
      EXPECT_GT(same, 0.7 * other) << m << ": " << same << " vs " << other;
    }
  }
  // FREAK with its orientation (the class; the extractor keeps it upright) follows the turn.
  cv::Mat g1, g2;
  cv::cvtColor(img, g1, cv::COLOR_BGR2GRAY);
  cv::cvtColor(turned, g2, cv::COLOR_BGR2GRAY);
  const detail::BoxSampler s1(g1), s2(g2);
  double same = 0, other = 0;
  std::vector<cv::Mat> d1, d2;
  for (std::size_t i = 0; i < px.size(); ++i) {
    cv::Mat r1(1, detail::Freak::kBytes, CV_8U), r2(1, detail::Freak::kBytes, CV_8U);
    detail::Freak::describe(s1, px[i], 13.0, detail::Freak::orientation(s1, px[i], 13.0), r1.ptr());
    detail::Freak::describe(s2, px2[i], 13.0, detail::Freak::orientation(s2, px2[i], 13.0), r2.ptr());
    d1.push_back(r1);
    d2.push_back(r2);
  }
  for (std::size_t i = 0; i < px.size(); ++i) {
    same += cv::norm(d1[i], d2[i], cv::NORM_HAMMING);
    other += cv::norm(d1[i], d1[(i + 1) % px.size()], cv::NORM_HAMMING);
  }
  EXPECT_LT(same, 0.35 * other) << "oriented FREAK: " << same << " vs " << other;
}

// A uniform image: every BRIEF and FREAK test is "not brighter", all bits zero, rows still valid.
TEST(Descriptors2d, UniformPatchGivesZeroBits) {
  const cv::Mat flat(240, 320, CV_8UC3, cv::Scalar(90, 90, 90));
  const PersonView v = viewOf(flat, kBaseK, skeletonAt(kBaseK, gridPixels(), kZ));
  for (const char* m : {"brief", "freak"}) {
    const Signature s = run2d(m, v);
    EXPECT_EQ(std::count(s.valid.begin(), s.valid.end(), 1), 20) << m;
    EXPECT_EQ(cv::countNonZero(s.rows), 0) << m;
  }
  // One bright pixel-sized step: the tests whose second point is on the bright half are set.
  cv::Mat half(240, 320, CV_8U, cv::Scalar(50));
  half(cv::Rect(160, 0, 160, 240)).setTo(200);
  const detail::BoxSampler sampler(half);
  std::uint8_t bits[detail::Brief::kBytes];
  const cv::Point2f c(160 - 0.5f, 120);  // the step is the vertical line x = 159.5
  detail::Brief::describe(sampler, c, 40.0, bits);
  const auto& tests = detail::Brief::pattern();
  for (int k = 0; k < detail::Brief::kTests; ++k) {
    const double xp = c.x + 40.0 * tests[std::size_t(k)].p.x, xq = c.x + 40.0 * tests[std::size_t(k)].q.x;
    if (std::fabs(xp - c.x) < 6 || std::fabs(xq - c.x) < 6) continue;  // smoothing square straddles the step
    const bool expected = xq > c.x && xp < c.x;
    EXPECT_EQ(bool(bits[k / 8] & (1u << (k % 8))), expected) << "test " << k;
  }
}

// The patterns: BRIEF's 256 Gaussian tests within 0.875 r, FREAK's 43 fields reaching r, 512 distinct
// pairs, 42 orientation pairs; pixels beyond the reach never change a descriptor, pixels inside do.
TEST(Descriptors2d, PatternsAndSupport) {
  const auto& tests = detail::Brief::pattern();
  ASSERT_EQ(tests.size(), 256u);
  double sum2 = 0;
  for (const auto& t : tests) {
    EXPECT_LE(std::hypot(t.p.x, t.p.y), 0.875 + 1e-12);
    EXPECT_LE(std::hypot(t.q.x, t.q.y), 0.875 + 1e-12);
    sum2 += t.p.x * t.p.x + t.p.y * t.p.y + t.q.x * t.q.x + t.q.y * t.q.y;
  }
  const double sigma = std::sqrt(sum2 / (4.0 * 256));  // per-coordinate spread: 0.4, a bit less (truncated)
  EXPECT_GT(sigma, 0.3);
  EXPECT_LT(sigma, 0.4);
  EXPECT_EQ(detail::Freak::fields().size(), 43u);
  double reach = 0;
  for (const auto& f : detail::Freak::fields()) reach = std::max(reach, std::hypot(f.centre.x, f.centre.y) + f.half_side);
  EXPECT_NEAR(reach, 1.0, 1e-9);
  const auto& pairs = detail::Freak::pairs();
  EXPECT_EQ(pairs.size(), 512u);
  const std::set<std::pair<int, int>> distinct(pairs.begin(), pairs.end());
  EXPECT_EQ(distinct.size(), 512u);
  EXPECT_EQ(detail::Freak::orientationPairs().size(), 42u);

  const cv::Mat base = texture(200, 200, 4, 2.0), noise = texture(200, 200, 5, 2.0);
  cv::Mat g0, gn;
  cv::cvtColor(base, g0, cv::COLOR_BGR2GRAY);
  cv::cvtColor(noise, gn, cv::COLOR_BGR2GRAY);
  const cv::Point2f c(100.3f, 99.6f);
  const double r = 30.0;
  auto replaced = [&](double from, double to) {  // base with noise where from < |p - c| <= to
    cv::Mat g = g0.clone();
    for (int y = 0; y < g.rows; ++y)
      for (int x = 0; x < g.cols; ++x) {
        const double d = std::hypot(x - c.x, y - c.y);
        if (d > from && d <= to) g.at<std::uint8_t>(y, x) = gn.at<std::uint8_t>(y, x);
      }
    return g;
  };
  auto brief = [&](const cv::Mat& g) {
    cv::Mat d(1, detail::Brief::kBytes, CV_8U);
    detail::Brief::describe(detail::BoxSampler(g), c, r, d.ptr());
    return d;
  };
  auto freak = [&](const cv::Mat& g, double angle) {
    cv::Mat d(1, detail::Freak::kBytes, CV_8U);
    detail::Freak::describe(detail::BoxSampler(g), c, r, angle, d.ptr());
    return d;
  };
  const cv::Mat outside_brief = replaced(detail::Brief::kReach * r + 1.5, 1e9);
  const cv::Mat outside_freak = replaced(detail::Freak::kReach * r + 1.5, 1e9);
  const cv::Mat inside = replaced(-1, 0.5 * r);
  EXPECT_EQ(cv::norm(brief(g0), brief(outside_brief), cv::NORM_HAMMING), 0);
  EXPECT_GT(cv::norm(brief(g0), brief(inside), cv::NORM_HAMMING), 30);
  for (double angle : {0.0, 0.7}) {
    EXPECT_EQ(cv::norm(freak(g0, angle), freak(outside_freak, angle), cv::NORM_HAMMING), 0) << angle;
    EXPECT_GT(cv::norm(freak(g0, angle), freak(inside, angle), cv::NORM_HAMMING), 30) << angle;
  }
}

TEST(Descriptors2d, Deterministic) {
  const PersonView v = viewOf(texture(320, 240, 6, 2.0), kBaseK, skeletonAt(kBaseK, gridPixels(), kZ));
  for (const std::string& m : kMethods) {
    const Signature a = run2d(m, v), b = run2d(m, v);
    EXPECT_EQ(cv::norm(a.rows, b.rows, cv::NORM_INF), 0) << m;
    EXPECT_EQ(a.valid, b.valid) << m;
  }
}

// Rows of joints off the image, with a disc that leaves it, off the mask, or left out by NHF are
// zero with valid = 0; a joint just beside the mask (within the slack) is still described.
TEST(Descriptors2d, ValidRows) {
  std::vector<cv::Point2f> px = gridPixels();
  px[int(KinectJoint::Head)] = {-30.0f, 40.0f};                 // off the image
  px[int(KinectJoint::ShoulderCenter)] = {315.0f, 100.0f};      // disc of 13 px leaves the image
  PersonView v = viewOf(texture(320, 240, 7, 2.0), kBaseK, skeletonAt(kBaseK, px, kZ));
  v.skeleton[int(KinectJoint::Spine)].state = JointState::Inferred;  // described all the same (TJ/AJ: matching)
  const cv::Point2f off = px[int(KinectJoint::ElbowLeft)], beside = px[int(KinectJoint::ElbowRight)];
  v.mask(cv::Rect(int(off.x) - 20, int(off.y) - 20, 41, 41)).setTo(0);       // elbow 20 px from the mask
  v.mask(cv::Rect(int(beside.x) - 1, int(beside.y) - 20, 23, 41)).setTo(0);  // mask 2 px from the elbow
  const std::set<int> invalid{int(KinectJoint::Head), int(KinectJoint::ShoulderCenter), int(KinectJoint::ElbowLeft)};
  for (const std::string& m : kMethods) {
    for (bool nhf : {false, true}) {
      const Signature s = run2d(m, v, nhf);
      const std::vector<int> used = signatureJoints(JointSet::Kinect20, nhf);
      for (int i = 0; i < 20; ++i) {
        const bool expected = !invalid.count(i) && std::find(used.begin(), used.end(), i) != used.end();
        EXPECT_EQ(bool(s.valid[std::size_t(i)]), expected) << m << " nhf " << nhf << " joint " << i;
        if (!expected) {
          EXPECT_EQ(cv::countNonZero(s.rows.row(i)), 0) << m << " joint " << i;
        }
      }
      EXPECT_EQ(s.state[int(KinectJoint::Spine)], JointState::Inferred);
      EXPECT_EQ(std::count(s.valid.begin(), s.valid.end(), 1), nhf ? 12 - 3 : 20 - 3) << m;
    }
  }
  // NiTE skeletons: 15 rows.
  std::vector<cv::Point2f> px15 = gridPixels();
  px15.resize(15);
  const PersonView n = viewOf(texture(320, 240, 8, 2.0), kBaseK, skeletonAt(kBaseK, px15, kZ, JointSet::Nite15));
  for (const std::string& m : kMethods) {
    const Signature s = run2d(m, n);
    EXPECT_EQ(s.rows.rows, 15) << m;
    EXPECT_EQ(s.set, JointSet::Nite15);
    EXPECT_EQ(std::count(s.valid.begin(), s.valid.end(), 1), 15) << m;
  }
}

TEST(Descriptors2d, MalformedViewsThrow) {
  const PersonView good = viewOf(texture(320, 240, 9, 2.0), kBaseK, skeletonAt(kBaseK, gridPixels(), kZ));
  for (const std::string& m : kMethods) {
    PersonView v = good;
    v.frame.color = cv::Mat();
    EXPECT_THROW(run2d(m, v), Error) << m;
    v = good;
    v.mask = cv::Mat();
    EXPECT_THROW(run2d(m, v), Error) << m;
    v = good;
    v.mask = cv::Mat(100, 100, CV_8U, cv::Scalar(255));
    EXPECT_THROW(run2d(m, v), Error) << m;
    v = good;
    v.frame.color_intrinsics = Intrinsics();
    EXPECT_THROW(run2d(m, v), Error) << m;
    v = good;
    v.frame.color = cv::Mat(240, 320, CV_8UC1, cv::Scalar(0));
    EXPECT_THROW(run2d(m, v), Error) << m;
    // A mask on the depth grid (QQVGA depth, QVGA colour) is accepted.
    v = good;
    v.frame.depth = cv::Mat(120, 160, CV_32F, cv::Scalar(2.0f));
    v.mask = cv::Mat(120, 160, CV_8U, cv::Scalar(255));
    const Signature s = run2d(m, v);
    EXPECT_EQ(std::count(s.valid.begin(), s.valid.end(), 1), 20) << m;
  }
}

// Tiny and large radii (far and near people, or odd R): no exception; below 2 px nothing is
// described; a large disc is described where it fits.
TEST(Descriptors2d, ExtremeRadii) {
  const Intrinsics K = Intrinsics::kinectV1();
  std::vector<cv::Point2f> px;
  for (int i = 0; i < 20; ++i) px.emplace_back(80.0f + 120.0f * float(i % 5), 60.0f + 120.0f * float(i / 5));
  px[12] = {319.5f, 239.5f};
  const PersonView v = viewOf(texture(640, 480, 10, 3.0), K, skeletonAt(K, px, kZ));
  for (const std::string& m : kMethods) {
    for (const double R : {0.005, 0.009, 0.012, 0.02, 0.3}) {
      ReidOptions o;
      o.method = m;
      o.radius_m = R;
      o.radius_depth = RadiusDepth::Joint;
      o.sides = JointSides::Skeleton;  // a grid, no person
      const Signature s = makeExtractor(o)->compute(v);
      const auto n = std::count(s.valid.begin(), s.valid.end(), 1);
      if (R == 0.005) {
        EXPECT_EQ(n, 0) << m;  // r = 1.3 px
      } else if (R < 0.1) {
        EXPECT_EQ(n, 20) << m;  // r = 2.4, 3.2, 5.3 px
      } else {
        EXPECT_TRUE(s.valid[12]) << m;  // r = 79 px: only the discs of rows 2 and 3 fit
        EXPECT_EQ(n, 10) << m;
      }
    }
  }
}

// One extractor used by two threads at once gives what it gives on one (Extractor's contract).
TEST(Descriptors2d, ConcurrentCallsAgree) {
  const PersonView v = viewOf(texture(320, 240, 11, 2.0), kBaseK, skeletonAt(kBaseK, gridPixels(), kZ));
  for (const std::string& m : kMethods) {
    ReidOptions o;
    o.method = m;
    const auto e = makeExtractor(o);
    const Signature ref = e->compute(v);
    std::vector<Signature> out(2);
    std::vector<std::thread> threads;
    for (int t = 0; t < 2; ++t)
      threads.emplace_back([&, t] {
        for (int k = 0; k < 3; ++k) out[std::size_t(t)] = e->compute(v);
      });
    for (auto& t : threads) t.join();
    for (const Signature& s : out) EXPECT_EQ(cv::norm(s.rows, ref.rows, cv::NORM_INF), 0) << m;
  }
}

}  // namespace
}  // namespace rgbd_people::reid
