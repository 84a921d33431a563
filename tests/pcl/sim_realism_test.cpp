// The synthetic world's realism bar (issue 3, point 2): HOG+SVM people classifiers (OpenCV's built-in
// Dalal-Triggs detector and PCL's trained SVM, evaluated like pcl::people::PersonClassifier) accept at
// least 80 % of generated upright, fully visible people at 2-5 m at their default threshold and at most
// 5 % of person-sized non-person objects of the built-in rooms cut out the same way.
//
// The classifiers are the library's (detect/person_classifier.h); PCL's own PersonClassifier scores
// every window too, cross-checking the library's PCL-HOG scores. Both kinds of candidates are cut out
// the way the detector will cut them: the KTP box (head top to the floor below it, width h/2, centred
// on the head: sim/truth.h) from the Kinect sensor model's colour
// image, padded with black where it leaves the image and resized to the 64x128 training window in which
// the person fills 0.75 of the height (PersonClassifier::evaluate). RGBDP_REALISM_DUMP=<dir> writes the
// windows as PNGs for inspection; RGBDP_REALISM_SEED=<n> draws another sample set.
#include <gtest/gtest.h>

#include <pcl/people/person_classifier.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "rgbd_people/detect/person_classifier.h"
#include "rgbd_people/sim/body.h"
#include "rgbd_people/sim/motion.h"
#include "rgbd_people/sim/scene.h"
#include "rgbd_people/sim/sensor.h"
#include "rgbd_people/sim/truth.h"
#include "pcl_image.h"
#include "support/test_support.h"

using namespace rgbd_people;
using namespace rgbd_people::sim;

namespace {

// Default thresholds: the detector's for OpenCV's Dalal-Triggs score (-1.0, chosen on the KTP-like
// world for 0.01 false positives per frame; OpenCV's own detect() uses 0); PCL's people detector app
// (pcl_ground_based_rgbd_people_detector --conf) and its unit test keep people with confidence > -1.5.
constexpr double kOpenCvThreshold = -1.0;
constexpr double kPclThreshold = -1.5;

// Inner floor rectangle of each built-in room (inside its walls), m: candidates are placed in it.
struct RoomBounds {
  std::string name;
  double x0, x1, y0, y1;
};
const std::vector<RoomBounds>& rooms() {
  static const std::vector<RoomBounds> r{
      {"lab", -1.5, 8.5, -3.5, 3.5}, {"office", -1.0, 6.0, -3.0, 3.0}, {"corridor", -2.0, 18.0, -1.3, 1.3}};
  return r;
}
bool inside(const RoomBounds& b, const Eigen::Vector2d& p, double margin) {
  return p.x() > b.x0 + margin && p.x() < b.x1 - margin && p.y() > b.y0 + margin && p.y() < b.y1 - margin;
}

// Distance from a vertical line at p (z from 0.05 to 2 m) to the nearest room object (walls included).
double clearance(const Scene& scene, const Eigen::Vector2d& p) {
  double best = 1e9;
  for (const Primitive& o : scene.objects)
    for (double z = 0.05; z <= 2.0; z += 0.15)
      best = std::min(best, distanceToPrimitive(o, Eigen::Vector3d(p.x(), p.y(), scene.floorHeight(p.x(), p.y()) + z)));
  return best;
}

// Both classifiers of the library (detect/person_classifier.h) on one colour image and one KTP box:
// SVM scores. PCL's own PersonClassifier::evaluate scores every window too, as a cross-check of the
// library's re-implementation of PCL's HOG (it must agree to 1e-4 relative).
class Classifiers {
 public:
  Classifiers() : opencv_(detect::makeOpenCvClassifier()) {
    if (test::haveSharedData(rgbd_people::test::kPclSvm)) {
      ours_ = detect::makePclClassifier(detect::loadLinearSvm(test::sharedData(rgbd_people::test::kPclSvm)));
      pcl_ = std::make_unique<pcl::people::PersonClassifier<pcl::RGB>>();
      if (!pcl_->loadSVMFromFile(test::sharedData(rgbd_people::test::kPclSvm))) pcl_.reset();
    }
  }
  bool havePcl() const { return pcl_ != nullptr; }
  double openCvThreshold() const { return opencv_->threshold(); }
  double pclThreshold() const { return ours_->threshold(); }
  double maxPclDifference() const { return max_diff_; }

  double opencv(const cv::Mat& bgr, const cv::Rect2d& box, const std::string& dump_name = "") const {
    const double s = opencv_->score(bgr, box);
    if (const char* dir = std::getenv("RGBDP_REALISM_DUMP"); dir && !dump_name.empty()) {
      char score[32];
      std::snprintf(score, sizeof score, "_%+.2f", s);
      cv::imwrite(std::string(dir) + "/" + dump_name + score + ".png", detect::openCvWindow(bgr, box));
    }
    return s;
  }

  // The library's PCL-HOG score, checked against PCL's own PersonClassifier::evaluate (black padding,
  // its resize, pcl::people::HOG, w.x - b) on the same image.
  double pcl(const cv::Mat& bgr, const cv::Rect2d& box) const {
    const double s = ours_->score(bgr, box);
    pcl::PointCloud<pcl::RGB>::Ptr im = test::toPclImage(bgr);
    const double theirs = pcl_->evaluate(static_cast<float>(box.height), static_cast<float>(box.x + 0.5 * box.width),
                                         static_cast<float>(box.y + 0.5 * box.height), im);
    const double diff = std::abs(s - theirs);
    max_diff_ = std::max(max_diff_, diff);
    EXPECT_LE(diff, 1e-4 * std::max(1.0, std::abs(theirs))) << "ours " << s << ", PCL " << theirs;
    return s;
  }

 private:
  std::unique_ptr<detect::PersonClassifier> opencv_, ours_;
  std::unique_ptr<pcl::people::PersonClassifier<pcl::RGB>> pcl_;
  mutable double max_diff_ = 0;
};


// The robot stands on the floor (the corridor's floor is tilted: its height changes along the room).
Pose robotCamera(const Scene& sc, const Eigen::Vector2d& at, double yaw, const SensorOptions& so) {
  Pose base = planarPose(at.x(), at.y(), yaw);
  base.translation().z() = sc.floorHeight(at.x(), at.y());
  return cameraPoseOnRobot(base, so);
}

bool fullyInImage(const cv::Rect2d& b, const Intrinsics& k) {
  return b.width > 0 && b.height > 0 && b.x >= 0 && b.y >= 0 && b.x + b.width <= k.width &&
         b.y + b.height <= k.height;
}

struct Result {
  std::string room, group;  // group: the view (positives) or the object kind (negatives)
  std::string pose;
  double distance = 0;
  double opencv = 0, pcl = NAN;
};

struct Tally {
  int n = 0, cv_ok = 0, pcl_ok = 0, pcl0_ok = 0;
};

void report(const char* title, const std::vector<Result>& rs, bool pcl) {
  std::map<std::string, Tally> by;
  Tally all;
  for (const Result& r : rs) {
    for (Tally* t : {&all, &by["view/kind " + r.group], &by["room " + r.room], &by["pose " + r.pose],
                     &by["distance " + std::to_string(int(r.distance)) + "-" + std::to_string(int(r.distance) + 1) + " m"]}) {
      ++t->n;
      t->cv_ok += r.opencv >= kOpenCvThreshold;
      t->pcl_ok += r.pcl > kPclThreshold;
      t->pcl0_ok += r.pcl >= 0;
    }
  }
  std::printf("%s: %d candidates accepted by OpenCV Dalal-Triggs (score >= -1.0) %d (%.1f %%)", title, all.n,
              all.cv_ok, 100.0 * all.cv_ok / all.n);
  if (pcl)
    std::printf(", by PCL's SVM (> -1.5) %d (%.1f %%), PCL's SVM >= 0: %d (%.1f %%)", all.pcl_ok,
                100.0 * all.pcl_ok / all.n, all.pcl0_ok, 100.0 * all.pcl0_ok / all.n);
  std::printf("\n");
  for (const auto& [k, t] : by)
    if (k != "pose ")
      std::printf("  %-24s %4d  OpenCV %5.1f %%  PCL %5.1f %% (PCL >= 0: %5.1f %%)\n", k.c_str(), t.n,
                  100.0 * t.cv_ok / t.n, pcl ? 100.0 * t.pcl_ok / t.n : NAN, pcl ? 100.0 * t.pcl0_ok / t.n : NAN);
}

const Scene& room(const std::string& name) {
  static std::map<std::string, Scene> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, scene(name)).first;
  return it->second;
}

// ---- positives -----------------------------------------------------------------------------------

// Upright, fully visible people at 2-5 m: random body, clothes, pose (walking at a random phase and
// speed, standing, turning on the spot), heading (front, side and back views), room and camera pose.
// A draw is redrawn only when it is not a valid instance of that: the person or the robot outside the
// room or within 0.5 / 0.3 m of an object, the KTP box not wholly inside the image, another surface
// hiding more than 1 % of the person, or a body pixel on the image border.
// The generators' seed: fixed (deterministic test); RGBDP_REALISM_SEED=<n> draws another sample set.
unsigned seed(unsigned fixed) {
  const char* s = std::getenv("RGBDP_REALISM_SEED");
  return s ? fixed + 7919u * static_cast<unsigned>(std::strtoul(s, nullptr, 10)) : fixed;
}

std::vector<Result> positives(const Classifiers& cls, int count) {
  std::mt19937 rng(seed(20261214));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  SensorOptions so;
  so.seed = 7;
  KinectSensor sensor(so);
  const Intrinsics& K = sensor.intrinsics();
  const double half_fov = std::atan(0.5 * K.width / K.fx);
  std::vector<Result> out;
  int attempts = 0;
  while (static_cast<int>(out.size()) < count && attempts < 100 * count) {
    ++attempts;
    const RoomBounds& rb = rooms()[out.size() % rooms().size()];
    const Scene& sc = room(rb.name);
    const BodyShape shape = BodyShape::sample(rng);
    const Clothing clothes = Clothing::sample(rng);
    // Camera: anywhere in the room (0.5 m from the walls), any heading.
    const Eigen::Vector2d robot(rb.x0 + 0.5 + (rb.x1 - rb.x0 - 1.0) * u(rng), rb.y0 + 0.5 + (rb.y1 - rb.y0 - 1.0) * u(rng));
    const double yaw = 2 * M_PI * u(rng);
    const double dist = 2.0 + 3.0 * u(rng);
    const double bearing = yaw + (2 * u(rng) - 1) * (half_fov - 0.12);
    const Eigen::Vector2d at = robot + dist * Eigen::Vector2d(std::cos(bearing), std::sin(bearing));
    const double heading = 2 * M_PI * u(rng);
    const double kind = u(rng);
    BodyPose local;
    std::string pose;
    if (kind < 0.5) {
      const Gait g = Gait::forSpeed(shape, 0.9 + 0.7 * u(rng));
      local = locomotionPose(shape, g, g.stridePeriod() * u(rng));
      pose = "walking";
    } else if (kind < 0.75) {
      local = standingPose(shape, 10.0 * u(rng), static_cast<unsigned>(rng()));
      pose = "standing";
    } else {
      local = turningPose(shape, 5.0 * u(rng), (u(rng) < 0.5 ? -1 : 1) * (0.5 + u(rng)));
      pose = "turning";
    }
    local.position = Eigen::Vector2d::Zero();  // the heading and the root are the placement's
    if (!inside(rb, robot, 0.4) || !inside(rb, at, 0.5) || clearance(sc, robot) < 0.3 || clearance(sc, at) < 0.5)
      continue;
    const BodyPose p = placePose(local, at, heading);
    const std::vector<Primitive> body = bodyPrimitives(shape, clothes, p, 1);
    const Pose T_wc = robotCamera(sc, robot, yaw, so);
    const Eigen::Vector3d top = headTop(shape, forwardKinematics(shape, p));
    const cv::Rect2d box = ktpBoxWorld(top, sc.floorNormal(), sc.floorHeight(top.x(), top.y()), T_wc, K, false);
    if (!fullyInImage(box, K)) continue;
    const SimulatedFrame f = sensor.capture(sc, body, T_wc, 0.0);
    // Fully visible: nothing in front (>= 99 % of its pixels seen) and no pixel on the image border.
    if (f.people.empty() || f.people[0].visibleFraction() < 0.99) continue;
    cv::Mat mask = f.person == 1;
    const cv::Rect extent = cv::boundingRect(mask);
    if (extent.x <= 0 || extent.y <= 0 || extent.br().x >= K.width || extent.br().y >= K.height) continue;

    Result r;
    r.room = rb.name;
    r.pose = pose;
    // View: angle between the person's facing direction and the direction to the camera.
    const Eigen::Vector2d to_cam = robot - at;
    double rel = std::remainder(p.heading - std::atan2(to_cam.y(), to_cam.x()), 2 * M_PI);
    rel = std::abs(rel);
    r.group = rel < M_PI / 4 ? "front" : (rel > 3 * M_PI / 4 ? "back" : "side");
    r.distance = dist;
    r.opencv = cls.opencv(f.frame.color, box, "pos" + std::to_string(out.size()) + "_" + r.group + "_" + pose);
    if (cls.havePcl()) r.pcl = cls.pcl(f.frame.color, box);
    out.push_back(r);
  }
  return out;
}

// ---- negatives -----------------------------------------------------------------------------------

struct Target {
  std::string room, kind;
  Eigen::Vector2d at;
  Eigen::Vector2d normal{0, 0};  // walls and doors: into the room (the camera stays on that side)
};

// Person-sized objects of the built-in rooms (positions from data/rooms/*.yaml; the test checks that a
// room object is really there), the doors and pieces of plain wall.
std::vector<Target> targets() {
  std::vector<Target> t{
      {"lab", "coat stand", {0.2, 3.0}},     {"lab", "plant", {8.0, 3.0}},
      {"lab", "divider", {5.5, 1.6}},        {"lab", "table", {4.0, -2.6}},
      {"lab", "table", {6.5, 2.7}},          {"lab", "boxes", {7.6, -2.8}},
      {"lab", "boxes", {2.2, 3.0}},          {"lab", "door", {8.5, -1.5}, {-1, 0}},
      {"lab", "door", {1.5, 3.5}, {0, -1}},  {"lab", "wall", {8.5, 1.2}, {-1, 0}},
      {"lab", "wall", {3.0, -3.5}, {0, 1}},  {"lab", "wall", {-1.5, 0.5}, {1, 0}},
      {"office", "plant", {5.6, 2.6}},       {"office", "divider", {3.5, 0.4}},
      {"office", "shelf", {1.5, 2.8}},       {"office", "table", {3.0, -2.5}},
      {"office", "table", {5.4, 0.0}},       {"office", "boxes", {0.5, -2.7}},
      {"office", "ball", {4.6, 2.5}},        {"office", "door", {6.0, 1.5}, {-1, 0}},
      {"office", "wall", {1.5, -3.0}, {0, 1}}, {"office", "wall", {-1.0, 0.5}, {1, 0}},
      {"corridor", "plant", {3.0, 1.0}},     {"corridor", "coat stand", {10.5, -1.0}},
      {"corridor", "boxes", {7.5, 1.05}},    {"corridor", "boxes", {14.0, -1.0}},
      {"corridor", "door", {3.0, -1.3}, {0, 1}}, {"corridor", "door", {10.0, -1.3}, {0, 1}},
      {"corridor", "door", {9.0, 1.3}, {0, -1}}, {"corridor", "wall", {6.5, 1.3}, {0, -1}},
      {"corridor", "wall", {16.0, -1.3}, {0, 1}}, {"corridor", "wall", {18.0, 0.3}, {-1, 0}}};
  return t;
}

std::vector<Result> negatives(const Classifiers& cls, int views_per_target) {
  std::mt19937 rng(seed(4242));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  SensorOptions so;
  so.seed = 11;
  KinectSensor sensor(so);
  const Intrinsics& K = sensor.intrinsics();
  std::vector<Result> out;
  for (const Target& t : targets()) {
    const RoomBounds& rb = *std::find_if(rooms().begin(), rooms().end(), [&](const RoomBounds& b) { return b.name == t.room; });
    const Scene& sc = room(t.room);
    // The object (or the wall) is really there: some room primitive within 0.35 m of the target.
    EXPECT_LT(clearance(sc, t.at), 0.35) << t.room << " " << t.kind << " at " << t.at.transpose();
    int got = 0;
    for (int attempt = 0; got < views_per_target && attempt < 400; ++attempt) {
      const double dist = 2.0 + 3.0 * u(rng);
      double dir = 2 * M_PI * u(rng);
      if (t.normal.squaredNorm() > 0) dir = std::atan2(t.normal.y(), t.normal.x()) + (2 * u(rng) - 1) * 1.2;
      const Eigen::Vector2d robot = t.at + dist * Eigen::Vector2d(std::cos(dir), std::sin(dir));
      if (!inside(rb, robot, 0.4) || clearance(sc, robot) < 0.3) continue;
      const Eigen::Vector2d look = t.at - robot;
      const double yaw = std::atan2(look.y(), look.x()) + (2 * u(rng) - 1) * 0.3;
      const Pose T_wc = robotCamera(sc, robot, yaw, so);
      // A "head top" 1.5-1.9 m above the floor at the object's place (a wall piece: just in front of it).
      const Eigen::Vector2d place = t.at + 0.1 * t.normal;
      const double floor = sc.floorHeight(place.x(), place.y());
      const Eigen::Vector3d top(place.x(), place.y(), floor + 1.5 + 0.4 * u(rng));
      const cv::Rect2d box = ktpBoxWorld(top, sc.floorNormal(), floor, T_wc, K, false);
      if (!fullyInImage(box, K)) continue;
      const SimulatedFrame f = sensor.capture(sc, {}, T_wc, 0.0);
      Result r;
      r.room = t.room;
      r.group = t.kind;
      r.distance = dist;
      r.opencv = cls.opencv(f.frame.color, box, "neg" + std::to_string(out.size()) + "_" + t.room + "_" + t.kind);
      if (cls.havePcl()) r.pcl = cls.pcl(f.frame.color, box);
      out.push_back(r);
      ++got;
    }
    EXPECT_EQ(got, views_per_target) << t.room << " " << t.kind << ": no camera place at 2-5 m";
  }
  return out;
}

double rate(const std::vector<Result>& rs, bool pcl) {
  int ok = 0;
  for (const Result& r : rs) ok += pcl ? r.pcl > kPclThreshold : r.opencv >= kOpenCvThreshold;
  return rs.empty() ? 0.0 : double(ok) / rs.size();
}

}  // namespace

TEST(SimRealism, HogClassifiersAcceptPeopleAndRejectObjects) {
  const auto t0 = std::chrono::steady_clock::now();
  const Classifiers cls;
  const std::vector<Result> pos = positives(cls, 150);
  const std::vector<Result> neg = negatives(cls, 3);
  ASSERT_EQ(pos.size(), 150u);
  ASSERT_GE(neg.size(), 90u);
  report("people", pos, cls.havePcl());
  report("objects", neg, cls.havePcl());
  std::printf("time %.1f s\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  // The thresholds used here are the library's defaults (DetectorOptions::min_confidence_*).
  EXPECT_EQ(cls.openCvThreshold(), kOpenCvThreshold);

  // The classifier the detector uses by default: OpenCV's Dalal-Triggs people detector.
  EXPECT_GE(rate(pos, false), 0.93);  // measured 96.0 % (docs/results.md "Realism check")
  EXPECT_LE(rate(neg, false), 0.05);
  if (!cls.havePcl()) GTEST_SKIP() << "../shared/data/" << rgbd_people::test::kPclSvm << " is absent: PCL's SVM not checked";
  EXPECT_EQ(cls.pclThreshold(), kPclThreshold);
  std::printf("PCL-HOG scores vs pcl::people::PersonClassifier::evaluate: max difference %.3g\n", cls.maxPclDifference());
  // PCL's SVM at its detector's default confidence -1.5 (at 0 it keeps only about a quarter of the people).
  EXPECT_GE(rate(pos, true), 0.80);  // measured 82.7 %
  EXPECT_LE(rate(neg, true), 0.05);
}
