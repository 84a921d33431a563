// Person masks (pose::personMask) on generated frames: against the world's true person-id image,
// from the detector's detections and from ground-truth boxes, with depth at half the colour
// resolution, and bad frames / detections.
#include "rgbd_people/config/config.h"
#include "rgbd_people/pose/person_mask.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "rgbd_people/core/error.h"
#include "rgbd_people/detect/people_detector.h"
#include "rgbd_people/sim/scenario.h"
#include "rgbd_people/sim/world.h"

namespace rgbd_people::detect {
namespace {
using pose::personMask;

// The world's floor (z = 0) in the camera frame of a generated frame.
GroundPlane trueGround(const Frame& f) {
  const Pose& T = *f.sensor_pose;  // T_world_camera
  const Eigen::Vector3d n = T.linear().transpose() * Eigen::Vector3d::UnitZ();
  return GroundPlane(n.x(), n.y(), n.z(), T.translation().z());
}

struct Quality {
  std::size_t truth = 0, covered = 0, mask = 0, false_px = 0;
  double recall() const { return truth ? double(covered) / truth : 0.0; }
  double falseFraction() const { return mask ? double(false_px) / mask : 1.0; }
};

// Mask vs the person's true pixels with a valid depth (person: CV_16UC1 ids on the depth grid).
Quality compare(const cv::Mat& mask, const cv::Mat& person, const cv::Mat& depth, int id) {
  Quality q;
  for (int v = 0; v < mask.rows; ++v)
    for (int u = 0; u < mask.cols; ++u) {
      const float z = depth.at<float>(v, u);
      const bool is_person = person.at<std::uint16_t>(v, u) == id && std::isfinite(z) && z > 0;
      const bool in_mask = mask.at<std::uint8_t>(v, u) != 0;
      q.truth += is_person;
      q.covered += is_person && in_mask;
      q.mask += in_mask;
      q.false_px += in_mask && !is_person;
    }
  return q;
}

// Four people standing in the lab, 2.5-5 m from the camera: two side by side 0.7 m apart, one facing
// away, one walking across.
const char* kStanding = R"(
name: mask-people
room: lab
duration: 1.0
robot: {start: [0.5, 0.0, 0], motion: still}
people:
  - id: 1
    body: 3
    start: [3.2, -0.35, 180]
    script:
      - {stand: 1.0}
  - id: 2
    body: 8
    start: [3.2, 0.35, 160]
    script:
      - {stand: 1.0}
  - id: 3
    body: 5
    start: [5.2, -1.2, 0]
    script:
      - {stand: 1.0}
  - id: 4
    body: 12
    start: [4.2, 1.6, -90]
    script:
      - {walk: [[4.2, -1.6]], speed: 1.0}
)";

sim::Scenario standing() { return sim::parseScenario(kStanding, "mask-people.yaml"); }

Config smallConfig() {
  Config c;
  c.sensor.resolution_scale = 0.5;
  return c;
}

// Detections of the detector matched to true persons (nearest within 0.3 m on the floor): every
// matched, fully visible person's mask covers > 85 % of its pixels with < 10 % false pixels.
TEST(PersonMask, DetectorDetectionsOnGeneratedGroup) {
  const Config c = smallConfig();
  sim::World world(standing(), c, 1, 12);
  PeopleDetector detector(c.detector, c.ground);
  sim::WorldFrame wf;
  Quality total;
  int people = 0;
  double worst_recall = 1.0, worst_false = 0.0;
  while (world.next(wf)) {
    if (wf.sensor.frame.index % 4 != 0) continue;
    const Frame& f = wf.sensor.frame;
    const DetectionResult r = detector.detect(f);
    ASSERT_TRUE(r.ground.plane);
    for (const PersonTruth& p : wf.truth.persons) {
      if (p.occluded || p.visible_fraction < 0.95) continue;
      const Detection* best = nullptr;
      double best_d = 0.3;
      for (const Detection& d : r.frame.detections) {
        const double dist = (d.world_xyz.head<2>() - p.centroid_world.head<2>()).norm();
        if (dist < best_d) {
          best_d = dist;
          best = &d;
        }
      }
      if (!best) continue;
      const cv::Mat mask = personMask(f, *best, *r.ground.plane);
      ASSERT_EQ(mask.size(), f.depth.size());
      ASSERT_EQ(mask.type(), CV_8UC1);
      const Quality q = compare(mask, wf.sensor.person, f.depth, p.id);
      ASSERT_GT(q.truth, 200u);
      EXPECT_GT(q.recall(), 0.85) << "frame " << f.index << " person " << p.id;
      EXPECT_LT(q.falseFraction(), 0.10) << "frame " << f.index << " person " << p.id;
      worst_recall = std::min(worst_recall, q.recall());
      worst_false = std::max(worst_false, q.falseFraction());
      total.truth += q.truth;
      total.covered += q.covered;
      total.mask += q.mask;
      total.false_px += q.false_px;
      ++people;
    }
  }
  EXPECT_GE(people, 6);
  EXPECT_GT(total.recall(), 0.9);
  EXPECT_LT(total.falseFraction(), 0.05);
  std::printf("[ mask    ] detector: %d people, recall %.3f (worst %.3f), false %.3f (worst %.3f)\n", people,
              total.recall(), worst_recall, total.falseFraction(), worst_false);
}

// Ground-truth boxes and positions with depth at half the colour resolution (the box is mapped from
// colour to depth pixels): the mask is still the person's.
TEST(PersonMask, TrueBoxesWithLowerResolutionDepth) {
  const Config c = smallConfig();
  sim::World world(standing(), c, 2, 1);
  sim::WorldFrame wf;
  ASSERT_TRUE(world.next(wf));
  Frame f = wf.sensor.frame;
  cv::Mat depth, person;
  cv::resize(f.depth, depth, cv::Size(), 0.5, 0.5, cv::INTER_NEAREST);
  cv::resize(wf.sensor.person, person, cv::Size(), 0.5, 0.5, cv::INTER_NEAREST);
  f.depth = depth;
  f.points.release();
  f.depth_intrinsics = f.depth_intrinsics.scaled(0.5);
  ASSERT_EQ(f.color.cols, 2 * f.depth.cols);
  const GroundPlane ground = trueGround(f);
  Quality total;
  int people = 0;
  for (const PersonTruth& p : wf.truth.persons) {
    if (p.occluded || p.box.area() <= 0) continue;
    Detection d;
    d.box = p.box;
    d.camera_xyz = p.head_camera;
    d.height = p.height;
    const cv::Mat mask = personMask(f, d, ground);
    ASSERT_EQ(mask.size(), f.depth.size());
    const Quality q = compare(mask, person, f.depth, p.id);
    if (q.truth < 50) continue;
    EXPECT_GT(q.recall(), 0.85) << "person " << p.id;
    EXPECT_LT(q.falseFraction(), 0.10) << "person " << p.id;
    total.truth += q.truth;
    total.covered += q.covered;
    total.mask += q.mask;
    total.false_px += q.false_px;
    ++people;
  }
  EXPECT_GE(people, 3);
  std::printf("[ mask    ] true boxes, depth at half the colour resolution: %d people, recall %.3f, false %.3f\n",
              people, total.recall(), total.falseFraction());
}

// A box away from the person (another part of the room) gives no pixels of that person, and a box
// outside the image an empty mask.
TEST(PersonMask, BoxElsewhereAndOutsideTheImage) {
  const Config c = smallConfig();
  sim::World world(standing(), c, 1, 1);
  sim::WorldFrame wf;
  ASSERT_TRUE(world.next(wf));
  const Frame& f = wf.sensor.frame;
  const GroundPlane ground = trueGround(f);
  ASSERT_FALSE(wf.truth.persons.empty());
  const PersonTruth& p = wf.truth.persons[0];
  Detection d;
  d.box = p.box;
  d.camera_xyz = p.head_camera + Eigen::Vector3d(0, 0, 3.0);  // 3 m behind the person
  d.height = p.height;
  EXPECT_EQ(compare(personMask(f, d, ground), wf.sensor.person, f.depth, p.id).covered, 0u);
  d.camera_xyz = p.head_camera;
  d.box = cv::Rect2d(-500, -500, 100, 200);
  EXPECT_EQ(cv::countNonZero(personMask(f, d, ground)), 0);
  d.box = cv::Rect2d(10, 10, 0, 0);
  EXPECT_EQ(cv::countNonZero(personMask(f, d, ground)), 0);
}

std::string errorOf(const Frame& f, const Detection& d, const GroundPlane& g, const SkeletonOptions& o = {}) {
  try {
    personMask(f, d, g, o);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(PersonMask, BadInputThrowsWithTheFramesSource) {
  const Config c = smallConfig();
  sim::World world(standing(), c, 1, 1);
  sim::WorldFrame wf;
  ASSERT_TRUE(world.next(wf));
  Frame f = wf.sensor.frame;
  f.source = "frame_7.pcd";
  const GroundPlane ground = trueGround(f);
  const PersonTruth& p = wf.truth.persons.at(0);
  Detection d;
  d.box = p.box;
  d.camera_xyz = p.head_camera;
  d.height = p.height;
  ASSERT_EQ(errorOf(f, d, ground), "no error");

  Frame no_depth = f;
  no_depth.depth.release();
  no_depth.points.release();
  EXPECT_EQ(errorOf(no_depth, d, ground), "frame_7.pcd: person mask: the frame has no depth");
  Frame no_k = f;
  no_k.points.release();
  no_k.depth_intrinsics = Intrinsics();
  EXPECT_EQ(errorOf(no_k, d, ground), "frame_7.pcd: person mask: depth intrinsics are zero or not finite");
  Frame wrong_type = f;
  wrong_type.points.release();
  f.depth.convertTo(wrong_type.depth, CV_16U, 1000.0);
  EXPECT_NE(errorOf(wrong_type, d, ground).find("frame_7.pcd: person mask: depth must be CV_32FC1"), std::string::npos);
  EXPECT_EQ(errorOf(f, d, GroundPlane()), "frame_7.pcd: person mask: no valid ground plane");
  Detection bad = d;
  bad.box.x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(errorOf(f, bad, ground), "frame_7.pcd: person mask: the detection's box is not finite");
  bad = d;
  bad.camera_xyz.z() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(errorOf(f, bad, ground), "frame_7.pcd: person mask: the detection's position is not finite");
  bad = d;
  bad.height = 0;
  EXPECT_EQ(errorOf(f, bad, ground), "frame_7.pcd: person mask: the detection's height must be > 0");
  SkeletonOptions o;
  o.mask_radius_m = -1;
  EXPECT_EQ(errorOf(f, d, ground, o), "skeleton: mask_radius_m: must be > 0");
}

}  // namespace
}  // namespace rgbd_people::detect
