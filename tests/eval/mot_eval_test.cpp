// Tracking metrics: py-motmetrics' hand-made cases, hand-built MT/PT/ML, fragmentation, IDF1 and
// re-entry cases, 2D/3D thresholds, don't care, the MOT16/17 devkit preprocessing, the project's
// own tracks, and the published TUD-Campus / TUD-Stadtmitte values.
#include "rgbd_people/eval/mot_eval.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>

#include "rgbd_people/core/assignment.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/eval/detection_eval.h"
#include "rgbd_people/io/mot.h"
#include "support/test_support.h"

using namespace rgbd_people;
using namespace rgbd_people::eval;

namespace {

const double kNan = std::numeric_limits<double>::quiet_NaN();

Eigen::MatrixXd mat(int rows, int cols, std::initializer_list<double> values) {
  Eigen::MatrixXd m(rows, cols);
  auto it = values.begin();
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) m(r, c) = *it++;
  return m;
}

std::vector<MotEventType> typesOf(const MotAccumulator& acc, std::int64_t frame) {
  std::vector<MotEventType> t;
  for (const MotEvent& e : acc.events())
    if (e.frame == frame) t.push_back(e.type);
  return t;
}

// py-motmetrics tests/test_mot.py test_events and tests/test_metrics.py test_mota_motp.
MotAccumulator motaMotpCase(MotAccumulator::Carryover c = MotAccumulator::Carryover::PreviousUpdate) {
  MotAccumulator acc(30, c);
  acc.update({}, {1, 2}, Eigen::MatrixXd(), 0);                        // all FP
  acc.update({1, 2}, {}, Eigen::MatrixXd(), 1);                        // all miss
  acc.update({1, 2}, {1, 2}, mat(2, 2, {1, 0.5, 0.3, 1}), 2);          // match
  acc.update({1, 2}, {1, 2}, mat(2, 2, {0.2, kNan, kNan, 0.1}), 3);      // switch
  acc.update({1, 2}, {1, 2}, mat(2, 2, {5, 1, 1, 5}), 4);              // match: history preferred
  acc.update({}, {}, Eigen::MatrixXd(), 5);                            // no data
  return acc;
}

MotObject box(int id, double x, double y, double w, double h, bool dont_care = false) {
  MotObject o;
  o.id = id;
  o.box = cv::Rect2d(x, y, w, h);
  o.dont_care = dont_care;
  return o;
}

MotObject at(int id, double x, double y, bool dont_care = false) {
  MotObject o;
  o.id = id;
  o.ground = Eigen::Vector2d(x, y);
  o.dont_care = dont_care;
  return o;
}

}  // namespace

TEST(MotAccumulator, EventsOfPyMotmetricsTestEvents) {
  const MotAccumulator acc = motaMotpCase();
  using T = MotEventType;
  EXPECT_EQ(typesOf(acc, 0), (std::vector<T>{T::FalsePositive, T::FalsePositive}));
  EXPECT_EQ(typesOf(acc, 1), (std::vector<T>{T::Miss, T::Miss}));
  EXPECT_EQ(typesOf(acc, 2), (std::vector<T>{T::Match, T::Match}));
  EXPECT_EQ(typesOf(acc, 3), (std::vector<T>{T::Switch, T::Switch}));
  EXPECT_EQ(typesOf(acc, 4), (std::vector<T>{T::Match, T::Match}));
  EXPECT_TRUE(typesOf(acc, 5).empty());
  // Frame 2: 1 -> 2 (0.5), 2 -> 1 (0.3); frame 4 keeps 1 -> 1, 2 -> 2 at distance 5 (history first).
  std::vector<std::tuple<int, int, double>> matches;
  for (const MotEvent& e : acc.events())
    if (e.type == T::Match || e.type == T::Switch) matches.emplace_back(e.object, e.hypothesis, e.distance);
  const std::vector<std::tuple<int, int, double>> expect = {{1, 2, 0.5}, {2, 1, 0.3}, {1, 1, 0.2},
                                                            {2, 2, 0.1}, {1, 1, 5.0}, {2, 2, 5.0}};
  EXPECT_EQ(matches, expect);
}

TEST(MotMetrics, MotaMotpOfPyMotmetrics) {
  const MotMetrics m = computeMetrics(motaMotpCase());
  EXPECT_EQ(m.matches, 4u);
  EXPECT_EQ(m.fp, 2u);
  EXPECT_EQ(m.fn, 2u);
  EXPECT_EQ(m.idsw, 2u);
  EXPECT_EQ(m.detections, 6u);
  EXPECT_EQ(m.objects, 8u);
  EXPECT_EQ(m.predictions, 8u);
  EXPECT_DOUBLE_EQ(m.mota, 1.0 - 6.0 / 8.0);
  EXPECT_NEAR(m.motp, 11.1 / 6.0, 1e-12);
  EXPECT_EQ(m.frames, 6u);
  EXPECT_TRUE(std::isnan(m.motp_iou));  // not IoU distances
}

TEST(MotMetrics, ExtractCountsOfPyMotmetrics) {
  // test_extract_counts: object / hypothesis frame counts and the frames each pair shares.
  const MotAccumulator acc = motaMotpCase();
  EXPECT_EQ(acc.objectFrames(), (std::map<int, std::size_t>{{1, 4}, {2, 4}}));
  EXPECT_EQ(acc.hypothesisFrames(), (std::map<int, std::size_t>{{1, 4}, {2, 4}}));
  const std::map<std::pair<int, int>, std::size_t> tps = {{{1, 1}, 3}, {{1, 2}, 2}, {{2, 1}, 2}, {{2, 2}, 3}};
  EXPECT_EQ(acc.pairFrames(), tps);
  const MotMetrics m = computeMetrics(acc);
  EXPECT_EQ(m.idtp, 6u);  // 1-1 and 2-2 share 3 + 3 frames
  EXPECT_EQ(m.idfn, 2u);
  EXPECT_EQ(m.idfp, 2u);
  EXPECT_DOUBLE_EQ(m.idf1, 12.0 / 16.0);
}

TEST(MotMetrics, IdsOfPyMotmetrics) {
  MotAccumulator acc;
  acc.update({}, {}, Eigen::MatrixXd(), 0);
  acc.update({1, 2}, {1, 2}, mat(2, 2, {1, 0, 0, 1}), 1);          // match
  acc.update({1, 2}, {1, 2}, mat(2, 2, {0.4, kNan, kNan, 0.4}), 2);  // switch (and transfer)
  acc.update({1, 2}, {1, 2}, mat(2, 2, {0, 1, 1, 0}), 3);          // match
  acc.update({1, 2}, {2, 3}, mat(2, 2, {1, 0, 0.4, 0.7}), 4);      // ascend (switch)
  acc.update({1, 3}, {2, 3}, mat(2, 2, {1, 0, 0.4, 0.7}), 5);      // migrate (transfer)
  acc.update({}, {}, Eigen::MatrixXd(), 6);
  const MotMetrics m = computeMetrics(acc);
  EXPECT_EQ(m.matches, 7u);
  EXPECT_EQ(m.fp, 0u);
  EXPECT_EQ(m.fn, 0u);
  EXPECT_EQ(m.idsw, 3u);
  EXPECT_EQ(m.detections, 10u);
  EXPECT_EQ(m.objects, 10u);
  EXPECT_EQ(m.predictions, 10u);
  EXPECT_NEAR(m.mota, 1.0 - 3.0 / 10.0, 1e-12);
  EXPECT_NEAR(m.motp, 1.6 / 10.0, 1e-12);
  EXPECT_EQ(m.frames, 7u);
}

TEST(MotMetrics, CorrectAverageOfPyMotmetrics) {
  MotAccumulator acc;
  std::int64_t f = 0;
  for (int i = 0; i < 4; ++i) acc.update({1, 2, 3, 4}, {}, Eigen::MatrixXd(), f++);
  for (int i = 0; i < 4; ++i) acc.update({4}, {4}, mat(1, 1, {0}), f++);
  EXPECT_NEAR(computeMetrics(acc).mota, 0.2, 1e-12);
}

TEST(MotMetrics, EmptyGroundTruthPredictionsOrBoth) {
  MotAccumulator no_gt, no_pred, none;
  for (std::int64_t f = 0; f < 4; ++f) {
    no_gt.update({}, {1, 2, 3, 4}, Eigen::MatrixXd(), f);
    no_pred.update({1, 2, 3, 4}, {}, Eigen::MatrixXd(), f);
    none.update({}, {}, Eigen::MatrixXd(), f);
  }
  const MotMetrics a = computeMetrics(no_gt), b = computeMetrics(no_pred), c = computeMetrics(none);
  EXPECT_EQ(a.matches, 0u);
  EXPECT_EQ(a.fp, 16u);
  EXPECT_EQ(a.fn, 0u);
  EXPECT_EQ(a.idtp, 0u);
  EXPECT_EQ(a.idfp, 16u);
  EXPECT_EQ(a.idfn, 0u);
  EXPECT_EQ(a.frames, 4u);
  EXPECT_EQ(b.matches, 0u);
  EXPECT_EQ(b.fp, 0u);
  EXPECT_EQ(b.fn, 16u);
  EXPECT_EQ(b.idtp, 0u);
  EXPECT_EQ(b.idfp, 0u);
  EXPECT_EQ(b.idfn, 16u);
  EXPECT_EQ(b.frames, 4u);
  EXPECT_EQ(c.matches + c.fp + c.fn + c.idtp + c.idfp + c.idfn, 0u);
  EXPECT_EQ(c.frames, 4u);
  // test_metrics_with_no_events: mota and motp are NaN for an empty accumulator.
  const MotMetrics e = computeMetrics(MotAccumulator());
  EXPECT_TRUE(std::isnan(e.mota));
  EXPECT_TRUE(std::isnan(e.motp));
  EXPECT_EQ(e.frames, 0u);
}

TEST(MotAccumulator, CarryOverOnlyFromThePreviousUpdate) {
  // py-motmetrics issue #41 / PR #127: A matched X at t1, missed at t2, at t3 X is back but Y is closer.
  MotAccumulator current;  // PreviousUpdate (py-motmetrics >= 1.2 and the MOTChallenge devkit)
  MotAccumulator old(30, MotAccumulator::Carryover::LastMatch);
  for (MotAccumulator* acc : {&current, &old}) {
    acc->update({1}, {10}, mat(1, 1, {0.1}), 1);
    acc->update({1}, {10}, mat(1, 1, {kNan}), 2);
    acc->update({1}, {10, 11}, mat(1, 2, {0.4, 0.1}), 3);
  }
  const MotEvent& sw = current.events()[current.events().size() - 2];
  EXPECT_EQ(sw.type, MotEventType::Switch);
  EXPECT_EQ(sw.hypothesis, 11);
  EXPECT_EQ(current.events().back().type, MotEventType::FalsePositive);
  EXPECT_EQ(current.events().back().hypothesis, 10);
  EXPECT_EQ(computeMetrics(current).idsw, 1u);
  EXPECT_EQ(computeMetrics(old).idsw, 0u);  // X kept, Y is a false positive
  EXPECT_EQ(computeMetrics(old).fp, 2u);
}

TEST(MotAccumulator, RejectsBadInput) {
  MotAccumulator acc;
  acc.update({1}, {1}, mat(1, 1, {0.1}), 5);
  EXPECT_THROW(acc.update({1}, {1}, mat(1, 1, {0.1}), 5), Error);                          // frame repeats
  EXPECT_THROW(acc.update({1, 1}, {1}, mat(2, 1, {0.1, 0.2}), 6), Error);                  // object twice
  EXPECT_THROW(acc.update({1}, {2, 2}, mat(1, 2, {0.1, 0.2}), 6), Error);                  // hypothesis twice
  EXPECT_THROW(acc.update({1}, {1, 2}, mat(1, 1, {0.1}), 6), Error);                       // wrong size
  EXPECT_THROW(acc.update({1}, {1}, mat(1, 1, {-std::numeric_limits<double>::infinity()}), 6), Error);
  EXPECT_THROW(MotAccumulator(0), Error);
}

namespace {

// Ten frames of objects by schedule: 'T' tracked (the object's own hypothesis, id 100 + object, at
// distance 0.1), 'M' missed, '.' absent.
MotAccumulator accumulateSchedule(const std::map<int, std::string>& schedule) {
  MotAccumulator acc;
  for (int f = 0; f < 10; ++f) {
    std::vector<int> objs, hyps;
    for (const auto& [id, s] : schedule) {
      if (s[std::size_t(f)] == '.') continue;
      objs.push_back(id);
      if (s[std::size_t(f)] == 'T') hyps.push_back(100 + id);
    }
    Eigen::MatrixXd d = Eigen::MatrixXd::Constant(Eigen::Index(objs.size()), Eigen::Index(hyps.size()), kNan);
    for (std::size_t i = 0; i < objs.size(); ++i)
      for (std::size_t j = 0; j < hyps.size(); ++j)
        if (hyps[j] == 100 + objs[i]) d(Eigen::Index(i), Eigen::Index(j)) = 0.1;
    acc.update(objs, hyps, d, f);
  }
  return acc;
}

}  // namespace

TEST(MotMetrics, MostlyTrackedPartlyTrackedMostlyLostAndFragmentations) {
  // Per object, the frames it is present in ('T' tracked, 'M' missed), frames 0..9.
  const std::map<int, std::string> schedule = {
      {1, "TTTTTMTTTT"},  // 0.9: MT, 1 fragmentation
      {2, "TTTMMMMMMM"},  // 0.3: PT, trailing misses are no fragmentation
      {3, "MMMMTMMMMM"},  // 0.1: ML, 0
      {4, "TMTMT....."},  // 0.6: PT, 2
      {5, "TMMMM....."},  // 0.2: PT (>= 0.2), 0
      {6, "TTTTM....."},  // 0.8: MT (>= 0.8), 0
  };
  const MotAccumulator acc = accumulateSchedule(schedule);
  const MotMetrics m = computeMetrics(acc);
  EXPECT_EQ(m.unique_objects, 6u);
  EXPECT_EQ(m.mt, 2u);
  EXPECT_EQ(m.pt, 3u);
  EXPECT_EQ(m.ml, 1u);
  EXPECT_EQ(m.frag, 3u);
  EXPECT_EQ(m.idsw, 0u);
  EXPECT_EQ(m.fp, 0u);
  EXPECT_EQ(m.objects, 10u * 3 + 5u * 3);
}

TEST(MotMetrics, Idf1IsTheGlobalOptimumNotTheGreedyOne) {
  // Shared frames: (1, h1) = 10, (1, h2) = 9, (2, h1) = 9, (2, h2) = 0. Greedy (1-h1) shares 10;
  // the optimum 1-h2 + 2-h1 shares 18.
  MotAccumulator acc;
  for (int f = 0; f < 10; ++f) {
    if (f < 9)
      acc.update({1, 2}, {1, 2}, mat(2, 2, {0.2, 0.1, 0.1, kNan}), f);
    else
      acc.update({1, 2}, {1}, mat(2, 1, {0.2, kNan}), f);
  }
  const MotMetrics m = computeMetrics(acc);
  EXPECT_EQ(m.objects, 20u);
  EXPECT_EQ(m.predictions, 19u);
  EXPECT_EQ(m.idtp, 18u);
  EXPECT_EQ(m.idfn, 2u);
  EXPECT_EQ(m.idfp, 1u);
  EXPECT_DOUBLE_EQ(m.idf1, 36.0 / 39.0);
  EXPECT_DOUBLE_EQ(m.idp, 18.0 / 19.0);
  EXPECT_DOUBLE_EQ(m.idr, 18.0 / 20.0);
}

TEST(MotMetrics, SwitchesSplitIntoSwapsAndReentries) {
  MotAccumulator acc(30);
  // Objects 1 and 3 are seen in frames 0..4 with hypotheses 11 and 13; object 2 is seen all along.
  for (int f = 0; f <= 4; ++f) acc.update({1, 2, 3}, {11, 12, 13}, mat(3, 3, {0, kNan, kNan, kNan, 0, kNan, kNan, kNan, 0}), f);
  // Object 2 swaps to hypothesis 22 at frame 5 (a swap).
  for (int f = 5; f <= 33; ++f) acc.update({2}, {22}, mat(1, 1, {0}), f);
  // Object 3 is back at frame 34 after 29 frames of absence (5..33): a swap.
  acc.update({2, 3}, {22, 23}, mat(2, 2, {0, kNan, kNan, 0}), 34);
  // Object 1 is back at frame 35 after 30 frames of absence (5..34): a re-entry.
  acc.update({1, 2, 3}, {21, 22, 23}, mat(3, 3, {0, kNan, kNan, kNan, 0, kNan, kNan, kNan, 0}), 35);
  const MotMetrics m = computeMetrics(acc);
  EXPECT_EQ(m.idsw, 3u);
  EXPECT_EQ(m.idsw_swap, 2u);
  EXPECT_EQ(m.idsw_reentry, 1u);
  int reentries = 0;
  for (const MotEvent& e : acc.events())
    if (e.reentry) {
      ++reentries;
      EXPECT_EQ(e.object, 1);
      EXPECT_EQ(e.frame, 35);
    }
  EXPECT_EQ(reentries, 1);
}

TEST(MotMetrics, OverallSumsCountsAndRecomputesRatios) {
  const MotAccumulator a = motaMotpCase();
  MotAccumulator b;
  for (std::int64_t f = 0; f < 4; ++f) b.update({1}, {7}, mat(1, 1, {0.5}), f);
  const MotMetrics ma = computeMetrics(a), mb = computeMetrics(b);
  const MotMetrics o = overallMetrics(std::vector<const MotAccumulator*>{&a, &b});
  EXPECT_EQ(o.objects, ma.objects + mb.objects);
  EXPECT_EQ(o.frames, 10u);
  EXPECT_EQ(o.unique_objects, 3u);  // ids of different sequences are different objects
  EXPECT_EQ(o.idtp, ma.idtp + mb.idtp);
  EXPECT_DOUBLE_EQ(o.mota, 1.0 - double(o.fn + o.idsw + o.fp) / double(o.objects));
  EXPECT_NEAR(o.motp, (11.1 + 2.0) / 10.0, 1e-12);
  EXPECT_DOUBLE_EQ(o.idf1, 2.0 * double(o.idtp) / double(o.objects + o.predictions));
  EXPECT_DOUBLE_EQ(o.recall, double(o.detections) / double(o.objects));
  EXPECT_DOUBLE_EQ(o.precision, double(o.detections) / double(o.detections + o.fp));
}

TEST(MotEval, BoxThresholdIsIouAtLeastMinIouAndMotpIouIsTheMeanIou) {
  MotOptions o;  // Box2D, min_iou 0.5
  MotFrame f0{0, {box(1, 0, 0, 10, 10)}, {box(7, 0, 0, 10, 5)}};    // IoU 0.5: a match
  MotFrame f1{1, {box(1, 0, 0, 10, 10)}, {box(7, 0, 0, 10, 4.9)}};  // IoU 0.49: miss + FP
  MotFrame f2{2, {box(1, 0, 0, 10, 10)}, {box(7, 0, 0, 10, 8)}};    // IoU 0.8
  const MotMetrics m = computeMetrics(accumulate({f0, f1, f2}, o));
  EXPECT_EQ(m.matches, 2u);
  EXPECT_EQ(m.fn, 1u);
  EXPECT_EQ(m.fp, 1u);
  EXPECT_NEAR(m.motp, (0.5 + 0.2) / 2, 1e-12);
  EXPECT_NEAR(m.motp_iou, (0.5 + 0.8) / 2, 1e-12);
  EXPECT_EQ(m.frag, 1u);
  o.min_iou = 0.45;
  EXPECT_EQ(computeMetrics(accumulate({f0, f1, f2}, o)).matches, 3u);
  EXPECT_THROW(accumulate({MotFrame{0, {box(1, 0, 0, -1, 10)}, {}}}, MotOptions{}), Error);
  EXPECT_THROW(accumulate({MotFrame{0, {box(1, kNan, 0, 1, 10)}, {}}}, MotOptions{}), Error);
  EXPECT_THROW(accumulate({f1, f0}, MotOptions{}), Error);  // frames out of order
}

TEST(MotEval, GroundPlaneThresholdInMetres) {
  MotOptions o;
  o.mode = MotMode::Position3D;  // max_distance 0.3
  MotFrame f0{0, {at(1, 1.0, 2.0)}, {at(5, 1.0, 2.3)}};   // 0.3 m: match
  MotFrame f1{1, {at(1, 1.0, 2.0)}, {at(5, 1.31, 2.0)}};  // 0.31 m: miss + FP
  MotFrame f2{2, {at(1, 1.0, 2.0)}, {at(5, 1.1, 2.0)}};   // 0.1 m
  const MotMetrics m = computeMetrics(accumulate({f0, f1, f2}, o));
  EXPECT_EQ(m.matches, 2u);
  EXPECT_EQ(m.fn, 1u);
  EXPECT_EQ(m.fp, 1u);
  EXPECT_NEAR(m.motp, 0.2, 1e-9);
  EXPECT_TRUE(std::isnan(m.motp_iou));
  o.max_distance = 0.35;
  EXPECT_EQ(computeMetrics(accumulate({f0, f1, f2}, o)).matches, 3u);
  // A hypothesis without a position is an error in 3D.
  EXPECT_THROW(accumulate({MotFrame{0, {at(1, 0, 0)}, {box(5, 0, 0, 1, 1)}}}, o), Error);
  MotOptions bad;
  bad.max_distance = -1;
  EXPECT_THROW(bad.validate(), Error);
  bad = MotOptions{};
  bad.min_iou = 0;
  EXPECT_THROW(bad.validate(), Error);
}

TEST(MotEval, DontCareObjectsAndTheHypothesesOnThemAreRemoved) {
  MotOptions o;
  o.mode = MotMode::Position3D;
  // Truth 1 (required) and 2 (don't care); hypotheses on 1, on 2, and far away.
  MotFrame f{0, {at(1, 0, 0), at(2, 3, 0, true)}, {at(10, 0.1, 0), at(20, 3.1, 0), at(30, 9, 9)}};
  MotFrame g{1, {at(1, 0, 0), at(2, 3, 0, true)}, {}};  // a missed don't-care object is no miss
  const MotMetrics m = computeMetrics(accumulate({f, g}, o));
  EXPECT_EQ(m.objects, 2u);
  EXPECT_EQ(m.matches, 1u);
  EXPECT_EQ(m.fp, 1u);  // only the far one
  EXPECT_EQ(m.fn, 1u);  // object 1 in frame 1
  EXPECT_EQ(m.unique_objects, 1u);
  EXPECT_EQ(m.predictions, 2u);
}

TEST(MotEval, DevkitPreprocessingOfMot17GroundTruth) {
  // frame,id,x,y,w,h,consider,class,visibility
  const std::string gt =
      "1,1,11,11,20,40,1,1,1.0\n"     // pedestrian
      "1,2,101,11,20,40,1,7,0.8\n"    // static person (distractor)
      "1,3,201,11,20,40,0,1,0.1\n"    // pedestrian not to consider
      "1,4,301,11,40,20,0,3,1.0\n"    // car
      "2,4,301,11,40,20,0,3,1.0\n";   // frame 2: only the car
  const std::string pred =
      "1,1,12,11,20,40,1,-1,-1,-1\n"
      "1,2,101,12,20,40,1,-1,-1,-1\n"
      "1,3,201,11,20,41,1,-1,-1,-1\n"
      "1,4,301,11,40,21,1,-1,-1,-1\n"
      "1,5,501,11,20,40,1,-1,-1,-1\n";
  const auto g = parseMot(gt, "gt.txt"), p = parseMot(pred, "pred.txt");
  const std::vector<MotFrame> dev = motFramesFromRows(g, p, true);
  ASSERT_EQ(dev.size(), 1u);  // frame 2 holds nothing after the preprocessing
  EXPECT_EQ(dev[0].frame, 0);
  ASSERT_EQ(dev[0].truth.size(), 1u);
  EXPECT_EQ(dev[0].truth[0].id, 1);
  EXPECT_DOUBLE_EQ(dev[0].truth[0].box.x, 10.0);  // 1-based MOTChallenge pixels -> 0-based
  ASSERT_EQ(dev[0].hypotheses.size(), 4u);        // the one on the static person is dropped
  for (const MotObject& h : dev[0].hypotheses) EXPECT_NE(h.id, 2);
  const MotMetrics md = computeMetrics(accumulate(dev, MotOptions{}));
  EXPECT_EQ(md.matches, 1u);
  EXPECT_EQ(md.fp, 3u);
  EXPECT_EQ(md.fn, 0u);

  // Without the devkit every row counts (py-motmetrics' loadtxt keeps consider = 0 rows).
  const std::vector<MotFrame> all = motFramesFromRows(g, p, false);
  ASSERT_EQ(all.size(), 2u);
  const MotMetrics ma = computeMetrics(accumulate(all, MotOptions{}));
  EXPECT_EQ(ma.matches, 4u);
  EXPECT_EQ(ma.fp, 1u);
  EXPECT_EQ(ma.fn, 1u);  // the car in frame 2
  EXPECT_EQ(ma.frames, 2u);

  // The devkit needs the 9-column ground truth.
  EXPECT_THROW(motFramesFromRows(p, p, true), Error);
}

TEST(MotEval, FramesFromRowsAreTheUnionOfBothFiles) {
  const auto g = parseMot("1,1,0,0,10,10,1,0.5,1.5,0\n3,1,0,0,10,10,1,0.5,1.5,0\n", "gt");
  const auto p = parseMot("2,9,0,0,10,10,1,0.6,1.5,0\n3,9,0,0,10,10,1,0.6,1.5,0\n", "pred");
  const std::vector<MotFrame> f = motFramesFromRows(g, p, false);
  ASSERT_EQ(f.size(), 3u);
  EXPECT_EQ(f[0].frame, 0);
  EXPECT_EQ(f[1].frame, 1);
  EXPECT_EQ(f[2].frame, 2);
  EXPECT_DOUBLE_EQ(f[2].hypotheses[0].ground.x(), 0.6);
  MotOptions o;
  o.mode = MotMode::Position3D;
  const MotMetrics m = computeMetrics(accumulate(f, o));
  EXPECT_EQ(m.frames, 3u);
  EXPECT_EQ(m.matches, 1u);
  EXPECT_EQ(m.fp, 1u);
  EXPECT_EQ(m.fn, 1u);
  EXPECT_NEAR(m.motp, 0.1, 1e-12);
}

namespace {

Track track(int id, TrackState state, double x, double y, double z, cv::Rect2d b, double conf, bool visible = true) {
  Track t;
  t.id = id;
  t.state = state;
  t.world_xyz = {x, y, z};
  t.box = b;
  t.confidence = conf;
  t.visible = visible;
  return t;
}

PersonTruth person(int id, double x, double y, cv::Rect2d b, double visible) {
  PersonTruth p;
  p.id = id;
  p.centroid_world = {x, y, 0.9};
  p.box = b;
  p.visible_fraction = visible;
  return p;
}

/// Two frames of truth: person 1 fully visible, person 2 at 20 % (don't care at min_visible 0.5).
std::vector<FrameTruth> twoTruthFrames() {
  FrameTruth t0;
  t0.index = 0;
  t0.persons = {person(1, 0, 0, {0, 0, 10, 20}, 1.0), person(2, 5, 0, {50, 0, 10, 20}, 0.2)};
  FrameTruth t1 = t0;
  t1.index = 1;
  return {t0, t1};
}

}  // namespace

TEST(MotEval, FramesFromTracksAndTruth) {
  const std::vector<FrameTruth> truth = twoTruthFrames();
  const FrameTruth &t0 = truth[0], &t1 = truth[1];
  TrackFrame k0;
  k0.frame = 0;
  k0.tracks = {track(7, TrackState::Validated, 0.1, 0, 1.7, {0, 0, 10, 20}, 2.0),   // on person 1 (z ignored)
               track(8, TrackState::New, 5, 0, 1.7, {50, 0, 10, 20}, 1.0),          // New: not reported
               track(9, TrackState::Occluded, 5, 0.1, 1.7, {50, 0, 10, 20}, 1.0, false),  // on person 2
               track(10, TrackState::Deleted, 9, 9, 1.7, {90, 0, 10, 20}, 1.0),     // Deleted: not reported
               track(11, TrackState::Validated, 9, 9, 1.7, {0, 0, 0, 20}, 1.0)};    // empty box: not reported
  const std::vector<MotFrame> f = motFramesFromTracks({k0}, {t0, t1}, 0.5);
  ASSERT_EQ(f.size(), 2u);  // frame 1 has truth but no tracks: evaluated with no hypotheses
  ASSERT_EQ(f[0].hypotheses.size(), 2u);
  EXPECT_EQ(f[0].hypotheses[0].id, 7);
  EXPECT_EQ(f[0].hypotheses[1].id, 9);
  EXPECT_FALSE(f[0].truth[0].dont_care);
  EXPECT_TRUE(f[0].truth[1].dont_care);
  MotOptions o3;
  o3.mode = MotMode::Position3D;
  for (const MotOptions& o : {MotOptions{}, o3}) {
    const MotMetrics m = computeMetrics(accumulate(f, o));
    EXPECT_EQ(m.matches, 1u) << toString(o.mode);
    EXPECT_EQ(m.fp, 0u) << toString(o.mode);  // track 9 sits on the don't-care person
    EXPECT_EQ(m.fn, 1u) << toString(o.mode);  // person 1 in frame 1
  }
  TrackFrame orphan;
  orphan.frame = 5;
  EXPECT_THROW(motFramesFromTracks({orphan}, {t0}, 0.5), Error);
  EXPECT_THROW(motFramesFromTracks({k0}, {t0}, 1.5), Error);
}

// `eval mot --gt RECORDING`: the recording's truth against MOT rows gives the frames of the tracks.
TEST(MotEval, FramesFromTruthAndMotRowsMatchTheTracks) {
  const std::vector<FrameTruth> truth = twoTruthFrames();
  const FrameTruth &t0 = truth[0], &t1 = truth[1];
  TrackFrame k0;
  k0.frame = 0;
  k0.tracks = {track(7, TrackState::Validated, 0.1, 0, 1.7, {0, 0, 10, 20}, 2.0),
               track(9, TrackState::Occluded, 5, 0.1, 1.7, {50, 0, 10, 20}, 1.0, false)};
  std::vector<MotRow> rows;
  for (const Track& t : k0.tracks) {  // what `track --mot` writes for them (1-based frames)
    MotRow r;
    r.frame = k0.frame + 1;
    r.id = t.id;
    r.box = t.box;
    r.xyz = t.world_xyz;
    rows.push_back(r);
  }
  const std::vector<MotFrame> a = motFramesFromTracks({k0}, {t0, t1}, 0.5);
  const std::vector<MotFrame> b = motFramesFromTruth({t0, t1}, rows, 0.5, "pred.txt");
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].hypotheses.size(), b[i].hypotheses.size());
    for (std::size_t k = 0; k < a[i].hypotheses.size(); ++k) {
      EXPECT_EQ(a[i].hypotheses[k].id, b[i].hypotheses[k].id);
      EXPECT_EQ(a[i].hypotheses[k].box, b[i].hypotheses[k].box);
      EXPECT_EQ(a[i].hypotheses[k].ground, b[i].hypotheses[k].ground);
    }
    ASSERT_EQ(a[i].truth.size(), b[i].truth.size());
    for (std::size_t k = 0; k < a[i].truth.size(); ++k) EXPECT_EQ(a[i].truth[k].dont_care, b[i].truth[k].dont_care);
  }
  MotRow late = rows[0];
  late.frame = 9;  // no truth for frame index 8
  EXPECT_NE(test::errorOf([&] { motFramesFromTruth({t0}, {late}, 0.5, "pred.txt"); }).find("pred.txt"), std::string::npos);
  MotRow gt = rows[0];
  gt.ground_truth = true;
  EXPECT_THROW(motFramesFromTruth({t0}, {gt}, 0.5, "pred.txt"), Error);
}

TEST(MotEval, TrackerDetCurveFromTracks) {
  // Three frames, one person; the tracker follows it (confidence 2) and has a false track (confidence 0.5)
  // in frame 1. Occluded-but-invisible tracks and New tracks are not detections.
  std::vector<FrameTruth> truth;
  std::vector<TrackFrame> tracks;
  for (int f = 0; f < 3; ++f) {
    FrameTruth t;
    t.index = f;
    t.persons = {person(1, 1.0 + 0.1 * f, 2.0, {10.0 + f, 10, 20, 40}, 1.0)};
    truth.push_back(t);
    TrackFrame k;
    k.frame = f;
    k.tracks.push_back(track(3, TrackState::Validated, 1.0 + 0.1 * f, 2.05, 1.6, {10.0 + f, 10, 20, 40}, 2.0));
    if (f == 1) k.tracks.push_back(track(4, TrackState::Validated, 4, 4, 1.6, {200, 10, 20, 40}, 0.5));
    k.tracks.push_back(track(5, TrackState::Occluded, 7, 7, 1.6, {300, 10, 20, 40}, 3.0, false));
    k.tracks.push_back(track(6, TrackState::New, 8, 8, 1.6, {400, 10, 20, 40}, 3.0));
    tracks.push_back(k);
  }
  const std::vector<DetectionFrame> dets = tracksAsDetections(tracks);
  ASSERT_EQ(dets.size(), 3u);
  EXPECT_EQ(dets[0].detections.size(), 1u);
  EXPECT_EQ(dets[1].detections.size(), 2u);
  EXPECT_DOUBLE_EQ(dets[1].detections[1].confidence, 0.5);
  for (MatchMethod method : {MatchMethod::Box2D, MatchMethod::Position3D}) {
    MatchOptions mo;
    mo.method = method;
    const DetCurve c = evaluateDetections(dets, truth, mo, "tracks");
    const DetPoint all = c.at(-std::numeric_limits<double>::infinity());
    EXPECT_EQ(all.tp, 3u) << toString(method);
    EXPECT_EQ(all.fp, 1u) << toString(method);
    EXPECT_DOUBLE_EQ(all.fppf, 1.0 / 3.0);
    const DetPoint high = c.at(1.0);
    EXPECT_EQ(high.fp, 0u);
    EXPECT_EQ(high.fn, 0u);
    const std::string csv = detCsv(c);
    EXPECT_NE(csv.find("threshold,fppf,frr,tp,fp,fn"), std::string::npos);
  }
  // Tracks have no camera-frame position: camera-frame matching refuses them.
  MatchOptions cam;
  cam.method = MatchMethod::Position3D;
  cam.frame = PositionFrame::Camera;
  EXPECT_THROW(evaluateDetections(dets, truth, cam, "tracks"), Error);
}

// py-motmetrics tests/test_metrics.py test_motchallenge_files: compare_to_groundtruth(gt, test, 'iou',
// distth=0.5) on both sequences, then compute_many(..., generate_overall=True). Columns: idf1, idp, idr,
// recall, precision, num_unique_objects, mt, pt, ml, fp, fn, idsw, frag, mota, motp.
TEST(MotEval, PyMotmetricsTudCampusAndStadtmitte) {
  RGBDP_REQUIRE_SHARED("motmetrics-tud");
  struct Expected {
    double idf1, idp, idr, recall, precision, unique, mt, pt, ml, fp, fn, idsw, frag, mota, motp;
  };
  const std::vector<std::pair<std::string, Expected>> cases = {
      {"TUD-Campus",
       {0.557659, 0.729730, 0.451253, 0.582173, 0.941441, 8, 1, 6, 1, 13, 150, 7, 7, 0.526462, 0.277201}},
      {"TUD-Stadtmitte",
       {0.644619, 0.819760, 0.531142, 0.608997, 0.939920, 10, 5, 4, 1, 45, 452, 7, 6, 0.564014, 0.345904}},
  };
  const Expected overall = {0.624296, 0.799176, 0.512211, 0.602640, 0.940268, 18, 6, 10, 2,
                            58,       602,      14,       13,       0.555116, 0.330177};
  auto check = [](const std::string& name, const MotMetrics& m, const Expected& e) {
    SCOPED_TRACE(name);
    const double tol = 1e-4;
    EXPECT_NEAR(m.idf1, e.idf1, tol);
    EXPECT_NEAR(m.idp, e.idp, tol);
    EXPECT_NEAR(m.idr, e.idr, tol);
    EXPECT_NEAR(m.recall, e.recall, tol);
    EXPECT_NEAR(m.precision, e.precision, tol);
    EXPECT_EQ(double(m.unique_objects), e.unique);
    EXPECT_EQ(double(m.mt), e.mt);
    EXPECT_EQ(double(m.pt), e.pt);
    EXPECT_EQ(double(m.ml), e.ml);
    EXPECT_EQ(double(m.fp), e.fp);
    EXPECT_EQ(double(m.fn), e.fn);
    EXPECT_EQ(double(m.idsw), e.idsw);
    EXPECT_EQ(double(m.frag), e.frag);
    EXPECT_NEAR(m.mota, e.mota, tol);
    EXPECT_NEAR(m.motp, e.motp, tol);
  };
  std::vector<MotMetrics> per;
  for (const auto& [name, expected] : cases) {
    const std::string dir = test::sharedData("motmetrics-tud/" + name);
    const auto gt = readMot(dir + "/gt.txt");
    const auto pred = readMot(dir + "/test.txt");
    const MotAccumulator acc = accumulate(motFramesFromRows(gt, pred, false), MotOptions{}, name);
    per.push_back(computeMetrics(acc));
    check(name, per.back(), expected);
  }
  check("OVERALL", overallMetrics(per), overall);
}

namespace {

// py-motmetrics' id_global_assignment as written there: an (no + nh) square matrix of fp + fn costs
// with dummy rows / columns, solved as one assignment; returns {idtp, idfp, idfn}.
std::array<std::size_t, 3> pyIdentityCounts(const MotAccumulator& acc) {
  std::vector<int> oids, hids;
  std::vector<double> ocs, hcs;
  for (const auto& [o, n] : acc.objectFrames()) {
    oids.push_back(o);
    ocs.push_back(double(n));
  }
  for (const auto& [h, n] : acc.hypothesisFrames()) {
    hids.push_back(h);
    hcs.push_back(double(n));
  }
  const Eigen::Index no = Eigen::Index(oids.size()), nh = Eigen::Index(hids.size()), n = no + nh;
  Eigen::MatrixXd fp = Eigen::MatrixXd::Zero(n, n), fn = Eigen::MatrixXd::Zero(n, n);
  fp.block(no, 0, nh, nh).setConstant(kNan);
  fn.block(0, nh, no, no).setConstant(kNan);
  for (Eigen::Index r = 0; r < no; ++r) {
    fn.block(r, 0, 1, nh).setConstant(ocs[std::size_t(r)]);
    fn(r, nh + r) = ocs[std::size_t(r)];
  }
  for (Eigen::Index c = 0; c < nh; ++c) {
    fp.block(0, c, no, 1).setConstant(hcs[std::size_t(c)]);
    fp(c + no, c) = hcs[std::size_t(c)];
  }
  for (const auto& [pair, count] : acc.pairFrames()) {
    const Eigen::Index r = std::find(oids.begin(), oids.end(), pair.first) - oids.begin();
    const Eigen::Index c = std::find(hids.begin(), hids.end(), pair.second) - hids.begin();
    fp(r, c) -= double(count);
    fn(r, c) -= double(count);
  }
  const Eigen::MatrixXd cost = fp + fn;
  const std::vector<int> r2c = solveAssignment(cost);
  double sfp = 0, sfn = 0;
  for (Eigen::Index r = 0; r < n; ++r) {
    EXPECT_GE(r2c[std::size_t(r)], 0);  // always a perfect matching
    sfp += fp(r, r2c[std::size_t(r)]);
    sfn += fn(r, r2c[std::size_t(r)]);
  }
  std::size_t objects = 0;
  for (double c : ocs) objects += std::size_t(c);
  return {objects - std::size_t(sfn), std::size_t(sfp), std::size_t(sfn)};
}

}  // namespace

TEST(MotMetrics, IdentityCountsEqualPyMotmetricsSquareFormulationOnRandomSequences) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    MotAccumulator acc;
    const int num_objs = 1 + trial % 7, num_hyps = 1 + (trial * 3) % 11, frames = 5 + trial % 20;
    for (int f = 0; f < frames; ++f) {
      std::vector<int> objs, hyps;
      for (int o = 0; o < num_objs; ++o)
        if (u(rng) < 0.7) objs.push_back(o);
      for (int h = 0; h < num_hyps; ++h)
        if (u(rng) < 0.5) hyps.push_back(100 + h);
      Eigen::MatrixXd d(Eigen::Index(objs.size()), Eigen::Index(hyps.size()));
      for (Eigen::Index i = 0; i < d.rows(); ++i)
        for (Eigen::Index j = 0; j < d.cols(); ++j) d(i, j) = u(rng) < 0.4 ? u(rng) : kNan;
      acc.update(objs, hyps, d, f);
    }
    const MotMetrics m = computeMetrics(acc);
    const auto py = pyIdentityCounts(acc);
    EXPECT_EQ(m.idtp, py[0]) << "trial " << trial;
    EXPECT_EQ(m.idfp, py[1]) << "trial " << trial;
    EXPECT_EQ(m.idfn, py[2]) << "trial " << trial;
    // Event bookkeeping: every object / hypothesis instance is exactly one event.
    EXPECT_EQ(m.objects, m.matches + m.idsw + m.fn);
    EXPECT_EQ(m.predictions, m.matches + m.idsw + m.fp);
    EXPECT_EQ(m.mt + m.pt + m.ml, m.unique_objects);
    EXPECT_LE(m.idtp, m.detections + m.fn);
  }
}

// The MOTChallenge devkit (TrackEval's CLEAR) counts a trajectory as mostly tracked only above 80 %
// (tracked_ratio > 0.8) and as partially tracked from 20 % (>= 0.2); py-motmetrics takes >= 0.8 as
// mostly tracked. The two agree everywhere but at exactly 80 %.
TEST(MotMetrics, TheDevkitCountsExactlyEightyPercentAsPartlyTracked) {
  const std::map<int, std::string> schedule = {
      {1, "TTTTTMTTTT"},  // 0.9: MT for both
      {5, "TMMMM....."},  // 0.2: PT for both
      {6, "TTTTM....."},  // 0.8: MT for py-motmetrics, PT for the devkit
      {7, "TTTTTTTTMM"},  // 0.8 again
      {8, "MMMMMMMMMT"},  // 0.1: ML for both
  };
  const MotAccumulator acc = accumulateSchedule(schedule);
  const MotMetrics motmetrics = computeMetrics(acc, TrackedRatioRule::Motmetrics);
  EXPECT_EQ(motmetrics.mt, 3u);
  EXPECT_EQ(motmetrics.pt, 1u);
  EXPECT_EQ(motmetrics.ml, 1u);
  const MotMetrics devkit = computeMetrics(acc, TrackedRatioRule::Devkit);
  EXPECT_EQ(devkit.mt, 1u);
  EXPECT_EQ(devkit.pt, 3u);
  EXPECT_EQ(devkit.ml, 1u);
  // Everything else is the same.
  EXPECT_EQ(devkit.fn, motmetrics.fn);
  EXPECT_EQ(devkit.frag, motmetrics.frag);
  EXPECT_EQ(computeMetrics(acc).mt, motmetrics.mt);  // py-motmetrics' rule is the default
  EXPECT_STREQ(toString(TrackedRatioRule::Devkit), "devkit");
}
