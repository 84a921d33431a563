// Ground plane estimation and tracking: synthetic point sets with known planes, synthetic world
// frames, and the real Kinect frames of ../shared/data.
#include "rgbd_people/detect/ground_estimator.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <functional>
#include <optional>
#include <sstream>
#include <cmath>
#include <limits>
#include <random>
#include <unordered_map>

#include "rgbd_people/core/error.h"
#include "rgbd_people/core/frame.h"
#include "rgbd_people/io/pcd.h"
#include "rgbd_people/sim/scenario.h"
#include "rgbd_people/sim/world.h"
#include "support/test_support.h"

namespace rgbd_people::detect {
namespace {

using Cloud = std::vector<Eigen::Vector3f>;
constexpr double kDeg = M_PI / 180.0;

// Voxel grid (mean of the points of each occupied voxel), in first-seen order: deterministic.
Cloud voxelize(const Cloud& in, double size) {
  std::unordered_map<std::int64_t, std::size_t> index;
  std::vector<Eigen::Vector3d> sum;
  std::vector<int> count;
  for (const auto& p : in) {
    if (!p.allFinite()) continue;
    const auto q = [&](float v) { return std::int64_t(std::floor(double(v) / size)) + (1 << 20); };
    const std::int64_t key = (q(p.x()) << 42) | (q(p.y()) << 21) | q(p.z());
    auto [it, fresh] = index.emplace(key, sum.size());
    if (fresh) {
      sum.emplace_back(Eigen::Vector3d::Zero());
      count.push_back(0);
    }
    sum[it->second] += p.cast<double>();
    ++count[it->second];
  }
  Cloud out;
  out.reserve(sum.size());
  for (std::size_t i = 0; i < sum.size(); ++i) out.push_back((sum[i] / count[i]).cast<float>());
  return out;
}

Cloud organizedToCloud(const cv::Mat& points) {
  Cloud out;
  out.reserve(points.total());
  for (int v = 0; v < points.rows; ++v)
    for (int u = 0; u < points.cols; ++u) {
      const cv::Vec3f p = points.at<cv::Vec3f>(v, u);
      if (std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])) out.emplace_back(p[0], p[1], p[2]);
    }
  return out;
}

// T_world_camera of a camera `height` above the floor z = 0, looking along world x, pitched down by
// `pitch_deg` and rolled by `roll_deg` about its optical axis.
Pose cameraPose(double height, double pitch_deg, double roll_deg = 0.0) {
  Eigen::Matrix3d R0;  // camera x right = -y world, y down = -z world, z forward = x world
  R0 << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(pitch_deg * kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix() * R0 *
               Eigen::AngleAxisd(roll_deg * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0, 0, height);
  return T;
}

// The world plane n_w . p + e = 0 in the camera frame of T_world_camera.
GroundPlane planeInCamera(const Pose& T_wc, const Eigen::Vector3d& n_w = Eigen::Vector3d::UnitZ(), double e = 0.0) {
  const Eigen::Vector3d n_c = T_wc.linear().transpose() * n_w;
  return GroundPlane(n_c.x(), n_c.y(), n_c.z(), n_w.dot(T_wc.translation()) + e);
}

// A synthetic scene in world coordinates, seen through a Kinect-like frustum with noise along the
// ray growing with z^2, then voxelized at 6 cm.
struct SceneBuilder {
  std::mt19937 rng;
  std::vector<Eigen::Vector3d> world;
  explicit SceneBuilder(unsigned seed) : rng(seed) {}

  // A rectangle: centre c, edge vectors u, v (full lengths), `density` points per m^2.
  void rect(const Eigen::Vector3d& c, const Eigen::Vector3d& u, const Eigen::Vector3d& v, double density) {
    std::uniform_real_distribution<double> U(-0.5, 0.5);
    const int n = int(u.norm() * v.norm() * density);
    for (int i = 0; i < n; ++i) world.push_back(c + U(rng) * u + U(rng) * v);
  }
  // A floor z = f(x, y) given by a plane n . p = 0 through the origin, over [x0, x1] x [y0, y1].
  void floor(double x0, double x1, double y0, double y1, double density,
             const Eigen::Vector3d& n = Eigen::Vector3d::UnitZ()) {
    std::uniform_real_distribution<double> X(x0, x1), Y(y0, y1);
    const int count = int((x1 - x0) * (y1 - y0) * density);
    for (int i = 0; i < count; ++i) {
      const double x = X(rng), y = Y(rng);
      world.emplace_back(x, y, -(n.x() * x + n.y() * y) / n.z());
    }
  }
  // A standing person-like box (0.5 x 0.3 x 1.75 m) at (x, y).
  void person(double x, double y, double density) {
    rect({x - 0.15, y, 0.875}, {0, 0.5, 0}, {0, 0, 1.75}, density);
    rect({x, y - 0.25, 0.875}, {0.3, 0, 0}, {0, 0, 1.75}, density);
    rect({x, y + 0.25, 0.875}, {0.3, 0, 0}, {0, 0, 1.75}, density);
  }

  // Camera-frame cloud: frustum (57 x 43 deg, 0.5-8 m), Kinect v1 noise along the ray (Nguyen et
  // al. 2012: sigma = 1.2 mm + 1.9 mm (z - 0.4)^2 / m^2, 4 cm at 5 m, 8 cm at 7 m),
  // `outliers` as a fraction of the points uniform in the frustum, voxelized at 6 cm.
  Cloud view(const Pose& T_wc, double outliers = 0.0) {
    const Pose T_cw = T_wc.inverse();
    std::normal_distribution<double> N(0.0, 1.0);
    Cloud cam;
    for (const auto& w : world) {
      Eigen::Vector3d p = T_cw * w;
      if (p.z() < 0.5 || p.z() > 8.0 || std::abs(p.x() / p.z()) > 0.53 || std::abs(p.y() / p.z()) > 0.4) continue;
      const double sigma = 0.0012 + 0.0019 * (p.z() - 0.4) * (p.z() - 0.4);
      p *= 1.0 + sigma / p.z() * N(rng);  // z + sigma(z) N along the ray
      cam.push_back(p.cast<float>());
    }
    std::uniform_real_distribution<double> U(-1.0, 1.0), Z(0.5, 8.0);
    const std::size_t n_out = std::size_t(outliers * double(cam.size()));
    for (std::size_t i = 0; i < n_out; ++i) {
      const double z = Z(rng);
      cam.emplace_back(float(0.53 * z * U(rng)), float(0.4 * z * U(rng)), float(z));
    }
    return voxelize(cam, 0.06);
  }
};

double angleDeg(const GroundPlane& a, const GroundPlane& b) { return a.angleTo(b) / kDeg; }

#define EXPECT_PLANE_NEAR(result, truth, deg, metres)                                                     \
  do {                                                                                                   \
    ASSERT_TRUE((result).plane) << toString((result).status) << ": " << (result).reason;                 \
    EXPECT_LT(angleDeg(*(result).plane, (truth)), (deg));                                                \
    EXPECT_NEAR((result).plane->offset(), (truth).offset(), (metres));                                   \
  } while (0)

// A room: floor 0.5-7 m ahead, 5 m wide, two side walls, a back wall and a few people.
SceneBuilder room(unsigned seed, double density = 1500) {
  SceneBuilder s(seed);
  s.floor(0.0, 7.0, -2.5, 2.5, density);
  s.rect({3.5, -2.5, 1.3}, {7, 0, 0}, {0, 0, 2.6}, density);
  s.rect({3.5, 2.5, 1.3}, {7, 0, 0}, {0, 0, 2.6}, density);
  s.rect({7.0, 0, 1.3}, {0, 5, 0}, {0, 0, 2.6}, density);
  s.person(2.5, 0.4, density);
  s.person(3.5, -0.8, density);
  s.person(4.5, 1.2, density);
  return s;
}

// ---------------------------------------------------------------------------------------------
// Options and parsing

TEST(GroundOptions, DefaultsValidate) { EXPECT_NO_THROW(GroundOptions{}.validate()); }

TEST(GroundOptions, BadValuesGiveOneLineErrors) {
  struct Case {
    std::function<void(GroundOptions&)> set;
    std::string prefix;
  };
  const std::vector<Case> cases{
      {[](GroundOptions& o) { o.mode = static_cast<GroundMode>(99); }, "ground: mode: "},
      {[](GroundOptions& o) { o.mode = GroundMode::Fixed; }, "ground: coefficients: "},
      {[](GroundOptions& o) { o.mode = GroundMode::Points; }, "ground: points: "},
      {[](GroundOptions& o) { o.mode = GroundMode::Fixed, setOption(o, "ground", "coefficients", "0,1,x,1.2"); }, "ground: coefficients: "},
      {[](GroundOptions& o) { o.mode = GroundMode::Fixed, setOption(o, "ground", "coefficients", "0,1,0"); }, "ground: coefficients: "},
      {[](GroundOptions& o) { o.mode = GroundMode::Fixed, setOption(o, "ground", "coefficients", "0,1,0,1,"); }, "ground: coefficients: "},
      {[](GroundOptions& o) { o.mode = GroundMode::Fixed, setOption(o, "ground", "coefficients", "0,,1,0,1"); }, "ground: coefficients: "},
      {[](GroundOptions& o) { o.mode = GroundMode::Fixed, setOption(o, "ground", "coefficients", "0,0,0,1"); }, "ground: coefficients: "},
      {[](GroundOptions& o) { o.mode = GroundMode::Fixed, setOption(o, "ground", "coefficients", "0,1,0,0"); }, "ground: coefficients: "},
      {[](GroundOptions& o) { o.mode = GroundMode::Fixed, setOption(o, "ground", "coefficients", "nan,1,0,1"); }, "ground: coefficients: "},
      {[](GroundOptions& o) { o.mode = GroundMode::Fixed, setOption(o, "ground", "coefficients", "0,1e999,0,1"); }, "ground: coefficients: "},
      {[](GroundOptions& o) { setOption(o, "ground", "coefficients", "garbage"); }, "ground: coefficients: "},
      {[](GroundOptions& o) { o.mode = GroundMode::Points, setOption(o, "ground", "points", "0,1,1, 1,1,1, 2,1,1"); }, "ground: points: "},
      {[](GroundOptions& o) { o.mode = GroundMode::Points, setOption(o, "ground", "points", "0,1,1,1,1,2"); }, "ground: points: "},
      {[](GroundOptions& o) { o.ransac_iterations = 0; }, "ground: ransac_iterations: "},
      {[](GroundOptions& o) { o.inlier_distance = 0; }, "ground: inlier_distance: "},
      {[](GroundOptions& o) { o.inlier_distance = std::nan(""); }, "ground: inlier_distance: "},
      {[](GroundOptions& o) { o.up_x = o.up_y = o.up_z = 0; }, "ground: up_x: "},
      {[](GroundOptions& o) { o.up_z = std::numeric_limits<double>::infinity(); }, "ground: up_x: "},
      {[](GroundOptions& o) { o.max_tilt_deg = 90; }, "ground: max_tilt_deg: "},
      {[](GroundOptions& o) { o.min_camera_height = -1; }, "ground: min_camera_height: "},
      {[](GroundOptions& o) { o.max_camera_height = 0.2; }, "ground: max_camera_height: "},
      {[](GroundOptions& o) { o.min_inliers = 2; }, "ground: min_inliers: "},
      {[](GroundOptions& o) { o.min_inlier_fraction = 1.5; }, "ground: min_inlier_fraction: "},
      {[](GroundOptions& o) { o.track_band = 0.01; }, "ground: track_band: "},
      {[](GroundOptions& o) { o.max_change_deg = 0; }, "ground: max_change_deg: "},
      {[](GroundOptions& o) { o.max_change_height = -0.1; }, "ground: max_change_height: "},
  };
  for (const auto& c : cases) {
    GroundOptions o;
    try {
      c.set(o);  // a value given as text is parsed here (the numbers), the rest checked by the estimator
      GroundEstimator g(o);
      ADD_FAILURE() << "no error, expected " << c.prefix;
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(c.prefix, 0), 0u) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
      EXPECT_GT(what.size(), c.prefix.size()) << what;
    }
  }
}

TEST(GroundOptions, NumberListsAcceptSpacesAndPclSigns) {
  GroundOptions o;
  o.mode = GroundMode::Fixed;
  setOption(o, "ground", "coefficients", " -0.0103586, 0.997011 ,0.0765573,-1.26614 ");
  GroundEstimator g(o);
  const GroundResult r = g.update({});
  EXPECT_EQ(r.status, GroundStatus::Given);
  ASSERT_TRUE(r.plane);
  EXPECT_LT(r.plane->normal().y(), -0.99);                      // normal up (-y) after normalisation
  EXPECT_NEAR(r.plane->offset(), 1.26614 / std::sqrt(0.0103586 * 0.0103586 + 0.997011 * 0.997011 +
                                                     0.0765573 * 0.0765573), 1e-9);
  setOption(o, "ground", "coefficients", "0 1 0 -1.5");  // white space separated too
  EXPECT_NEAR(GroundEstimator(o).update({}).plane->offset(), 1.5, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// fitPlane

TEST(FitPlane, ExactPlaneAndErrors) {
  const GroundPlane truth(0.1, -0.98, 0.15, 1.3);
  Cloud pts;
  std::vector<int> idx;
  for (int i = 0; i < 50; ++i) {
    Eigen::Vector3d p(-2 + 0.09 * i, 0, 1 + 0.13 * (i % 7));
    p = truth.project(p);
    pts.push_back(p.cast<float>());
    idx.push_back(i);
  }
  const GroundPlane g = fitPlane(pts, idx, {0, -1, 0});
  EXPECT_LT(angleDeg(g, truth), 1e-3);
  EXPECT_NEAR(g.offset(), truth.offset(), 1e-5);
  EXPECT_THROW(fitPlane(pts, {0, 1}, {0, -1, 0}), Error);
  EXPECT_THROW(fitPlane(pts, {0, 1, 99}, {0, -1, 0}), Error);
  const Cloud line{{0, 1, 1}, {0, 1, 2}, {0, 1, 3}, {0, 1, 4}};
  EXPECT_THROW(fitPlane(line, {0, 1, 2, 3}, {0, -1, 0}), Error);
}

// ---------------------------------------------------------------------------------------------
// Initialisation on synthetic scenes

TEST(GroundEstimator, RoomWithKinectNoiseOutliersWallsAndPeople) {
  for (unsigned seed : {1u, 2u, 3u}) {
    SceneBuilder s = room(seed);
    const Pose T = cameraPose(1.1 + 0.1 * seed, 8.0 + 4 * seed);
    const Cloud cloud = s.view(T, 0.03);
    GroundEstimator g;
    const GroundResult r = g.update(cloud);
    EXPECT_EQ(r.status, GroundStatus::Initialised) << r.reason;
    EXPECT_PLANE_NEAR(r, planeInCamera(T), 1.0, 0.01);
    EXPECT_GT(r.inliers, 1000);
    EXPECT_LT(r.rms, 0.03);
    EXPECT_TRUE(r.reason.empty());
  }
}

TEST(GroundEstimator, TableTopAndBedHigherThanTheFloorDoNotWin) {
  // A 2.4 x 1.6 m table top at 0.75 m and a 2 x 1.6 m bed at 0.5 m right in front of the camera: each
  // has about as many voxels as the visible floor, and the floor lies beneath them.
  SceneBuilder s(7);
  s.floor(0.0, 4.5, -1.5, 1.5, 1500);
  s.rect({1.8, -0.3, 0.75}, {2.0, 0, 0}, {0, 2.4, 0}, 4000);
  s.rect({3.6, 0.8, 0.5}, {2.0, 0, 0}, {0, 1.6, 0}, 4000);
  const Pose T = cameraPose(1.4, 25.0);
  const Cloud cloud = s.view(T, 0.02);
  GroundEstimator g;
  const GroundResult r = g.update(cloud);
  EXPECT_EQ(r.status, GroundStatus::Initialised) << r.reason;
  EXPECT_PLANE_NEAR(r, planeInCamera(T), 1.0, 0.01);
  // Check the table is the plane with the largest support: the rule (not the count) chose the floor.
  const GroundPlane table = planeInCamera(T, Eigen::Vector3d::UnitZ(), -0.75);
  int on_table = 0, on_floor = 0;
  for (const auto& p : cloud) {
    on_table += std::abs(table.height(p.cast<double>())) < 0.05;
    on_floor += std::abs(planeInCamera(T).height(p.cast<double>())) < 0.05;
  }
  EXPECT_GT(on_table, on_floor / 3) << "the test scene must make the table a serious rival";
}

TEST(GroundEstimator, TiltedAndRolledCamera) {
  for (const auto& [pitch, roll] : std::vector<std::pair<double, double>>{{30, 0}, {20, 15}, {3, 10}, {0, 0}}) {
    SceneBuilder s = room(11);
    const Pose T = cameraPose(1.5, pitch, roll);
    const GroundResult r = GroundEstimator().update(s.view(T, 0.03));
    EXPECT_EQ(r.status, GroundStatus::Initialised) << "pitch " << pitch << " roll " << roll << ": " << r.reason;
    EXPECT_PLANE_NEAR(r, planeInCamera(T), 1.0, 0.01);
  }
}

TEST(GroundEstimator, InitialisesOnASlope) {
  // People on a ramp: the floor rises by 8 deg ahead of a level camera (and, second case, sideways).
  for (const Eigen::Vector3d& n : {Eigen::Vector3d(-std::sin(8 * kDeg), 0, std::cos(8 * kDeg)),
                                   Eigen::Vector3d(0, std::sin(6 * kDeg), std::cos(6 * kDeg))}) {
    SceneBuilder s(51);
    s.floor(0.0, 7.0, -2.5, 2.5, 1500, n);
    s.person(2.0, 0.0, 1500);
    s.person(3.0, 0.3, 1500);
    const Pose T = cameraPose(1.3, 10.0);
    const GroundResult r = GroundEstimator().update(s.view(T, 0.02));
    EXPECT_EQ(r.status, GroundStatus::Initialised) << r.reason;
    EXPECT_PLANE_NEAR(r, planeInCamera(T, n), 1.0, 0.01);
  }
}

TEST(GroundEstimator, NoFloorIsNotFoundWithAReason) {
  // Facing a wall 1.5 m away.
  SceneBuilder wall(3);
  wall.rect({1.5, 0, 1.3}, {0, 6, 0}, {0, 0, 2.6}, 3000);
  const Pose T = cameraPose(1.2, 0.0);
  GroundResult r = GroundEstimator().update(wall.view(T));
  EXPECT_EQ(r.status, GroundStatus::NotFound);
  EXPECT_FALSE(r.plane);
  EXPECT_NE(r.reason.find("wall"), std::string::npos) << r.reason;

  // Floor outside the camera-height range (camera 3.5 m up).
  SceneBuilder s = room(4);
  r = GroundEstimator().update(s.view(cameraPose(3.5, 30.0)));
  EXPECT_EQ(r.status, GroundStatus::NotFound) << r.reason;

  // Only a tiny patch of floor among many wall points: below min_inlier_fraction.
  SceneBuilder patch(5);
  patch.rect({3.0, 0, 1.3}, {0, 6, 0}, {0, 0, 2.6}, 3000);
  patch.floor(2.6, 2.9, -0.2, 0.2, 3000);
  r = GroundEstimator().update(patch.view(cameraPose(1.2, 0.0)));
  EXPECT_EQ(r.status, GroundStatus::NotFound);
  EXPECT_FALSE(r.reason.empty());
}

TEST(GroundEstimator, EmptyAndNanCloudsAreNotFound) {
  GroundEstimator g;
  GroundResult r = g.update({});
  EXPECT_EQ(r.status, GroundStatus::NotFound);
  EXPECT_NE(r.reason.find("empty"), std::string::npos) << r.reason;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  r = g.update(Cloud(5000, Eigen::Vector3f(nan, nan, nan)));
  EXPECT_EQ(r.status, GroundStatus::NotFound);
  EXPECT_NE(r.reason.find("NaN"), std::string::npos) << r.reason;
  r = g.update(Cloud{{0, 1.2f, 2}, {0.1f, 1.2f, 2}, {0, 1.2f, 2.1f}});
  EXPECT_EQ(r.status, GroundStatus::NotFound);
  EXPECT_FALSE(g.plane());
  // NaN points mixed into a good cloud are ignored.
  SceneBuilder s = room(6);
  const Pose T = cameraPose(1.2, 15.0);
  Cloud cloud = s.view(T);
  for (std::size_t i = 0; i < cloud.size(); i += 3) cloud[i] = Eigen::Vector3f(nan, 0, nan);
  r = g.update(cloud);
  EXPECT_PLANE_NEAR(r, planeInCamera(T), 1.0, 0.01);
}

TEST(GroundEstimator, DeterministicPerFrame) {
  SceneBuilder s = room(8);
  const Cloud cloud = s.view(cameraPose(1.3, 12.0), 0.03);
  const GroundResult a = GroundEstimator().update(cloud);
  GroundEstimator g;
  g.update(cloud);
  g.reset();
  EXPECT_FALSE(g.plane());
  const GroundResult b = g.update(cloud);
  ASSERT_TRUE(a.plane && b.plane);
  EXPECT_EQ(a.plane->coefficients(), b.plane->coefficients());
  EXPECT_EQ(a.inliers, b.inliers);
}

// ---------------------------------------------------------------------------------------------
// Tracking

TEST(GroundEstimator, TracksARotatingFloorAndABobbingCamera) {
  // The floor turns by 0.5 deg per frame about the world y axis (a slope appears), the camera bobs
  // by +-1 cm per frame.
  GroundEstimator g;
  for (int f = 0; f < 24; ++f) {
    const double slope = 0.5 * f * kDeg;
    const Eigen::Vector3d n(std::sin(slope), 0, std::cos(slope));
    SceneBuilder s(100 + unsigned(f));
    s.floor(0.0, 7.0, -2.5, 2.5, 1500, n);
    s.person(2.5, 0.3, 1500);
    s.rect({3.5, 2.5, 1.3}, {7, 0, 0}, {0, 0, 2.6}, 1500);
    const Pose T = cameraPose(1.2 + (f % 2 ? 0.01 : -0.01), 15.0);
    const GroundResult r = g.update(s.view(T, 0.03));
    EXPECT_EQ(r.status, f == 0 ? GroundStatus::Initialised : GroundStatus::Tracked) << "frame " << f << ": " << r.reason;
    EXPECT_PLANE_NEAR(r, planeInCamera(T, n), 1.0, 0.01);
  }
}

TEST(GroundEstimator, TrackingFallsBackToKeptThenReinitialises) {
  SceneBuilder s = room(21);
  const Pose T1 = cameraPose(1.2, 15.0);
  const Cloud good = s.view(T1);
  SceneBuilder wall(22);
  wall.rect({1.5, 0, 1.3}, {0, 6, 0}, {0, 0, 2.6}, 3000);
  const Cloud bad = wall.view(cameraPose(1.2, 0.0));

  GroundEstimator g;
  ASSERT_EQ(g.update(good).status, GroundStatus::Initialised);
  const GroundPlane first = *g.plane();
  for (int k = 1; k <= GroundEstimator::kMaxKeptFrames; ++k) {
    const GroundResult r = g.update(bad);
    EXPECT_EQ(r.status, GroundStatus::Kept) << k;
    ASSERT_TRUE(r.plane);
    EXPECT_EQ(r.plane->coefficients(), first.coefficients());
    EXPECT_NE(r.reason.find("tracking"), std::string::npos) << r.reason;
  }
  GroundResult r = g.update(bad);  // re-initialisation fails: the frame has no floor
  EXPECT_EQ(r.status, GroundStatus::NotFound);
  EXPECT_FALSE(g.plane());
  r = g.update(good);
  EXPECT_EQ(r.status, GroundStatus::Initialised);

  // A jump of the camera height by 0.3 m (> max_change_height): kept, then re-initialised on the new plane.
  const Pose T2 = cameraPose(1.5, 15.0);
  const Cloud jumped = room(23).view(T2);
  for (int k = 1; k <= GroundEstimator::kMaxKeptFrames; ++k) {
    r = g.update(jumped);
    EXPECT_EQ(r.status, GroundStatus::Kept) << k << ": " << r.reason;
  }
  r = g.update(jumped);
  EXPECT_EQ(r.status, GroundStatus::Initialised) << r.reason;
  EXPECT_PLANE_NEAR(r, planeInCamera(T2), 1.0, 0.01);
  r = g.update(jumped);
  EXPECT_EQ(r.status, GroundStatus::Tracked) << r.reason;
}

// ---------------------------------------------------------------------------------------------
// Modes

TEST(GroundEstimator, FixedPointsAndLockedModes) {
  const Pose T1 = cameraPose(1.2, 15.0), T2 = cameraPose(1.35, 20.0);
  const Cloud c1 = room(31).view(T1), c2 = room(32).view(T2);
  const GroundPlane truth = planeInCamera(T1);

  GroundOptions fixed;
  fixed.mode = GroundMode::Fixed;
  const Eigen::Vector4d k = -2.0 * truth.coefficients();  // PCL-like: normal down, scaled
  setOption(fixed, "ground", "coefficients",
            std::to_string(k[0]) + "," + std::to_string(k[1]) + "," + std::to_string(k[2]) + "," + std::to_string(k[3]));
  GroundEstimator gf(fixed);
  for (const Cloud* c : {&c1, &c2}) {
    const GroundResult r = gf.update(*c);
    EXPECT_EQ(r.status, GroundStatus::Given);
    EXPECT_PLANE_NEAR(r, truth, 1e-3, 1e-5);
  }
  EXPECT_GT(gf.update(c1).inliers, 1000);  // support is reported for the given plane

  GroundOptions pts;
  pts.mode = GroundMode::Points;
  const Eigen::Vector3d a = truth.project({-1, 0, 2}), b = truth.project({1, 0, 2.5}), e = truth.project({0, 0, 4});
  std::ostringstream s;
  s.precision(10);
  s << a.x() << "," << a.y() << "," << a.z() << "," << b.x() << "," << b.y() << "," << b.z() << "," << e.x() << ","
    << e.y() << "," << e.z();
  setOption(pts, "ground", "points", s.str());
  const GroundResult rp = GroundEstimator(pts).update(c2);
  EXPECT_EQ(rp.status, GroundStatus::Given);
  EXPECT_PLANE_NEAR(rp, truth, 1e-4, 1e-6);

  GroundOptions locked;
  locked.mode = GroundMode::Locked;
  GroundEstimator gl(locked);
  EXPECT_EQ(gl.update({}).status, GroundStatus::NotFound);  // not found yet: tries again next frame
  GroundResult r = gl.update(c1);
  EXPECT_EQ(r.status, GroundStatus::Initialised);
  EXPECT_PLANE_NEAR(r, truth, 1.0, 0.01);
  r = gl.update(c2);  // the camera moved, the lock keeps the first plane
  EXPECT_EQ(r.status, GroundStatus::Kept);
  EXPECT_PLANE_NEAR(r, truth, 1.0, 0.01);
  EXPECT_EQ(gl.update({}).status, GroundStatus::Kept);
}

// Speed: bench/bench_detect.cpp (BM_GroundInitialisation, BM_GroundTracking).

// ---------------------------------------------------------------------------------------------
// Synthetic world frames

GroundPlane worldFloorInCamera(const sim::World& world, const Pose& T_wc) {
  return planeInCamera(T_wc, world.scene().floorNormal(), 0.0);
}

void runWorld(sim::Scenario scenario, std::size_t frames, double max_deg, double max_m) {
  sim::WorldOptions config;
  config.sensor.resolution_scale = 0.5;
  sim::World world(std::move(scenario), config, 3, frames);
  sim::WorldFrame wf;
  GroundEstimator g;
  int n = 0;
  while (world.next(wf)) {
    const Frame& f = wf.sensor.frame;
    ASSERT_TRUE(f.sensor_pose);
    const cv::Mat pts = f.hasPoints() ? f.points : depthToPoints(f.depth, f.depth_intrinsics);
    const Cloud cloud = voxelize(organizedToCloud(pts), 0.06);
    const GroundResult r = g.update(cloud);
    EXPECT_EQ(r.status, n == 0 ? GroundStatus::Initialised : GroundStatus::Tracked) << "frame " << n << ": " << r.reason;
    const GroundPlane truth = worldFloorInCamera(world, *f.sensor_pose);
    EXPECT_PLANE_NEAR(r, truth, max_deg, max_m);
    if (n == 0)
      std::printf("[ground] %s frame 0: %zu voxels, %.3f deg, %.4f m off\n", world.scenario().name.c_str(),
                  cloud.size(), angleDeg(*r.plane, truth), std::abs(r.plane->offset() - truth.offset()));
    ++n;
  }
  EXPECT_EQ(std::size_t(n), frames);
}

TEST(GroundEstimatorWorld, LabWithPeople) { runWorld(sim::builtinScenario("ktp-group-still", 1), 4, 1.0, 0.01); }

TEST(GroundEstimatorWorld, TiltedCorridorWithTranslatingRobot) {
  sim::Scenario s = sim::builtinScenario("ktp-back-and-forth-translation", 1);
  s.room = "corridor";
  s.robot.speed = 1.0;  // faster than KTP so that a few frames cover some floor slope
  runWorld(s, 12, 1.0, 0.01);
}

// ---------------------------------------------------------------------------------------------
// Real Kinect frames

TEST(GroundEstimatorReal, FivePeopleMatchesPclsPlane) {
  RGBDP_REQUIRE_SHARED("pcl-five-people/five_people.pcd");
  const PcdCloud pcd = readPcdFile(test::sharedData("pcl-five-people/five_people.pcd"));
  const Cloud cloud = voxelize(pcd.cloud.xyz, 0.06);
  const GroundPlane pcl(-0.0103586, 0.997011, 0.0765573, -1.26614);
  GroundEstimator g;
  const auto t0 = std::chrono::steady_clock::now();
  const GroundResult r = g.update(cloud);
  const auto t1 = std::chrono::steady_clock::now();
  const GroundResult t = g.update(cloud);
  const auto t2 = std::chrono::steady_clock::now();
  EXPECT_EQ(r.status, GroundStatus::Initialised) << r.reason;
  EXPECT_EQ(t.status, GroundStatus::Tracked) << t.reason;
  ASSERT_TRUE(r.plane);
  std::printf("[ground] five_people: initialisation %.3f ms, tracking %.3f ms\n",
              std::chrono::duration<double, std::milli>(t1 - t0).count(),
              std::chrono::duration<double, std::milli>(t2 - t1).count());
  const double deg = angleDeg(*r.plane, pcl), dm = r.plane->offset() - pcl.offset();
  std::printf("[ground] five_people: %zu voxels, %d inliers, rms %.4f m; vs PCL plane %.3f deg, %.4f m\n",
              cloud.size(), r.inliers, r.rms, deg, dm);
  EXPECT_LT(deg, 2.0);
  EXPECT_LT(std::abs(dm), 0.03);
}

TEST(GroundEstimatorReal, KinectNegativesFindTheFloor) {
  // These frames look down at a carpet from 0.71 m with the optical axis 46 deg below the
  // horizon: the floor normal is 46 deg from the default up, beyond max_tilt_deg = 35. With the
  // defaults the frame is NotFound (with the reason); with max_tilt_deg = 60 the floor is found.
  RGBDP_REQUIRE_SHARED("kinect-negatives");
  GroundOptions steep;
  steep.max_tilt_deg = 60;
  GroundEstimator tracker(steep);
  std::optional<GroundPlane> first;
  for (const char* name : {"frame_20121214T142255.814212.pcd", "frame_20121214T142256.068683.pcd",
                           "frame_20121214T142256.332395.pcd"}) {
    const PcdCloud pcd = readPcdFile(test::sharedData(std::string("kinect-negatives/") + name));
    const Cloud cloud = voxelize(pcd.cloud.xyz, 0.06);
    const GroundResult d = GroundEstimator().update(cloud);
    EXPECT_EQ(d.status, GroundStatus::NotFound) << name;
    EXPECT_FALSE(d.plane);
    EXPECT_FALSE(d.reason.empty());
    const GroundResult r = GroundEstimator(steep).update(cloud);
    ASSERT_EQ(r.status, GroundStatus::Initialised) << name << ": " << r.reason;
    const double tilt = std::acos(-r.plane->normal().y()) / kDeg;
    std::printf("[ground] %s: %zu voxels, %d inliers, camera height %.3f m, tilt %.1f deg, rms %.4f\n", name,
                cloud.size(), r.inliers, r.plane->offset(), tilt, r.rms);
    EXPECT_NEAR(r.plane->offset(), 0.71, 0.05);
    EXPECT_NEAR(tilt, 46.0, 3.0);
    EXPECT_GT(r.inliers, int(cloud.size() / 2));
    if (!first) first = r.plane;
    // The frames are 0.25 s apart from a still camera: the same plane.
    EXPECT_LT(angleDeg(*r.plane, *first), 1.0);
    EXPECT_NEAR(r.plane->offset(), first->offset(), 0.02);
    const GroundResult t = tracker.update(cloud);
    EXPECT_TRUE(t.status == GroundStatus::Initialised || t.status == GroundStatus::Tracked) << t.reason;
  }
}

// ---------------------------------------------------------------------------------------------
// The camera's mount (issue 27: ground without a visible floor)

GroundOptions mount(double height, double pitch_up_deg, double roll_deg = 0.0) {
  GroundOptions o;
  o.camera_height = height;
  o.camera_pitch_deg = pitch_up_deg;
  o.camera_roll_deg = roll_deg;
  return o;
}

// A hall whose shiny floor returns no depth, and nothing else near the floor either (the lowest
// 0.4 m return nothing, as the service robot's bag of issue 27): walls, shelves, people's bodies.
SceneBuilder floorlessRoom(unsigned seed) {
  SceneBuilder s(seed);
  s.rect({3.5, -2.5, 1.5}, {7, 0, 0}, {0, 0, 2.2}, 1500);
  s.rect({3.5, 2.5, 1.5}, {7, 0, 0}, {0, 0, 2.2}, 1500);
  s.rect({7.0, 0, 1.5}, {0, 5, 0}, {0, 0, 2.2}, 1500);
  for (const auto& [x, y] : std::vector<std::pair<double, double>>{{2.5, 0.4}, {3.5, -0.8}}) {
    s.rect({x - 0.15, y, 1.1}, {0, 0.5, 0}, {0, 0, 1.4}, 1500);  // from 0.4 m up to 1.8 m
    s.rect({x, y - 0.25, 1.1}, {0.3, 0, 0}, {0, 0, 1.4}, 1500);
  }
  return s;
}

TEST(GroundMount, PlaneOfHeightPitchAndRoll) {
  // cameraPose pitches down by its angle; the mount's pitch is positive looking up.
  for (const auto& [pitch_down, roll] : std::vector<std::pair<double, double>>{{0, 0}, {20, 0}, {-10, 0}, {15, 8}, {0, -12}}) {
    const GroundPlane truth = planeInCamera(cameraPose(1.2, pitch_down, roll));
    const GroundPlane m = mountPlane(mount(1.2, -pitch_down, roll));
    EXPECT_LT(angleDeg(m, truth), 1e-6) << "pitch " << pitch_down << " roll " << roll;
    EXPECT_NEAR(m.offset(), 1.2, 1e-9);
  }
  EXPECT_THROW(mountPlane(GroundOptions()), Error);  // no height given
}

TEST(GroundMount, UsedWhenNoFloorIsVisible) {
  const Pose T = cameraPose(1.3, 10.0);
  const Cloud cloud = floorlessRoom(3).view(T);
  ASSERT_GT(cloud.size(), 500u);
  GroundEstimator g(mount(1.3, -10.0));
  for (int frame = 0; frame < 3; ++frame) {
    const GroundResult r = g.update(cloud);
    EXPECT_EQ(r.status, GroundStatus::Mount) << r.reason;
    EXPECT_PLANE_NEAR(r, planeInCamera(T), 1e-3, 1e-9);
    EXPECT_NE(r.reason.find("no floor near the mount"), std::string::npos) << r.reason;
    EXPECT_FALSE(g.plane());  // not tracked: refined as soon as floor points appear
  }
}

TEST(GroundMount, RefinedWhereTheFloorIsVisible) {
  // The user's mount is 6 cm and 3 degrees off; the visible floor corrects it.
  const Pose T = cameraPose(1.25, 12.0, 2.0);
  SceneBuilder s = room(5);
  GroundEstimator g(mount(1.19, -9.0, 2.0));
  const GroundResult r = g.update(s.view(T, 0.02));
  EXPECT_EQ(r.status, GroundStatus::Initialised) << r.reason;
  EXPECT_EQ(r.reason, "refined from the mount");
  EXPECT_PLANE_NEAR(r, planeInCamera(T), 1.0, 0.02);
  EXPECT_EQ(g.update(s.view(T, 0.02)).status, GroundStatus::Tracked);
  // Mode mount: the mount plane always, floor or not.
  GroundOptions fixed = mount(1.19, -9.0, 2.0);
  fixed.mode = GroundMode::Mount;
  const GroundResult m = GroundEstimator(fixed).update(s.view(T));
  EXPECT_EQ(m.status, GroundStatus::Mount);
  EXPECT_NEAR(m.plane->offset(), 1.19, 1e-9);
  EXPECT_GT(m.inliers, 0);  // its support is still counted
}

TEST(GroundMount, OptionsAreChecked) {
  GroundOptions o;
  o.mode = GroundMode::Mount;
  EXPECT_NE(test::errorOf([&] { o.validate(); }).find("--camera-height"), std::string::npos);
  for (const auto& [key, set] : std::vector<std::pair<std::string, std::function<void(GroundOptions&)>>>{
           {"camera_height", [](GroundOptions& g) { g.camera_height = -1; }},
           {"camera_height", [](GroundOptions& g) { g.camera_height = std::numeric_limits<double>::quiet_NaN(); }},
           {"camera_pitch_deg", [](GroundOptions& g) { g.camera_pitch_deg = 95; }},
           {"camera_roll_deg", [](GroundOptions& g) { g.camera_roll_deg = -90; }}}) {
    GroundOptions bad;
    set(bad);
    EXPECT_NE(test::errorOf([&] { bad.validate(); }).find("ground: " + key), std::string::npos) << key;
  }
}

// Gravity (an IMU's up direction, Frame::up): the mount's tilt, or the centre of the search.
TEST(GroundGravity, AnImuGivesTheMountItsTilt) {
  // The user gives only the height; the camera is pitched 20 degrees down and rolled 5.
  const Pose T = cameraPose(1.3, 20.0, 5.0);
  const GroundPlane truth = planeInCamera(T);
  const Cloud cloud = floorlessRoom(4).view(T);
  GroundEstimator level(mount(1.3, 0.0));
  const GroundResult wrong = level.update(cloud);
  EXPECT_EQ(wrong.status, GroundStatus::Mount);
  EXPECT_GT(angleDeg(*wrong.plane, truth), 19.0);
  GroundEstimator g(mount(1.3, 0.0));
  const Eigen::Vector3d up = truth.normal();
  const GroundResult r = g.update(cloud, &up);
  EXPECT_EQ(r.status, GroundStatus::Mount) << r.reason;
  EXPECT_PLANE_NEAR(r, truth, 1e-6, 1e-9);
  // use_gravity is the detector's switch; the estimator takes what it is given. Bad vectors: Error.
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero(), nan(NAN, 0, 0);
  EXPECT_THROW(g.update(cloud, &zero), Error);
  EXPECT_THROW(g.update(cloud, &nan), Error);
}

TEST(GroundGravity, AnImuCentresTheSearchOfASteepCamera) {
  // 45 degrees down: beyond max_tilt_deg (35) around the default up, so no floor is accepted; the
  // measured up puts the search where the floor is.
  const Pose T = cameraPose(1.4, 45.0);
  SceneBuilder s = room(6);
  const Cloud cloud = s.view(T, 0.01);
  const GroundResult none = GroundEstimator().update(cloud);
  EXPECT_FALSE(none.plane && angleDeg(*none.plane, planeInCamera(T)) < 2.0) << "found without gravity";
  GroundEstimator g;
  const Eigen::Vector3d up = (planeInCamera(T).normal() + Eigen::Vector3d(0.01, 0.0, -0.01)).normalized();  // 0.8 deg off
  const GroundResult r = g.update(cloud, &up);
  ASSERT_EQ(r.status, GroundStatus::Initialised) << r.reason;
  EXPECT_PLANE_NEAR(r, planeInCamera(T), 1.0, 0.02);
  EXPECT_EQ(g.update(cloud, &up).status, GroundStatus::Tracked);
}

TEST(GroundReport, WarnsOnceAndCountsFramesWithoutGround) {
  GroundReport report;
  GroundResult found;
  found.status = GroundStatus::Tracked;
  GroundResult none;
  none.reason = "empty cloud";
  EXPECT_EQ(report.add(found, 0), "");
  const std::string w = report.add(none, 1);
  EXPECT_EQ(w.rfind("frame 1: no ground plane (empty cloud)", 0), 0u) << w;
  EXPECT_NE(w.find("--camera-height"), std::string::npos) << w;
  EXPECT_NE(w.find("--ground"), std::string::npos) << w;
  EXPECT_EQ(report.add(none, 2), "");  // once per run
  EXPECT_EQ(report.frames(), 3u);
  EXPECT_EQ(report.framesWithoutGround(), 2u);
  EXPECT_EQ(report.summary(), "not_found 2, tracked 1");
}

}  // namespace
}  // namespace rgbd_people::detect
