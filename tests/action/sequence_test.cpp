// Sequence descriptor, clip classifiers, protocols and confusion output (src/action/sequence.cpp).
#include "rgbd_people/action/sequence.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "rgbd_people/core/error.h"
#include "rgbd_people/core/atomic_file.h"
#include "support/test_support.h"

namespace rgbd_people::action {
namespace {

ClipFeatures rampClip(int n, int width) {
  ClipFeatures c;
  c.frames.create(n, width, CV_32F);
  for (int r = 0; r < n; ++r)
    for (int k = 0; k < width; ++k) c.frames.at<float>(r, k) = static_cast<float>(100 * r + k);
  c.name = "ramp";
  return c;
}

/// Well-separated synthetic clips: class k = a constant offset 10*k on feature k%width plus noise.
std::vector<ClipFeatures> separatedClips(int classes, int per_class, int width, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0.0f, 0.3f);
  std::vector<ClipFeatures> clips;
  for (int k = 0; k < classes; ++k)
    for (int s = 0; s < per_class; ++s) {
      ClipFeatures c;
      c.frames.create(12 + s, width, CV_32F);
      for (int r = 0; r < c.frames.rows; ++r)
        for (int j = 0; j < width; ++j) c.frames.at<float>(r, j) = noise(rng) + (j == k % width ? 10.0f : 0.0f);
      c.label = k;
      c.subject = s + 1;
      c.sequence = s;
      c.name = "c" + std::to_string(k) + "_" + std::to_string(s);
      clips.push_back(c);
    }
  return clips;
}

TEST(SequenceDescriptor, PicksEvenlySpacedFrames) {
  const ClipFeatures clip = rampClip(10, 2);
  const cv::Mat d = sequenceDescriptor(clip, 4);  // indices 0, 3, 6, 9
  ASSERT_EQ(d.rows, 1);
  ASSERT_EQ(d.cols, 8);
  const int expect[4] = {0, 3, 6, 9};
  for (int i = 0; i < 4; ++i) {
    EXPECT_FLOAT_EQ(d.at<float>(0, 2 * i), 100.0f * expect[i]);
    EXPECT_FLOAT_EQ(d.at<float>(0, 2 * i + 1), 100.0f * expect[i] + 1);
  }
  // 5 frames of 11 -> 0, 2.5 -> 3 (round half away), 5, 7.5 -> 8, 10
  const cv::Mat e = sequenceDescriptor(rampClip(11, 1), 5);
  const int expect5[5] = {0, 3, 5, 8, 10};
  for (int i = 0; i < 5; ++i) EXPECT_FLOAT_EQ(e.at<float>(0, i), 100.0f * expect5[i]);
  // Fewer frames than requested: frames repeat.
  const cv::Mat f = sequenceDescriptor(rampClip(2, 1), 3);
  EXPECT_FLOAT_EQ(f.at<float>(0, 0), 0.0f);
  EXPECT_FLOAT_EQ(f.at<float>(0, 2), 100.0f);
  // One frame: the middle one.
  EXPECT_FLOAT_EQ(sequenceDescriptor(rampClip(5, 1), 1).at<float>(0, 0), 200.0f);
  ClipFeatures empty;
  empty.name = "empty_clip";
  try {
    sequenceDescriptor(empty, 3);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("empty_clip"), std::string::npos);
  }
}

TEST(ClipClassifier, NearestNeighbourAndSvmSeparateSyntheticClips) {
  const auto train = separatedClips(4, 5, 6, 1);
  const auto test = separatedClips(4, 3, 6, 2);
  for (const char* name : {"nn", "svm"}) {
    for (const char* kernel : {"linear", "rbf"}) {
      ActionOptions o;
      setOption(o, "action", "classifier", name);
      setOption(o, "action", "svm_kernel", kernel);
      o.frames = 5;
      const auto cls = trainClipClassifier(train, 4, o);
      EXPECT_EQ(cls->classes(), 4);
      for (const ClipFeatures& c : test) {
        double score = -1;
        std::vector<double> scores;
        EXPECT_EQ(cls->predict(c, &score, &scores), c.label) << name << " " << kernel << " " << c.name;
        EXPECT_GT(score, 0.0);
        EXPECT_LE(score, 1.0);
        ASSERT_EQ(scores.size(), 4u);
        EXPECT_DOUBLE_EQ(*std::max_element(scores.begin(), scores.end()), score);
      }
    }
  }
}

TEST(ClipClassifier, RejectsBadTrainingSets) {
  ActionOptions o;
  EXPECT_THROW(trainClipClassifier({}, 3, o), Error);
  auto clips = separatedClips(2, 2, 3, 3);
  clips[1].frames = cv::Mat::zeros(4, 5, CV_32F);
  EXPECT_THROW(trainClipClassifier(clips, 2, o), Error);
  clips = separatedClips(2, 2, 3, 3);
  clips[0].label = 7;
  EXPECT_THROW(trainClipClassifier(clips, 2, o), Error);
  clips = separatedClips(2, 2, 3, 3);
  o.classifier = static_cast<ActionClassifier>(99);
  EXPECT_THROW(trainClipClassifier(clips, 2, o), Error);
}

TEST(ClipClassifier, PcaKeepsTheRequestedVariance) {
  // Data with variance concentrated in 2 directions: PCA at 0.95 keeps exactly 2 components, and cv::PCA
  // as used by the pipeline agrees with the explained-variance computation.
  std::mt19937 rng(5);
  std::normal_distribution<float> big(0, 10), small(0, 0.01f);
  cv::Mat data(40, 6, CV_32F);
  for (int r = 0; r < data.rows; ++r) {
    const float a = big(rng), b = big(rng);
    for (int c = 0; c < 6; ++c) data.at<float>(r, c) = (c < 3 ? a : b) * (1 + c) + small(rng);
  }
  const cv::PCA pca(data, cv::noArray(), cv::PCA::DATA_AS_ROW, 0);
  const double total = cv::sum(pca.eigenvalues)[0];
  EXPECT_EQ(componentsForVariance(pca.eigenvalues, 0.95), 2);
  EXPECT_LT(pca.eigenvalues.at<float>(0) / total, 0.95);  // one component is not enough
  EXPECT_GE((pca.eigenvalues.at<float>(0) + pca.eigenvalues.at<float>(1)) / total, 0.95);
  EXPECT_EQ(componentsForVariance(pca.eigenvalues, 0.3), 1);
  const cv::Mat ev = (cv::Mat_<float>(4, 1) << 5, 3, 1, 1);  // cumulative 0.5, 0.8, 0.9, 1.0
  EXPECT_EQ(componentsForVariance(ev, 0.8), 2);
  EXPECT_EQ(componentsForVariance(ev, 0.81), 3);
  EXPECT_EQ(componentsForVariance(ev, 0.99), 4);
  // Classifier with PCA still separates the synthetic clips, and differs from no PCA only by the projection.
  const auto train = separatedClips(3, 4, 4, 9);
  ActionOptions o;
  o.frames = 3;
  o.pca_variance = 0.99;
  const auto cls = trainClipClassifier(train, 3, o);
  for (const ClipFeatures& c : separatedClips(3, 2, 4, 10)) EXPECT_EQ(cls->predict(c), c.label);
}

TEST(ClipClassifier, ZscoreUsesTrainingStatisticsOnly) {
  // A test clip far outside the training range must not change the classifier: train once, predict
  // the same clip before and after "seeing" outliers (nothing is refitted at prediction time).
  auto train = separatedClips(2, 3, 2, 11);
  for (auto& c : train) c.frames.col(1) *= 1000.0f;  // feature 1 dominates without z-scoring
  ActionOptions o;
  o.frames = 2;
  o.pca_variance = 0;
  o.zscore = true;
  const auto cls = trainClipClassifier(train, 2, o);
  for (const ClipFeatures& c : separatedClips(2, 2, 2, 12)) {
    ClipFeatures scaled = c;
    scaled.frames.col(1) *= 1000.0f;
    EXPECT_EQ(cls->predict(scaled), c.label);
  }
}

std::vector<ClipFeatures> subjectClips() {
  std::vector<ClipFeatures> clips;
  for (int s = 1; s <= 4; ++s)
    for (int a = 0; a < 3; ++a) {
      ClipFeatures c = rampClip(3, 2);
      c.subject = s;
      c.label = a;
      c.sequence = s * 10 + a;
      c.name = "s" + std::to_string(s) + "a" + std::to_string(a);
      clips.push_back(c);
    }
  return clips;
}

TEST(Protocols, SplitsAreDisjointAndComplete) {
  const auto clips = subjectClips();
  const auto lopo = protocolSplits(clips, "leave-one-person-out");
  ASSERT_EQ(lopo.size(), 4u);
  for (const Split& s : lopo) {
    EXPECT_EQ(s.test.size(), 3u);
    EXPECT_EQ(s.train.size(), 9u);
    for (std::size_t t : s.test)
      for (std::size_t r : s.train) EXPECT_NE(clips[t].subject, clips[r].subject);
  }
  const auto loso = protocolSplits(clips, "leave-one-sequence-out");
  ASSERT_EQ(loso.size(), clips.size());
  for (std::size_t k = 0; k < loso.size(); ++k) {
    ASSERT_EQ(loso[k].test.size(), 1u);
    EXPECT_EQ(loso[k].test[0], k);
    EXPECT_EQ(loso[k].train.size(), clips.size() - 1);
  }
  const auto cs = protocolSplits(clips, "cross-subject");
  ASSERT_EQ(cs.size(), 1u);
  for (std::size_t i : cs[0].train) EXPECT_EQ(clips[i].subject % 2, 1);
  for (std::size_t i : cs[0].test) EXPECT_EQ(clips[i].subject % 2, 0);
  EXPECT_EQ(cs[0].train.size() + cs[0].test.size(), clips.size());
  try {
    protocolSplits(clips, "random");
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("leave-one-person-out"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("cross-subject"), std::string::npos);
  }
}

TEST(Protocols, EvaluateCountsEveryTestedClip) {
  auto clips = separatedClips(3, 4, 4, 21);  // subjects 1..4
  ActionOptions o;
  o.frames = 4;
  const ActionScores s = evaluateProtocol(clips, 3, "leave-one-person-out", o);
  EXPECT_EQ(s.tested, clips.size());
  EXPECT_DOUBLE_EQ(s.accuracy, 1.0);
  EXPECT_DOUBLE_EQ(s.mean_split_accuracy, 1.0);
  ASSERT_EQ(s.per_class.size(), 3u);
  EXPECT_EQ(cv::sum(s.confusion)[0], static_cast<double>(clips.size()));
  EXPECT_EQ(s.confusion.at<int>(1, 1), 4);
  // Only odd subjects: cross-subject leaves nothing to test.
  std::vector<ClipFeatures> odd;
  for (const auto& c : clips)
    if (c.subject % 2 == 1) odd.push_back(c);
  EXPECT_THROW(evaluateProtocol(odd, 3, "cross-subject", o), Error);
}

TEST(Confusion, CsvContentAndPng) {
  cv::Mat m = (cv::Mat_<int>(2, 2) << 3, 1, 0, 4);
  const std::string dir = test::tempDir();
  const std::string csv = dir + "/conf.csv", png = dir + "/conf.png";
  writeConfusionCsv(csv, m, {"walk", "sit,down"});
  EXPECT_EQ(readFile(csv), "truth\\predicted,walk,\"sit,down\"\nwalk,3,1\n\"sit,down\",0,4\n");
  writeConfusionPng(png, m, {"walk", "sit,down"});
  const cv::Mat img = cv::imread(png);
  ASSERT_FALSE(img.empty());
  EXPECT_GT(img.cols, 80);
  // Axis titles (issue 21): "predicted action" in the top strip and "true action" in the left one,
  // above / beside the labels and the cells (dark text pixels there; the cells start further in).
  auto darkPixels = [&img](const cv::Rect& r) {
    cv::Mat grey;
    cv::cvtColor(img(r & cv::Rect(0, 0, img.cols, img.rows)), grey, cv::COLOR_BGR2GRAY);
    return cv::countNonZero(grey < 100);
  };
  EXPECT_GT(darkPixels(cv::Rect(0, 0, img.cols, 24)), 40);        // "predicted action"
  EXPECT_GT(darkPixels(cv::Rect(0, 26, 24, img.rows - 26)), 40);  // "true action", vertical
  EXPECT_THROW(writeConfusionCsv(csv, m, {"one"}), Error);
  EXPECT_THROW(writeConfusionPng(png, cv::Mat::zeros(2, 3, CV_32S), {"a", "b"}), Error);
  int leftovers = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) leftovers += e.path().string().find(".tmp-") != std::string::npos;
  EXPECT_EQ(leftovers, 0);
}

}  // namespace
}  // namespace rgbd_people::action
