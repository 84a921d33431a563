// Kinect v1 sensor model: noise statistics, quantization, dropouts, determinism, mount, odometry.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <cmath>
#include <cstring>
#include <set>

#include "rgbd_people/io/options.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/sim/render.h"
#include "rgbd_people/sim/scene.h"
#include "rgbd_people/sim/sensor.h"

namespace rgbd_people::sim {
namespace {

/// A room with only a vertical plane facing the camera (camera at the origin looking along +x),
/// slanted by `slant_deg` about the vertical so that the true depth varies across the image.
Scene wallAt(double x, double slant_deg = 0.0) {
  Scene s;
  s.name = "wall";
  Plane p;
  const double a = slant_deg * M_PI / 180.0;
  p.normal = Eigen::Vector3d(-std::cos(a), -std::sin(a), 0.0);
  p.offset = p.normal.dot(Eigen::Vector3d(x, 0, 0));
  s.planes.push_back(p);
  return s;
}

Primitive box(const Eigen::Vector3d& centre, const Eigen::Vector3d& half, double ir = 1.0) {
  Primitive p;
  p.kind = Primitive::Kind::Box;
  p.box.centre = centre;
  p.box.half = half;
  p.material.ir_reflectivity = ir;
  return p;
}

const Pose kCamera = cameraPoseOnRobot(Pose::Identity(), SensorOptions());  // at (0, 0, 1.1) looking along +x

struct ErrorStats {
  double mean = 0, std = 0, normalised_std = 0;
  int n = 0;
};

/// Depth error statistics over pixels whose true depth is within 3 % of z0.
ErrorStats errorsNear(double z0, int seed) {
  SensorOptions o;
  o.seed = seed;
  KinectSensor sensor(o);
  const IoOptions io;
  ErrorStats st;
  double s = 0, s2 = 0, sn2 = 0;
  for (int frame = 0; frame < 3; ++frame) {
    const SimulatedFrame f = sensor.capture(wallAt(z0, 5.0), {}, kCamera, frame / 30.0);
    for (int v = 0; v < f.true_depth.rows; ++v)
      for (int u = 0; u < f.true_depth.cols; ++u) {
        const double t = f.true_depth.at<float>(v, u), m = f.frame.depth.at<float>(v, u);
        if (!std::isfinite(t) || std::abs(t - z0) > 0.03 * z0) continue;
        EXPECT_TRUE(std::isfinite(m)) << u << "," << v;  // a plain plane in range has no dropouts
        if (!std::isfinite(m)) continue;
        const double e = m - t;
        s += e;
        s2 += e * e;
        sn2 += (e / (std::abs(io.disparity_a) * t * t)) * (e / (std::abs(io.disparity_a) * t * t));
        ++st.n;
      }
  }
  st.mean = s / st.n;
  st.std = std::sqrt(s2 / st.n - st.mean * st.mean);
  st.normalised_std = std::sqrt(sn2 / st.n);
  return st;
}

TEST(Sensor, DepthErrorGrowsWithTheSquaredDistanceAsModelled) {
  const SensorOptions o;
  const ErrorStats near = errorsNear(2.0, 7), far = errorsNear(4.0, 7);
  ASSERT_GT(near.n, 20000);
  ASSERT_GT(far.n, 20000);
  // Model: sigma_z = |a| z^2 sqrt(sigma_n^2 + 1/12) (raw noise + uniform 1-raw quantization).
  EXPECT_NEAR(near.std / depthErrorStd(2.0, o), 1.0, 0.1);
  EXPECT_NEAR(far.std / depthErrorStd(4.0, o), 1.0, 0.1);
  EXPECT_NEAR(far.std / near.std, 4.0, 0.4);
  // In raw disparity units the error std is the same at both distances.
  const double raw_std = std::sqrt(o.disparity_noise * o.disparity_noise + 1.0 / 12.0);
  EXPECT_NEAR(near.normalised_std / raw_std, 1.0, 0.08);
  EXPECT_NEAR(far.normalised_std / raw_std, 1.0, 0.08);
  EXPECT_LT(std::abs(near.mean), 0.1 * near.std);
  EXPECT_LT(std::abs(far.mean), 0.1 * far.std);
  // Thesis eq. 2.3 with f B = 1 / (8 |a|): 7.1 mm at 2 m, 2.8 cm at 4 m, 4.4 cm at 5 m with the defaults.
  EXPECT_NEAR(depthErrorStd(2.0, o), 0.0071, 0.0002);
  EXPECT_NEAR(depthErrorStd(5.0, o), 0.0443, 0.001);
}

TEST(Sensor, QuantizationStepsGrowWithTheSquaredDistance) {
  const SensorOptions o;
  const IoOptions io;
  for (double z0 : {1.0, 2.0, 4.0, 6.0}) {
    std::set<double> levels;
    for (double z = z0 * 0.97; z < z0 * 1.03; z += 1e-5) levels.insert(measureDepth(z, 0.0, o));
    ASSERT_GE(levels.size(), 3u) << z0;
    std::vector<double> l(levels.begin(), levels.end());
    for (std::size_t i = 1; i < l.size(); ++i) {
      const double mid = 0.5 * (l[i] + l[i - 1]);
      EXPECT_NEAR((l[i] - l[i - 1]) / (std::abs(io.disparity_a) * mid * mid), 1.0, 0.02) << z0;
    }
  }
  // Out of range.
  EXPECT_TRUE(std::isnan(measureDepth(0.4, 0.0, o)));
  EXPECT_TRUE(std::isnan(measureDepth(9.0, 0.0, o)));
  EXPECT_FALSE(std::isnan(measureDepth(0.6, 0.0, o)));
  EXPECT_FALSE(std::isnan(measureDepth(7.9, 0.0, o)));
}

TEST(Sensor, OutOfRangeSurfacesHaveNoDepth) {
  KinectSensor sensor;
  SimulatedFrame far = sensor.capture(wallAt(9.0), {}, kCamera, 0.0);
  EXPECT_EQ(far.frame.validDepthCount(), 0u);
  EXPECT_GT(cv::countNonZero(far.true_depth == far.true_depth), 300000);  // the truth does have it
  SimulatedFrame near = sensor.capture(wallAt(0.4), {}, kCamera, 0.0);
  EXPECT_EQ(near.frame.validDepthCount(), 0u);
}

/// Columns of row v where the depth is NaN.
std::vector<int> nanColumns(const cv::Mat& d, int v, int u0, int u1) {
  std::vector<int> out;
  for (int u = u0; u <= u1; ++u)
    if (std::isnan(d.at<float>(v, u))) out.push_back(u);
  return out;
}

TEST(Sensor, ProjectorShadowBandLiesOnOneSideOfAForegroundObject) {
  for (int side : {1, -1}) {
    SensorOptions o;
    o.projector_side = side;
    o.edge_dropout = 0.0;
    KinectSensor sensor(o);
    const Intrinsics& K = sensor.intrinsics();
    const double zf = 1.95, zb = 4.0;
    const Scene s = wallAt(zb);
    const SimulatedFrame f = sensor.capture(s, {box({2.0, 0.0, 1.1}, {0.05, 0.3, 0.3})}, kCamera, 0.0);
    const double left = K.cx - K.fx * 0.3 / zf, right = K.cx + K.fx * 0.3 / zf;  // box edges in u
    const double band = K.fx * o.baseline * (1.0 / zf - 1.0 / zb);              // shadow width, px
    ASSERT_GT(band, 9.0);
    for (int v = 200; v <= 280; v += 5) {
      // Inside the box and on the lit side: depth everywhere.
      for (int u = int(left) + 2; u < int(right) - 1; ++u) ASSERT_TRUE(std::isfinite(f.frame.depth.at<float>(v, u)));
      const int shadow_from = side > 0 ? int(std::ceil(left - band)) + 1 : int(std::ceil(right)) + 1;
      const int shadow_to = side > 0 ? int(std::floor(left)) - 1 : int(std::floor(right + band)) - 1;
      const int lit_from = side > 0 ? int(std::ceil(right)) + 1 : int(std::ceil(left - band)) - 12;
      const auto shadow = nanColumns(f.frame.depth, v, shadow_from, shadow_to);
      EXPECT_EQ(int(shadow.size()), shadow_to - shadow_from + 1) << "side " << side << " row " << v;
      const auto lit = nanColumns(f.frame.depth, v, lit_from, lit_from + 10);
      EXPECT_TRUE(lit.empty()) << "side " << side << " row " << v;
      // Beyond the band the background is measured again.
      const int after = side > 0 ? int(std::floor(left - band)) - 2 : int(std::ceil(right + band)) + 2;
      EXPECT_TRUE(std::isfinite(f.frame.depth.at<float>(v, after))) << "side " << side;
    }
  }
}

TEST(Sensor, EdgeDropoutsHappenOnlyAtDiscontinuities) {
  SensorOptions o;
  o.baseline = 0.0;  // no shadow: only the edge dropouts
  o.edge_dropout = 1.0;
  KinectSensor sensor(o);
  const SimulatedFrame f = sensor.capture(wallAt(4.0), {box({2.0, 0.0, 1.1}, {0.05, 0.3, 0.3})}, kCamera, 0.0);
  int edge_nan = 0, other_nan = 0;
  const cv::Mat& t = f.true_depth;
  for (int v = 1; v + 1 < t.rows; ++v)
    for (int u = 1; u + 1 < t.cols; ++u) {
      const float z = t.at<float>(v, u);
      const bool edge = std::abs(t.at<float>(v, u - 1) - z) > 0.05 * z || std::abs(t.at<float>(v, u + 1) - z) > 0.05 * z ||
                        std::abs(t.at<float>(v - 1, u) - z) > 0.05 * z || std::abs(t.at<float>(v + 1, u) - z) > 0.05 * z;
      const bool nan = std::isnan(f.frame.depth.at<float>(v, u));
      if (edge) {
        EXPECT_TRUE(nan);
        edge_nan += nan;
      } else {
        other_nan += nan;
      }
    }
  EXPECT_GT(edge_nan, 600);  // both sides of the box outline
  EXPECT_EQ(other_nan, 0);
}

TEST(Sensor, DarkMaterialsReturnNoDepth) {
  KinectSensor sensor;
  const Scene s = wallAt(4.0);
  const SimulatedFrame dark = sensor.capture(s, {box({2.0, 0.0, 1.1}, {0.05, 0.3, 0.3}, 0.05)}, kCamera, 0.0);
  const SimulatedFrame bright = sensor.capture(s, {box({2.0, 0.0, 1.1}, {0.05, 0.3, 0.3}, 0.9)}, kCamera, 0.0);
  for (int v = 200; v <= 280; v += 4)
    for (int u = 260; u <= 380; u += 4) {
      ASSERT_FLOAT_EQ(dark.true_depth.at<float>(v, u), bright.true_depth.at<float>(v, u));
      EXPECT_TRUE(std::isnan(dark.frame.depth.at<float>(v, u)));
      EXPECT_NEAR(bright.frame.depth.at<float>(v, u), bright.true_depth.at<float>(v, u), 0.05);
    }
  EXPECT_TRUE(std::isfinite(dark.frame.depth.at<float>(240, 450)));  // the bright wall around it
}

bool sameBytes(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && a.isContinuous() && b.isContinuous() &&
         std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

TEST(Sensor, DeterministicBySeed) {
  const Scene lab = scene("lab");
  const auto people = mannequin(1, 3.0, 0.3, M_PI);
  SensorOptions o;
  o.seed = 42;
  o.exposure_step_probability = 0.3;
  KinectSensor a(o), b(o);
  o.seed = 43;
  KinectSensor c(o);
  bool differs = false;
  for (int i = 0; i < 4; ++i) {
    const Pose T = cameraPoseOnRobot(planarPose(0.1 * i, 0, 0.05 * i), o);
    const SimulatedFrame fa = a.capture(lab, people, T, i / 30.0), fb = b.capture(lab, people, T, i / 30.0),
                         fc = c.capture(lab, people, T, i / 30.0);
    EXPECT_TRUE(sameBytes(fa.frame.depth, fb.frame.depth));
    EXPECT_TRUE(sameBytes(fa.frame.color, fb.frame.color));
    EXPECT_EQ(a.gain(), b.gain());
    differs = differs || !sameBytes(fa.frame.depth, fc.frame.depth);
  }
  EXPECT_TRUE(differs);
}

TEST(Sensor, FrameCarriesPosesStampsLabelsAndQqvgaIntrinsics) {
  SensorOptions o;
  o.resolution_scale = 0.25;
  KinectSensor sensor(o);
  EXPECT_EQ(sensor.intrinsics().width, 160);
  EXPECT_EQ(sensor.intrinsics().height, 120);
  EXPECT_DOUBLE_EQ(sensor.intrinsics().cx, 79.5);
  const Scene lab = scene("lab");
  const auto people = mannequin(2, 3.0, 0.0, M_PI);
  const Pose T = cameraPoseOnRobot(planarPose(0, 0, 0), o);
  const Pose odom = planarPose(0.01, 0.0, 0.001);
  sensor.capture(lab, people, T, 0.0);
  const SimulatedFrame f = sensor.capture(lab, people, T, 0.5, odom);
  EXPECT_NO_THROW(f.frame.validate());
  EXPECT_EQ(f.frame.index, 1);
  EXPECT_EQ(f.frame.stamp, 0.5);
  EXPECT_EQ(f.frame.source, "sim:lab");
  EXPECT_EQ(f.frame.depth.size(), cv::Size(160, 120));
  EXPECT_EQ(f.frame.color.type(), CV_8UC3);
  ASSERT_TRUE(f.frame.sensor_pose && f.frame.odometry);
  EXPECT_TRUE(f.frame.sensor_pose->isApprox(T));
  EXPECT_TRUE(f.frame.odometry->isApprox(odom));
  EXPECT_EQ(f.person.type(), CV_16UC1);
  EXPECT_EQ(f.part.type(), CV_8UC1);
  ASSERT_EQ(f.people.size(), 1u);
  EXPECT_EQ(f.people[0].person, 2);
  // Measured depth on the person agrees with the truth within the noise model.
  const double sigma = depthErrorStd(3.3, o);
  int on = 0;
  for (int v = 0; v < 120; ++v)
    for (int u = 0; u < 160; ++u) {
      if (f.person.at<std::uint16_t>(v, u) != 2) continue;
      const float m = f.frame.depth.at<float>(v, u);
      if (!std::isfinite(m)) continue;
      EXPECT_NEAR(m, f.true_depth.at<float>(v, u), 6 * sigma);
      ++on;
    }
  EXPECT_GT(on, 300);
}

TEST(Sensor, ColourHasMildNoiseAndAutoExposureSteps) {
  const Scene lab = scene("lab");
  const Pose T = cameraPoseOnRobot(planarPose(0, 0, 0), SensorOptions());
  RenderOutput truth;
  KinectSensor plain;
  render(lab, {}, plain.intrinsics(), T, truth, RenderOptions{0.05, 12.0});
  const SimulatedFrame f = plain.capture(lab, {}, T, 0.0);
  cv::Mat diff;
  cv::subtract(f.frame.color, truth.color, diff, cv::noArray(), CV_32F);
  // Away from 0 and 255, where clipping would bias the noise.
  const cv::Mat t1 = truth.color.reshape(1);
  const cv::Mat unclipped = (t1 > 10) & (t1 < 245);
  cv::Scalar mean, sd;
  cv::meanStdDev(diff.reshape(1), mean, sd, unclipped);
  EXPECT_NEAR(sd[0], SensorOptions().color_noise, 0.3);
  EXPECT_NEAR(mean[0], 0.0, 0.2);

  SensorOptions o;
  o.exposure_step_probability = 1.0;
  o.color_noise = 0.0;
  KinectSensor stepping(o);
  std::set<double> gains;
  for (int i = 0; i < 5; ++i) {
    const SimulatedFrame g = stepping.capture(lab, {}, T, i / 30.0);
    gains.insert(stepping.gain());
    const double ratio = cv::mean(g.frame.color)[1] / cv::mean(truth.color)[1];
    EXPECT_NEAR(ratio, stepping.gain(), 0.03);
    EXPECT_LE(std::abs(stepping.gain() - 1.0), o.exposure_step_size + 1e-12);
  }
  EXPECT_EQ(gains.size(), 5u);
}

TEST(Sensor, CameraMountOnTheRobot) {
  SensorOptions o;
  o.mount_height = 1.2;
  o.mount_forward = 0.1;
  o.mount_tilt_deg = 10.0;
  const Pose T = cameraPoseOnRobot(planarPose(1.0, 2.0, M_PI / 2), o);
  EXPECT_TRUE(T.translation().isApprox(Eigen::Vector3d(1.0, 2.1, 1.2)));
  const double t = 10.0 * M_PI / 180.0;
  EXPECT_TRUE((T.linear() * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d(0, std::cos(t), -std::sin(t))));
  EXPECT_TRUE((T.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d(1, 0, 0)));
  EXPECT_NEAR(T.linear().determinant(), 1.0, 1e-12);
  // The floor point straight ahead at the centre pixel: height / tan(tilt) in front of the camera.
  const Eigen::Vector3d axis = T.linear().col(2);
  const double s = -T.translation().z() / axis.z();
  EXPECT_NEAR((T.translation() + s * axis).y() - 2.1, 1.2 / std::tan(t), 1e-9);
}

TEST(Sensor, OdometryDriftsFromTheTruePathButIsExactWithoutNoise) {
  SensorOptions exact;
  exact.odom_trans_noise = exact.odom_rot_noise = exact.odom_heading_noise = 0.0;
  const Pose start = planarPose(1.0, -1.0, 0.3);
  OdometrySimulator ideal(exact, start, 5);
  for (int i = 0; i < 300; ++i) ideal.step(0.15, 0.11, 1.0 / 30);
  EXPECT_TRUE(ideal.odometry().isApprox(start.inverse() * ideal.truePose(), 1e-9));
  // Unicycle: 10 s at 0.15 m/s and 0.11 rad/s turns 1.1 rad on a circle of radius 0.15 / 0.11.
  const Pose rel = start.inverse() * ideal.truePose();
  const double r = 0.15 / 0.11;
  EXPECT_NEAR(rel.translation().x(), r * std::sin(1.1), 1e-9);
  EXPECT_NEAR(rel.translation().y(), r * (1 - std::cos(1.1)), 1e-9);

  const SensorOptions noisy;
  double sum_err = 0;
  for (int seed = 0; seed < 20; ++seed) {
    OdometrySimulator od(noisy, start, seed);
    OdometrySimulator again(noisy, start, seed);
    for (int i = 0; i < 300; ++i) {
      od.step(0.15, 0.0, 1.0 / 30);
      again.step(0.15, 0.0, 1.0 / 30);
    }
    EXPECT_TRUE(od.odometry().isApprox(again.odometry()));
    const Pose truth = start.inverse() * od.truePose();
    sum_err += (od.odometry().translation() - truth.translation()).norm();
  }
  // 1.5 m driven: translation std 0.02 sqrt(1.5) = 2.4 cm (mean |error| ~ 2 cm), plus heading drift.
  EXPECT_GT(sum_err / 20, 0.01);
  EXPECT_LT(sum_err / 20, 0.05);
}

TEST(Sensor, InvalidOptionsAreRejected) {
  SensorOptions o;
  o.max_range = 0.3;
  try {
    KinectSensor s(o);
    FAIL() << "accepted max_range < min_range";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "sim.sensor: max_range: must be larger than min_range");
  }
  o = SensorOptions();
  o.disparity_noise = NAN;
  EXPECT_THROW(KinectSensor{o}, Error);
  o = SensorOptions();
  o.projector_side = 0;
  EXPECT_THROW(KinectSensor{o}, Error);
  // Mismatched true images.
  KinectSensor sensor;
  RenderOutput truth;
  truth.depth = cv::Mat(480, 640, CV_32FC1, cv::Scalar(2.0f));
  truth.color = cv::Mat(240, 320, CV_8UC3, cv::Scalar(0, 0, 0));
  cv::Mat d, c;
  EXPECT_THROW(sensor.corrupt(truth, d, c), Error);
  truth.color = cv::Mat(480, 640, CV_8UC3, cv::Scalar(100, 100, 100));
  EXPECT_NO_THROW(sensor.corrupt(truth, d, c));  // no reflectivity image: every surface reflects
  EXPECT_EQ(cv::countNonZero(d == d), 640 * 480);
}

}  // namespace
}  // namespace rgbd_people::sim
