// Test data for the surf, 3D-descriptor and baseline tests: a person-like upright cylinder rendered
// as a depth image + mask + colour image, with a Kinect20 skeleton along its axis. Built in code.
#pragma once

#include <cmath>
#include <functional>

#include <opencv2/core.hpp>

#include "rgbd_people/core/intrinsics.h"
#include "rgbd_people/reid/signature.h"

namespace rgbd_people::test {

/// Colour (BGR) of the cylinder's surface point (x, y, z) in the camera frame; the axis is at (0, *, zc).
using SurfaceColour = std::function<cv::Vec3b(const Eigen::Vector3d& p)>;

/// Stripes of 5 cm along the height, alternating by angle around the axis: texture that sticks to the surface.
inline cv::Vec3b stripedColour(const Eigen::Vector3d& p, double zc) {
  const int band = int(std::floor(p.y() / 0.05));
  const int sector = int(std::floor(std::atan2(p.x(), zc - p.z()) / 0.3));
  const bool a = ((band + sector) & 1) != 0;
  return a ? cv::Vec3b(40, 180, 220) : cv::Vec3b(200, 60, 30);
}

/// A cylinder of radius `radius` (m) with vertical axis x = 0, z = zc, from y = -0.9 to y = 0.8 (y down),
/// seen by a Kinect-like camera of width x height (fx = 525 at VGA, scaled). The joints lie inside, at
/// depth joint_z (the axis, zc, when NaN).
inline reid::PersonView cylinderPerson(int width, int height, double zc, const SurfaceColour& colour,
                                       double radius = 0.17, double joint_z = std::nan("")) {
  if (std::isnan(joint_z)) joint_z = zc;
  const Intrinsics K = Intrinsics::kinectV1().scaled(double(width) / 640.0);
  reid::PersonView view;
  view.frame.index = 7;
  view.frame.stamp = 1.5;
  view.frame.depth = cv::Mat(height, width, CV_32F, cv::Scalar(std::nanf("")));
  view.frame.color = cv::Mat(height, width, CV_8UC3, cv::Scalar(128, 128, 128));
  view.mask = cv::Mat::zeros(height, width, CV_8U);
  view.frame.depth_intrinsics = K;
  view.frame.color_intrinsics = K;
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      const double dx = (u - K.cx) / K.fx, dy = (v - K.cy) / K.fy;
      const double a = dx * dx + 1, b = -2 * zc, c = zc * zc - radius * radius;
      const double disc = b * b - 4 * a * c;
      if (disc < 0) continue;
      const double t = (-b - std::sqrt(disc)) / (2 * a);
      const Eigen::Vector3d p(t * dx, t * dy, t);
      if (p.y() < -0.9 || p.y() > 0.8) continue;
      view.frame.depth.at<float>(v, u) = float(t);
      view.mask.at<std::uint8_t>(v, u) = 255;
      view.frame.color.at<cv::Vec3b>(v, u) = colour(p);
    }
  Skeleton& sk = view.skeleton;
  auto set = [&](KinectJoint j, double x, double y) {
    sk[j].position = Eigen::Vector3d(x, y, joint_z);
    sk[j].state = JointState::Tracked;
  };
  set(KinectJoint::HipCenter, 0, 0.0);
  set(KinectJoint::Spine, 0, -0.15);
  set(KinectJoint::ShoulderCenter, 0, -0.45);
  set(KinectJoint::Head, 0, -0.7);
  set(KinectJoint::ShoulderLeft, 0.12, -0.42);
  set(KinectJoint::ElbowLeft, 0.12, -0.2);
  set(KinectJoint::WristLeft, 0.12, 0.0);
  set(KinectJoint::HandLeft, 0.12, 0.05);
  set(KinectJoint::ShoulderRight, -0.12, -0.42);
  set(KinectJoint::ElbowRight, -0.12, -0.2);
  set(KinectJoint::WristRight, -0.12, 0.0);
  set(KinectJoint::HandRight, -0.12, 0.05);
  set(KinectJoint::HipLeft, 0.08, 0.02);
  set(KinectJoint::KneeLeft, 0.08, 0.35);
  set(KinectJoint::AnkleLeft, 0.08, 0.7);
  set(KinectJoint::FootLeft, 0.08, 0.75);
  set(KinectJoint::HipRight, -0.08, 0.02);
  set(KinectJoint::KneeRight, -0.08, 0.35);
  set(KinectJoint::AnkleRight, -0.08, 0.7);
  set(KinectJoint::FootRight, -0.08, 0.75);
  view.person = 3;
  view.sequence = 1;
  return view;
}

}  // namespace rgbd_people::test
