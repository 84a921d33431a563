#include "rgbd_people/eval/detection_eval.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "rgbd_people/core/error.h"
#include "rgbd_people/core/atomic_file.h"
#include "rgbd_people/io/recording.h"
#include "rgbd_people/sim/scenario.h"
#include "rgbd_people/sim/world.h"
#include "support/test_support.h"

namespace fs = std::filesystem;
using namespace rgbd_people;
using namespace rgbd_people::eval;

namespace {

PersonTruth person(cv::Rect2d box, Eigen::Vector3d world, double visible = 1.0) {
  PersonTruth p;
  p.box = box;
  p.centroid_world = world;
  // A level camera 1 m above the floor looking along world +x: camera x = -world y, z = world x.
  p.centroid_camera = Eigen::Vector3d(-world.y(), 1.0 - world.z(), world.x());
  p.visible_fraction = visible;
  p.occluded = visible < 0.95;
  return p;
}

Detection det(double confidence, cv::Rect2d box, Eigen::Vector3d world = {0, 0, 0}) {
  Detection d;
  d.confidence = confidence;
  d.box = box;
  d.world_xyz = world;
  d.camera_xyz = Eigen::Vector3d(-world.y(), 1.0 - world.z(), world.x());
  return d;
}

using test::errorOf;

MatchOptions opts3d(PositionFrame frame = PositionFrame::World) {
  MatchOptions o;
  o.method = MatchMethod::Position3D;
  o.frame = frame;
  return o;
}

}  // namespace

TEST(DetectionEval, Box2DGreedyByConfidenceOneToOne) {
  FrameTruth t;
  t.index = 4;
  t.persons = {person({100, 100, 50, 100}, {3, 0, 0.9}), person({200, 100, 50, 100}, {3, -1, 0.9}),
               person({20, 20, 40, 80}, {2, 1, 0.9})};
  DetectionFrame d;
  d.frame = 4;
  d.detections = {
      det(0.6, {300, 10, 30, 60}),     // nowhere: FP
      det(0.9, {100, 100, 50, 100}),   // exactly person 0: TP
      det(0.7, {105, 100, 50, 100}),   // duplicate on person 0 (IoU 0.82): FP
      det(0.8, {210, 100, 50, 100}),   // person 1 shifted by 10 px: IoU 40/60 = 0.667, TP
      det(0.5, {20, 20, 40, 39}),      // half of person 2's box: IoU 0.4875 < 0.5, FP
  };
  const FrameMatch m = matchFrame(d, t, MatchOptions{});
  EXPECT_EQ(m.frame, 4);
  EXPECT_EQ(m.required, 3u);
  ASSERT_EQ(m.detections.size(), 5u);
  const std::vector<std::size_t> order{1, 3, 2, 0, 4};
  const std::vector<MatchKind> kinds{MatchKind::TruePositive, MatchKind::TruePositive, MatchKind::FalsePositive,
                                     MatchKind::FalsePositive, MatchKind::FalsePositive};
  const std::vector<int> truth{0, 1, -1, -1, -1};
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(m.detections[i].detection, order[i]) << i;
    EXPECT_EQ(m.detections[i].kind, kinds[i]) << i;
    EXPECT_EQ(m.detections[i].truth, truth[i]) << i;
  }
  EXPECT_DOUBLE_EQ(m.detections[0].score, 1.0);
  EXPECT_NEAR(m.detections[1].score, 40.0 / 60.0, 1e-12);
  EXPECT_EQ(m.truth_match, (std::vector<int>{0, 1, -1}));

  // The greedy order is by confidence: the better-fitting but less confident box loses.
  DetectionFrame g;
  g.frame = 4;
  g.detections = {det(0.2, {100, 100, 50, 100}), det(0.3, {110, 100, 50, 100})};
  const FrameMatch gm = matchFrame(g, t, MatchOptions{});
  EXPECT_EQ(gm.detections[0].detection, 1u);
  EXPECT_EQ(gm.detections[0].kind, MatchKind::TruePositive);
  EXPECT_EQ(gm.detections[1].kind, MatchKind::FalsePositive);
  // A stricter IoU turns the shifted box into a miss.
  MatchOptions strict;
  strict.min_iou = 0.9;
  EXPECT_EQ(matchFrame(g, t, strict).detections[0].kind, MatchKind::FalsePositive);
}

TEST(DetectionEval, Position3DOnTheGroundPlaneWorldAndCamera) {
  FrameTruth t;
  t.index = 0;
  t.persons = {person({0, 0, 10, 20}, {3, 0, 0.9}), person({50, 0, 10, 20}, {3, 1, 0.9})};
  DetectionFrame d;
  d.frame = 0;
  d.detections = {
      det(0.9, {}, {3.2, 0.1, 1.6}),  // 0.224 m from person 0 on the floor (the height is ignored): TP
      det(0.8, {}, {3.0, 1.31, 0.9}), // 0.31 m from person 1: FP
      det(0.7, {}, {3.0, 0.05, 0.9}), // 0.05 m from person 0, already taken: FP
  };
  for (PositionFrame frame : {PositionFrame::World, PositionFrame::Camera}) {
    const FrameMatch m = matchFrame(d, t, opts3d(frame));
    ASSERT_EQ(m.detections.size(), 3u);
    EXPECT_EQ(m.detections[0].kind, MatchKind::TruePositive);
    EXPECT_EQ(m.detections[0].truth, 0);
    EXPECT_NEAR(m.detections[0].score, std::hypot(0.2, 0.1), 1e-12);
    EXPECT_EQ(m.detections[1].kind, MatchKind::FalsePositive);
    EXPECT_EQ(m.detections[2].kind, MatchKind::FalsePositive);
    EXPECT_EQ(m.truth_match, (std::vector<int>{0, -1}));
  }
  // Camera matching uses camera_xyz only: a detection with a wrong world position still matches there.
  DetectionFrame c;
  c.frame = 0;
  c.detections = {det(1.0, {}, {3.0, 1.0, 0.9})};
  c.detections[0].world_xyz = {9, 9, 9};
  EXPECT_EQ(matchFrame(c, t, opts3d(PositionFrame::Camera)).detections[0].kind, MatchKind::TruePositive);
  EXPECT_EQ(matchFrame(c, t, opts3d(PositionFrame::World)).detections[0].kind, MatchKind::FalsePositive);
  // 2D matching ignores positions, 3D ignores boxes: a NaN box is fine for 3D.
  c.detections[0].box = cv::Rect2d(NAN, 0, 1, 1);
  EXPECT_NO_THROW(matchFrame(c, t, opts3d(PositionFrame::Camera)));
  EXPECT_NE(errorOf([&] { matchFrame(c, t, MatchOptions{}, "d.jsonl"); }).find("d.jsonl: frame 0, detection 0: box"),
            std::string::npos);
}

TEST(DetectionEval, DontCarePeopleAreNeitherHitNorMiss) {
  FrameTruth t;
  t.index = 1;
  t.persons = {person({100, 100, 50, 100}, {3, 0, 0.9}, 0.3),   // don't care
               person({110, 100, 50, 100}, {3, 0.1, 0.9}, 0.5), // required (exactly half visible)
               person({300, 100, 50, 100}, {4, 2, 0.9}, 0.49)}; // don't care, not detected: no miss
  DetectionFrame d;
  d.frame = 1;
  // The first detection fits person 0 best (IoU 1) but goes to the required person 1 (IoU 0.67).
  d.detections = {det(0.9, {100, 100, 50, 100}), det(0.8, {100, 100, 50, 100}), det(0.7, {100, 100, 50, 100})};
  const FrameMatch m = matchFrame(d, t, MatchOptions{});
  EXPECT_EQ(m.required, 1u);
  EXPECT_EQ(m.dont_care, 2u);
  EXPECT_EQ(m.detections[0].kind, MatchKind::TruePositive);
  EXPECT_EQ(m.detections[0].truth, 1);
  EXPECT_EQ(m.detections[1].kind, MatchKind::DontCare);
  EXPECT_EQ(m.detections[1].truth, 0);
  EXPECT_EQ(m.detections[2].kind, MatchKind::FalsePositive);  // one-to-one even for don't-care people
  const DetCurve c = detCurve({m}, MatchOptions{});
  const DetPoint all = c.at(-INFINITY);
  EXPECT_EQ(all.tp, 1u);
  EXPECT_EQ(all.fp, 1u);
  EXPECT_EQ(all.fn, 0u);
  // With min_visible 0 everybody is required.
  MatchOptions every;
  every.min_visible = 0.0;
  const FrameMatch e = matchFrame(d, t, every);
  EXPECT_EQ(e.required, 3u);
  const DetPoint pe = detCurve({e}, every).at(-INFINITY);
  EXPECT_EQ(pe.tp, 2u);
  EXPECT_EQ(pe.fn, 1u);
  EXPECT_EQ(pe.fp, 1u);
}

TEST(DetectionEval, ThresholdSweepIsExact) {
  // Frame 0: two people; frame 1: one person; frame 2: nobody.
  std::vector<FrameTruth> truth(3);
  for (int i = 0; i < 3; ++i) truth[i].index = i;
  truth[0].persons = {person({0, 0, 50, 100}, {2, 0, 0.9}), person({100, 0, 50, 100}, {2, 1, 0.9})};
  truth[1].persons = {person({0, 0, 50, 100}, {2, 0, 0.9})};
  std::vector<DetectionFrame> dets(3);
  for (int i = 0; i < 3; ++i) dets[i].frame = i;
  dets[0].detections = {det(2.0, {0, 0, 50, 100}), det(0.5, {400, 0, 50, 100}), det(-1.0, {100, 0, 50, 100})};
  dets[1].detections = {det(0.5, {0, 0, 50, 100})};
  dets[2].detections = {det(1.0, {200, 0, 50, 100}), det(-2.0, {300, 0, 50, 100})};
  const DetCurve c = evaluateDetections(dets, truth, MatchOptions{}, "d.jsonl");
  EXPECT_EQ(c.frames, 3u);
  EXPECT_EQ(c.required, 3u);
  EXPECT_EQ(c.detections, 6u);
  struct Expected {
    double threshold;
    std::size_t tp, fp;
  };
  const std::vector<Expected> expected{{INFINITY, 0, 0}, {2.0, 1, 0}, {1.0, 1, 1}, {0.5, 2, 2}, {-1.0, 3, 2}, {-2.0, 3, 3}};
  ASSERT_EQ(c.points.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const DetPoint& p = c.points[i];
    EXPECT_EQ(p.threshold, expected[i].threshold) << i;
    EXPECT_EQ(p.tp, expected[i].tp) << i;
    EXPECT_EQ(p.fp, expected[i].fp) << i;
    EXPECT_EQ(p.fn, 3 - expected[i].tp) << i;
    EXPECT_DOUBLE_EQ(p.fppf, expected[i].fp / 3.0) << i;
    EXPECT_DOUBLE_EQ(p.frr, (3 - expected[i].tp) / 3.0) << i;
  }
  // Operating points between and beyond the confidences.
  EXPECT_EQ(c.at(1.5).tp, 1u);
  EXPECT_EQ(c.at(1.5).fp, 0u);
  EXPECT_EQ(c.at(1.5).threshold, 1.5);
  EXPECT_EQ(c.at(0.5).fp, 2u);
  EXPECT_EQ(c.at(5.0).tp, 0u);
  EXPECT_EQ(c.at(-INFINITY).fp, 3u);
  // FRR at a FPPF: the staircase.
  EXPECT_DOUBLE_EQ(c.frrAtFppf(0.0), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(c.frrAtFppf(0.01), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(c.frrAtFppf(0.5), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(c.frrAtFppf(2.0 / 3.0), 0.0);
  EXPECT_DOUBLE_EQ(c.frrAtFppf(10.0), 0.0);

  EXPECT_EQ(detCsv(c),
            "threshold,fppf,frr,tp,fp,fn\n"
            "inf,0,1,0,0,3\n"
            "2,0,0.6666666666666666,1,0,2\n"
            "1,0.3333333333333333,0.6666666666666666,1,1,2\n"
            "0.5,0.6666666666666666,0.3333333333333333,2,2,1\n"
            "-1,0.6666666666666666,0,3,2,0\n"
            "-2,1,0,3,3,0\n");
}

TEST(DetectionEval, CurveIsMonotonic) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<FrameTruth> truth(50);
  std::vector<DetectionFrame> dets(50);
  for (int i = 0; i < 50; ++i) {
    truth[i].index = dets[i].frame = i;
    for (int k = 0; k < 3; ++k) {
      const cv::Rect2d b(k * 120.0, 50, 40, 80);
      truth[i].persons.push_back(person(b, {2.0 + k, 0, 0.9}, u(rng)));
      if (u(rng) < 0.7) dets[i].detections.push_back(det(std::round(u(rng) * 10) / 10, b + cv::Point2d(u(rng) * 20, 0)));
    }
    if (u(rng) < 0.5) dets[i].detections.push_back(det(std::round(u(rng) * 10) / 10 - 0.5, {500, 0, 40, 80}));
  }
  const DetCurve c = evaluateDetections(dets, truth, MatchOptions{});
  ASSERT_GT(c.points.size(), 5u);
  EXPECT_EQ(c.points.front().frr, 1.0);
  EXPECT_EQ(c.points.front().fppf, 0.0);
  for (std::size_t i = 1; i < c.points.size(); ++i) {
    EXPECT_LT(c.points[i].threshold, c.points[i - 1].threshold);
    EXPECT_GE(c.points[i].fppf, c.points[i - 1].fppf);
    EXPECT_LE(c.points[i].frr, c.points[i - 1].frr);
    EXPECT_EQ(c.points[i].tp + c.points[i].fn, c.required);
  }
  std::size_t counted = 0;
  for (const FrameTruth& f : truth)
    for (const PersonTruth& p : f.persons) counted += p.visible_fraction >= 0.5;
  EXPECT_EQ(c.required, counted);
  EXPECT_EQ(c.required + c.dont_care, 150u);
}

TEST(DetectionEval, BadInputIsAOneLineError) {
  std::vector<FrameTruth> truth(2);
  truth[0].index = 0;
  truth[1].index = 1;
  truth[0].persons = {person({0, 0, 10, 20}, {1, 0, 1})};
  std::vector<DetectionFrame> dets(1);
  dets[0].frame = 5;
  EXPECT_EQ(errorOf([&] { evaluateDetections(dets, truth, MatchOptions{}, "d.jsonl", "rec"); }),
            "d.jsonl: frame 5 has no ground truth in rec");
  dets = std::vector<DetectionFrame>(2);
  dets[0].frame = dets[1].frame = 1;
  EXPECT_EQ(errorOf([&] { evaluateDetections(dets, truth, MatchOptions{}, "d.jsonl", "rec"); }),
            "d.jsonl: frame 1 appears twice");
  dets.resize(1);
  dets[0].frame = 0;
  dets[0].detections = {det(NAN, {0, 0, 10, 20})};
  EXPECT_EQ(errorOf([&] { evaluateDetections(dets, truth, MatchOptions{}, "d.jsonl", "rec"); }),
            "d.jsonl: frame 0, detection 0: confidence is not a finite number");
  dets[0].detections = {det(1, {0, 0, 10, 20}, {NAN, 0, 0})};
  EXPECT_NE(errorOf([&] { evaluateDetections(dets, truth, opts3d(), "d.jsonl", "rec"); }).find("world_xyz is not finite"),
            std::string::npos);
  std::vector<FrameTruth> twice{truth[0], truth[0]};
  EXPECT_EQ(errorOf([&] { evaluateDetections(dets, twice, MatchOptions{}, "d.jsonl", "rec"); }),
            "rec: frame 0 appears twice in the ground truth");
  truth[0].persons[0].visible_fraction = NAN;
  EXPECT_NE(errorOf([&] { evaluateDetections({}, truth, MatchOptions{}, "d.jsonl", "rec"); }), "x");  // no frame: fine
  dets[0].detections.clear();
  EXPECT_NE(errorOf([&] { evaluateDetections(dets, truth, MatchOptions{}, "d.jsonl", "rec"); })
                .find("frame 0, person 0: visible_fraction"),
            std::string::npos);
  MatchOptions bad;
  bad.min_iou = 0;
  EXPECT_NE(errorOf([&] { validate(bad); }).find("min_iou"), std::string::npos);
  bad = MatchOptions{};
  bad.max_distance = NAN;
  EXPECT_NE(errorOf([&] { validate(bad); }).find("max_distance"), std::string::npos);
  bad = MatchOptions{};
  bad.min_visible = 1.5;
  EXPECT_NE(errorOf([&] { validate(bad); }).find("min_visible"), std::string::npos);
}

TEST(DetectionEval, WritesCsvAndPng) {
  std::vector<FrameTruth> truth(2);
  std::vector<DetectionFrame> dets(2);
  for (int i = 0; i < 2; ++i) {
    truth[i].index = dets[i].frame = i;
    truth[i].persons = {person({0, 0, 50, 100}, {2, 0, 0.9})};
    dets[i].detections = {det(1.0 - i, {0, 0, 50, 100}), det(0.5, {300, 0, 50, 100})};
  }
  DetCurve c = evaluateDetections(dets, truth, MatchOptions{});
  c.label = "test";
  const std::string dir = test::tempDir();
  writeDetCsv(dir + "/sub/det.csv", c);
  EXPECT_EQ(readFile(dir + "/sub/det.csv"), detCsv(c));
  DetCurve c3 = evaluateDetections(dets, truth, opts3d());
  writeDetPlot(dir + "/det.png", {PlotCurve{&c, "a (2D)", false, 0, 0.5}, PlotCurve{&c3, "a (3D)", true, 1}});
  const cv::Mat img = cv::imread(dir + "/det.png", cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 800);
  EXPECT_EQ(img.rows, 600);
  // Both palette colours appear (the curves and their legend lines).
  auto count = [&](cv::Vec3b c) {
    int n = 0;
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x) n += img.at<cv::Vec3b>(y, x) == c;
    return n;
  };
  EXPECT_GT(count({180, 119, 31}), 50);
  EXPECT_GT(count({14, 127, 255}), 50);
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1u);  // no temporary left behind
  EXPECT_NE(errorOf([&] { writeDetPlot(dir + "/x.png", {PlotCurve{}}); }).find("curve is missing"), std::string::npos);
}

namespace {

// The ground truth turned into detections: every person (also the don't-care ones) found exactly.
std::vector<DetectionFrame> perfectDetections(const std::vector<FrameTruth>& truth) {
  std::vector<DetectionFrame> out;
  for (const FrameTruth& t : truth) {
    DetectionFrame f;
    f.frame = t.index;
    for (const PersonTruth& p : t.persons) {
      Detection d;
      d.box = p.box;
      d.world_xyz = p.centroid_world;
      d.camera_xyz = p.centroid_camera;
      d.confidence = p.visible_fraction;
      f.detections.push_back(d);
    }
    out.push_back(f);
  }
  return out;
}

}  // namespace

TEST(DetectionEval, EndToEndOnASimulatedRecording) {
  sim::WorldOptions config;
  config.sensor.resolution_scale = 0.25;  // QQVGA
  // 40 frames: the two people enter the view at frame 15 (0.5 s), so the first frames are empty.
  sim::World world(sim::builtinScenario("ktp-side-by-side-still", 3), config, 3, 40);
  const std::string dir = test::tempDir() + "/rec";
  sim::writeWorldRecording(world, dir);
  const std::vector<FrameTruth> truth = readRecordingTruth(dir);
  ASSERT_EQ(truth.size(), 40u);
  std::size_t required = 0;
  for (const FrameTruth& t : truth)
    for (const PersonTruth& p : t.persons) required += p.visible_fraction >= 0.5;
  ASSERT_GE(required, 40u);

  // Perfect detector.
  const std::vector<DetectionFrame> perfect = perfectDetections(truth);
  for (const MatchOptions& o : {MatchOptions{}, opts3d(PositionFrame::World), opts3d(PositionFrame::Camera)}) {
    const DetCurve c = evaluateDetections(perfect, truth, o, "perfect", dir);
    EXPECT_EQ(c.frames, 40u);
    EXPECT_EQ(c.required, required);
    const DetPoint p = c.at(-INFINITY);
    EXPECT_EQ(p.tp, required);
    EXPECT_EQ(p.fp, 0u);
    EXPECT_EQ(p.frr, 0.0);
    EXPECT_EQ(p.fppf, 0.0);
    EXPECT_EQ(c.frrAtFppf(0.01), 0.0);
  }

  // Corrupted: in frames 0, 4, 8, ... the required people are dropped; in frames 1, 5, 9, ... the first
  // required person's box moves up by its height (no overlap: a 2D FP + FN) and its world position
  // 10 m sideways (a 3D FP + FN; the camera position is left alone).
  std::vector<DetectionFrame> bad = perfect;
  std::size_t dropped = 0, shifted = 0;
  for (std::size_t i = 0; i < bad.size(); ++i) {
    std::vector<Detection> kept;
    bool moved = false;
    for (std::size_t k = 0; k < bad[i].detections.size(); ++k) {
      Detection d = bad[i].detections[k];
      const bool req = truth[i].persons[k].visible_fraction >= 0.5;
      if (req && i % 4 == 0) {
        ++dropped;
        continue;
      }
      if (req && i % 4 == 1 && !moved) {
        d.box.y -= d.box.height + 1;
        d.world_xyz.y() += 10.0;
        moved = true;
        ++shifted;
      }
      kept.push_back(d);
    }
    bad[i].detections = kept;
  }
  ASSERT_GT(dropped, 0u);
  ASSERT_GE(shifted, 5u);
  for (const MatchOptions& o : {MatchOptions{}, opts3d(PositionFrame::World)}) {
    const DetPoint p = evaluateDetections(bad, truth, o, "bad", dir).at(-INFINITY);
    EXPECT_EQ(p.fn, dropped + shifted) << toString(o.method);
    EXPECT_EQ(p.fp, shifted) << toString(o.method);
    EXPECT_DOUBLE_EQ(p.fppf, shifted / 40.0);
    EXPECT_DOUBLE_EQ(p.frr, double(dropped + shifted) / double(required));
  }
  const DetPoint cam = evaluateDetections(bad, truth, opts3d(PositionFrame::Camera), "bad", dir).at(-INFINITY);
  EXPECT_EQ(cam.fn, dropped);
  EXPECT_EQ(cam.fp, 0u);

  EXPECT_NE(errorOf([&] { readRecordingTruth(dir + "/missing"); }).find("missing"), std::string::npos);
}
