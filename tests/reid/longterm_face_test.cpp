// Long-term re-identification, the face baseline (thesis 4.2.7, A.1): Viola-Jones in a window around
// the projected head joint finds the synthetic world's faces (Clothing::face) in frontal views, not in
// back views nor on heads without a face; the descriptor at facial points with one-vs-all SVMs tells
// people apart across clothes; bad options and files give one line.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <random>

#include "rgbd_people/core/error.h"
#include "rgbd_people/core/atomic_file.h"
#include "rgbd_people/reid/longterm.h"
#include "rgbd_people/sim/body.h"
#include "rgbd_people/sim/motion.h"
#include "rgbd_people/sim/render.h"
#include "rgbd_people/sim/sensor.h"
#include "rgbd_people/sim/tracker_skeleton.h"
#include "support/test_support.h"

namespace rgbd_people::reid {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct HeadView {
  cv::Mat color;
  Eigen::Vector3d head;  // the head joint, camera frame
  Skeleton skeleton;     // the true skeleton, camera frame
  Eigen::Vector3d up;    // the ground in the camera frame: height = up . p + offset
  double offset = 0;
};

// One person standing at distance d in front of a camera 1.1 m up (heading pi: facing it), VGA.
HeadView renderHead(const sim::BodyShape& shape, const sim::Clothing& clothing, double d, double heading) {
  SensorOptions so;
  so.mount_height = 1.1;
  const Pose T = sim::cameraPoseOnRobot(Pose::Identity(), so);
  sim::BodyPose pose = sim::poseFromAngles(sim::JointAngles{});
  pose.position = Eigen::Vector2d(d, 0.05);
  pose.heading = heading;
  sim::RenderOutput out;
  sim::render(sim::bodyPrimitives(shape, clothing, pose, 1), {}, sim::Light(), Intrinsics::kinectV1(), T, out);
  const Skeleton s =
      sim::toFrame(sim::bodySkeleton(shape, pose, JointSet::Kinect20, 1), T.inverse(), "camera_optical");
  return {out.color, s[std::size_t(KinectJoint::Head)].position, s, T.linear().row(2).transpose(), T.translation().z()};
}

bool haveCascade() { return std::filesystem::exists(FaceOptions().cascade); }

TEST(LongTermFace, FoundNearTheHeadJointInFrontalViewsOnly) {
  if (!haveCascade()) GTEST_SKIP() << FaceOptions().cascade << " missing (Debian package opencv-data)";
  FaceFinder finder{FaceOptions()};
  const Intrinsics K = Intrinsics::kinectV1();
  std::mt19937 rng(21);
  int frontal = 0, found = 0, turned_found = 0, side_found = 0, back_found = 0, plain_found = 0;
  for (int person = 0; person < 8; ++person) {
    const sim::BodyShape shape = sim::BodyShape::sample(rng);
    sim::Clothing clothing = sim::Clothing::sample(rng);
    clothing.face = true;
    sim::Clothing plain = clothing;
    plain.face = false;
    for (double d : {2.0, 2.8, 3.6}) {
      ++frontal;
      const HeadView v = renderHead(shape, clothing, d, kPi);
      const cv::Rect f = finder.find(v.color, K, v.head);
      if (!f.empty()) {
        ++found;
        // The box is the face: about a head wide, centred near the head joint's projection.
        const double head_px = K.fx * shape.head_width / v.head.z();
        const Eigen::Vector2d c = K.project(v.head);
        EXPECT_GT(f.width, 0.6 * head_px) << person << " " << d;
        EXPECT_LT(f.width, 1.9 * head_px) << person << " " << d;
        EXPECT_LT(std::hypot(f.x + 0.5 * f.width - c.x(), f.y + 0.5 * f.height - c.y()), 0.4 * head_px) << person << " " << d;
        EXPECT_TRUE((f & finder.window(v.head, K, v.color.size())) == f);
      }
      const HeadView t = renderHead(shape, clothing, d, kPi + 0.35);
      turned_found += !finder.find(t.color, K, t.head).empty();
      const HeadView s = renderHead(shape, clothing, d, kPi + 1.5);
      side_found += !finder.find(s.color, K, s.head).empty();
      const HeadView b = renderHead(shape, clothing, d, 0.0);
      back_found += !finder.find(b.color, K, b.head).empty();
      const HeadView p = renderHead(shape, plain, d, kPi);
      plain_found += !finder.find(p.color, K, p.head).empty();
    }
  }
  std::cout << "faces found: frontal " << found << " of " << frontal << ", turned by 20 degrees " << turned_found
            << ", side views (86 degrees) " << side_found << ", back views " << back_found
            << ", heads without a face " << plain_found << " (of " << frontal << " each)\n";
  // Measured (docs/results.md "Faces"): 24 of 24 frontal, 22 turned by 20 degrees.
  EXPECT_GE(found, frontal - 1);
  EXPECT_GE(turned_found, frontal * 5 / 6);
  EXPECT_EQ(back_found, 0);
  EXPECT_EQ(plain_found, 0);
}

TEST(LongTermFace, WindowFollowsTheHeadJointAndItsDepth) {
  if (!haveCascade()) GTEST_SKIP() << FaceOptions().cascade << " missing (Debian package opencv-data)";
  const FaceFinder finder{FaceOptions()};
  const Intrinsics K = Intrinsics::kinectV1();
  const cv::Size vga(640, 480);
  const cv::Rect near = finder.window(K.backproject(320, 100, 2.0), K, vga);
  const cv::Rect far = finder.window(K.backproject(320, 100, 4.0), K, vga);
  EXPECT_NEAR(near.width, 3 * 525 * 0.16 / 2.0, 1.0);  // 3 head widths of 0.16 m at 2 m
  EXPECT_NEAR(far.width, 0.5 * near.width, 1.0);
  EXPECT_NEAR(near.x + 0.5 * near.width, 320, 1.0);
  EXPECT_TRUE(finder.window(Eigen::Vector3d(0, 0, -1), K, vga).empty());  // behind the camera
  EXPECT_TRUE(finder.window(K.backproject(-400, 100, 2.0), K, vga).empty());  // outside the image
  FaceFinder moved = FaceFinder(FaceOptions());
  EXPECT_TRUE(moved.find(cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(90)), K, K.backproject(320, 100, 2.0)).empty());
  EXPECT_THROW(moved.find(cv::Mat(480, 640, CV_8UC1), K, K.backproject(320, 100, 2.0)), Error);
}

// Ten people seen on two "days" in other clothes (the same skin, hair and face), walking about in
// front of the camera at 2-3.4 m: faces found, described and classified.
TEST(LongTermFace, DescriptorTellsPeopleApartAcrossClothes) {
  if (!haveCascade()) GTEST_SKIP() << FaceOptions().cascade << " missing (Debian package opencv-data)";
  FaceFinder finder{FaceOptions()};
  const Intrinsics K = Intrinsics::kinectV1();
  std::mt19937 rng(5);
  const int people = 10;
  std::vector<std::vector<double>> gallery, probes, gallery_skel, probes_skel, gallery_both, probes_both;
  std::vector<int> gallery_id, probe_id;
  int missed = 0;
  std::mt19937 noise_rng(9);
  std::normal_distribution<double> noise(0.0, 0.01);  // 1 cm per joint and axis, as the skeleton tests
  for (int p = 0; p < people; ++p) {
    const sim::BodyShape shape = sim::BodyShape::sample(rng);
    sim::Clothing day1 = sim::Clothing::sample(rng), day2 = sim::Clothing::sample(rng);
    day1.face = day2.face = true;
    day2.skin = day1.skin;
    day2.hair = day1.hair;
    day2.hair_style = day1.hair_style;
    for (int k = 0; k < 8; ++k) {
      const bool probe = k >= 5;
      const double d = 2.0 + 0.2 * k, heading = kPi + 0.15 * std::cos(2.3 * k);
      const HeadView v = renderHead(shape, probe ? day2 : day1, d, heading);
      const cv::Rect f = finder.find(v.color, K, v.head);
      if (f.empty()) {
        ++missed;
        continue;
      }
      const std::vector<double> x = faceDescriptor(v.color, f);
      ASSERT_EQ(x.size(), kFaceDescriptorSize);
      (probe ? probes : gallery).push_back(x);
      Skeleton noisy = v.skeleton;
      for (std::size_t j = 0; j < noisy.size(); ++j) noisy[j].position += Eigen::Vector3d(noise(noise_rng), noise(noise_rng), noise(noise_rng));
      const SkeletonDescriptor sd = skeletonDescriptor(noisy, v.up, v.offset);
      std::vector<double> both = x;
      both.insert(both.end(), sd.begin(), sd.end());
      (probe ? probes_skel : gallery_skel).emplace_back(sd.begin(), sd.end());
      (probe ? probes_both : gallery_both).push_back(both);
      (probe ? probe_id : gallery_id).push_back(p);
    }
  }
  ASSERT_GE(gallery.size(), 40u);
  ASSERT_GE(probes.size(), 24u);
  const OneVsAllSvm svm(gallery, gallery_id, LongTermReidOptions());
  ASSERT_EQ(svm.subjects().size(), std::size_t(people));
  int svm_right = 0, nn_right = 0;
  for (std::size_t i = 0; i < probes.size(); ++i) {
    svm_right += svm.subjects()[std::size_t(argmin(svm.distances(probes[i])))] == probe_id[i];
    double best = 1e300;
    int who = -1;
    for (std::size_t j = 0; j < gallery.size(); ++j) {
      double d2 = 0;
      for (std::size_t k = 0; k < kFaceDescriptorSize; ++k) d2 += (gallery[j][k] - probes[i][k]) * (gallery[j][k] - probes[i][k]);
      if (d2 < best) best = d2, who = gallery_id[j];
    }
    nn_right += who == probe_id[i];
  }
  const double svm_rank1 = double(svm_right) / double(probes.size()), nn_rank1 = double(nn_right) / double(probes.size());
  // Face + skeleton concatenated (thesis 4.2.7), and the skeleton alone, with the same one-vs-all SVMs.
  auto rank1 = [&](const std::vector<std::vector<double>>& g, const std::vector<std::vector<double>>& t) {
    const OneVsAllSvm m(g, gallery_id, LongTermReidOptions());
    int right = 0;
    for (std::size_t i = 0; i < t.size(); ++i) right += m.subjects()[std::size_t(argmin(m.distances(t[i])))] == probe_id[i];
    return double(right) / double(t.size());
  };
  const double skel_rank1 = rank1(gallery_skel, probes_skel), both_rank1 = rank1(gallery_both, probes_both);
  std::cout << "one-vs-all SVM rank-1: skeleton (1 cm joint noise) " << skel_rank1 << ", face + skeleton " << both_rank1 << "\n";
  std::cout << gallery.size() << " gallery and " << probes.size() << " probe faces (" << missed
            << " not found): rank-1 one-vs-all SVM " << svm_rank1 << ", nearest neighbour " << nn_rank1 << " (chance "
            << 1.0 / people << ")\n";
  // Measured (docs/results.md, published): SVM 55.2 %, nearest neighbour 41.4 %, skeleton 62.1 %,
  // face + skeleton 72.4 % of 29 probes: the bounds allow one or two probes fewer.
  EXPECT_GE(svm_rank1, 0.50);
  EXPECT_GT(both_rank1, skel_rank1);  // the thesis's conclusion: face + skeleton beats the skeleton
  EXPECT_GE(both_rank1, 0.65);
  EXPECT_GE(nn_rank1, 0.37);
  EXPECT_THROW(faceDescriptor(cv::Mat(480, 640, CV_8UC3), cv::Rect(630, 10, 40, 40)), Error);
  EXPECT_THROW(faceDescriptor(cv::Mat(480, 640, CV_8UC1), cv::Rect(10, 10, 40, 40)), Error);
  EXPECT_THROW(svm.distances(std::vector<double>(5, 0.0)), Error);
}

TEST(LongTermFace, BadOptionsAndCascadesGiveOneLineErrors) {
  FaceOptions o;
  o.scaled_head_px = 10;
  EXPECT_THROW(FaceFinder{o}, Error);
  const std::string dir = rgbd_people::test::tempDir();
  for (const auto& [path, needle] : std::vector<std::pair<std::string, std::string>>{
           {dir + "/no_such_cascade.xml", "no such face cascade"}, {dir + "/not_a_cascade.xml", "not an OpenCV cascade"}}) {
    if (needle.rfind("not", 0) == 0) writeFileAtomic(path, "<?xml version=\"1.0\"?>\n<opencv_storage></opencv_storage>\n");
    o = FaceOptions();
    o.cascade = path;
    try {
      FaceFinder f{o};
      ADD_FAILURE() << needle;
    } catch (const Error& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(path), std::string::npos) << m;
      EXPECT_NE(m.find(needle), std::string::npos) << m;
      EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    }
  }
}

}  // namespace
}  // namespace rgbd_people::reid
