// Long-term re-identification: body models of moving people (thesis 4.2.3): merging, voxel grid,
// per-part local ICP, MLS smoothing, PCD / PLY files and pictures; radius queries of the model index.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <fstream>
#include <iostream>
#include <random>
#include <vector>

#include "longterm_fixture.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/core/atomic_file.h"
#include "rgbd_people/io/pcd.h"
#include "rgbd_people/pipeline/body_model_files.h"
#include "rgbd_people/io/ply.h"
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

// A small model of a generated person: two warped frames.
BodyModel smallModel(JointSet set) {
  const LongTermReidOptions o;
  const sim::BodyShape shape = sim::BodyShape::standard();
  StandardPose pose;
  const auto v0 = test::renderBody(shape, test::placed(test::bentAngles(0.2), 2.4, 0.0, test::kPi), 0.5);
  const Skeleton s0 = set == JointSet::Kinect20 ? v0.skeleton : v0.skeleton.toJointSet(set);
  pose = StandardPose::fromSkeleton(withLinkOrientations(s0, o), o);
  BodyModelBuilder builder(set, o);
  for (double heading : {test::kPi, test::kPi + 0.5}) {
    const auto v = test::renderBody(shape, test::placed(test::bentAngles(0.7), 2.5, 0.1, heading), 0.5);
    const Skeleton s = withLinkOrientations(set == JointSet::Kinect20 ? v.skeleton : v.skeleton.toJointSet(set), o);
    std::vector<int> kept;
    const Cloud c = toStandardPose(v.points, segmentBody(v.points, s, o), s, pose, o, &kept);
    builder.add(c, kept);
  }
  return builder.model();
}

TEST(LongTermBodyModel, FilesKeepPointsAndPartLabels) {
  for (JointSet set : {JointSet::Kinect20, JointSet::Nite15}) {
    const BodyModel m = smallModel(set);
    ASSERT_GT(m.points.size(), 1000u);
    ASSERT_EQ(m.labels.size(), m.points.size());
    for (const char* ext : {".pcd", ".ply", ".PLY"}) {
      const std::string path = rgbd_people::test::tempDir() + "/longterm_model" + ext;
      saveBodyModel(path, m);
      const BodyModel back = loadBodyModel(path);
      EXPECT_EQ(back.set, set) << ext;
      EXPECT_EQ(back.points, m.points) << ext;
      EXPECT_EQ(back.labels, m.labels) << ext;
    }
  }
}

// Loads `path` expecting one line naming the file and containing `needle`.
void expectLoadError(const std::string& path, const std::string& needle) {
  try {
    loadBodyModel(path);
    ADD_FAILURE() << "no error for " << path << " (" << needle << ")";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path), std::string::npos) << m;
    EXPECT_NE(m.find(needle), std::string::npos) << "expected '" << needle << "' in: " << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

TEST(LongTermBodyModel, BadFilesGiveOneLineErrors) {
  const std::string dir = rgbd_people::test::tempDir();
  const BodyModel m = smallModel(JointSet::Nite15);
  expectLoadError(dir + "/no_such_model.ply", "no_such_model.ply");
  expectLoadError(dir + "/model.xyz", "must end in .pcd or .ply");
  for (const char* ext : {".pcd", ".ply"}) {
    const std::string good = dir + "/good" + ext, cut = dir + "/truncated" + ext;
    saveBodyModel(good, m);
    const std::string bytes = readFile(good);
    writeFileAtomic(cut, bytes.substr(0, bytes.size() - 100));
    expectLoadError(cut, "truncated");
  }
  // A plain cloud (no comment, no labels), another joint set's labels, a foreign file.
  PcdCloud plain;
  plain.cloud.xyz = m.points;
  plain.width = int(m.points.size());
  plain.height = 1;
  writePcd(dir + "/plain.pcd", plain);
  expectLoadError(dir + "/plain.pcd", "not a body model: no '# rgbd_people body_model");
  plain.comments = {"rgbd_people body_model joints nite15 links 16"};
  writePcd(dir + "/unlabelled.pcd", plain);
  expectLoadError(dir + "/unlabelled.pcd", "no label field");
  plain.comments = {"rgbd_people body_model joints nite15 links 21"};
  writePcd(dir + "/links.pcd", plain);
  expectLoadError(dir + "/links.pcd", "does not give the 16 links");
  BodyModel kinect = smallModel(JointSet::Kinect20);
  PlyCloud ply;
  ply.cloud.xyz = kinect.points;
  for (int l : kinect.labels) ply.cloud.label.push_back(std::uint32_t(l));
  ply.comments = {"rgbd_people body_model joints nite15 links 16"};
  writePly(dir + "/wrong_set.ply", ply);
  expectLoadError(dir + "/wrong_set.ply", "is not a link of nite15 (0-15)");
  writeFileAtomic(dir + "/text.ply", "hello\n");
  expectLoadError(dir + "/text.ply", "not a PLY file");
  // Saving: wrong extension, empty, mismatched labels.
  EXPECT_THROW(saveBodyModel(dir + "/m.txt", m), Error);
  EXPECT_THROW(saveBodyModel(dir + "/m.ply", BodyModel{}), Error);
  BodyModel odd = m;
  odd.labels.pop_back();
  EXPECT_THROW(saveBodyModel(dir + "/m.ply", odd), Error);
  odd = m;
  odd.labels[0] = 16;
  EXPECT_THROW(saveBodyModel(dir + "/m.pcd", odd), Error);
}

TEST(LongTermBodyModel, PictureShowsThreeViewsInThePartColours) {
  const BodyModel m = smallModel(JointSet::Kinect20);
  const cv::Mat img = renderBodyModel(m, 200);
  ASSERT_EQ(img.rows, 200);
  ASSERT_EQ(img.cols, 600);
  ASSERT_EQ(img.type(), CV_8UC3);
  // Every view covers a body-sized share of its panel; the head's colour is in the top of the front view.
  for (int v = 0; v < 3; ++v) {
    cv::Mat panel = img(cv::Rect(v * 200, 0, 200, 200)), gray;
    cv::cvtColor(panel, gray, cv::COLOR_BGR2GRAY);
    const double covered = double(cv::countNonZero(gray > 70)) / (200.0 * 200.0);
    EXPECT_GT(covered, v == 1 ? 0.03 : 0.06) << v;
    EXPECT_LT(covered, 0.5) << v;
  }
  int head_link = -1;
  for (std::size_t l = 0; l < bodyLinks(JointSet::Kinect20).size(); ++l)
    if (bodyLinks(JointSet::Kinect20)[l].child == int(KinectJoint::Head)) head_link = int(l);
  ASSERT_GE(head_link, 0);
  const cv::Vec3b head = bodyLinkColor(JointSet::Kinect20, head_link);
  int near_head = 0;
  for (int r = 0; r < 60; ++r)
    for (int c = 0; c < 200; ++c) {
      const cv::Vec3b p = img.at<cv::Vec3b>(r, c);
      // the same hue, any shade: proportional to the link colour
      const double k = double(p[0] + p[1] + p[2]) / std::max(1, head[0] + head[1] + head[2]);
      if (k > 0.3 && std::abs(p[0] - k * head[0]) < 12 && std::abs(p[1] - k * head[1]) < 12 && std::abs(p[2] - k * head[2]) < 12)
        ++near_head;
    }
  EXPECT_GT(near_head, 100);
  EXPECT_THROW(renderBodyModel(BodyModel{}, 200), Error);
  EXPECT_THROW(renderBodyModel(m, 8), Error);
}

}  // namespace
}  // namespace rgbd_people::reid
