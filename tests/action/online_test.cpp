// Online action detection: segments from a synthetic stream with a real clip classifier, short-segment
// absorption, flush / gaps, bad input, and the UTKinect label-file streams on the real data.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <set>

#include "rgbd_people/action/online.h"
#include "rgbd_people/action/skeleton_descriptor.h"
#include "rgbd_people/pipeline/action_datasets.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/eval/action_eval.h"
#include "rgbd_people/io/skeleton_io.h"
#include "support/test_support.h"

namespace rgbd_people::action {
namespace {

constexpr double kRate = 30.0;
constexpr int kWidth = 4;

/// A piece of a synthetic stream: `seconds` of class `label` (-1 = no action).
struct Piece {
  int label;
  double seconds;
};

/// Per-frame descriptors: class k = 1 in column k, no action = all 0, plus small noise.
ActionStream makeStream(const std::vector<Piece>& pieces, unsigned seed, int subject) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0.f, 0.05f);
  ActionStream s;
  s.name = "synthetic " + std::to_string(seed);
  s.subject = subject;
  std::int64_t frame = 0;
  for (const Piece& p : pieces) {
    const int n = int(std::lround(p.seconds * kRate));
    const std::int64_t first = frame;
    for (int i = 0; i < n; ++i, ++frame) {
      cv::Mat row(1, kWidth, CV_32F);
      for (int c = 0; c < kWidth; ++c) row.at<float>(0, c) = (c == p.label ? 1.f : 0.f) + noise(rng);
      s.frames.push_back(row);
      s.stamps.push_back(double(frame) / kRate);
      s.frame_numbers.push_back(frame);
    }
    if (p.label >= 0) s.truth.push_back({p.label, first, frame - 1});
  }
  return s;
}

ActionOptions testOptions() {
  ActionOptions o;
  o.frames = 10;
  o.pca_variance = 0;
  o.classifier = ActionClassifier::NearestNeighbour;
  o.min_score = 0;
  o.window_s = 1.0;
  o.window_step_s = 0.25;
  o.min_segment_s = 0.5;
  o.smooth_windows = 1;  // the segment logic alone (smoothing: online_smooth_test.cpp)
  return o;
}

constexpr int kNoAction = 3;  // classes 0..2 are actions, 3 = no action

std::shared_ptr<const ClipClassifier> trainSynthetic(const ActionOptions& o) {
  const ActionStream train = makeStream(
      {{-1, 2}, {0, 3}, {-1, 1.5}, {1, 3}, {2, 3}, {-1, 2}, {2, 2}, {0, 2}, {1, 2}, {-1, 1}}, 1, 1);
  const std::vector<ClipFeatures> clips = windowTrainingClips(train, o, kNoAction, 0.25);
  return trainClipClassifier(clips, 4, o);
}

TEST(OnlineAction, SyntheticStreamGivesTheSegmentsWithinAWindowStep) {
  const ActionOptions o = testOptions();
  auto classifier = trainSynthetic(o);
  const ActionStream test = makeStream({{-1, 3}, {0, 4}, {-1, 2}, {1, 3}, {2, 4}, {-1, 3}}, 7, 2);
  const std::vector<DetectedAction> got =
      detectActions(classifier, o, kNoAction, test.frames, test.stamps, test.frame_numbers);
  ASSERT_EQ(got.size(), 3u);
  const int labels[3] = {0, 1, 2};
  const double starts[3] = {3, 9, 12}, ends[3] = {7, 12, 16};
  for (int k = 0; k < 3; ++k) {
    SCOPED_TRACE(k);
    EXPECT_EQ(got[std::size_t(k)].label, labels[k]);
    EXPECT_NEAR(got[std::size_t(k)].start, starts[k], o.window_step_s);
    EXPECT_NEAR(got[std::size_t(k)].end, ends[k], o.window_step_s);
    EXPECT_NEAR(double(got[std::size_t(k)].start_frame), starts[k] * kRate, o.window_step_s * kRate);
    EXPECT_NEAR(double(got[std::size_t(k)].end_frame), ends[k] * kRate - 1, o.window_step_s * kRate);
    EXPECT_GT(got[std::size_t(k)].windows, 4);
    EXPECT_GT(got[std::size_t(k)].score, 0.0);
    EXPECT_LE(got[std::size_t(k)].score, 1.0);
  }
  // Segments do not overlap and come in time order.
  EXPECT_LT(got[0].end_frame, got[1].start_frame);
  EXPECT_EQ(got[1].end_frame + 1, got[2].start_frame);
}

TEST(OnlineAction, MinScoreTurnsWeakWindowsIntoNoAction) {
  ActionOptions o = testOptions();
  auto classifier = trainSynthetic(o);
  const ActionStream test = makeStream({{-1, 2}, {0, 3}, {-1, 2}}, 9, 2);
  EXPECT_EQ(detectActions(classifier, o, kNoAction, test.frames, test.stamps, test.frame_numbers).size(), 1u);
  o.min_score = 1.0;  // no window scores 1
  EXPECT_TRUE(detectActions(classifier, o, kNoAction, test.frames, test.stamps, test.frame_numbers).empty());
}

/// A stand-in classifier for the segment logic: the class is column 0 of the window's centre frame
/// (-1 -> class `none`), the score is column 1 there.
class CentreFrameClassifier : public ClipClassifier {
 public:
  explicit CentreFrameClassifier(int classes) : classes_(classes) {}
  int predict(const ClipFeatures& clip, double* score, std::vector<double>*) const override {
    const int c = clip.frames.rows / 2;
    if (score) *score = clip.frames.at<float>(c, 1);
    const int label = int(std::lround(clip.frames.at<float>(c, 0)));
    return label < 0 ? classes_ - 1 : label;
  }
  int classes() const override { return classes_; }

 private:
  int classes_;
};

/// Frames at 10 Hz with the given labels per piece (score 0.9).
struct Fed {
  std::vector<DetectedAction> online;   ///< emitted by push, with the stamp they came out at
  std::vector<double> emitted_at;
  std::vector<DetectedAction> flushed;
};
Fed feed(OnlineActionDetector& d, const std::vector<Piece>& pieces, double score = 0.9) {
  Fed f;
  std::int64_t frame = 0;
  for (const Piece& p : pieces)
    for (int i = 0; i < int(std::lround(p.seconds * 10)); ++i, ++frame) {
      cv::Mat row = (cv::Mat_<float>(1, 2) << float(p.label), float(score));
      for (const DetectedAction& s : d.push(row, double(frame) / 10, frame)) {
        f.online.push_back(s);
        f.emitted_at.push_back(double(frame) / 10);
      }
    }
  f.flushed = d.flush();
  return f;
}

ActionOptions stubOptions(double min_segment) {
  ActionOptions o;
  o.window_s = 1.0;
  o.window_step_s = 0.1;
  o.min_score = 0.5;
  o.min_segment_s = min_segment;
  o.smooth_windows = 1;
  return o;
}

TEST(OnlineAction, ShortSegmentBetweenEqualNeighboursIsMerged) {
  auto c = std::make_shared<CentreFrameClassifier>(3);
  {
    OnlineActionDetector d(c, stubOptions(0.5), 2);
    const Fed f = feed(d, {{0, 3}, {1, 0.3}, {0, 3}});
    std::vector<DetectedAction> all = f.online;
    all.insert(all.end(), f.flushed.begin(), f.flushed.end());
    ASSERT_EQ(all.size(), 1u);
    EXPECT_EQ(all[0].label, 0);
    EXPECT_EQ(all[0].start_frame, 0);
    EXPECT_EQ(all[0].end_frame, 62);
  }
  {  // without the minimum the short piece stays
    OnlineActionDetector d(c, stubOptions(0.0), 2);
    const Fed f = feed(d, {{0, 3}, {1, 0.3}, {0, 3}});
    std::vector<DetectedAction> all = f.online;
    all.insert(all.end(), f.flushed.begin(), f.flushed.end());
    ASSERT_EQ(all.size(), 3u);
    EXPECT_EQ(all[1].label, 1);
    EXPECT_NEAR(double(all[1].end_frame - all[1].start_frame + 1), 3.0, 1.0);
  }
}

TEST(OnlineAction, ShortSegmentBetweenDifferentNeighboursIsSplit) {
  auto c = std::make_shared<CentreFrameClassifier>(3);
  OnlineActionDetector d(c, stubOptions(0.5), 2);
  const Fed f = feed(d, {{0, 3}, {-1, 0.3}, {1, 3}});
  std::vector<DetectedAction> all = f.online;
  all.insert(all.end(), f.flushed.begin(), f.flushed.end());
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].label, 0);
  EXPECT_EQ(all[1].label, 1);
  EXPECT_EQ(all[0].start_frame, 0);
  EXPECT_EQ(all[0].end_frame + 1, all[1].start_frame);  // the no-action piece split between them
  EXPECT_NEAR(double(all[0].end_frame), 31.0, 1.0);     // half-way through frames 30..32
  EXPECT_EQ(all[1].end_frame, 62);
}

TEST(OnlineAction, SegmentsAreEmittedOnlineAndTheLastByFlush) {
  auto c = std::make_shared<CentreFrameClassifier>(3);
  OnlineActionDetector d(c, stubOptions(0.5), 2);
  const Fed f = feed(d, {{-1, 2}, {0, 3}, {-1, 3}, {1, 3}});
  ASSERT_EQ(f.online.size(), 1u);
  EXPECT_EQ(f.online[0].label, 0);
  EXPECT_NEAR(double(f.online[0].start_frame), 20, 1);
  EXPECT_NEAR(double(f.online[0].end_frame), 49, 1);
  // Out after half a window (the centre delay) plus min_segment_s of no action, well before the end.
  EXPECT_LE(f.emitted_at[0], 5.0 + 0.5 + 0.5 + 0.2);
  ASSERT_EQ(f.flushed.size(), 1u);
  EXPECT_EQ(f.flushed[0].label, 1);
  EXPECT_EQ(f.flushed[0].end_frame, 109);
  EXPECT_NEAR(f.flushed[0].score, 0.9, 1e-6);
  // After flush the detector takes a new stream (stamps may restart).
  EXPECT_TRUE(d.flush().empty());
  const Fed again = feed(d, {{1, 2}});
  ASSERT_EQ(again.flushed.size(), 1u);
  EXPECT_EQ(again.flushed[0].start_frame, 0);
}

TEST(OnlineAction, AGapLongerThanTheWindowClosesTheStream) {
  auto c = std::make_shared<CentreFrameClassifier>(3);
  OnlineActionDetector d(c, stubOptions(0.5), 2);
  for (int i = 0; i < 20; ++i) EXPECT_TRUE(d.push((cv::Mat_<float>(1, 2) << 0.f, 0.9f), i * 0.1, i).empty());
  const std::vector<DetectedAction> out = d.push((cv::Mat_<float>(1, 2) << 1.f, 0.9f), 10.0, 100);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].label, 0);
  EXPECT_EQ(out[0].start_frame, 0);
  EXPECT_EQ(out[0].end_frame, 19);
  const std::vector<DetectedAction> last = d.flush();
  ASSERT_EQ(last.size(), 1u);
  EXPECT_EQ(last[0].start_frame, 100);
  EXPECT_EQ(last[0].end_frame, 100);
}

TEST(OnlineAction, LowScoresAndTheNoActionClassEmitNothing) {
  auto c = std::make_shared<CentreFrameClassifier>(3);
  OnlineActionDetector low(c, stubOptions(0.5), 2);
  const Fed f = feed(low, {{0, 3}}, 0.2);
  EXPECT_TRUE(f.online.empty());
  EXPECT_TRUE(f.flushed.empty());
  ASSERT_FALSE(low.decisions().empty());
  EXPECT_EQ(low.decisions().front().predicted, 0);
  EXPECT_EQ(low.decisions().front().label, -1);
  OnlineActionDetector none(c, stubOptions(0.5), 2);
  EXPECT_TRUE(feed(none, {{-1, 3}}).flushed.empty());
}

TEST(OnlineAction, BadInputThrows) {
  auto c = std::make_shared<CentreFrameClassifier>(3);
  EXPECT_THROW(OnlineActionDetector(nullptr, stubOptions(0.5)), Error);
  EXPECT_THROW(OnlineActionDetector(c, stubOptions(0.5), 3), Error);
  ActionOptions bad = stubOptions(0.5);
  bad.window_s = 0;
  EXPECT_THROW(OnlineActionDetector(c, bad), Error);
  OnlineActionDetector d(c, stubOptions(0.5), 2);
  d.push((cv::Mat_<float>(1, 2) << 0.f, 0.9f), 1.0, 0);
  EXPECT_THROW(d.push((cv::Mat_<float>(1, 3) << 0.f, 0.9f, 0.f), 1.1, 1), Error);        // width
  EXPECT_THROW(d.push((cv::Mat_<float>(1, 2) << NAN, 0.9f), 1.1, 1), Error);             // NaN
  EXPECT_THROW(d.push((cv::Mat_<float>(1, 2) << 0.f, 0.9f), 1.0, 1), Error);             // stamp repeats
  EXPECT_THROW(d.push((cv::Mat_<double>(1, 2) << 0.0, 0.9), 1.1, 1), Error);             // type
  EXPECT_THROW(d.push((cv::Mat_<float>(1, 2) << 0.f, 0.9f), std::nan(""), 1), Error);    // stamp
  try {
    d.push((cv::Mat_<float>(1, 2) << 0.f, 0.9f), 0.5, 7);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("frame 7"), std::string::npos) << e.what();
  }
}

TEST(OnlineAction, TrainingWindowsTakeTheCentreLabel) {
  ActionOptions o = testOptions();
  const ActionStream s = makeStream({{-1, 2}, {0, 2}, {-1, 2}}, 3, 5);
  const std::vector<ClipFeatures> with_none = windowTrainingClips(s, o, kNoAction, 0.5);
  const std::vector<ClipFeatures> without = windowTrainingClips(s, o, -1, 0.5);
  // Windows end at 1.0, 1.5, ..., 5.5 s (10 windows); centres 0.5 .. 5.0 s.
  ASSERT_EQ(with_none.size(), 10u);
  std::vector<int> labels;
  for (const ClipFeatures& c : with_none) {
    labels.push_back(c.label);
    EXPECT_EQ(c.subject, 5);
    EXPECT_EQ(c.frames.rows, int(c.stamps.size()));
    EXPECT_EQ(c.frames.rows, 31);
  }
  // Centre at exactly 2.0 / 4.0 s is the first frame of the next piece.
  EXPECT_EQ(labels, (std::vector<int>{3, 3, 3, 0, 0, 0, 0, 3, 3, 3}));
  EXPECT_EQ(without.size(), 4u);
  ActionStream broken = s;
  broken.stamps.pop_back();
  EXPECT_THROW(windowTrainingClips(broken, o, kNoAction, 0.5), Error);
}

/// A simple describer for the real-data test: joint positions relative to the hip centre.
cv::Mat relativeJoints(const std::vector<Skeleton>& skeletons) {
  cv::Mat out(int(skeletons.size()), 60, CV_32F);
  for (std::size_t i = 0; i < skeletons.size(); ++i)
    for (std::size_t j = 0; j < 20; ++j)
      for (int k = 0; k < 3; ++k)
        out.at<float>(int(i), int(j * 3) + k) = float(skeletons[i][j].position[k] - skeletons[i][0].position[k]);
  return out;
}

TEST(OnlineAction, UtkinectStreamsFollowTheLabelFile) {
  RGBDP_REQUIRE_SHARED("utkinect-action3d/actionLabel.txt");
  const std::string dir = test::sharedData("utkinect-action3d");
  const std::vector<ActionStream> streams = utkinectStreams(readUtkinectDataset(dir), relativeJoints);
  ASSERT_EQ(streams.size(), 20u);
  std::set<int> subjects;
  for (const ActionStream& s : streams) subjects.insert(s.subject);
  EXPECT_EQ(subjects.size(), 10u);
  const ActionStream& s = streams.front();  // s01_e01
  EXPECT_EQ(s.name, "s01_e01");
  EXPECT_EQ(s.subject, 1);
  ASSERT_EQ(s.truth.size(), 10u);
  EXPECT_EQ(s.truth[0].label, 0);  // walk: 252 390
  EXPECT_EQ(s.truth[0].start, 252);
  EXPECT_EQ(s.truth[0].end, 390);
  EXPECT_EQ(s.frames.rows, 545);  // unique frame numbers of s01_e01
  const std::vector<int> labels = streamFrameLabels(s);
  std::size_t walk = 0, none = 0, push = 0, pull = 0;
  for (std::size_t k = 0; k < labels.size(); ++k) {
    const std::int64_t f = s.frame_numbers[k];
    walk += labels[k] == 0;
    none += labels[k] == -1;
    if (f >= 252 && f <= 390) {
      EXPECT_EQ(labels[k], 0) << f;
    }
    if (f < 252 || (f > 390 && f < 572)) {
      EXPECT_EQ(labels[k], -1) << f;
    }
    if (f == 1686) {
      EXPECT_EQ(labels[k], 6) << "push (1686..1748) starts after pull (1640..1686) and wins";
    }
    push += labels[k] == 6;
    pull += labels[k] == 7;
  }
  std::size_t expected_walk = 0;
  for (std::int64_t f : s.frame_numbers) expected_walk += f >= 252 && f <= 390;
  EXPECT_EQ(walk, expected_walk);
  EXPECT_GT(walk, 40u);  // 44 skeleton frames in 252..390
  EXPECT_GT(none, 100u);
  EXPECT_GT(push, 0u);
  EXPECT_GT(pull, 0u);
  // The carry of the label file's NaN entry is absent from its sequence; every other has 10 actions.
  std::size_t with_nine = 0;
  for (const ActionStream& q : streams) with_nine += q.truth.size() == 9;
  EXPECT_EQ(with_nine, 1u);
  // Training windows of one sequence: every action class and the no-action class appear.
  ActionOptions o;
  const std::vector<ClipFeatures> clips = windowTrainingClips(s, o, 10, 0.5);
  std::set<int> classes;
  for (const ClipFeatures& c : clips) classes.insert(c.label);
  EXPECT_TRUE(classes.count(10));
  EXPECT_TRUE(classes.count(0));
  EXPECT_GE(classes.size(), 8u);
}

}  // namespace
}  // namespace rgbd_people::action

namespace rgbd_people::action {
namespace {

// Measurement (not part of the suite: minutes): leave-one-person-out online detection on UTKinect.
// Run: test_action --gtest_also_run_disabled_tests --gtest_filter='*DISABLED_UtkinectLeaveOnePersonOut*'
// Environment RGBDP_ONLINE_METHOD (joints | dP | dTOT | body), RGBDP_ONLINE_MIN_SCORE.
TEST(OnlineAction, DISABLED_UtkinectLeaveOnePersonOut) {
  RGBDP_REQUIRE_SHARED("utkinect-action3d/actionLabel.txt");
  const char* env_method = std::getenv("RGBDP_ONLINE_METHOD");
  const std::string method = env_method ? env_method : "joints";
  ActionOptions o;
  o.frames = 15;
  o.pca_variance = 0;
  o.zscore = true;
  if (const char* m = std::getenv("RGBDP_ONLINE_MIN_SCORE")) o.min_score = std::atof(m);
  SkeletonDescriber describe;
  ClassifierTrainer trainer;
  if (method == "joints") {
    describe = [&](const std::vector<Skeleton>& s) { return relativeJointDescriptors(s, o.standard_height); };
  } else if (method == "body") {
    describe = rawJointRows;
    trainer = [&](const std::vector<ClipFeatures>& c, int k) { return trainSkeletonWindowClassifier(c, k, method, o); };
  } else {
    describe = [&](const std::vector<Skeleton>& s) { return skeletonClipFeatures(s, method, o, "s").frames; };
  }
  const std::vector<ActionStream> streams =
      utkinectStreams(readUtkinectDataset(test::sharedData("utkinect-action3d")), describe);
  const auto det = detectLeaveOnePersonOut(streams, 11, 10, o, 0.5, {}, trainer);
  eval::ActionDetectionAccumulator acc(10);
  for (const StreamDetections& d : det) {
    const ActionStream& s = streams[d.stream];
    std::vector<eval::LabelledInterval> truth, found;
    for (const StreamInterval& t : s.truth) truth.push_back({t.label, t.start, t.end});
    for (const DetectedAction& x : d.detected) found.push_back({x.label, x.start_frame, x.end_frame});
    acc.add(s.frame_numbers, truth, found, s.name);
  }
  const eval::ActionDetectionScores sc = acc.scores();
  std::printf("method %s min_score %.2f: frame accuracy %.1f %%, segments P %.1f R %.1f F1 %.1f (%zu/%zu/%zu)\n",
              method.c_str(), o.min_score, 100 * sc.frame_accuracy, 100 * sc.precision, 100 * sc.recall,
              100 * sc.f1, sc.truths, sc.detections, sc.matched);
}

}  // namespace
}  // namespace rgbd_people::action
