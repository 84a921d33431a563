// Online action detection scores on hand-made segments: exact frame accuracy, precision, recall, F1.
#include <gtest/gtest.h>

#include <numeric>

#include "rgbd_people/core/error.h"
#include "rgbd_people/eval/action_eval.h"

namespace rgbd_people::eval {
namespace {

std::vector<std::int64_t> range(std::int64_t a, std::int64_t b) {
  std::vector<std::int64_t> v(std::size_t(b - a + 1));
  std::iota(v.begin(), v.end(), a);
  return v;
}

TEST(ActionEval, TemporalIoUCountsFrameNumbers) {
  EXPECT_DOUBLE_EQ(temporalIoU({0, 0, 9}, {0, 5, 14}), 5.0 / 15.0);
  EXPECT_DOUBLE_EQ(temporalIoU({0, 0, 9}, {1, 0, 9}), 1.0);  // labels are not looked at
  EXPECT_DOUBLE_EQ(temporalIoU({0, 0, 9}, {0, 10, 19}), 0.0);
  EXPECT_DOUBLE_EQ(temporalIoU({0, 3, 3}, {0, 3, 3}), 1.0);
  EXPECT_DOUBLE_EQ(temporalIoU({0, 12, 31}, {0, 10, 29}), 18.0 / 22.0);
}

TEST(ActionEval, HandMadeSegmentsGiveExactScores) {
  const std::vector<LabelledInterval> truth = {{0, 10, 29}, {1, 40, 59}, {0, 70, 89}};
  const std::vector<LabelledInterval> detected = {{0, 12, 31}, {1, 40, 44}, {2, 50, 59}, {0, 75, 95}, {1, 96, 99}};
  const ActionDetectionScores s = scoreActionDetection(range(0, 99), truth, detected, 3);
  EXPECT_EQ(s.frames, 100u);
  EXPECT_EQ(s.correct_frames, 66u);
  EXPECT_DOUBLE_EQ(s.frame_accuracy, 0.66);
  EXPECT_EQ(s.no_action_frames, 40u);
  EXPECT_EQ(s.no_action_correct, 28u);
  EXPECT_EQ(s.truths, 3u);
  EXPECT_EQ(s.detections, 5u);
  EXPECT_EQ(s.matched, 2u);
  EXPECT_DOUBLE_EQ(s.precision, 0.4);
  EXPECT_DOUBLE_EQ(s.recall, 2.0 / 3.0);
  EXPECT_NEAR(s.f1, 0.5, 1e-12);
  ASSERT_EQ(s.per_class.size(), 3u);
  EXPECT_EQ(s.per_class[0].matched, 2u);
  EXPECT_DOUBLE_EQ(s.per_class[0].f1, 1.0);
  EXPECT_EQ(s.per_class[0].truth_frames, 40u);
  EXPECT_EQ(s.per_class[0].correct_frames, 33u);
  EXPECT_EQ(s.per_class[1].truths, 1u);
  EXPECT_EQ(s.per_class[1].detections, 2u);
  EXPECT_EQ(s.per_class[1].matched, 0u);  // [40, 44] has IoU 0.25 with [40, 59]
  EXPECT_DOUBLE_EQ(s.per_class[1].f1, 0.0);
  EXPECT_EQ(s.per_class[1].truth_frames, 20u);
  EXPECT_EQ(s.per_class[1].correct_frames, 5u);
  EXPECT_EQ(s.per_class[2].truths, 0u);
  EXPECT_EQ(s.per_class[2].detections, 1u);
  EXPECT_DOUBLE_EQ(s.per_class[2].precision, 0.0);
  EXPECT_NEAR(s.macro_f1, 1.0 / 3.0, 1e-12);
}

TEST(ActionEval, OnlyTheStreamsFramesAreCounted) {
  // Every other frame number exists (UTKinect-like sparse numbering): frame counts halve, IoU does not change.
  std::vector<std::int64_t> even;
  for (std::int64_t f = 0; f < 100; f += 2) even.push_back(f);
  const ActionDetectionScores s = scoreActionDetection(even, {{0, 10, 29}}, {{0, 12, 31}}, 1);
  EXPECT_EQ(s.frames, 50u);
  EXPECT_EQ(s.correct_frames, 48u);  // 10 (truth A, detected none) and 30 (truth none, detected A)
  EXPECT_EQ(s.matched, 1u);
}

TEST(ActionEval, MatchingIsOneToOneByDecreasingIoU) {
  // Two detections of one truth: one match, one false positive.
  ActionDetectionScores s = scoreActionDetection(range(0, 20), {{0, 0, 9}}, {{0, 0, 9}, {0, 0, 8}}, 1);
  EXPECT_EQ(s.matched, 1u);
  EXPECT_DOUBLE_EQ(s.precision, 0.5);
  EXPECT_DOUBLE_EQ(s.recall, 1.0);
  // D1 = [3, 12] overlaps T1 = [0, 9] (IoU 7/13) and T2 = [5, 14] (8/12): it takes T2, leaving T1 to D2.
  s = scoreActionDetection(range(0, 20), {{0, 0, 9}, {0, 5, 14}}, {{0, 3, 12}, {0, 0, 7}}, 1);
  EXPECT_EQ(s.matched, 2u);
  // The other label never matches.
  s = scoreActionDetection(range(0, 20), {{0, 0, 9}}, {{1, 0, 9}}, 2);
  EXPECT_EQ(s.matched, 0u);
  EXPECT_DOUBLE_EQ(s.f1, 0.0);
  // A stricter threshold.
  s = scoreActionDetection(range(0, 20), {{0, 0, 9}}, {{0, 0, 6}}, 1, 0.75);
  EXPECT_EQ(s.matched, 0u);
  s = scoreActionDetection(range(0, 20), {{0, 0, 9}}, {{0, 0, 6}}, 1, 0.5);
  EXPECT_EQ(s.matched, 1u);
}

TEST(ActionEval, AccumulatorPoolsStreams) {
  ActionDetectionAccumulator acc(2);
  acc.add(range(0, 9), {{0, 0, 9}}, {{0, 0, 9}}, "a");
  acc.add(range(0, 9), {{1, 0, 4}}, {}, "b");
  const ActionDetectionScores s = acc.scores();
  EXPECT_EQ(s.frames, 20u);
  EXPECT_EQ(s.correct_frames, 15u);
  EXPECT_EQ(s.matched, 1u);
  EXPECT_EQ(s.truths, 2u);
  EXPECT_DOUBLE_EQ(s.precision, 1.0);
  EXPECT_DOUBLE_EQ(s.recall, 0.5);
  EXPECT_DOUBLE_EQ(s.macro_f1, 0.5);  // class 0: F1 1, class 1: F1 0
}

TEST(ActionEval, LaterStartingIntervalsWinOverlappingFrames) {
  const std::vector<int> l = frameLabels({4, 5, 6, 7}, {{1, 5, 9}, {0, 0, 5}});
  EXPECT_EQ(l, (std::vector<int>{0, 1, 1, 1}));
}

TEST(ActionEval, BadInputThrows) {
  EXPECT_THROW(ActionDetectionAccumulator(0), Error);
  EXPECT_THROW(ActionDetectionAccumulator(2, 0.0), Error);
  EXPECT_THROW(ActionDetectionAccumulator(2, 1.5), Error);
  ActionDetectionAccumulator acc(2);
  EXPECT_THROW(acc.add(range(0, 9), {{2, 0, 3}}, {}, "s"), Error);
  EXPECT_THROW(acc.add(range(0, 9), {}, {{-1, 0, 3}}, "s"), Error);
  try {
    acc.add(range(0, 9), {{0, 5, 3}}, {}, "seq7");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("seq7: ", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace rgbd_people::eval
