// Online detection: score smoothing over windows (action.smooth_windows) and the online options.
#include <gtest/gtest.h>

#include <cmath>

#include "rgbd_people/action/online.h"
#include "rgbd_people/action/skeleton_descriptor.h"
#include "rgbd_people/core/error.h"

namespace rgbd_people::action {
namespace {

/// Stand-in classifier: the class is column 0 of the window's centre frame (-1 -> the last class),
/// per-class scores one-hot with column 1 as the score.
class OneHotClassifier : public ClipClassifier {
 public:
  explicit OneHotClassifier(int classes) : classes_(classes) {}
  int predict(const ClipFeatures& clip, double* score, std::vector<double>* scores) const override {
    const int c = clip.frames.rows / 2;
    const int v = int(std::lround(clip.frames.at<float>(c, 0)));
    const int label = v < 0 ? classes_ - 1 : v;
    const double s = clip.frames.at<float>(c, 1);
    if (score) *score = s;
    if (scores) {
      scores->assign(std::size_t(classes_), 0.0);
      (*scores)[std::size_t(label)] = s;
    }
    return label;
  }
  int classes() const override { return classes_; }

 private:
  int classes_;
};

/// 10 Hz frames: `label` for `seconds` per piece.
std::vector<DetectedAction> run(const ActionOptions& o, const std::vector<std::pair<int, double>>& pieces,
                                std::vector<WindowDecision>* decisions = nullptr) {
  auto c = std::make_shared<OneHotClassifier>(3);
  OnlineActionDetector d(c, o, 2);
  std::vector<DetectedAction> all;
  std::int64_t frame = 0;
  for (const auto& [label, seconds] : pieces)
    for (int i = 0; i < int(std::lround(seconds * 10)); ++i, ++frame) {
      cv::Mat row = (cv::Mat_<float>(1, 2) << float(label), 0.9f);
      for (const DetectedAction& s : d.push(row, double(frame) / 10, frame)) all.push_back(s);
    }
  if (decisions) *decisions = d.decisions();
  for (const DetectedAction& s : d.flush()) all.push_back(s);
  return all;
}

ActionOptions options(int smooth) {
  ActionOptions o;
  o.window_s = 1.0;
  o.window_step_s = 0.1;
  o.min_score = 0.5;
  o.min_segment_s = 0.0;  // no absorption: only the smoothing can remove the blip
  o.smooth_windows = smooth;
  return o;
}

TEST(OnlineSmoothing, AveragedScoresRemoveAShortWrongRun) {
  const std::vector<std::pair<int, double>> blip = {{0, 3}, {1, 0.3}, {0, 3}};
  // Without smoothing the 0.3 s of class 1 is a segment of its own.
  const std::vector<DetectedAction> plain = run(options(1), blip);
  ASSERT_EQ(plain.size(), 3u);
  EXPECT_EQ(plain[1].label, 1);
  // Averaged over 9 windows (0.9 s) class 1 never wins: one segment over the whole stream.
  std::vector<WindowDecision> dec;
  const std::vector<DetectedAction> smooth = run(options(9), blip, &dec);
  ASSERT_EQ(smooth.size(), 1u);
  EXPECT_EQ(smooth[0].label, 0);
  EXPECT_EQ(smooth[0].start_frame, 0);
  EXPECT_EQ(smooth[0].end_frame, 62);
  // Inside the blip the averaged score of class 0 is 6/9 of 0.9.
  double lowest = 1;
  for (const WindowDecision& d : dec) lowest = std::min(lowest, d.score);
  EXPECT_NEAR(lowest, 0.9 * 6 / 9, 1e-6);
  for (std::size_t i = 1; i < dec.size(); ++i) EXPECT_GT(dec[i].centre, dec[i - 1].centre);
}

TEST(OnlineSmoothing, LongActionsKeepTheirBoundaries) {
  // Two 3 s actions: smoothing over 5 windows moves the boundary by less than a window step.
  const std::vector<DetectedAction> s = run(options(5), {{0, 3}, {1, 3}});
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].label, 0);
  EXPECT_EQ(s[1].label, 1);
  EXPECT_NEAR(double(s[0].end_frame), 29.0, 1.5);
  EXPECT_EQ(s[0].end_frame + 1, s[1].start_frame);
}

TEST(OnlineSmoothing, OptionsAreChecked) {
  ActionOptions o = options(0);
  EXPECT_THROW(o.validate(), Error);
  o.smooth_windows = 1;
  o.train_step_s = 0;
  EXPECT_THROW(o.validate(), Error);
  o.train_step_s = 0.5;
  o.body_classifier = static_cast<ActionClassifier>(99);
  EXPECT_THROW(o.validate(), Error);
}

TEST(SkeletonMethodOptions, ClipLevelMethodsUseTheBodySettings) {
  ActionOptions base;
  base.classifier = ActionClassifier::NearestNeighbour;
  base.pca_variance = 0.99;
  base.frames = 30;
  base.body_classifier = ActionClassifier::Svm;
  base.body_pca_variance = 0.0;
  const ActionOptions body = skeletonMethodOptions(base, "body");
  EXPECT_EQ(body.classifier, ActionClassifier::Svm);
  EXPECT_EQ(body.pca_variance, 0.0);
  EXPECT_EQ(body.frames, 1);
  EXPECT_TRUE(body.zscore);
  EXPECT_EQ(body.method, "body");
  const ActionOptions dp = skeletonMethodOptions(base, "dP");
  EXPECT_EQ(dp.classifier, ActionClassifier::NearestNeighbour);
  EXPECT_EQ(dp.pca_variance, 0.99);
  EXPECT_EQ(dp.frames, 30);
  EXPECT_TRUE(dp.zscore);
}

}  // namespace
}  // namespace rgbd_people::action
