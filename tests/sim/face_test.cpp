// Faces on the synthetic heads (Clothing::face, Material texture 4; issue 9 item 6): OpenCV's
// Viola-Jones frontal-face cascade (Debian's opencv-data) finds them next to the projected head joint
// in frontal views, not in back views nor on heads without a face; the features are per person.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <random>

#include "rgbd_people/core/intrinsics.h"
#include "rgbd_people/core/parameters.h"
#include "rgbd_people/sim/body.h"
#include "rgbd_people/sim/motion.h"
#include "rgbd_people/sim/render.h"
#include "rgbd_people/sim/sensor.h"
#include "rgbd_people/sim/tracker_skeleton.h"

namespace rgbd_people::sim {
namespace {

constexpr const char* kCascade = "/usr/share/opencv4/haarcascades/haarcascade_frontalface_default.xml";
constexpr double kPi = 3.14159265358979323846;

struct HeadView {
  cv::Mat color;
  Eigen::Vector2d head_px;  // the head joint projected
  double head_width_px = 0;
};

// One person at distance d in front of a camera 1.1 m up (heading pi: facing it), VGA.
HeadView renderHead(const BodyShape& shape, const Clothing& clothing, double d, double heading) {
  SensorOptions so;
  so.mount_height = 1.1;
  const Pose T = cameraPoseOnRobot(Pose::Identity(), so);
  BodyPose pose = poseFromAngles(JointAngles{});
  pose.position = Eigen::Vector2d(d, 0.05);
  pose.heading = heading;
  const Intrinsics K = Intrinsics::kinectV1();
  RenderOutput out;
  render(bodyPrimitives(shape, clothing, pose, 1), {}, Light(), K, T, out);
  const Skeleton s = toFrame(bodySkeleton(shape, pose, JointSet::Kinect20, 1), T.inverse(), "camera_optical");
  const Eigen::Vector3d head = s[std::size_t(KinectJoint::Head)].position;
  return {out.color, K.project(head), K.fx * shape.head_width / head.z()};
}

// Faces found by the cascade in a square of 3 head widths around the head joint, scaled so that the
// head is 72 px wide (the cascade's windows start at 24 px); boxes in the scaled crop.
std::vector<cv::Rect> facesNearHead(cv::CascadeClassifier& cascade, const HeadView& v) {
  const int half = int(std::lround(1.5 * v.head_width_px));
  const cv::Rect box(int(v.head_px.x()) - half, int(v.head_px.y()) - half, 2 * half, 2 * half);
  const cv::Rect roi = box & cv::Rect(0, 0, v.color.cols, v.color.rows);
  cv::Mat big, gray;
  const double scale = 72.0 / v.head_width_px;
  cv::resize(v.color(roi), big, {}, scale, scale, cv::INTER_LINEAR);
  cv::cvtColor(big, gray, cv::COLOR_BGR2GRAY);
  // No histogram equalisation: on the renderer's black background it makes faces of hair
  // textures and plain heads (measured: 9 of 24 back views, 4 of 24 plain heads).
  std::vector<cv::Rect> faces;
  cascade.detectMultiScale(gray, faces, 1.1, 3, 0, cv::Size(30, 30));
  return faces;
}

TEST(SimFace, TheFrontalFaceCascadeFindsRenderedFacesNearTheHeadJoint) {
  if (!std::filesystem::exists(kCascade)) GTEST_SKIP() << kCascade << " missing (Debian package opencv-data)";
  cv::CascadeClassifier cascade(kCascade);
  ASSERT_FALSE(cascade.empty());
  std::mt19937 rng(21);
  int frontal = 0, found = 0, back_found = 0, plain_found = 0, turned = 0, turned_found = 0, side_found = 0;
  for (int person = 0; person < 8; ++person) {
    const BodyShape shape = BodyShape::sample(rng);
    Clothing clothing = Clothing::sample(rng);
    clothing.face = true;
    Clothing plain = clothing;
    plain.face = false;
    for (double d : {2.0, 2.8, 3.6}) {
      const std::vector<cv::Rect> f = facesNearHead(cascade, renderHead(shape, clothing, d, kPi));
      ++frontal;
      found += f.size() == 1;
      // The box is the face: about the head's width, its centre near the crop's centre.
      if (f.size() == 1) {
        const double side = 3.0 * 72.0;
        EXPECT_GT(f[0].width, 45) << person << " " << d;
        EXPECT_LT(f[0].width, 130) << person << " " << d;
        EXPECT_NEAR(f[0].x + 0.5 * f[0].width, 0.5 * side, 25.0) << person << " " << d;
      }
      back_found += !facesNearHead(cascade, renderHead(shape, clothing, d, 0.0)).empty();
      plain_found += !facesNearHead(cascade, renderHead(shape, plain, d, kPi)).empty();
      ++turned;
      turned_found += !facesNearHead(cascade, renderHead(shape, clothing, d, kPi + 0.35)).empty();
      side_found += !facesNearHead(cascade, renderHead(shape, clothing, d, kPi + 1.5)).empty();
    }
  }
  std::cout << "faces found: frontal " << found << " of " << frontal << ", turned by 20 degrees " << turned_found
            << " of " << turned << ", side views (86 degrees) " << side_found << ", back views " << back_found << ", heads without a face " << plain_found << "\n";
  EXPECT_GE(found, frontal * 9 / 10);
  EXPECT_GE(turned_found, turned * 3 / 4);
  EXPECT_EQ(back_found, 0);
  EXPECT_EQ(plain_found, 0);
}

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
