// Kinect v1 sensor model (docs/simulator-sensor.md, "Sensor model").
#include "rgbd_people/sim/sensor.h"

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "rgbd_people/core/error.h"
#include "rgbd_people/io/options.h"

namespace rgbd_people::sim {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr std::size_t kNoiseTable = std::size_t(1) << 18;

/// Uniform [0, 1) from a hash of (frame key, pixel index).
inline double hashUniform(std::uint64_t key, std::uint64_t i) {
  std::uint64_t z = key + 0x9E3779B97F4A7C15ULL * (i + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return (z >> 11) * (1.0 / 9007199254740992.0);
}

void need(bool ok, const std::string& key, const std::string& problem) {
  if (!ok) throw Error("sim.sensor", key + ": " + problem);
}

}  // namespace
}  // namespace rgbd_people::sim

namespace rgbd_people {

void SensorOptions::validate() const {
  using namespace sim;  // need()
  auto finite = [](double v) { return std::isfinite(v); };
  need(finite(resolution_scale) && resolution_scale > 0 && resolution_scale <= 4, "resolution_scale", "must lie in (0, 4]");
  need(finite(frame_rate) && frame_rate > 0, "frame_rate", "must be positive");
  need(finite(min_range) && min_range > 0, "min_range", "must be positive");
  need(finite(max_range) && max_range > min_range, "max_range", "must be larger than min_range");
  need(finite(disparity_noise) && disparity_noise >= 0, "disparity_noise", "must not be negative");
  need(finite(baseline) && baseline >= 0, "baseline", "must not be negative");
  need(projector_side == 1 || projector_side == -1, "projector_side", "must be 1 or -1");
  need(finite(edge_jump) && edge_jump > 0, "edge_jump", "must be positive");
  need(finite(edge_dropout) && edge_dropout >= 0 && edge_dropout <= 1, "edge_dropout", "must lie in [0, 1]");
  need(finite(ir_threshold) && ir_threshold >= 0 && ir_threshold <= 1, "ir_threshold", "must lie in [0, 1]");
  need(finite(color_noise) && color_noise >= 0, "color_noise", "must not be negative");
  need(finite(exposure_step_probability) && exposure_step_probability >= 0 && exposure_step_probability <= 1,
       "exposure_step_probability", "must lie in [0, 1]");
  need(finite(exposure_step_size) && exposure_step_size >= 0 && exposure_step_size < 1, "exposure_step_size", "must lie in [0, 1)");
  need(finite(exposure_recovery) && exposure_recovery >= 0 && exposure_recovery <= 1, "exposure_recovery", "must lie in [0, 1]");
  need(finite(mount_height), "mount_height", "must be finite");
  need(finite(mount_forward), "mount_forward", "must be finite");
  need(finite(mount_tilt_deg) && std::abs(mount_tilt_deg) < 90, "mount_tilt_deg", "must lie in (-90, 90)");
  need(finite(imu_noise_deg) && imu_noise_deg >= 0 && imu_noise_deg < 45, "imu_noise_deg", "must lie in [0, 45)");
  need(finite(odom_trans_noise) && odom_trans_noise >= 0, "odom_trans_noise", "must not be negative");
  need(finite(odom_rot_noise) && odom_rot_noise >= 0, "odom_rot_noise", "must not be negative");
  need(finite(odom_heading_noise) && odom_heading_noise >= 0, "odom_heading_noise", "must not be negative");
}

}  // namespace rgbd_people

namespace rgbd_people::sim {


Pose baseToCamera(const SensorOptions& o) {
  Eigen::Matrix3d R0;  // columns: camera x, y, z in the base frame (x right = -y_base, y down = -z_base, z = x_base)
  R0 << 0, 0, 1,
       -1, 0, 0,
        0, -1, 0;
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(o.mount_tilt_deg * M_PI / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix() * R0;
  T.translation() = Eigen::Vector3d(o.mount_forward, 0.0, o.mount_height);
  return T;
}

Pose cameraPoseOnRobot(const Pose& T_world_base, const SensorOptions& o) { return T_world_base * baseToCamera(o); }

Pose planarPose(double x, double y, double yaw) {
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, 0.0);
  return T;
}

double depthErrorStd(double z, const SensorOptions& o) { return depthErrorStd(z, o, IoOptions()); }

double depthErrorStd(double z, const SensorOptions& o, const IoOptions& io) {
  return std::abs(io.disparity_a) * z * z * std::sqrt(o.disparity_noise * o.disparity_noise + 1.0 / 12.0);
}

namespace {

/// The disparity round trip (see measureDepth), inlined for the per-pixel loop.
inline double measure(double z, double noise, double min_range, double max_range, double a, double b, int invalid) {
  if (!(z >= min_range && z <= max_range)) return std::numeric_limits<double>::quiet_NaN();
  const double x = (1.0 / z - b) / a + noise;
  // round() without the libm call: x >= 0 here, and a negative x is an invalid raw value anyway.
  if (!(x >= 0.0) || x >= invalid) return std::numeric_limits<double>::quiet_NaN();
  const double raw = static_cast<double>(static_cast<long>(x + 0.5));
  const double inv = a * raw + b;
  if (raw >= invalid || !(inv > 0)) return std::numeric_limits<double>::quiet_NaN();
  const double m = 1.0 / inv;
  return (m >= min_range && m <= max_range) ? m : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

double measureDepth(double z, double noise, const SensorOptions& o) { return measureDepth(z, noise, o, IoOptions()); }

double measureDepth(double z, double noise, const SensorOptions& o, const IoOptions& io) {
  return measure(z, noise, o.min_range, o.max_range, io.disparity_a, io.disparity_b, io.disparity_invalid);
}

KinectSensor::KinectSensor(const SensorOptions& options) : KinectSensor(options, IoOptions()) {}

KinectSensor::KinectSensor(const SensorOptions& options, const IoOptions& io)
    : options_(options), disparity_a_(io.disparity_a), disparity_b_(io.disparity_b),
      disparity_invalid_(io.disparity_invalid), rng_(static_cast<std::uint64_t>(options.seed)),
      imu_rng_(static_cast<std::uint64_t>(options.seed) * 7919u + 13u) {
  options_.validate();
  need(std::isfinite(io.disparity_a) && io.disparity_a != 0 && std::isfinite(io.disparity_b), "io.disparity_a/b",
       "must be finite and a non-zero");
  intrinsics_ = kinectIntrinsics(io);
  if (options_.resolution_scale != 1.0) intrinsics_ = intrinsics_.scaled(options_.resolution_scale);
  // Per-pixel noise comes from fixed tables of Gaussian samples read at a fresh random offset for
  // every image row of every frame: marginally N(0, sigma) per pixel, and ~20x cheaper than drawing.
  std::normal_distribution<double> n01(0.0, 1.0);
  depth_noise_.resize(kNoiseTable + 9 * std::size_t(intrinsics_.width));
  for (float& x : depth_noise_) x = static_cast<float>(n01(rng_));
  color_noise_.resize(kNoiseTable + 9 * std::size_t(intrinsics_.width));
  for (std::int16_t& x : color_noise_) x = static_cast<std::int16_t>(std::lround(std::clamp(n01(rng_) * options_.color_noise, -100.0, 100.0)));
}

void KinectSensor::corrupt(const RenderOutput& truth, cv::Mat& depth, cv::Mat& color) {
  const int W = truth.depth.cols, H = truth.depth.rows;
  require(W > 0 && H > 0 && truth.depth.type() == CV_32FC1, "sim::KinectSensor", "empty or non-float true depth");
  require(W <= 3 * intrinsics_.width, "sim::KinectSensor", "true depth wider than the sensor's noise tables");
  require(truth.color.type() == CV_8UC3 && truth.color.size() == truth.depth.size(), "sim::KinectSensor",
          "true colour must be CV_8UC3 of the depth's size");
  require(truth.reflectivity.empty() ||
              (truth.reflectivity.type() == CV_32FC1 && truth.reflectivity.size() == truth.depth.size()),
          "sim::KinectSensor", "reflectivity must be CV_32FC1 of the depth's size");
  const SensorOptions& o = options_;
  const std::uint64_t key = rng_();
  std::uniform_int_distribution<std::size_t> offset(0, kNoiseTable - 1);

  // --- depth ---
  depth.create(H, W, CV_32FC1);
  // Shadow disparity in pixels of this image: fx B / z (scaled if the truth has another width).
  const double fB = intrinsics_.fx * o.baseline * (W / double(intrinsics_.width));
  std::vector<double> proj(W);
  std::vector<std::uint8_t> shadow(W);
  for (int v = 0; v < H; ++v) {
    const float* t = truth.depth.ptr<float>(v);
    const float* tu = v > 0 ? truth.depth.ptr<float>(v - 1) : nullptr;
    const float* td = v + 1 < H ? truth.depth.ptr<float>(v + 1) : nullptr;
    const float* refl = truth.reflectivity.empty() ? nullptr : truth.reflectivity.ptr<float>(v);
    const float* nz = depth_noise_.data() + offset(rng_);
    float* out = depth.ptr<float>(v);
    // Projector shadow: with the projector at +side*B along x, a point at pixel u is seen by the projector
    // at column u - side * fB / z; it is lit only if no pixel nearer to the projector maps beyond it.
    std::fill(shadow.begin(), shadow.end(), 0);
    if (fB > 0) {
      for (int u = 0; u < W; ++u) proj[u] = std::isfinite(t[u]) ? u - o.projector_side * fB / t[u] : u;
      if (o.projector_side > 0) {
        double m = 1e300;
        for (int u = W - 1; u >= 0; --u) {
          if (std::isfinite(t[u]) && proj[u] > m + 0.5) shadow[u] = 1;
          else m = std::min(m, proj[u]);
        }
      } else {
        double m = -1e300;
        for (int u = 0; u < W; ++u) {
          if (std::isfinite(t[u]) && proj[u] < m - 0.5) shadow[u] = 1;
          else m = std::max(m, proj[u]);
        }
      }
    }
    for (int u = 0; u < W; ++u) {
      const double z = t[u];
      if (!std::isfinite(z) || shadow[u] || (refl && refl[u] < o.ir_threshold)) {
        out[u] = kNaN;
        continue;
      }
      // Discontinuity: a 4-neighbour whose depth differs by more than edge_jump * z (or has none).
      bool edge = false;
      const double lim = o.edge_jump * z;
      auto jump = [&](float n) { return !std::isfinite(n) || std::abs(n - z) > lim; };
      if (u > 0 && jump(t[u - 1])) edge = true;
      if (u + 1 < W && jump(t[u + 1])) edge = true;
      if (tu && jump(tu[u])) edge = true;
      if (td && jump(td[u])) edge = true;
      if (edge && hashUniform(key, std::uint64_t(v) * W + u) < o.edge_dropout) {
        out[u] = kNaN;
        continue;
      }
      out[u] = static_cast<float>(measure(z, o.disparity_noise * nz[u], o.min_range, o.max_range, disparity_a_,
                                          disparity_b_, disparity_invalid_));
    }
  }

  // --- colour: auto-exposure gain and mild noise ---
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  if (o.exposure_step_probability > 0 && uni(rng_) < o.exposure_step_probability)
    gain_ = 1.0 + (2.0 * uni(rng_) - 1.0) * o.exposure_step_size;
  else
    gain_ = 1.0 + (gain_ - 1.0) * (1.0 - o.exposure_recovery);
  color.create(truth.color.size(), CV_8UC3);
  const int n = truth.color.cols * 3;
  // Gain in 1/256 steps, so the common case is integer arithmetic.
  const int g = static_cast<int>(std::lround(gain_ * 256.0));
  for (int v = 0; v < truth.color.rows; ++v) {
    const std::uint8_t* in = truth.color.ptr<std::uint8_t>(v);
    std::uint8_t* outc = color.ptr<std::uint8_t>(v);
    const std::int16_t* cn = color_noise_.data() + offset(rng_);
    for (int i = 0; i < n; ++i) {
      const int x = ((in[i] * g + 128) >> 8) + cn[i];
      outc[i] = static_cast<std::uint8_t>(x < 0 ? 0 : (x > 255 ? 255 : x));
    }
  }
}

SimulatedFrame KinectSensor::capture(const Scene& scene, const std::vector<Primitive>& people,
                                     const Pose& T_world_camera, double stamp, const std::optional<Pose>& odometry) {
  RenderOptions ro;
  ro.far = options_.max_range * 1.5;  // beyond that no depth and no shadow effect
  render(scene, people, intrinsics_, T_world_camera, render_, ro);
  SimulatedFrame f;
  corrupt(render_, f.frame.depth, f.frame.color);
  f.frame.index = index_++;
  f.frame.stamp = stamp;
  f.frame.source = "sim:" + scene.name;
  f.frame.color_intrinsics = intrinsics_;
  f.frame.depth_intrinsics = intrinsics_;
  f.frame.sensor_pose = T_world_camera;
  f.frame.odometry = odometry;
  if (options_.imu) {  // world up (z) in the camera frame, tilted by the accelerometer's error
    const Eigen::Vector3d up = T_world_camera.linear().transpose() * Eigen::Vector3d::UnitZ();
    std::normal_distribution<double> tilt(0.0, options_.imu_noise_deg * M_PI / 180.0);
    const Eigen::Vector3d axis = up.cross(Eigen::Vector3d(tilt(imu_rng_), tilt(imu_rng_), tilt(imu_rng_)));
    const double angle = axis.norm();
    f.frame.up = angle > 0 ? Eigen::AngleAxisd(angle, axis / angle) * up : up;
  }
  // Hand the render's images over (the next render allocates new ones).
  f.true_depth = render_.depth;
  f.person = render_.person;
  f.part = render_.part;
  render_.depth = cv::Mat();
  render_.person = cv::Mat();
  render_.part = cv::Mat();
  f.people = render_.people;
  return f;
}

OdometrySimulator::OdometrySimulator(const SensorOptions& options, const Pose& start, std::uint64_t seed)
    : options_(options), rng_(seed), true_(start) {
  options_.validate();
}

const Pose& OdometrySimulator::update(const Pose& T_world_base) {
  // True planar increment in the previous base frame.
  const Pose inc = true_.inverse() * T_world_base;
  const double dx = inc.translation().x(), dy = inc.translation().y();
  const Eigen::Matrix3d R = inc.linear();
  const double dyaw = std::atan2(R(1, 0), R(0, 0));
  const double dist = std::hypot(dx, dy);
  std::normal_distribution<double> n01(0.0, 1.0);
  const double nt = n01(rng_), nr = n01(rng_);
  const double trans_sigma = options_.odom_trans_noise * std::sqrt(dist);
  const double yaw_sigma = std::sqrt(options_.odom_rot_noise * options_.odom_rot_noise * std::abs(dyaw) +
                                     options_.odom_heading_noise * options_.odom_heading_noise * dist);
  const double scale = dist > 0 ? 1.0 + trans_sigma * nt / dist : 1.0;  // noise along the motion
  Pose step = Pose::Identity();
  step.linear() = Eigen::AngleAxisd(dyaw + yaw_sigma * nr, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  step.translation() = Eigen::Vector3d(dx * scale, dy * scale, 0.0);
  odom_ = odom_ * step;
  true_ = T_world_base;
  return odom_;
}

const Pose& OdometrySimulator::step(double v, double omega, double dt) {
  // Exact unicycle integration over dt.
  const double th = omega * dt;
  double fx, fy;
  if (std::abs(th) < 1e-9) {
    fx = v * dt;
    fy = 0.0;
  } else {
    fx = v / omega * std::sin(th);
    fy = v / omega * (1.0 - std::cos(th));
  }
  Pose inc = Pose::Identity();
  inc.linear() = Eigen::AngleAxisd(th, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  inc.translation() = Eigen::Vector3d(fx, fy, 0.0);
  return update(true_ * inc);
}

}  // namespace rgbd_people::sim
