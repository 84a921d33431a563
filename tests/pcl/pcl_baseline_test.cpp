// The PCL baseline (src/baseline/pcl_people.cpp): PCL's GroundBasedPeopleDetectionApp on our Frames.
// - PCL's own unit test (five_people.pcd, PCL's SVM, voxel 0.06, heights 1.3-2.3, given ground,
//   confidence > -1.5: exactly 5 people) reproduced through the wrapper and our PCD reader;
// - the same frame read by PCL's own PCD reader gives bit-identical results (the conversion);
// - the depth-only path (points back-projected from depth) finds the same people;
// - no person on the three kinect-negatives frames (floor fitted by RANSAC in the test), also with
//   the height limit lowered so that the objects become candidates;
// - bad input: one-line Error, never a crash; an all-NaN frame gives no detection.
// PCL's time per frame is printed (median of 10 runs; RGBDP_PCL_BASELINE_RUNS=<n> for more).
#include <gtest/gtest.h>

#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "rgbd_people/core/statistics.h"
#include "rgbd_people/baseline/pcl_people.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/core/ground_plane.h"
#include "rgbd_people/io/frame_source.h"
#include "rgbd_people/io/pcd.h"
#include "rgbd_people/sim/scenario.h"
#include "rgbd_people/sim/world.h"
#include "support/test_support.h"

#ifndef RGBDP_HAVE_PCL_BASELINE
#error "test_pcl links rgbd_people_baseline, which defines RGBDP_HAVE_PCL_BASELINE"
#endif

using namespace rgbd_people;
using namespace rgbd_people::baseline;

namespace {

const char* const kFive = "pcl-five-people/five_people.pcd";
const char* const kNegatives = "kinect-negatives";
// PCL's unit test ground plane (camera frame, PCL's sign: normal pointing down).
const Eigen::Vector4d kFiveGround(-0.0103586, 0.997011, 0.0765573, -1.26614);

PclPeopleOptions unitTestOptions() {
  PclPeopleOptions o;  // defaults = PCL's unit-test settings
  o.svm_file = test::sharedData(rgbd_people::test::kPclSvm);
  return o;
}

// Frame 0 of a PCD file through the project's reader, with PCL's test intrinsics (Kinect v1).
Frame readFrame(const std::string& path) {
  SourceOptions so;
  so.intrinsics = Intrinsics::kinectV1();
  auto source = openFrameSource(path, so);
  Frame f;
  EXPECT_TRUE(source->next(f));
  return f;
}


// Plane through the dominant flat surface: RANSAC on every 4th valid point (fixed seed), then the
// inlier fraction. Returns (a, b, c, d) with unit normal.
Eigen::Vector4d ransacFloor(const Frame& f, double* inlier_fraction) {
  std::vector<Eigen::Vector3d> pts;
  for (int v = 0; v < f.points.rows; v += 4)
    for (int u = 0; u < f.points.cols; u += 4) {
      const cv::Vec3f p = f.points.at<cv::Vec3f>(v, u);
      if (std::isfinite(p[2])) pts.emplace_back(p[0], p[1], p[2]);
    }
  EXPECT_GT(pts.size(), 1000u);
  std::mt19937 rng(7);
  std::uniform_int_distribution<std::size_t> pick(0, pts.size() - 1);
  Eigen::Vector4d best(0, 0, 0, 0);
  std::size_t best_count = 0;
  for (int it = 0; it < 500; ++it) {
    const Eigen::Vector3d a = pts[pick(rng)], b = pts[pick(rng)], c = pts[pick(rng)];
    Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() < 1e-6) continue;
    n.normalize();
    const double d = -n.dot(a);
    std::size_t count = 0;
    for (const auto& p : pts) count += std::abs(n.dot(p) + d) < 0.02;
    if (count > best_count) best_count = count, best = Eigen::Vector4d(n.x(), n.y(), n.z(), d);
  }
  *inlier_fraction = static_cast<double>(best_count) / static_cast<double>(pts.size());
  return best;
}

}  // namespace

// PCL's test_people_groundBasedPeopleDetectionApp: exactly 5 people with confidence > -1.5.
TEST(PclBaseline, FivePeopleAsPclUnitTest) {
  RGBDP_REQUIRE_SHARED(kFive);
  RGBDP_REQUIRE_SHARED(rgbd_people::test::kPclSvm);
  const Frame f = readFrame(test::sharedData(kFive));
  ASSERT_EQ(f.color.cols, 640);
  ASSERT_EQ(f.color.rows, 480);
  PclPeopleDetector pcl(unitTestOptions());
  const DetectionFrame out = pcl.detect(f, kFiveGround);
  ASSERT_EQ(out.detections.size(), 5u);
  EXPECT_GE(pcl.lastCandidates().size(), 5u);
  EXPECT_EQ(out.frame, f.index);
  const GroundPlane ground(kFiveGround[0], kFiveGround[1], kFiveGround[2], kFiveGround[3]);
  for (const Detection& d : out.detections) {
    EXPECT_GT(d.confidence, -1.5);
    // Side by side down the corridor at about 2-3 m (SOURCE.md), height within the limits.
    EXPECT_GT(d.camera_xyz.z(), 1.5);
    EXPECT_LT(d.camera_xyz.z(), 5.0);
    EXPECT_GE(d.height, 1.3);
    EXPECT_LE(d.height, 2.3);
    // camera_xyz is PCL's getTCenter(): half the person's height above the floor.
    EXPECT_NEAR(ground.height(d.camera_xyz), 0.5 * d.height, 0.01);
    // world_xyz (no sensor pose): ground-plane frame, z up, so z is the centre's height too.
    EXPECT_NEAR(d.world_xyz.z(), 0.5 * d.height, 0.01);
    // The box: twice as tall as wide, centred on the projected centre, plausible size.
    EXPECT_NEAR(d.box.height, 2.0 * d.box.width, 1e-9);
    const Eigen::Vector2d c = f.color_intrinsics.project(d.camera_xyz);
    EXPECT_NEAR(d.box.x + 0.5 * d.box.width, c.x(), 1e-6);
    EXPECT_NEAR(d.box.y + 0.5 * d.box.height, c.y(), 1e-6);
    EXPECT_GT(d.box.height, 150.0);
    EXPECT_LT(d.box.height, 600.0);  // the nearest one, at 1.9 m, is 481 px tall
  }
  // Five different people: centres at least 0.3 m apart on the floor.
  for (std::size_t i = 0; i < out.detections.size(); ++i)
    for (std::size_t j = i + 1; j < out.detections.size(); ++j) {
      const Eigen::Vector3d a = ground.project(out.detections[i].camera_xyz), b = ground.project(out.detections[j].camera_xyz);
      EXPECT_GT((a - b).norm(), 0.3) << i << " " << j;
    }
  EXPECT_GT(pcl.lastMilliseconds(), 0.0);
  EXPECT_GT(pcl.lastConversionMilliseconds(), 0.0);
}

// The same file read by PCL's own reader, made into a Frame by hand: the same clusters, bit for bit.
TEST(PclBaseline, SameResultAsPclReader) {
  RGBDP_REQUIRE_SHARED(kFive);
  RGBDP_REQUIRE_SHARED(rgbd_people::test::kPclSvm);
  pcl::PointCloud<pcl::PointXYZRGBA> cloud;
  ASSERT_EQ(pcl::io::loadPCDFile(test::sharedData(kFive), cloud), 0);
  ASSERT_EQ(cloud.width, 640u);
  ASSERT_EQ(cloud.height, 480u);
  Frame g;
  g.source = "pcl::io::loadPCDFile";
  g.points.create(480, 640, CV_32FC3);
  g.depth.create(480, 640, CV_32FC1);
  g.color.create(480, 640, CV_8UC3);
  const float nan = std::nanf("");
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) {
      const auto& p = cloud(u, v);
      const bool ok = std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
      g.points.at<cv::Vec3f>(v, u) = ok ? cv::Vec3f(p.x, p.y, p.z) : cv::Vec3f(nan, nan, nan);
      g.depth.at<float>(v, u) = ok ? p.z : nan;
      g.color.at<cv::Vec3b>(v, u) = cv::Vec3b(p.b, p.g, p.r);
    }
  g.color_intrinsics = g.depth_intrinsics = Intrinsics::kinectV1();

  const Frame f = readFrame(test::sharedData(kFive));
  PclPeopleDetector pcl(unitTestOptions());
  pcl.detect(f, kFiveGround);
  const std::vector<Detection> ours = pcl.lastCandidates();
  pcl.detect(g, kFiveGround);
  const std::vector<Detection>& theirs = pcl.lastCandidates();
  ASSERT_EQ(ours.size(), theirs.size());
  for (std::size_t i = 0; i < ours.size(); ++i) {
    EXPECT_EQ(ours[i].confidence, theirs[i].confidence) << i;
    EXPECT_EQ(ours[i].camera_xyz, theirs[i].camera_xyz) << i;
    EXPECT_EQ(ours[i].height, theirs[i].height) << i;
  }
}

// Depth only (no organized points): back-projected with the Kinect intrinsics, the same five people
// within a centimetre.
TEST(PclBaseline, DepthPathFindsTheSamePeople) {
  RGBDP_REQUIRE_SHARED(kFive);
  RGBDP_REQUIRE_SHARED(rgbd_people::test::kPclSvm);
  const Frame f = readFrame(test::sharedData(kFive));
  Frame d = f;
  d.points = cv::Mat();
  PclPeopleDetector pcl(unitTestOptions());
  const DetectionFrame a = pcl.detect(f, kFiveGround);
  const DetectionFrame b = pcl.detect(d, kFiveGround);
  ASSERT_EQ(a.detections.size(), 5u);
  ASSERT_EQ(b.detections.size(), 5u);
  for (const Detection& x : a.detections) {
    double best = 1e9;
    for (const Detection& y : b.detections) best = std::min(best, (x.camera_xyz - y.camera_xyz).norm());
    EXPECT_LT(best, 0.01);
  }
}

// PCL's own decimation (sampling factor 2: QVGA-like depth with the VGA image) still sees people.
TEST(PclBaseline, SamplingFactorTwo) {
  RGBDP_REQUIRE_SHARED(kFive);
  RGBDP_REQUIRE_SHARED(rgbd_people::test::kPclSvm);
  const Frame f = readFrame(test::sharedData(kFive));
  PclPeopleOptions o = unitTestOptions();
  o.sampling_factor = 2;
  PclPeopleDetector pcl(o);
  const DetectionFrame out = pcl.detect(f, kFiveGround);
  std::printf("[ PCL      ] sampling factor 2: %zu detections, compute %.1f ms\n", out.detections.size(),
              pcl.lastMilliseconds());
  EXPECT_GE(out.detections.size(), 3u);
  EXPECT_LE(out.detections.size(), 5u);
}

// No people on the kinect-negatives frames (desk-top objects seen from above, floor by RANSAC).
TEST(PclBaseline, NoPersonOnNegatives) {
  RGBDP_REQUIRE_SHARED(kNegatives);
  RGBDP_REQUIRE_SHARED(rgbd_people::test::kPclSvm);
  PclPeopleDetector pcl(unitTestOptions());
  // The camera is only 0.7 m above this floor, so at heights 1.3-2.3 m no cluster qualifies at all;
  // with heights down to 0.2 m the laptop and the box become candidates that the HOG must reject.
  PclPeopleOptions low = unitTestOptions();
  low.min_height = 0.2;
  PclPeopleDetector pcl_low(low);
  std::size_t low_candidates = 0;
  int frames = 0;
  for (const char* name : {"frame_20121214T142255.814212.pcd", "frame_20121214T142256.068683.pcd",
                           "frame_20121214T142256.332395.pcd"}) {
    const Frame f = readFrame(test::sharedData(std::string(kNegatives) + "/" + name));
    double fraction = 0;
    const Eigen::Vector4d plane = ransacFloor(f, &fraction);
    EXPECT_GT(fraction, 0.3) << name;  // the floor is the main surface: a real plane, not noise
    EXPECT_GT(std::abs(plane[3]), 0.4) << name;  // camera height above it, m
    const DetectionFrame out = pcl.detect(f, plane);
    EXPECT_TRUE(out.detections.empty()) << name << ": " << out.detections.size() << " detections";
    std::printf("[ PCL      ] %s: floor (%.4f, %.4f, %.4f, %.4f) (%.0f %% inliers), %zu candidates\n", name, plane[0],
                plane[1], plane[2], plane[3], 100 * fraction, pcl.lastCandidates().size());
    const DetectionFrame out_low = pcl_low.detect(f, plane);
    EXPECT_TRUE(out_low.detections.empty()) << name << " (min height 0.2 m): " << out_low.detections.size();
    low_candidates += pcl_low.lastCandidates().size();
    for (const Detection& c : pcl_low.lastCandidates()) EXPECT_LT(c.confidence, -2.5) << name;
    ++frames;
  }
  EXPECT_EQ(frames, 3);
  EXPECT_GE(low_candidates, 3u);  // objects were seen and scored, not missed
}

// Simulated frames (what the benchmark also runs): the floor from the sensor pose (world z = 0), the
// people of the scenario's ground truth. Checks the world mapping (sensor_pose) and prints what PCL
// finds; PCL's recall on simulated people is not asserted (that is the realism test's business).
TEST(PclBaseline, SimulatedFrames) {
  RGBDP_REQUIRE_SHARED(rgbd_people::test::kPclSvm);
  sim::WorldOptions config;
  config.sensor.resolution_scale = 0.5;  // QVGA colour and depth
  // The group walks in during the first ~140 frames; frames 0-19 show the room only (its coat stand
  // and plants are PCL's only candidates there). 4 frames without people, 10 with 4-5.
  sim::WorldSource world(sim::builtinScenario("ktp-group-still", 1), config, 1, 290);
  PclPeopleDetector pcl(unitTestOptions());
  Frame f;
  int frames = 0;
  std::size_t found = 0, truth_visible = 0, candidates = 0, empty_room_detections = 0;
  std::vector<double> ms, voxels, non_ground;
  for (int i = 0; world.next(f); ++i) {
    const bool empty_room = i < 20 && i % 5 == 0;
    if (!empty_room && (i < 140 || i % 15 != 5)) continue;
    ++frames;
    ASSERT_TRUE(f.sensor_pose.has_value());
    const Pose& T = *f.sensor_pose;  // T_world_camera; floor z = 0 in the world
    const Eigen::Vector3d n = T.rotation().transpose() * Eigen::Vector3d::UnitZ();
    const DetectionFrame out = pcl.detect(f, Eigen::Vector4d(n.x(), n.y(), n.z(), T.translation().z()));
    ms.push_back(pcl.lastMilliseconds());
    voxels.push_back(static_cast<double>(pcl.lastStats().voxels));
    non_ground.push_back(static_cast<double>(pcl.lastStats().non_ground_voxels));
    EXPECT_GT(pcl.lastStats().voxels, 0u);
    EXPECT_LE(pcl.lastStats().non_ground_voxels, pcl.lastStats().voxels);
    EXPECT_EQ(pcl.lastStats().candidates, pcl.lastCandidates().size());
    candidates += pcl.lastCandidates().size();
    for (const Detection& c : pcl.lastCandidates()) {
      EXPECT_NEAR(c.world_xyz.z(), 0.5 * c.height, 0.03);  // world frame from sensor_pose, flat floor
      EXPECT_NEAR((T * c.camera_xyz - c.world_xyz).norm(), 0.0, 1e-9);
    }
    if (empty_room) {
      EXPECT_TRUE(world.last().truth.persons.empty()) << i;
      empty_room_detections += out.detections.size();
    }
    for (const PersonTruth& p : world.last().truth.persons) {
      if (p.visible_fraction < 0.9) continue;
      ++truth_visible;
      for (const Detection& d : out.detections)
        if ((d.world_xyz - p.centroid_world).head<2>().norm() < 0.3) {
          ++found;
          break;
        }
    }
  }
  EXPECT_EQ(frames, 14);
  EXPECT_GT(candidates, 0u);
  EXPECT_GT(truth_visible, 0u);
  std::printf("[ PCL      ] ktp-group-still QVGA, %d frames: %zu of %zu fully visible people found, %zu detections in "
              "4 empty-room frames, %zu candidates, compute median %.1f ms, voxels median %.0f (%.0f off the ground)\n",
              frames, found, truth_visible, empty_room_detections, candidates, upperMedian(ms), upperMedian(voxels), upperMedian(non_ground));
}

TEST(PclBaseline, AllNanFrameGivesNothing) {
  RGBDP_REQUIRE_SHARED(rgbd_people::test::kPclSvm);
  Frame f;
  f.source = "all-nan";
  f.color = cv::Mat(480, 640, CV_8UC3, cv::Scalar(40, 80, 120));
  f.depth = cv::Mat(480, 640, CV_32FC1, cv::Scalar(std::nanf("")));
  f.color_intrinsics = f.depth_intrinsics = Intrinsics::kinectV1();
  PclPeopleDetector pcl(unitTestOptions());
  EXPECT_TRUE(pcl.detect(f, kFiveGround).detections.empty());
  EXPECT_TRUE(pcl.lastCandidates().empty());
  // Only the floor: a flat plane 1.27 m below the camera, no cluster on it.
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) {
      // Ray (u, v) meets the plane n.p + d = 0 at z = -d / (n . ray).
      const Eigen::Vector3d ray((u - 319.5) / 525.0, (v - 239.5) / 525.0, 1.0);
      const double t = -kFiveGround[3] / kFiveGround.head<3>().dot(ray);
      f.depth.at<float>(v, u) = (t > 0 && t < 8) ? static_cast<float>(t) : std::nanf("");
    }
  EXPECT_TRUE(pcl.detect(f, kFiveGround).detections.empty());
}

TEST(PclBaseline, BadInputThrowsOneLineErrors) {
  RGBDP_REQUIRE_SHARED(rgbd_people::test::kPclSvm);
  PclPeopleDetector pcl(unitTestOptions());
  Frame f;
  f.source = "bad.pcd";
  f.color = cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(0));
  f.depth = cv::Mat(480, 640, CV_32FC1, cv::Scalar(2.0f));
  f.color_intrinsics = f.depth_intrinsics = Intrinsics::kinectV1();
  auto expectError = [&](const Frame& frame, const Eigen::Vector4d& g, const std::string& needle) {
    try {
      pcl.detect(frame, g);
      ADD_FAILURE() << "no error for " << needle;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
    }
  };
  EXPECT_NO_THROW(pcl.detect(f, kFiveGround));
  Frame no_color = f;
  no_color.color = cv::Mat();
  expectError(no_color, kFiveGround, "colour image");
  Frame small_depth = f;
  small_depth.depth = cv::Mat(120, 160, CV_32FC1, cv::Scalar(2.0f));
  small_depth.depth_intrinsics = Intrinsics::kinectV1().scaled(0.25);
  expectError(small_depth, kFiveGround, "same size");
  Frame grey = f;
  grey.color = cv::Mat(480, 640, CV_8UC1, cv::Scalar::all(0));
  expectError(grey, kFiveGround, "8-bit BGR");
  Frame no_k = f;
  no_k.color_intrinsics = Intrinsics();
  no_k.depth_intrinsics = Intrinsics();
  expectError(no_k, kFiveGround, "intrinsics");
  expectError(f, Eigen::Vector4d(0, std::nan(""), 0, 1), "ground plane");
  expectError(f, Eigen::Vector4d(0, 0, 0, 1), "ground plane");

  // Options and SVM files.
  PclPeopleOptions o = unitTestOptions();
  o.voxel_size = 0;
  EXPECT_THROW(PclPeopleDetector{o}, Error);
  o = unitTestOptions();
  o.max_height = o.min_height;
  EXPECT_THROW(PclPeopleDetector{o}, Error);
  o = unitTestOptions();
  o.sampling_factor = 0;
  EXPECT_THROW(PclPeopleDetector{o}, Error);
  o = unitTestOptions();
  o.svm_file = test::tempDir() + "/missing.yaml";
  EXPECT_THROW(PclPeopleDetector{o}, Error);
  o.svm_file = test::tempDir() + "/short.yaml";  // too few weights: PCL's HOG would overflow its buffer
  std::ofstream(o.svm_file) << "window_height: 128\nwindow_width: 64\nb: 1.0\nweights: [0.1, 0.2, 0.3]\n";
  try {
    PclPeopleDetector bad(o);
    ADD_FAILURE() << "a 3-weight SVM was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("3 weights"), std::string::npos) << e.what();
  }
  DetectorOptions none;
  none.svm_file.clear();
  EXPECT_THROW(fromDetectorOptions(none), Error);
}

TEST(PclBaseline, FromDetectorOptions) {
  DetectorOptions d;
  d.voxel_size = 0.08;
  d.min_height = 1.2;
  d.max_height = 2.1;
  d.min_width = 0.2;
  d.max_width = 6.0;
  d.heads_min_distance = 0.35;
  d.min_confidence_pcl = -1.25;
  d.svm_file = "x.yaml";
  const PclPeopleOptions o = fromDetectorOptions(d);
  EXPECT_EQ(o.voxel_size, 0.08);
  EXPECT_EQ(o.min_height, 1.2);
  EXPECT_EQ(o.max_height, 2.1);
  EXPECT_EQ(o.min_width, 0.2);
  EXPECT_EQ(o.max_width, 6.0);
  EXPECT_EQ(o.heads_min_distance, 0.35);
  EXPECT_EQ(o.min_confidence, -1.25);
  EXPECT_EQ(o.svm_file, "x.yaml");
  EXPECT_EQ(o.sampling_factor, 1);
}

// PCL's time per VGA frame (compute() only, and the conversion), median of 10 runs.
TEST(PclBaseline, TimePerFrame) {
  RGBDP_REQUIRE_SHARED(kFive);
  RGBDP_REQUIRE_SHARED(rgbd_people::test::kPclSvm);
  const Frame f = readFrame(test::sharedData(kFive));
  PclPeopleDetector pcl(unitTestOptions());
  int runs = 10;
  if (const char* n = std::getenv("RGBDP_PCL_BASELINE_RUNS")) runs = std::max(1, std::atoi(n));
  std::vector<double> compute, convert;
  for (int i = 0; i < runs; ++i) {
    ASSERT_EQ(pcl.detect(f, kFiveGround).detections.size(), 5u);
    compute.push_back(pcl.lastMilliseconds());
    convert.push_back(pcl.lastConversionMilliseconds());
  }
  std::printf("[ PCL      ] five_people 640x480, %d runs: compute() median %.1f ms (min %.1f), conversion median %.2f ms, "
              "%zu points, %zu voxels (%zu off the ground)\n",
              runs, upperMedian(compute), *std::min_element(compute.begin(), compute.end()), upperMedian(convert),
              pcl.lastStats().input_points, pcl.lastStats().voxels, pcl.lastStats().non_ground_voxels);
  RecordProperty("pcl_compute_ms_median", std::to_string(upperMedian(compute)));
  RecordProperty("pcl_conversion_ms_median", std::to_string(upperMedian(convert)));
}
