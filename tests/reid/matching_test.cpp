// Signature distances (thesis eqs. 4.5, 4.6, the TJ / AJ / NHF joint choices, the baselines'
// metrics), gallery ranking, the pruned search against brute force and the gallery file.
#include "rgbd_people/reid/matching.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <string>

#include <opencv2/core.hpp>

#include "rgbd_people/core/error.h"
#include "support/test_support.h"

namespace rgbd_people::reid {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A per-joint Kinect signature with every joint invalid and NotTracked.
Signature jointSignature(const std::string& method, Metric metric, int cols, int person = 0) {
  Signature s;
  s.method = method;
  s.metric = metric;
  s.per_joint = true;
  s.set = JointSet::Kinect20;
  s.rows = cv::Mat::zeros(20, cols, metric == Metric::Hamming ? CV_8U : CV_32F);
  s.valid.assign(20, 0);
  s.state.assign(20, JointState::NotTracked);
  s.person = person;
  return s;
}

void setJoint(Signature& s, int j, std::vector<float> row, JointState state = JointState::Tracked) {
  for (std::size_t c = 0; c < row.size(); ++c) s.rows.at<float>(j, int(c)) = row[c];
  s.valid[std::size_t(j)] = 1;
  s.state[std::size_t(j)] = state;
}

ReidOptions opts(const std::string& method, const std::string& matching = "tj", bool nhf = false) {
  ReidOptions o;
  o.method = method;
  setOption(o, "reid", "matching", matching);
  o.no_hands_feet = nhf;
  return o;
}

TEST(SignatureDistance, EuclideanOverJointsValidInBoth) {
  Signature p = jointSignature("sift", Metric::L2, 4), g = jointSignature("sift", Metric::L2, 4);
  setJoint(p, 0, {1, 0, 0, 0});
  setJoint(p, 1, {0, 0, 0, 0});
  setJoint(g, 0, {0, 0, 0, 0});
  setJoint(g, 1, {0, 2, 0, 0});
  setJoint(g, 2, {9, 9, 9, 9});  // not in the probe: ignored
  setJoint(p, 3, {5, 5, 5, 5});  // not in the gallery: ignored
  EXPECT_DOUBLE_EQ(signatureDistance(p, g, opts("sift")), std::sqrt(5.0));
  // A non-contiguous column count (tail of the 8-wide kernel).
  Signature p2 = jointSignature("sift", Metric::L2, 11), g2 = jointSignature("sift", Metric::L2, 11);
  setJoint(p2, 4, std::vector<float>(11, 1.0f));
  setJoint(g2, 4, std::vector<float>(11, 3.0f));
  EXPECT_DOUBLE_EQ(signatureDistance(p2, g2, opts("sift")), std::sqrt(44.0));
}

TEST(SignatureDistance, TrackedJointsUsesOnlyTrackedProbeJoints) {
  Signature p = jointSignature("sift", Metric::L2, 2), g = jointSignature("sift", Metric::L2, 2);
  setJoint(p, 0, {3, 0});
  setJoint(p, 2, {0, 0}, JointState::Inferred);  // ShoulderCenter (no mirror), valid but inferred
  setJoint(g, 0, {0, 0});
  setJoint(g, 2, {0, 4});
  EXPECT_DOUBLE_EQ(signatureDistance(p, g, opts("sift", "tj")), 3.0);
  // All Joints compares the inferred joint too: sqrt(9 + 16).
  EXPECT_DOUBLE_EQ(signatureDistance(p, g, opts("sift", "aj")), 5.0);
}

TEST(SignatureDistance, AllJointsTakesTheTrackedMirror) {
  const int hand_left = int(KinectJoint::HandLeft), hand_right = int(KinectJoint::HandRight);
  ASSERT_EQ(Skeleton::mirrorJoint(JointSet::Kinect20, hand_left), hand_right);
  Signature p = jointSignature("sift", Metric::L2, 2), g = jointSignature("sift", Metric::L2, 2);
  setJoint(p, hand_right, {1, 1});  // tracked right hand; the left one is not tracked, invalid
  setJoint(g, hand_right, {1, 2});
  setJoint(g, hand_left, {4, 5});
  // tj: the right hand only.
  EXPECT_DOUBLE_EQ(signatureDistance(p, g, opts("sift", "tj")), 1.0);
  // aj: the left hand takes the right hand's row (1,1): sqrt(1 + 9 + 16).
  EXPECT_DOUBLE_EQ(signatureDistance(p, g, opts("sift", "aj")), std::sqrt(26.0));
  // A probe whose left hand is tracked itself keeps its own row.
  setJoint(p, hand_left, {4, 5});
  EXPECT_DOUBLE_EQ(signatureDistance(p, g, opts("sift", "aj")), 1.0);
}

TEST(SignatureDistance, NoHandsAndFeetDropsThoseJoints) {
  Signature p = jointSignature("sift", Metric::L2, 1), g = jointSignature("sift", Metric::L2, 1);
  for (int j = 0; j < 20; ++j) {
    setJoint(p, j, {0});
    setJoint(g, j, {1});
  }
  EXPECT_DOUBLE_EQ(signatureDistance(p, g, opts("sift", "tj", false)), std::sqrt(20.0));
  EXPECT_DOUBLE_EQ(signatureDistance(p, g, opts("sift", "tj", true)), std::sqrt(12.0));
}

TEST(SignatureDistance, NoComparableJointIsInfinite) {
  Signature p = jointSignature("sift", Metric::L2, 2), g = jointSignature("sift", Metric::L2, 2);
  setJoint(p, 0, {0, 0});
  setJoint(g, 1, {0, 0});
  EXPECT_EQ(signatureDistance(p, g, opts("sift")), kInf);
  // Valid in both but not tracked in the probe (tj).
  setJoint(p, 1, {0, 0}, JointState::Inferred);
  EXPECT_EQ(signatureDistance(p, g, opts("sift", "tj")), kInf);
  EXPECT_EQ(signatureDistance(p, g, opts("sift", "aj")), 0.0);
}

TEST(SignatureDistance, HammingCountsDifferingBits) {
  Signature p = jointSignature("brief", Metric::Hamming, 13), g = jointSignature("brief", Metric::Hamming, 13);
  p.valid[0] = p.valid[5] = g.valid[0] = g.valid[5] = 1;
  p.state[0] = p.state[5] = JointState::Tracked;
  g.rows.at<std::uint8_t>(0, 3) = 0xFF;   // 8 bits in the 8-byte block
  g.rows.at<std::uint8_t>(0, 12) = 0x05;  // 2 bits in the tail
  p.rows.at<std::uint8_t>(5, 9) = 0x80;   // 1 bit
  g.rows.at<std::uint8_t>(7, 0) = 0xFF;   // joint 7 invalid in the probe: ignored
  EXPECT_DOUBLE_EQ(signatureDistance(p, g, opts("brief")), 11.0);
}

Signature histSignature(std::vector<std::vector<float>> rows, std::vector<std::uint8_t> valid, int person = 0) {
  Signature s;
  s.method = "local-hist";
  s.metric = Metric::Bhattacharyya;
  s.per_joint = false;
  s.rows = cv::Mat(int(rows.size()), int(rows[0].size()), CV_32F);
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (std::size_t c = 0; c < rows[r].size(); ++c) s.rows.at<float>(int(r), int(c)) = rows[r][c];
  s.valid = valid;
  s.person = person;
  return s;
}

TEST(SignatureDistance, BhattacharyyaMeanOverRowsValidInBoth) {
  const ReidOptions o = opts("local-hist");
  // Row 0: disjoint -> 1; row 1: same shape, other scale -> 0; row 2: invalid in the gallery.
  Signature p = histSignature({{1, 0}, {1, 1}, {1, 0}}, {1, 1, 1});
  Signature g = histSignature({{0, 1}, {3, 3}, {1, 0}}, {1, 1, 0});
  EXPECT_NEAR(signatureDistance(p, g, o), 0.5, 1e-12);
  // (1,1) vs (1,0): BC = sqrt(0.5) -> sqrt(1 - 0.70711).
  Signature a = histSignature({{1, 1}}, {1}), b = histSignature({{2, 0}}, {1});
  EXPECT_NEAR(signatureDistance(a, b, o), std::sqrt(1.0 - std::sqrt(0.5)), 1e-12);
  // An empty histogram is not comparable.
  Signature e = histSignature({{0, 0}}, {1});
  EXPECT_EQ(signatureDistance(a, e, o), kInf);
}

Signature keypointSignature(std::vector<std::vector<float>> rows, int person = 0) {
  Signature s;
  s.method = "sift-keypoints";
  s.metric = Metric::KeypointRatio;
  s.per_joint = false;
  s.rows = cv::Mat(int(rows.size()), 2, CV_32F);
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (int c = 0; c < 2; ++c) s.rows.at<float>(int(r), c) = rows[r][std::size_t(c)];
  s.valid.assign(rows.size(), 1);
  s.person = person;
  return s;
}

TEST(SignatureDistance, KeypointRatioCountsLoweMatches) {
  ReidOptions o = opts("sift-keypoints");
  o.keypoint_ratio = 0.8;
  const Signature g = keypointSignature({{0, 0}, {10, 0}, {0.5f, 0}});
  // (0,0): d1 = 0, d2 = 0.5 -> match; (5,0): d1 = 4.5, d2 = 5 -> 4.5 >= 0.8 * 5, no match.
  EXPECT_DOUBLE_EQ(signatureDistance(keypointSignature({{0, 0}, {5, 0}}), g, o), 0.5);
  // (10.2,0): d1 = 0.2, d2 = 9.7 -> match too.
  EXPECT_DOUBLE_EQ(signatureDistance(keypointSignature({{0, 0}, {5, 0}, {10.2f, 0}}), g, o), 1.0 / 3.0);
  // A single gallery descriptor has no second neighbour: no match.
  EXPECT_DOUBLE_EQ(signatureDistance(keypointSignature({{0, 0}}), keypointSignature({{0, 0}}), o), 1.0);
  // No keypoints at all.
  Signature empty = keypointSignature({});
  EXPECT_DOUBLE_EQ(signatureDistance(empty, g, o), 1.0);
}

TEST(SignatureDistance, MismatchesThrow) {
  Signature p = jointSignature("sift", Metric::L2, 4), g = jointSignature("sift", Metric::L2, 8);
  EXPECT_THROW(signatureDistance(p, g, opts("sift")), Error);
  Signature o = jointSignature("orb", Metric::Hamming, 4);
  EXPECT_THROW(signatureDistance(p, o, opts("sift")), Error);
  Signature bad = jointSignature("sift", Metric::L2, 4);
  bad.valid.pop_back();
  try {
    signatureDistance(p, bad, opts("sift"));
    FAIL() << "expected Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.source(), "reid");
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
  }
}

TEST(Gallery, RanksEverySubjectOnceWithTiesAndInfinityLast) {
  Gallery gallery(opts("sift"));
  auto frame = [](int person, float v, int joint = 0) {
    Signature s = jointSignature("sift", Metric::L2, 1, person);
    setJoint(s, joint, {v});
    return s;
  };
  gallery.add(frame(5, 2.0f));   // 0: distance 2
  gallery.add(frame(9, 0.0f, 3));  // 1: no joint in common with the probe
  gallery.add(frame(5, 1.0f));   // 2: distance 1 (subject 5's best)
  gallery.add(frame(2, -1.0f));  // 3: distance 1, tie with 5 -> 2 first
  gallery.add(frame(7, 0.5f));   // 4: distance 0.5
  EXPECT_EQ(gallery.subjects(), (std::vector<int>{2, 5, 7, 9}));
  Signature probe = frame(-1, 0.0f);
  for (const char* search : {"brute", "index"}) {
    ReidOptions o = opts("sift");
    setOption(o, "reid", "search", search);
    Gallery g2(o);
    for (const Signature& s : gallery.signatures()) g2.add(s);
    const auto r = g2.rank(probe);
    ASSERT_EQ(r.size(), 4u) << search;
    EXPECT_EQ(r[0].person, 7);
    EXPECT_DOUBLE_EQ(r[0].distance, 0.5);
    EXPECT_EQ(r[0].index, 4u);
    EXPECT_EQ(r[1].person, 2);
    EXPECT_EQ(r[1].index, 3u);
    EXPECT_EQ(r[2].person, 5);
    EXPECT_DOUBLE_EQ(r[2].distance, 1.0);
    EXPECT_EQ(r[2].index, 2u);
    EXPECT_EQ(r[3].person, 9);
    EXPECT_EQ(r[3].distance, kInf);
  }
  EXPECT_TRUE(Gallery(opts("sift")).rank(probe).empty());
}

TEST(Gallery, AddRejectsBadSignatures) {
  Gallery g(opts("sift"));
  Signature s = jointSignature("sift", Metric::L2, 4, 1);
  setJoint(s, 0, {1, 2, 3, 4});
  g.add(s);
  Signature neg = s;
  neg.person = -1;
  EXPECT_THROW(g.add(neg), Error);
  EXPECT_THROW(g.add(jointSignature("orb", Metric::Hamming, 4, 1)), Error);
  EXPECT_THROW(g.add(jointSignature("sift", Metric::L2, 8, 1)), Error);
  Signature nan = s;
  nan.rows = s.rows.clone();
  nan.rows.at<float>(0, 0) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(g.add(nan), Error);
  Signature rows = s;
  rows.rows = cv::Mat::zeros(15, 4, CV_32F);
  EXPECT_THROW(g.add(rows), Error);
  EXPECT_EQ(g.size(), 1u);
  // A probe with NaN values is refused by rank().
  EXPECT_THROW(g.rank(nan), Error);
}

// Random galleries: the pruned search returns exactly the brute-force ranking.
TEST(Gallery, PrunedSearchEqualsBruteForce) {
  for (Metric metric : {Metric::L2, Metric::Hamming}) {
    const std::string method = metric == Metric::L2 ? "sift" : "brief";
    const int cols = metric == Metric::L2 ? 16 : 32;
    std::mt19937 rng(20261215u);
    std::uniform_real_distribution<float> value(0.0f, 1.0f);
    std::bernoulli_distribution coin(0.8);
    auto randomSignature = [&](int person) {
      Signature s = jointSignature(method, metric, cols, person);
      for (int j = 0; j < 20; ++j) {
        if (!coin(rng)) continue;
        s.valid[std::size_t(j)] = 1;
        s.state[std::size_t(j)] = coin(rng) ? JointState::Tracked : JointState::Inferred;
        for (int c = 0; c < cols; ++c) {
          if (metric == Metric::L2)
            s.rows.at<float>(j, c) = value(rng) + 0.05f * float(person);
          else
            s.rows.at<std::uint8_t>(j, c) = std::uint8_t(rng() & 0xFF);
        }
      }
      return s;
    };
    for (const char* matching : {"tj", "aj"}) {
      ReidOptions brute = opts(method, matching), index = opts(method, matching);
      brute.search = GallerySearch::Brute;
      index.search = GallerySearch::Index;
      Gallery a(brute), b(index);
      for (int i = 0; i < 600; ++i) {
        const Signature s = randomSignature(i % 12);
        a.add(s);
        b.add(s);
      }
      for (int q = 0; q < 40; ++q) {
        const Signature probe = randomSignature(q % 12);
        const auto ra = a.rank(probe), rb = b.rank(probe);
        ASSERT_EQ(ra.size(), 12u);
        ASSERT_EQ(ra.size(), rb.size());
        for (std::size_t k = 0; k < ra.size(); ++k) {
          EXPECT_EQ(ra[k].person, rb[k].person);
          EXPECT_EQ(ra[k].distance, rb[k].distance);
          EXPECT_EQ(ra[k].index, rb[k].index);
        }
        // The brute ranking agrees with signatureDistance frame by frame.
        const double d = signatureDistance(probe, a.signatures()[ra[0].index], brute);
        EXPECT_EQ(d, ra[0].distance);
      }
    }
  }
}

Gallery sampleGallery() {
  ReidOptions o = opts("sift", "aj", true);
  o.search = GallerySearch::Index;
  o.keypoint_ratio = 0.7;
  Gallery g(o);
  for (int i = 0; i < 3; ++i) {
    Signature s = jointSignature("sift", Metric::L2, 3, 10 + i);
    setJoint(s, i, {float(i), 0.5f, -1.25f});
    setJoint(s, 19, {1e-7f, 3.0f, 2.0f}, JointState::Inferred);
    s.sequence = 100 + i;
    s.frame = 4000000000LL + i;
    s.stamp = 12.345 + i;
    g.add(s);
  }
  return g;
}

void expectSame(const Gallery& a, const Gallery& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.options().method, b.options().method);
  EXPECT_EQ(a.options().matching, b.options().matching);
  EXPECT_EQ(a.options().no_hands_feet, b.options().no_hands_feet);
  EXPECT_EQ(a.options().search, b.options().search);
  EXPECT_EQ(a.options().keypoint_ratio, b.options().keypoint_ratio);
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Signature &x = a.signatures()[i], &y = b.signatures()[i];
    EXPECT_EQ(x.method, y.method);
    EXPECT_EQ(x.metric, y.metric);
    EXPECT_EQ(x.per_joint, y.per_joint);
    EXPECT_EQ(x.set, y.set);
    EXPECT_EQ(x.person, y.person);
    EXPECT_EQ(x.sequence, y.sequence);
    EXPECT_EQ(x.frame, y.frame);
    EXPECT_EQ(x.stamp, y.stamp);
    EXPECT_EQ(x.valid, y.valid);
    EXPECT_EQ(x.state, y.state);
    ASSERT_EQ(x.rows.size(), y.rows.size());
    ASSERT_EQ(x.rows.type(), y.rows.type());
    if (!x.rows.empty()) {
      EXPECT_EQ(cv::norm(x.rows, y.rows, cv::NORM_INF), 0.0);
    }
  }
}

TEST(GalleryFile, RoundTrip) {
  const std::string path = rgbd_people::test::tempDir() + "/g.gal";
  const Gallery g = sampleGallery();
  g.save(path);
  expectSame(g, Gallery::load(path));
  // Binary and baseline signatures too.
  Gallery b(opts("brief"));
  Signature s = jointSignature("brief", Metric::Hamming, 32, 3);
  s.valid[4] = 1;
  s.state[4] = JointState::Tracked;
  s.rows.at<std::uint8_t>(4, 31) = 0xA5;
  b.add(s);
  b.save(path);
  expectSame(b, Gallery::load(path));
  Gallery k(opts("sift-keypoints"));
  k.add(keypointSignature({{1, 2}, {3, 4}}, 1));
  k.add(keypointSignature({}, 2));
  k.save(path);
  expectSame(k, Gallery::load(path));
}

std::string fileBytes(const Gallery& g) {
  const std::string path = rgbd_people::test::tempDir() + "/bytes.gal";
  g.save(path);
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void expectOneLineError(const std::string& bytes, const std::string& source, const std::string& contains = "") {
  try {
    Gallery::parse(bytes, source);
    ADD_FAILURE() << "expected Error for " << bytes.size() << " bytes";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(source + ": ", 0), 0u) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    if (!contains.empty()) {
      EXPECT_NE(what.find(contains), std::string::npos) << what;
    }
  }
}

TEST(GalleryFile, TruncatedCorruptAndWrongMagicFail) {
  const std::string bytes = fileBytes(sampleGallery());
  for (std::size_t n = 0; n < bytes.size(); ++n) expectOneLineError(bytes.substr(0, n), "g.gal");
  expectOneLineError(bytes.substr(0, bytes.size() - 1), "g.gal", "truncated");
  expectOneLineError("RGBDPGAX" + bytes.substr(8), "g.gal", "magic");
  expectOneLineError(bytes + "x", "g.gal", "after the last signature");
  std::string version = bytes;
  version[8] = 9;
  expectOneLineError(version, "g.gal", "version 9");
  // A signature count far larger than the file.
  std::string count = bytes;
  const std::size_t text = std::size_t(std::uint8_t(bytes[12])) | std::size_t(std::uint8_t(bytes[13])) << 8;
  count[16 + text + 7] = char(0x7F);
  expectOneLineError(count, "g.gal", "signatures");
  // Every single-byte corruption either parses or fails with a one-line Error.
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    std::string c = bytes;
    c[i] = char(c[i] ^ 0xFF);
    try {
      Gallery::parse(c, "g.gal");
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()).rfind("g.gal: ", 0), 0u);
    }
  }
  // A missing file names itself.
  const std::string missing = rgbd_people::test::tempDir() + "/none.gal";
  try {
    Gallery::load(missing);
    FAIL() << "expected Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("none.gal"), std::string::npos);
  }
}

}  // namespace
}  // namespace rgbd_people::reid
