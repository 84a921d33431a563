// MSR Action3D / UTKinect-Action3D readers: generated inputs (exact values, every error case) and
// the real files in ../shared/data (counts, joint order, left/right, coordinate frame).
#include "rgbd_people/io/options.h"
#include "rgbd_people/io/skeleton_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "rgbd_people/core/error.h"
#include "support/test_support.h"

namespace rgbd_people {
namespace {

using K = KinectJoint;
constexpr std::size_t kj(K j) { return static_cast<std::size_t>(j); }

const char* kMsrDir = "msr-action3d-sample";
const char* kUtkDir = "utkinect-action3d";

// ---- helpers ------------------------------------------------------------------------------

// One MSR frame: row r (0-based) at (0.01 * (r + 1) + dx, 0.05 * r - 0.5, 2 + 0.001 * r).
std::string msrFrame(double dx = 0.0) {
  std::ostringstream os;
  for (int r = 0; r < 20; ++r) os << 0.01 * (r + 1) + dx << ' ' << 0.05 * r - 0.5 << ' ' << 2 + 0.001 * r << " 1\n";
  return os.str();
}
std::string msrZeroFrame() {
  std::string s;
  for (int r = 0; r < 20; ++r) s += "0.000000 0.000000 0.000000 0.000000\n";
  return s;
}
// One UTKinect row: joint j at (0.1 + 0.01 j + dx, 0.3 - 0.05 j, 2 + 0.002 j).
std::string utkRow(long frame, double dx = 0.0) {
  std::ostringstream os;
  os << frame;
  for (int j = 0; j < 20; ++j) os << "  " << 0.1 + 0.01 * j + dx << "  " << 0.3 - 0.05 * j << "  " << 2 + 0.002 * j;
  os << "  \n";  // the real files end each row with two spaces
  return os.str();
}

// Runs `f`, expects an Error whose message contains every string of `parts`.
template <class F>
void expectSkeletonError(F&& f, std::initializer_list<std::string> parts) {
  try {
    f();
    ADD_FAILURE() << "no Error thrown";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    for (const auto& p : parts) EXPECT_NE(what.find(p), std::string::npos) << "'" << p << "' not in: " << what;
  }
}

std::string replaceLine(const std::string& text, std::size_t line, const std::string& with) {
  std::istringstream is(text);
  std::string out, l;
  for (std::size_t n = 1; std::getline(is, l); ++n) out += (n == line ? with : l) + "\n";
  return out;
}

std::size_t countRows(const std::string& path) {
  std::ifstream in(path);
  std::size_t n = 0;
  for (std::string l; std::getline(in, l);)
    if (l.find_first_not_of(" \t\r") != std::string::npos) ++n;
  return n;
}

// Mean of joint j's position over the frames where it is tracked.
Eigen::Vector3d meanPosition(const SkeletonSequence& s, std::size_t j) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  for (const auto& f : s.frames)
    for (const auto& sk : f.skeletons)
      if (sk[j].state != JointState::NotTracked) sum += sk[j].position, ++n;
  return n ? Eigen::Vector3d(sum / n) : Eigen::Vector3d::Constant(NAN);
}

// Root-mean-square distance of joint j from its mean, relative to the hip centre (motion extent).
double motion(const SkeletonSequence& s, std::size_t j, std::int64_t from = -1, std::int64_t to = -1) {
  std::vector<Eigen::Vector3d> rel;
  for (const auto& f : s.frames)
    if (from < 0 || (f.frame >= from && f.frame <= to))
      rel.push_back(f.skeletons.at(0)[j].position - f.skeletons.at(0)[kj(K::HipCenter)].position);
  if (rel.empty()) return 0.0;
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  for (const auto& p : rel) m += p;
  m /= static_cast<double>(rel.size());
  double ss = 0.0;
  for (const auto& p : rel) ss += (p - m).squaredNorm();
  return std::sqrt(ss / static_cast<double>(rel.size()));
}

// Body "forward" (the way the chest faces) in a right-handed frame: up x right.
double meanForwardZ(const SkeletonSequence& s) {
  double z = 0.0;
  for (const auto& f : s.frames) {
    const Skeleton& k = f.skeletons.at(0);
    const Eigen::Vector3d up = k[K::ShoulderCenter].position - k[K::HipCenter].position;
    const Eigen::Vector3d right = k[K::ShoulderRight].position - k[K::ShoulderLeft].position;
    z += up.cross(right).normalized().z();
  }
  return z / static_cast<double>(s.frames.size());
}

// The whole-sequence checks every real file must pass: joint order by height, symmetric pairs at
// similar heights, stable bone lengths. `bone_cv` is the largest allowed std/mean of a bone of at
// least `min_bone` metres.
void checkAnatomy(const SkeletonSequence& s, double pair_dy, double bone_cv, double min_bone,
                  bool legs_symmetric) {
  SCOPED_TRACE(s.name);
  auto y = [&](K j) { return meanPosition(s, kj(j)).y(); };  // smaller = higher
  EXPECT_LT(y(K::Head), y(K::ShoulderCenter));
  EXPECT_LT(y(K::ShoulderCenter), y(K::Spine));
  EXPECT_LT(y(K::Spine), y(K::HipCenter));
  for (K knee : {K::KneeLeft, K::KneeRight}) {
    EXPECT_LT(y(K::HipCenter), y(knee));
    for (K low : {K::AnkleLeft, K::AnkleRight, K::FootLeft, K::FootRight}) EXPECT_LT(y(knee), y(low));
  }
  EXPECT_GT(y(K::FootLeft) - y(K::Head), 1.0);  // a standing adult: head to foot > 1 m
  EXPECT_LT(y(K::FootLeft) - y(K::Head), 2.2);
  const auto& pairs = Skeleton::symmetricPairs(JointSet::Kinect20);
  for (const auto& [l, r] : pairs) {
    const bool leg = l >= static_cast<int>(K::KneeLeft) && l != static_cast<int>(K::HipRight);
    const bool arm = l >= static_cast<int>(K::ElbowLeft) && l <= static_cast<int>(K::HandLeft);
    if (arm || (leg && !legs_symmetric)) continue;
    EXPECT_LT(std::abs(meanPosition(s, l).y() - meanPosition(s, r).y()), pair_dy)
        << Skeleton::jointName(JointSet::Kinect20, l);
  }
  for (const auto& [a, b] : Skeleton::bones(JointSet::Kinect20)) {
    double sum = 0, ss = 0;
    for (const auto& f : s.frames) {
      const double d = (f.skeletons[0][a].position - f.skeletons[0][b].position).norm();
      sum += d, ss += d * d;
    }
    const double n = static_cast<double>(s.frames.size());
    const double mean = sum / n, sd = std::sqrt(std::max(0.0, ss / n - mean * mean));
    EXPECT_GT(mean, 0.01) << Skeleton::jointName(JointSet::Kinect20, b);
    EXPECT_LT(mean, 0.7) << Skeleton::jointName(JointSet::Kinect20, b);
    if (mean >= min_bone) {
      EXPECT_LT(sd / mean, bone_cv) << Skeleton::jointName(JointSet::Kinect20, b);
    }
  }
}

// ---- conversion ---------------------------------------------------------------------------

TEST(SkeletonIo, KinectToOpticalIsRotationAboutZ) {
  EXPECT_EQ(kinectSkeletonToOptical({1, 2, 3}), Eigen::Vector3d(-1, -2, 3));
  EXPECT_EQ(kinectSkeletonToOptical(kinectSkeletonToOptical({0.3, -0.2, 2.5})), Eigen::Vector3d(0.3, -0.2, 2.5));
  // a proper rotation: the cross product is preserved (no mirroring)
  const Eigen::Vector3d a(0.2, 0.5, 1.0), b(-0.3, 0.1, 2.0);
  EXPECT_TRUE(kinectSkeletonToOptical(a.cross(b)).isApprox(kinectSkeletonToOptical(a).cross(kinectSkeletonToOptical(b))));
}

// ---- MSR Action3D, generated ----------------------------------------------------------------

TEST(MsrAction3d, JointOrderMapsOntoKinect) {
  const int expected[20] = {4, 8, 2, 1, 12, 16, 0, 5, 9, 6, 10, 7, 11, 13, 17, 14, 18, 15, 19, 3};
  std::vector<int> seen(20, 0);
  for (int r = 0; r < 20; ++r) {
    EXPECT_EQ(msrAction3dToKinect(r), expected[r]) << r;
    ++seen.at(msrAction3dToKinect(r));
  }
  for (int c : seen) EXPECT_EQ(c, 1);  // a permutation
  EXPECT_EQ(msrAction3dToKinect(-1), -1);
  EXPECT_EQ(msrAction3dToKinect(20), -1);
  EXPECT_EQ(msrAction3dToKinect(19), static_cast<int>(K::Head));
  EXPECT_EQ(msrAction3dToKinect(0), static_cast<int>(K::ShoulderLeft));
}

TEST(MsrAction3d, ParsesValuesIntoOpticalFrame) {
  const auto s = parseMsrAction3dSkeleton(msrFrame() + msrFrame(0.5), "x/a13_s09_e02_skeleton3D.txt");
  EXPECT_EQ(s.name, "a13_s09_e02");
  EXPECT_EQ(s.action, "bend");
  EXPECT_EQ(s.action_index, 13);
  EXPECT_EQ(s.subject, 9);
  EXPECT_EQ(s.execution, 2);
  EXPECT_EQ(s.source, "x/a13_s09_e02_skeleton3D.txt");
  ASSERT_EQ(s.frames.size(), 2u);
  EXPECT_FALSE(s.all_zero);
  EXPECT_EQ(s.zero_frames, 0u);
  for (std::size_t f = 0; f < 2; ++f) {
    EXPECT_EQ(s.frames[f].frame, static_cast<std::int64_t>(f));
    EXPECT_DOUBLE_EQ(s.frames[f].stamp, f / 30.0);
    ASSERT_EQ(s.frames[f].skeletons.size(), 1u);
    const Skeleton& k = s.frames[f].skeletons[0];
    EXPECT_EQ(k.jointSet(), JointSet::Kinect20);
    EXPECT_EQ(k.trackedCount(), 20u);
    for (int r = 0; r < 20; ++r) {
      const Eigen::Vector3d p = k[static_cast<std::size_t>(msrAction3dToKinect(r))].position;
      EXPECT_NEAR(p.x(), -(0.01 * (r + 1) + 0.5 * f), 1e-12);
      EXPECT_NEAR(p.y(), -(0.05 * r - 0.5), 1e-12);
      EXPECT_NEAR(p.z(), 2 + 0.001 * r, 1e-12);
    }
  }
  // Head is row 20: (0.2, 0.45, 2.019) -> (-0.2, -0.45, 2.019)
  EXPECT_TRUE(s.frames[0].skeletons[0][K::Head].position.isApprox(Eigen::Vector3d(-0.2, -0.45, 2.019)));

  IoOptions io;
  io.default_frame_period = 1.0 / 15.0;
  EXPECT_DOUBLE_EQ(parseMsrAction3dSkeleton(msrFrame() + msrFrame(), "m", io).frames[1].stamp, 1.0 / 15.0);
}

TEST(MsrAction3d, NameScheme) {
  auto n = parseMsrAction3dName("/data/a01_s10_e03_skeleton3D.txt");
  ASSERT_TRUE(n);
  EXPECT_EQ(n->action, 1);
  EXPECT_EQ(n->subject, 10);
  EXPECT_EQ(n->execution, 3);
  EXPECT_EQ(n->name, "a01_s10_e03");
  EXPECT_TRUE(parseMsrAction3dName("a20_s01_e01"));
  EXPECT_FALSE(parseMsrAction3dName("b01_s01_e01_skeleton3D.txt"));
  EXPECT_FALSE(parseMsrAction3dName("a01_s01_skeleton3D.txt"));
  EXPECT_FALSE(parseMsrAction3dName("a01_s01_e01x"));
  ASSERT_EQ(msrAction3dActions().size(), 20u);
  EXPECT_EQ(msrAction3dActions()[0], "high arm wave");
  EXPECT_EQ(msrAction3dActions()[19], "pick up & throw");
  // a name outside the scheme: no action, name = stem
  const auto s = parseMsrAction3dSkeleton(msrFrame(), "fuzz.txt");
  EXPECT_EQ(s.name, "fuzz");
  EXPECT_EQ(s.action, "");
  EXPECT_EQ(s.subject, -1);
  // Any positive action number (a dataset of one's own laid out like MSR Action3D, issue 23).
  const auto a27 = parseMsrAction3dSkeleton(msrFrame(), "a27_s01_e01_skeleton3D.txt");
  EXPECT_EQ(a27.action_index, 27);
  EXPECT_EQ(a27.action, "a27");
  expectSkeletonError([] { parseMsrAction3dSkeleton(msrFrame(), "a00_s01_e01_skeleton3D.txt"); },
                      {"a00_s01_e01_skeleton3D.txt: ", "outside 1..999"});
}

TEST(MsrAction3d, AllZeroSequenceIsFlagged) {
  const std::string dir = test::tempDir();
  const std::string path = dir + "/a13_s09_e02_skeleton3D.txt";
  std::ofstream(path) << msrZeroFrame() << msrZeroFrame() << msrZeroFrame();
  const auto s = readMsrAction3dSkeleton(path);
  ASSERT_EQ(s.frames.size(), 3u);
  EXPECT_TRUE(s.all_zero);
  EXPECT_EQ(s.zero_frames, 3u);
  for (const auto& f : s.frames) {
    ASSERT_EQ(f.skeletons.size(), 1u);
    EXPECT_EQ(f.skeletons[0].trackedCount(), 0u);
    for (const auto& j : f.skeletons[0].joints()) EXPECT_EQ(j.state, JointState::NotTracked);
  }
  // one zero frame among real ones: counted, not flagged
  const auto m = parseMsrAction3dSkeleton(msrFrame() + msrZeroFrame() + msrFrame(), "m.txt");
  EXPECT_FALSE(m.all_zero);
  EXPECT_EQ(m.zero_frames, 1u);
  EXPECT_EQ(m.frames[1].skeletons[0].trackedCount(), 0u);
  EXPECT_EQ(m.frames[2].skeletons[0].trackedCount(), 20u);
  // a single zero joint is NotTracked, the others stay tracked
  const auto one = parseMsrAction3dSkeleton(replaceLine(msrFrame(), 5, "0 0 0 0"), "one.txt");
  EXPECT_EQ(one.zero_frames, 0u);
  EXPECT_EQ(one.frames[0].skeletons[0].trackedCount(), 19u);
  EXPECT_EQ(one.frames[0].skeletons[0][K::HipLeft].state, JointState::NotTracked);
  // the dataset reader keeps it (with the flag)
  const auto all = readMsrAction3dDataset(dir);
  ASSERT_EQ(all.size(), 1u);
  EXPECT_TRUE(all[0].all_zero);
}

TEST(MsrAction3d, ToleratesCrlfAndBlankLines) {
  std::string crlf;
  for (char c : msrFrame()) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  const auto s = parseMsrAction3dSkeleton("\n" + crlf + "\n\n", "crlf.txt");
  ASSERT_EQ(s.frames.size(), 1u);
  EXPECT_EQ(s.frames[0].skeletons[0].trackedCount(), 20u);
}

TEST(MsrAction3d, Errors) {
  const std::string good = msrFrame() + msrFrame();
  expectSkeletonError([&] { parseMsrAction3dSkeleton(replaceLine(good, 7, "0.1 0.2 2.0"), "f.txt"); },
              {"f.txt: ", "line 7", "3 columns, expected 4"});
  expectSkeletonError([&] { parseMsrAction3dSkeleton(replaceLine(good, 3, "0.1 0.2 2.0 1 5"), "f.txt"); },
              {"line 3", "5 columns"});
  expectSkeletonError([&] { parseMsrAction3dSkeleton(replaceLine(good, 22, "0.1 abc 2.0 1"), "f.txt"); },
              {"f.txt: line 22", "'abc' is not a number"});
  expectSkeletonError([&] { parseMsrAction3dSkeleton(replaceLine(good, 2, "0.1 0.2 2.0x 1"), "f.txt"); },
              {"line 2", "not a number"});
  expectSkeletonError([&] { parseMsrAction3dSkeleton(replaceLine(good, 40, "nan 0.2 2.0 1"), "f.txt"); },
              {"line 40", "not finite"});
  expectSkeletonError([&] { parseMsrAction3dSkeleton(replaceLine(good, 40, "0.1 0.2 2.0 -inf"), "f.txt"); },
              {"line 40", "confidence", "not finite"});
  expectSkeletonError([&] { parseMsrAction3dSkeleton(replaceLine(good, 1, "0.1 0.2 1e999 1"), "f.txt"); },
              {"line 1", "out of range"});
  // truncated last frame (21 rows)
  expectSkeletonError([&] { parseMsrAction3dSkeleton(good.substr(0, good.find('\n') + 1) + msrFrame(), "t.txt"); },
              {"t.txt: line 21", "truncated", "21 rows"});
  expectSkeletonError([&] { parseMsrAction3dSkeleton(good + "0.1 0.2 2.0 1\n", "t.txt"); }, {"line 41", "truncated"});
  expectSkeletonError([] { parseMsrAction3dSkeleton("", "e.txt"); }, {"e.txt: ", "empty"});
  expectSkeletonError([] { parseMsrAction3dSkeleton(" \n\n", "e.txt"); }, {"empty"});
  // screen coordinates (pixels and depth) instead of metres
  expectSkeletonError([&] { parseMsrAction3dSkeleton(replaceLine(good, 20, "155 64 1950 0"), "s.txt"); },
              {"s.txt: line 20", "Head", "not a position in metres"});
  expectSkeletonError([&] { parseMsrAction3dSkeleton(replaceLine(good, 4, "0.1 0.2 -2 1"), "s.txt"); }, {"line 4"});
  expectSkeletonError([] { readMsrAction3dSkeleton("/nonexistent/a01_s01_e01_skeleton3D.txt"); },
              {"/nonexistent/a01_s01_e01_skeleton3D.txt: ", "no such file"});
  expectSkeletonError([] { readMsrAction3dDataset("/nonexistent_folder"); }, {"/nonexistent_folder: "});
  expectSkeletonError([] { readMsrAction3dDataset(test::tempDir()); }, {"no aXX_sYY_eZZ_skeleton3D.txt"});
  IoOptions bad;
  bad.default_frame_period = 0.0;
  expectSkeletonError([&] { parseMsrAction3dSkeleton(good, "f.txt", bad); }, {"default_frame_period"});
}

// ---- UTKinect, generated ------------------------------------------------------------------

TEST(Utkinect, ParsesValuesAndDeduplicates) {
  const std::string text = utkRow(34) + utkRow(34, 0.5) + utkRow(38) + utkRow(38, 0.7) + utkRow(38, 0.9) + utkRow(42);
  const auto s = parseUtkinectJoints(text, "dir/joints_s03_e02.txt");
  EXPECT_EQ(s.name, "s03_e02");
  EXPECT_EQ(s.subject, 3);
  EXPECT_EQ(s.execution, 2);
  EXPECT_EQ(s.action, "");
  ASSERT_EQ(s.frames.size(), 3u);
  EXPECT_EQ(s.dropped_duplicates, 3u);
  const std::int64_t numbers[3] = {34, 38, 42};
  for (std::size_t f = 0; f < 3; ++f) {
    EXPECT_EQ(s.frames[f].frame, numbers[f]);
    EXPECT_DOUBLE_EQ(s.frames[f].stamp, numbers[f] / 30.0);
    ASSERT_EQ(s.frames[f].skeletons.size(), 1u);
    const Skeleton& k = s.frames[f].skeletons[0];
    EXPECT_DOUBLE_EQ(k.stamp, numbers[f] / 30.0);
    EXPECT_EQ(k.trackedCount(), 20u);
    for (std::size_t j = 0; j < 20; ++j) {  // SDK order = KinectJoint order; first row kept (dx = 0)
      EXPECT_NEAR(k[j].position.x(), -(0.1 + 0.01 * j), 1e-12) << f << " " << j;
      EXPECT_NEAR(k[j].position.y(), -(0.3 - 0.05 * j), 1e-12);
      EXPECT_NEAR(k[j].position.z(), 2 + 0.002 * j, 1e-12);
    }
  }
  EXPECT_EQ(parseUtkinectJoints(utkRow(1), "other.txt").name, "other");
}

TEST(Utkinect, ZeroRowsAreNotTracked) {
  std::string zero = "7";
  for (int i = 0; i < 60; ++i) zero += " 0";
  const auto s = parseUtkinectJoints(zero + "\n" + utkRow(8), "z.txt");
  EXPECT_EQ(s.zero_frames, 1u);
  EXPECT_FALSE(s.all_zero);
  EXPECT_EQ(s.frames[0].skeletons[0].trackedCount(), 0u);
  EXPECT_TRUE(parseUtkinectJoints(zero + "\n", "z.txt").all_zero);
}

TEST(Utkinect, Errors) {
  const std::string good = utkRow(10) + utkRow(12) + utkRow(14);
  std::string short_row = utkRow(12);
  short_row = short_row.substr(0, short_row.rfind("  2"));  // drop the last z
  expectSkeletonError([&] { parseUtkinectJoints(replaceLine(good, 2, short_row), "j.txt"); },
              {"j.txt: line 2", "60 columns, expected 61"});
  std::string long_row = utkRow(14);
  long_row = long_row.substr(0, long_row.find('\n')) + " 1";
  expectSkeletonError([&] { parseUtkinectJoints(replaceLine(good, 3, long_row), "j.txt"); },
              {"line 3", "62 columns"});
  std::string bad = utkRow(12);
  bad.replace(bad.find("2.002"), 5, "2.0o2");
  expectSkeletonError([&] { parseUtkinectJoints(replaceLine(good, 2, bad), "j.txt"); }, {"line 2", "'2.0o2' is not a number"});
  bad = utkRow(12);
  bad.replace(bad.find("2.002"), 5, "NaN");
  expectSkeletonError([&] { parseUtkinectJoints(replaceLine(good, 2, bad), "j.txt"); }, {"line 2", "not finite"});
  expectSkeletonError([&] { parseUtkinectJoints(utkRow(10) + utkRow(8), "j.txt"); },
              {"line 2", "frame number 8 after 10"});
  expectSkeletonError([&] { parseUtkinectJoints("-" + utkRow(10), "j.txt"); }, {"line 1", "'-10'", "non-negative integer"});
  expectSkeletonError([&] { parseUtkinectJoints("1.5" + utkRow(10).substr(2), "j.txt"); }, {"line 1", "'1.5'"});
  expectSkeletonError([&] { parseUtkinectJoints(utkRow(10).substr(0, 40), "j.txt"); }, {"line 1", "columns"});
  expectSkeletonError([&] { parseUtkinectJoints(utkRow(10, 200.0), "j.txt"); }, {"line 1", "not a position in metres"});
  // a dropped duplicate is still validated
  expectSkeletonError([&] { parseUtkinectJoints(utkRow(10) + utkRow(10, 200.0), "j.txt"); }, {"line 2", "metres"});
  expectSkeletonError([] { parseUtkinectJoints("\n", "j.txt"); }, {"j.txt: ", "empty"});
  expectSkeletonError([] { readUtkinectJoints("/nonexistent/joints_s01_e01.txt"); }, {"/nonexistent/joints_s01_e01.txt: "});
  expectSkeletonError([] { readUtkinectJoints(test::tempDir()); }, {"not a regular file"});
}

// ---- UTKinect labels, generated -------------------------------------------------------------

TEST(UtkinectLabels, ParsesSegmentsAndAbsentActions) {
  const std::string text =
      "s01_e01\r\nwalk: 252 390\r\nstandUp: 704 752 \r\ncarry:  NaN NaN\r\n"
      "s02_e01\nthrow:1434 1488\n\n";
  const auto l = parseUtkinectLabels(text, "labels.txt");
  ASSERT_EQ(l.size(), 2u);
  const auto& a = l.at("s01_e01");
  ASSERT_EQ(a.size(), 2u);  // carry is absent
  EXPECT_EQ(a[0].label, "walk");
  EXPECT_EQ(a[0].start, 252);
  EXPECT_EQ(a[0].end, 390);
  EXPECT_EQ(a[1].label, "standUp");
  EXPECT_EQ(a[1].end, 752);
  ASSERT_EQ(l.at("s02_e01").size(), 1u);
  EXPECT_EQ(l.at("s02_e01")[0].label, "throw");
  EXPECT_EQ(l.at("s02_e01")[0].start, 1434);
}

TEST(UtkinectLabels, Errors) {
  auto bad = [](const std::string& text, std::initializer_list<std::string> parts) {
    expectSkeletonError([&] { parseUtkinectLabels(text, "L.txt"); }, parts);
  };
  bad("walk: 1 2\n", {"L.txt: line 1", "before any sequence"});
  bad("s01_e01\nwalk: 1\n", {"line 2", "expected 'action: start end'"});
  bad("s01_e01\nwalk: 1 2 3\n", {"line 2"});
  bad("s01_e01\nwalk: NaN 5\n", {"line 2", "'NaN'", "start frame"});
  bad("s01_e01\nwalk: 5 NaN\n", {"line 2", "end frame"});
  bad("s01_e01\nwalk: 5 x\n", {"line 2", "'x'"});
  bad("s01_e01\nwalk: -5 7\n", {"line 2", "'-5'"});
  bad("s01_e01\nwalk: 9 7\n", {"line 2", "start frame 9 after end frame 7"});
  bad("s01_e01\n: 1 2\n", {"line 2", "bad action label"});
  bad("s01_e01\nwalk fast: 1 2\n", {"line 2", "bad action label"});
  bad("s01_e01\nwalk: 1 2\nwalk: 3 4\n", {"line 3", "twice"});
  bad("s01_e01\nwalk: 1 2\ns01_e01\n", {"line 3", "s01_e01 listed twice"});
  bad("s01_e01\n\nsomething else\n", {"line 3", "expected a sequence name"});
  bad("s01e01\n", {"line 1"});
  bad("", {"L.txt: ", "no sequence"});
  expectSkeletonError([] { readUtkinectLabels("/nonexistent/actionLabel.txt"); }, {"/nonexistent/actionLabel.txt: "});
}

// Found while fuzzing: std::regex (since replaced) overflowed the stack on a ~50 KB label or
// sequence name. Too large for fuzz/regressions, so generated here.
TEST(UtkinectLabels, HugeTokensAreRejectedWithoutCrashing) {
  const std::string huge(1 << 20, 'a');
  const auto ok = parseUtkinectLabels("s01_e01\n" + huge + ": 1 2\n", "L.txt").at("s01_e01");
  ASSERT_EQ(ok.size(), 1u);
  EXPECT_EQ(ok[0].label.size(), huge.size());
  expectSkeletonError([&] { parseUtkinectLabels("s01_e01\n" + huge + "-" + huge + ": 1 2\n", "L.txt"); },
              {"line 2", "bad action label"});
  expectSkeletonError([&] { parseUtkinectLabels(huge + "\n", "L.txt"); }, {"line 1", "expected a sequence name"});
  expectSkeletonError([&] { parseUtkinectLabels("s" + std::string(1 << 20, '1') + "_e01\n", "L.txt"); }, {"line 1"});
  // long source names are matched without regex too
  EXPECT_FALSE(parseMsrAction3dName(std::string(1 << 20, 'a')));
  EXPECT_EQ(parseUtkinectJoints(utkRow(1), "joints_" + huge + ".txt").subject, -1);
}

TEST(Utkinect, DatasetFolderAttachesLabels) {
  const std::string dir = test::tempDir();
  std::ofstream(dir + "/joints_s01_e02.txt") << utkRow(5) << utkRow(9);
  std::ofstream(dir + "/joints_s01_e01.txt") << utkRow(1);
  std::ofstream(dir + "/notes.txt") << "ignored";
  std::ofstream(dir + "/actionLabel.txt") << "s01_e01\nwalk: 1 3\ns01_e02\nwalk: 5 9\npush: NaN NaN\ns09_e09\nwalk: 1 1\n";
  const auto all = readUtkinectDataset(dir);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].name, "s01_e01");
  EXPECT_EQ(all[1].name, "s01_e02");
  ASSERT_EQ(all[1].segments.size(), 1u);
  EXPECT_EQ(all[1].segments[0].end, 9);
  EXPECT_EQ(all[1].frames.size(), 2u);
  EXPECT_TRUE(readUtkinectDataset(dir, "")[0].segments.empty());
  std::ofstream(dir + "/other.txt") << "s01_e01\nwalk: 1 3\n";
  expectSkeletonError([&] { readUtkinectDataset(dir, "other.txt"); }, {"other.txt: ", "no entry for sequence s01_e02"});
  expectSkeletonError([&] { readUtkinectDataset(dir, "missing.txt"); }, {"missing.txt: "});
  expectSkeletonError([] { readUtkinectDataset(test::tempDir()); }, {"no joints_sNN_eMM.txt"});
}

// ---- real data: MSR Action3D sample -------------------------------------------------------------

TEST(MsrAction3dReal, EverySampleFileReads) {
  RGBDP_REQUIRE_SHARED(kMsrDir);
  const auto all = readMsrAction3dDataset(test::sharedData(kMsrDir));
  ASSERT_EQ(all.size(), 20u);
  for (std::size_t i = 0; i < all.size(); ++i) {
    const auto& s = all[i];
    SCOPED_TRACE(s.name);
    const std::size_t rows = countRows(s.source);
    EXPECT_EQ(rows % 20, 0u);
    EXPECT_EQ(s.frames.size() * 20, rows);
    EXPECT_EQ(s.action_index, static_cast<int>(i) + 1);
    EXPECT_EQ(s.action, msrAction3dActions()[i]);
    EXPECT_EQ(s.subject, 1);
    EXPECT_EQ(s.execution, 1);
    EXPECT_FALSE(s.all_zero);
    EXPECT_EQ(s.zero_frames, 0u);
    for (const auto& f : s.frames) EXPECT_EQ(f.skeletons.at(0).trackedCount(), 20u);
    // the person stands 1.4 .. 3.3 m in front of the sensor
    const Eigen::Vector3d hip = meanPosition(s, kj(K::HipCenter));
    EXPECT_GT(hip.z(), 1.4);
    EXPECT_LT(hip.z(), 3.3);
  }
  EXPECT_EQ(all[0].frames.size(), 54u);  // a01: 1080 rows
  EXPECT_EQ(all[18].frames.size(), 59u);  // a19: 1180 rows
  // first row of a01: L-shoulder -0.371736 0.371031 2.674849 -> optical (0.371736, -0.371031, 2.674849)
  EXPECT_TRUE(all[0].frames[0].skeletons[0][K::ShoulderLeft].position.isApprox(
      Eigen::Vector3d(0.371736, -0.371031, 2.674849), 1e-12));
  // row 20 = head: -0.182593 0.659618 2.547210
  EXPECT_TRUE(all[0].frames[0].skeletons[0][K::Head].position.isApprox(
      Eigen::Vector3d(0.182593, -0.659618, 2.547210), 1e-12));
}

TEST(MsrAction3dReal, JointOrderAnatomy) {
  RGBDP_REQUIRE_SHARED(kMsrDir);
  for (const auto& s : readMsrAction3dDataset(test::sharedData(kMsrDir))) {
    // legs are symmetric except in the kicks, jogging and the whole-body actions
    const bool legs = s.action_index <= 12;
    checkAnatomy(s, 0.06, 0.2, 0.0, legs);
  }
}

TEST(MsrAction3dReal, ActorsUseTheirRightArmAndLeg) {
  RGBDP_REQUIRE_SHARED(kMsrDir);
  const auto all = readMsrAction3dDataset(test::sharedData(kMsrDir));
  // a01 high arm wave: the hand that moves is HandRight (MSR row 13), the other stays still
  const double right = motion(all[0], kj(K::HandRight)), left = motion(all[0], kj(K::HandLeft));
  EXPECT_GT(right, 0.3);
  EXPECT_LT(left, 0.1);
  // every one-arm action a01..a09 and a12: the right hand moves far more
  for (int a : {1, 2, 3, 4, 5, 6, 7, 8, 9, 12}) {
    const auto& s = all[static_cast<std::size_t>(a - 1)];
    EXPECT_GT(motion(s, kj(K::HandRight)), 2.5 * motion(s, kj(K::HandLeft))) << s.name;
  }
  // a14 forward kick, a15 side kick: the right foot
  for (int a : {14, 15}) {
    const auto& s = all[static_cast<std::size_t>(a - 1)];
    EXPECT_GT(motion(s, kj(K::FootRight)), 2.5 * motion(s, kj(K::FootLeft))) << s.name;
  }
  // With these labels the chest faces the camera (-z) in the right-handed optical frame: the
  // conversion keeps handedness, so the labels are the person's own sides (no mirroring).
  for (const auto& s : all) {
    EXPECT_LT(meanForwardZ(s), -0.5) << s.name;  // measured -0.61 .. -0.94
    // the person's left shoulder is on the image's right (+x) when facing the camera
    EXPECT_GT(meanPosition(s, kj(K::ShoulderLeft)).x(), meanPosition(s, kj(K::ShoulderRight)).x()) << s.name;
  }
}

// ---- real data: UTKinect-Action3D ----------------------------------------------------------------

TEST(UtkinectReal, S01E01Counts) {
  RGBDP_REQUIRE_SHARED(kUtkDir);
  const std::string path = test::sharedData(std::string(kUtkDir) + "/joints_s01_e01.txt");
  EXPECT_EQ(countRows(path), 560u);
  const auto s = readUtkinectJoints(path);
  EXPECT_EQ(s.frames.size(), 545u);
  EXPECT_EQ(s.dropped_duplicates, 15u);
  EXPECT_EQ(s.frames.front().frame, 190);
  EXPECT_EQ(s.frames.back().frame, 2290);
  EXPECT_DOUBLE_EQ(s.frames.front().stamp, 190.0 / 30.0);
  for (std::size_t i = 1; i < s.frames.size(); ++i) EXPECT_GT(s.frames[i].frame, s.frames[i - 1].frame);
  // first row: hip centre 0.807139 -0.063421 1.998671 -> (-0.807139, 0.063421, 1.998671); the
  // second row repeats frame 190 (hip 0.807173 ...) and is dropped
  EXPECT_TRUE(s.frames[0].skeletons[0][K::HipCenter].position.isApprox(
      Eigen::Vector3d(-0.807139, 0.063421, 1.998671), 1e-12));
  EXPECT_FALSE(s.all_zero);
}

TEST(UtkinectReal, AllSequencesAnatomyAndFrameCounts) {
  RGBDP_REQUIRE_SHARED(kUtkDir);
  const auto all = readUtkinectDataset(test::sharedData(kUtkDir));
  ASSERT_EQ(all.size(), 20u);
  // unique frame numbers per file, s01_e01 .. s10_e02 (counted independently with awk / Python)
  const std::size_t unique[20] = {545, 634, 587, 733, 742, 830, 535, 1271, 819, 526,
                                  655, 692, 840, 609, 607, 589, 1244, 1283, 949, 628};
  std::size_t total = 0;
  for (std::size_t i = 0; i < 20; ++i) {
    const auto& s = all[i];
    SCOPED_TRACE(s.name);
    EXPECT_EQ(s.subject, static_cast<int>(i / 2) + 1);
    EXPECT_EQ(s.execution, static_cast<int>(i % 2) + 1);
    EXPECT_EQ(s.frames.size(), unique[i]);
    EXPECT_EQ(s.frames.size() + s.dropped_duplicates, countRows(s.source));
    EXPECT_EQ(s.zero_frames, 0u);
    total += s.frames.size();
    // every action but one (s? carry: NaN NaN) is labelled
    EXPECT_GE(s.segments.size(), 9u);
    checkAnatomy(s, 0.06, 0.25, 0.2, true);
    // the chest faces the camera in the right-handed optical frame (labels = person's sides)
    EXPECT_LT(meanForwardZ(s), -0.5);  // measured -0.75 .. -0.89
  }
  EXPECT_EQ(total, 15860u - 542u);  // 15860 rows, 542 repeated frame numbers
}

TEST(UtkinectReal, ThrowIsDoneWithTheRightHand) {
  RGBDP_REQUIRE_SHARED(kUtkDir);
  const auto all = readUtkinectDataset(test::sharedData(kUtkDir));
  int right = 0;
  for (const auto& s : all)
    for (const auto& seg : s.segments)
      if (seg.label == "throw")
        right += motion(s, kj(K::HandRight), seg.start, seg.end) > motion(s, kj(K::HandLeft), seg.start, seg.end);
  EXPECT_GE(right, 17);  // measured: 18 of 20 (subject 9 throws with the left)
}

TEST(UtkinectReal, LabelFiles) {
  RGBDP_REQUIRE_SHARED(kUtkDir);
  const auto a = readUtkinectLabels(test::sharedData(std::string(kUtkDir) + "/actionLabel.txt"));
  const auto b = readUtkinectLabels(test::sharedData(std::string(kUtkDir) + "/actionLabel_modified.txt"));
  ASSERT_EQ(a.size(), 20u);
  ASSERT_EQ(b.size(), 20u);
  std::size_t segments = 0, differ = 0;
  std::string missing;
  for (const auto& [name, segs] : a) {
    segments += segs.size();
    ASSERT_TRUE(b.count(name));
    ASSERT_EQ(segs.size(), b.at(name).size());
    if (segs.size() != 10) missing = name;
    for (std::size_t i = 0; i < segs.size(); ++i) {
      EXPECT_EQ(segs[i].label, utkinectActions()[i + (segs.size() != 10 && i >= 4)]);
      differ += segs[i].start != b.at(name)[i].start || segs[i].end != b.at(name)[i].end;
    }
  }
  EXPECT_EQ(segments, 199u);  // 20 x 10 minus the one carry: NaN NaN
  EXPECT_EQ(missing, "s10_e02");
  EXPECT_EQ(differ, 7u);
  const auto& s = a.at("s01_e01");
  EXPECT_EQ(s[0].label, "walk");
  EXPECT_EQ(s[0].start, 252);
  EXPECT_EQ(s[0].end, 390);
  EXPECT_EQ(a.at("s01_e02")[0].end, 192);
  EXPECT_EQ(b.at("s01_e02")[0].end, 270);
}

}  // namespace
}  // namespace rgbd_people
