// Renderer: exact depths of each shape, labels, visible fractions, shading.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <tuple>

#include "rgbd_people/core/error.h"
#include "rgbd_people/sim/render.h"
#include "rgbd_people/sim/scene.h"
#include "rgbd_people/sim/sensor.h"

namespace rgbd_people::sim {
namespace {

const Intrinsics K = Intrinsics::kinectV1();

/// Camera at (0, 0, h) looking along world +x (optional downward tilt).
Pose camera(double h = 1.0, double tilt_deg = 0.0) {
  SensorOptions o;
  o.mount_height = h;
  o.mount_tilt_deg = tilt_deg;
  return cameraPoseOnRobot(Pose::Identity(), o);
}

/// World ray direction of pixel (u, v), scaled so that its camera-z component is 1.
Eigen::Vector3d ray(const Pose& T, double u, double v) {
  return T.linear() * Eigen::Vector3d((u - K.cx) / K.fx, (v - K.cy) / K.fy, 1.0);
}

/// Independent reference: nearest t >= 0 with |o + t d - c| = r.
double sphereT(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& c, double r) {
  const Eigen::Vector3d oc = o - c;
  const double A = d.squaredNorm(), B = 2 * d.dot(oc), C = oc.squaredNorm() - r * r;
  const double disc = B * B - 4 * A * C;
  return disc < 0 ? NAN : (-B - std::sqrt(disc)) / (2 * A);
}

Primitive sphere(const Eigen::Vector3d& c, double r) {
  Primitive p;
  p.kind = Primitive::Kind::Capsule;
  p.capsule.a = p.capsule.b = c;
  p.capsule.radius = r;
  return p;
}

TEST(Render, SphereDepthIsAnalytic) {
  const Pose T = camera();
  const Eigen::Vector3d c(3.0, 0.2, 1.1);
  RenderOutput out;
  render({sphere(c, 0.3)}, {}, Light(), K, T, out);
  int checked = 0;
  for (int v = 150; v < 330; v += 7)
    for (int u = 250; u < 420; u += 7) {
      const double t = sphereT(T.translation(), ray(T, u, v), c, 0.3);
      const float z = out.depth.at<float>(v, u);
      if (std::isnan(t)) {
        EXPECT_TRUE(std::isnan(z)) << u << "," << v;
      } else {
        ASSERT_NEAR(z, t, 1e-4) << u << "," << v;
        ++checked;
      }
    }
  EXPECT_GT(checked, 50);
}

TEST(Render, CapsuleCylinderAndCapsAreAnalytic) {
  const Pose T = camera();
  Primitive p;
  p.capsule.a = Eigen::Vector3d(3.0, 0.8, 1.0);
  p.capsule.b = Eigen::Vector3d(3.0, -0.8, 1.0);  // horizontal, across the view
  p.capsule.radius = 0.1;
  RenderOutput out;
  render({p}, {}, Light(), K, T, out);
  // Cylinder part: pixel column through the world point (3, 0, 1) and rows around it.
  for (int dv = -15; dv <= 15; dv += 3) {
    const double u = K.cx + 0.5, v = K.cy + 0.5 + dv;
    const Eigen::Vector3d d = ray(T, u, v);
    const Eigen::Vector3d o = T.translation();
    // Infinite cylinder around the world y axis line (x = 3, z = 1), radius 0.1: solve in the x-z plane.
    const double ox = o.x() - 3.0, oz = o.z() - 1.0;
    const double A = d.x() * d.x() + d.z() * d.z(), B = 2 * (ox * d.x() + oz * d.z()), C = ox * ox + oz * oz - 0.01;
    const double disc = B * B - 4 * A * C;
    const float z = out.depth.at<float>(int(v), int(u));
    if (disc < 0) {
      EXPECT_TRUE(std::isnan(z));
    } else {
      EXPECT_NEAR(z, (-B - std::sqrt(disc)) / (2 * A), 1e-4);
    }
  }
  // End cap: pixel looking beyond the end of the segment (y < -0.8) hits the sphere around b.
  const Eigen::Vector3d capPoint(2.95, -0.85, 1.0);
  const Eigen::Vector2d px = K.project(T.inverse() * capPoint);
  const int u = int(std::lround(px.x())), v = int(std::lround(px.y()));
  const double t = sphereT(T.translation(), ray(T, u, v), p.capsule.b, 0.1);
  ASSERT_FALSE(std::isnan(t));
  EXPECT_NEAR(out.depth.at<float>(v, u), t, 1e-4);
}

TEST(Render, RotatedBoxDepthIsAnalytic) {
  const Pose T = camera();
  Primitive p;
  p.kind = Primitive::Kind::Box;
  p.box.centre = Eigen::Vector3d(4.0, 0.0, 1.0);
  p.box.half = Eigen::Vector3d(0.4, 0.6, 0.5);
  p.box.rotation = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  RenderOutput out;
  render({p}, {}, Light(), K, T, out);
  int hits = 0;
  for (int v = 100; v < 380; v += 5)
    for (int u = 200; u < 440; u += 5) {
      // Slab method in the box frame.
      const Eigen::Vector3d o = p.box.rotation.transpose() * (T.translation() - p.box.centre);
      const Eigen::Vector3d d = p.box.rotation.transpose() * ray(T, u, v);
      double t0 = -1e9, t1 = 1e9;
      for (int k = 0; k < 3; ++k) {
        const double a = (-p.box.half[k] - o[k]) / d[k], b = (p.box.half[k] - o[k]) / d[k];
        t0 = std::max(t0, std::min(a, b));
        t1 = std::min(t1, std::max(a, b));
      }
      const float z = out.depth.at<float>(v, u);
      if (t1 - t0 > 1e-3) {  // clearly inside the silhouette
        ASSERT_NEAR(z, t0, 1e-4) << u << "," << v;
        ++hits;
      } else if (t0 - t1 > 1e-3) {
        ASSERT_TRUE(std::isnan(z)) << u << "," << v;
      }
    }
  EXPECT_GT(hits, 300);
}

TEST(Render, EllipsoidDepthIsAnalytic) {
  const Pose T = camera();
  Primitive p;
  p.kind = Primitive::Kind::Ellipsoid;
  p.ellipsoid.centre = Eigen::Vector3d(3.0, 0.0, 1.2);
  p.ellipsoid.radii = Eigen::Vector3d(0.2, 0.4, 0.3);
  p.ellipsoid.rotation = Eigen::AngleAxisd(0.3, Eigen::Vector3d(0, 1, 1).normalized()).toRotationMatrix();
  RenderOutput out;
  render({p}, {}, Light(), K, T, out);
  int hits = 0;
  for (int v = 100; v < 330; v += 6)
    for (int u = 220; u < 420; u += 6) {
      const Eigen::Matrix3d S = p.ellipsoid.radii.cwiseInverse().asDiagonal() * p.ellipsoid.rotation.transpose();
      const double t = sphereT(S * (T.translation() - p.ellipsoid.centre), S * ray(T, u, v), Eigen::Vector3d::Zero(), 1.0);
      const float z = out.depth.at<float>(v, u);
      if (std::isnan(t)) {
        EXPECT_TRUE(std::isnan(z));
      } else {
        ASSERT_NEAR(z, t, 1e-4);
        ++hits;
      }
    }
  EXPECT_GT(hits, 100);
}

TEST(Render, TiltedCameraSeesTheFloorAtTheAnalyticDepth) {
  const Pose T = camera(1.1, 20.0);
  Plane floor;
  RenderOutput out;
  render({}, {floor}, Light(), K, T, out);
  for (int v = 0; v < K.height; v += 40)
    for (int u = 0; u < K.width; u += 64) {
      const Eigen::Vector3d d = ray(T, u, v);
      const float z = out.depth.at<float>(v, u);
      if (d.z() < 0) {
        const double t = -T.translation().z() / d.z();
        if (t <= RenderOptions().far) {
          EXPECT_NEAR(z, t, 1e-4 * std::max(1.0, t));
          continue;
        }
      }
      EXPECT_TRUE(std::isnan(z)) << u << "," << v;
    }
  EXPECT_EQ(cv::countNonZero(out.person), 0);
}

TEST(Render, PersonMaskHasDepthAndLabels) {
  const Scene lab = scene("lab");
  const auto person = mannequin(3, 3.0, 0.0, M_PI, 1.8);
  RenderOutput out;
  render(lab, person, K, camera(1.1), out);
  int mask = 0;
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u) {
      const bool on = out.person.at<std::uint16_t>(v, u) != 0;
      if (!on) {
        EXPECT_EQ(out.part.at<std::uint8_t>(v, u), 0);
        continue;
      }
      ++mask;
      ASSERT_EQ(out.person.at<std::uint16_t>(v, u), 3);
      ASSERT_TRUE(std::isfinite(out.depth.at<float>(v, u)));
      // The person stands 2.7-3.3 m away; scenery behind is farther.
      ASSERT_NEAR(out.depth.at<float>(v, u), 3.0, 0.35);
      ASSERT_NE(out.part.at<std::uint8_t>(v, u), 0);
    }
  ASSERT_EQ(out.people.size(), 1u);
  EXPECT_EQ(out.people[0].person, 3);
  EXPECT_EQ(out.people[0].visible, mask);
  EXPECT_EQ(out.people[0].unoccluded, mask);
  EXPECT_DOUBLE_EQ(out.people[0].visibleFraction(), 1.0);
  // Camera at 1.1 m: head top (1.81 m, ~2.9 m away) 525 * 0.71 / 2.9 = 128 px above the centre row,
  // toes (~2.85 m away) 525 * 1.1 / 2.85 = 203 px below it.
  cv::Mat m = out.person > 0;
  const cv::Rect box = cv::boundingRect(m);
  EXPECT_NEAR(box.height, 331, 6);
  // Head pixels on top, feet at the bottom.
  EXPECT_EQ(out.part.at<std::uint8_t>(box.y + 3, box.x + box.width / 2), std::uint8_t(BodyPart::Head));
}

TEST(Render, HalfHiddenPersonHasHalfVisibleFraction) {
  const auto person = mannequin(1, 4.0, 0.0, M_PI);
  Primitive wall;
  wall.kind = Primitive::Kind::Box;
  wall.box.centre = Eigen::Vector3d(2.0, 1.0, 1.0);  // covers world y in [0, 2]: the left half of the image
  wall.box.half = Eigen::Vector3d(0.05, 1.0, 1.5);
  std::vector<Primitive> all = person;
  all.push_back(wall);
  RenderOutput out;
  render(all, {}, Light(), K, camera(1.0), out);
  ASSERT_EQ(out.people.size(), 1u);
  EXPECT_NEAR(out.people[0].visibleFraction(), 0.5, 0.05);
  RenderOutput alone;
  render(person, {}, Light(), K, camera(1.0), alone);
  EXPECT_EQ(alone.people[0].unoccluded, out.people[0].unoccluded);
  EXPECT_EQ(alone.people[0].visible, alone.people[0].unoccluded);
}

TEST(Render, LambertShadingOfAFaceLitHeadOn) {
  Primitive p;
  p.kind = Primitive::Kind::Box;
  p.box.centre = Eigen::Vector3d(3.0, 0.0, 1.0);
  p.material.bgr = cv::Vec3b(40, 100, 200);
  Light light;
  light.direction = Eigen::Vector3d(-1, 0, 0);  // towards the camera: the front face is lit head on
  light.ambient = 0.3;
  light.diffuse = 0.6;
  RenderOutput out;
  render({p}, {}, light, K, camera(1.0), out);
  const cv::Vec3b c = out.color.at<cv::Vec3b>(240, 320);
  EXPECT_NEAR(c[0], 40 * 0.9, 1);
  EXPECT_NEAR(c[1], 100 * 0.9, 1);
  EXPECT_NEAR(c[2], 200 * 0.9, 1);
  light.direction = Eigen::Vector3d(1, 0, 0);  // from behind: ambient only
  render({p}, {}, light, K, camera(1.0), out);
  EXPECT_NEAR(out.color.at<cv::Vec3b>(240, 320)[2], 200 * 0.3, 1);
  EXPECT_EQ(out.color.at<cv::Vec3b>(5, 5), cv::Vec3b(0, 0, 0));  // nothing there
}

TEST(Render, TexturesAlternateColours) {
  Plane wall;
  wall.normal = Eigen::Vector3d(-1, 0, 0);
  wall.offset = -3.0;  // x = 3
  wall.material.texture = 2;
  wall.material.texture_scale = 0.2;
  wall.material.bgr = cv::Vec3b(200, 200, 200);
  wall.material.bgr2 = cv::Vec3b(20, 20, 20);
  RenderOutput out;
  render({}, {wall}, Light(), K, camera(1.0), out);
  cv::Mat grey;
  cv::extractChannel(out.color, grey, 0);
  double lo, hi;
  cv::minMaxLoc(grey, &lo, &hi);
  // The light comes from behind the wall: ambient only (0.35 of the albedo), both colours present.
  EXPECT_NEAR(lo, 20 * 0.35, 1);
  EXPECT_NEAR(hi, 200 * 0.35, 1);
}

TEST(Render, CameraInsideOrBehindShapesIsHandled) {
  // A box around the camera and a sphere behind it: boxes are solid and only their front faces are
  // drawn, so from inside nothing of the box is visible, and nothing behind the camera is either.
  Primitive inside;
  inside.kind = Primitive::Kind::Box;
  inside.box.centre = Eigen::Vector3d(0, 0, 1);
  RenderOutput out;
  render({inside, sphere(Eigen::Vector3d(-3, 0, 1), 0.5)}, {}, Light(), K, camera(1.0), out);
  EXPECT_EQ(cv::countNonZero(out.depth == out.depth), 0);
  // A wall crossing the near plane: still drawn where it is in front of the camera.
  Primitive wall;
  wall.kind = Primitive::Kind::Box;
  wall.box.centre = Eigen::Vector3d(2, 1.0, 1);
  wall.box.half = Eigen::Vector3d(3, 0.05, 1);  // along x at y = 0.95: from behind the camera to 5 m
  render({wall}, {}, Light(), K, camera(1.0), out);
  EXPECT_GT(cv::countNonZero(out.depth == out.depth), 10000);
  const Eigen::Vector3d d = ray(camera(1.0), 100, 240);
  const double t = (0.95 - 0.0) / d.y();  // plane y = 0.95
  EXPECT_NEAR(out.depth.at<float>(240, 100), t, 1e-4);
}

TEST(Render, ShapesCrossingTheImageBorderAreClipped) {
  const Pose T = camera();
  // Spheres and an ellipsoid over the right/bottom and left/top corners (screen bounds beyond the image).
  const Eigen::Vector3d c1 = T * Eigen::Vector3d(1.2, 0.9, 2.0), c2 = T * Eigen::Vector3d(-1.2, -0.9, 2.0);
  Primitive e;
  e.kind = Primitive::Kind::Ellipsoid;
  e.ellipsoid.centre = T * Eigen::Vector3d(1.25, -0.95, 2.0);
  e.ellipsoid.radii = Eigen::Vector3d(0.3, 0.2, 0.25);
  RenderOutput out;
  render({sphere(c1, 0.4), sphere(c2, 0.4), e}, {}, Light(), K, T, out);
  for (const auto& [u, v, c] : {std::tuple{639, 479, c1}, std::tuple{0, 0, c2}}) {
    const double t = sphereT(T.translation(), ray(T, u, v), c, 0.4);
    ASSERT_FALSE(std::isnan(t));
    EXPECT_NEAR(out.depth.at<float>(v, u), t, 1e-4);
  }
  EXPECT_TRUE(std::isfinite(out.depth.at<float>(0, 639)));
}

TEST(Render, InvalidShapesThrowInsteadOfDrawingGarbage) {
  RenderOutput out;
  Primitive bad = sphere(Eigen::Vector3d(3, 0, NAN), 0.2);
  EXPECT_THROW(render({bad}, {}, Light(), K, camera(), out), Error);
  bad = sphere(Eigen::Vector3d(3, 0, 1), -0.2);
  EXPECT_THROW(render({bad}, {}, Light(), K, camera(), out), Error);
  Primitive box;
  box.kind = Primitive::Kind::Box;
  box.box.half = Eigen::Vector3d(0.1, 0, 0.1);
  EXPECT_THROW(render({box}, {}, Light(), K, camera(), out), Error);
  Pose nan_pose = camera();
  nan_pose.translation().x() = NAN;
  EXPECT_THROW(render({}, {Plane()}, Light(), K, nan_pose, out), Error);
  // Far-off but finite shapes are fine (no integer overflow in the screen bounds).
  render({sphere(Eigen::Vector3d(1e12, 1e15, -1e15), 1.0), sphere(Eigen::Vector3d(0.5, 0, 1.0), 1e9)}, {}, Light(), K,
         camera(), out);
  Primitive far_box;
  far_box.kind = Primitive::Kind::Box;
  far_box.box.centre = Eigen::Vector3d(0.06, 1e13, 1.0);
  far_box.box.half = Eigen::Vector3d(0.01, 1e13, 1e13);
  render({far_box}, {}, Light(), K, camera(), out);
  SUCCEED();
}

}  // namespace
}  // namespace rgbd_people::sim
