// Body-part forest: features, training determinism and accuracy on hand-made crops, model file.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <string>

#include "rgbd_people/core/error.h"
#include "rgbd_people/pose/forest.h"
#include "support/test_support.h"

namespace rgbd_people::pose {
namespace {

PersonCrop blankCrop(int w, int h, float background = 10.0f) {
  PersonCrop c;
  c.depth = cv::Mat(h, w, CV_32FC1, cv::Scalar(background));
  c.mask = cv::Mat(h, w, CV_8UC1, cv::Scalar(0));
  c.intrinsics.fx = c.intrinsics.fy = 262.5;
  c.intrinsics.width = w;
  c.intrinsics.height = h;
  return c;
}

TEST(DepthFeature, ExactValuesBackgroundAndDepthScaling) {
  PersonCrop c = blankCrop(10, 10);
  for (int y = 1; y < 9; ++y)
    for (int x = 1; x < 9; ++x) {
      c.depth.at<float>(y, x) = 2.0f;
      c.mask.at<std::uint8_t>(y, x) = 255;
    }
  c.depth.at<float>(3, 5) = 2.5f;
  c.depth.at<float>(3, 4) = 2.25f;
  c.depth.at<float>(7, 3) = 1.5f;
  const float bg = 10.0f;
  // u = (4, 0) px m at 2 m -> 2 px: probe (5, 3); v = 0: the pixel itself.
  EXPECT_FLOAT_EQ(evaluateFeature({4, 0, 0, 0}, c.depth, 3, 3, bg), 0.5f);
  // rounding to the nearest pixel: 3 + 3.2 / 2 = 4.6 -> 5; 3 + 2.9 / 2 = 4.45 -> 4; ties to even:
  // 3 + 3 / 2 = 4.5 -> 4, 3 + 5 / 2 = 5.5 -> 6.
  EXPECT_FLOAT_EQ(evaluateFeature({3.2f, 0, 0, 0}, c.depth, 3, 3, bg), 0.5f);
  EXPECT_FLOAT_EQ(evaluateFeature({2.9f, 0, 0, 0}, c.depth, 3, 3, bg), 0.25f);
  EXPECT_FLOAT_EQ(evaluateFeature({3, 0, 0, 0}, c.depth, 3, 3, bg), 0.25f);
  EXPECT_FLOAT_EQ(evaluateFeature({5, 0, 0, 0}, c.depth, 3, 3, bg), 0.0f);
  // two probes: u -> (5, 3) 2.5, v = (0, 8) / 2 = 4 px down -> (3, 7) 1.5.
  EXPECT_FLOAT_EQ(evaluateFeature({4, 0, 0, 8}, c.depth, 3, 3, bg), 1.0f);
  // the same offset from a pixel at 2.5 m moves 4 / 2.5 = 1.6 -> 2 px: (7, 3) = 2.0.
  EXPECT_FLOAT_EQ(evaluateFeature({4, 0, 0, 0}, c.depth, 5, 3, bg), 2.0f - 2.5f);
  // probes outside the crop read the background depth given (not the image).
  EXPECT_FLOAT_EQ(evaluateFeature({-20, 0, 0, 0}, c.depth, 3, 3, bg), bg - 2.0f);
  EXPECT_FLOAT_EQ(evaluateFeature({0, 100, 0, 0}, c.depth, 3, 3, 7.0f), 7.0f - 2.0f);
  // off the person but inside the crop: the crop's own background value (10).
  EXPECT_FLOAT_EQ(evaluateFeature({0, -6, 0, 0}, c.depth, 3, 3, bg), 8.0f);
  // a pixel without depth is refused.
  EXPECT_THROW(evaluateFeature({1, 0, 0, 0}, c.depth, 20, 3, bg), Error);
  c.depth.at<float>(2, 2) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(evaluateFeature({1, 0, 0, 0}, c.depth, 2, 2, bg), Error);
}

// A "person" rectangle at depth D whose rows below a random step are 0.3 m farther: upper rows are
// class 3, lower rows class 0. The class is decidable only from depth differences near the step
// and from the silhouette, at offsets that scale with 1 / D.
constexpr int kUpper = 3, kLower = 0;

void makeStepCrop(std::mt19937& rng, TrainingSet& set) {
  std::uniform_real_distribution<float> depth(1.5f, 3.0f), stepf(0.3f, 0.7f);
  const float d = depth(rng);
  const int w = static_cast<int>(std::lround(24 * 2.0f / d)) + 4;
  const int h = static_cast<int>(std::lround(48 * 2.0f / d)) + 4;
  PersonCrop c = blankCrop(w, h);
  cv::Mat labels(h, w, CV_8UC1, cv::Scalar(kNoLabel));
  const int step = 2 + static_cast<int>(std::lround(stepf(rng) * (h - 4)));
  for (int y = 2; y < h - 2; ++y)
    for (int x = 2; x < w - 2; ++x) {
      const bool upper = y < step;
      c.depth.at<float>(y, x) = upper ? d : d + 0.3f;
      c.mask.at<std::uint8_t>(y, x) = 255;
      labels.at<std::uint8_t>(y, x) = upper ? kUpper : kLower;
    }
  set.crops.push_back(c);
  set.labels.push_back(labels);
  set.joints.emplace_back(kBodyClasses, Eigen::Vector3f(0, 0, d + 0.05f));
}

TrainingSet stepSet(int n, unsigned seed) {
  std::mt19937 rng(seed);
  TrainingSet s;
  for (int i = 0; i < n; ++i) makeStepCrop(rng, s);
  return s;
}

SkeletonTrainOptions tinyOptions(int threads) {
  SkeletonTrainOptions o;
  o.images = 200;
  o.pixels_per_image = 60;
  o.trees = 2;
  o.max_depth = 8;
  o.candidate_features = 50;
  o.candidate_thresholds = 16;
  o.max_offset = 30;
  o.min_samples_leaf = 5;
  o.min_gain = 0.01;
  o.threads = threads;
  return o;
}

class TrainedForest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const TrainingSet set = stepSet(200, 7);
    forest1_ = new BodyPartForest(trainForest(set, tinyOptions(1), SkeletonOptions{}, 42, [](const std::string& m) {
      messages_.push_back(m);
    }));
    forest2_ = new BodyPartForest(trainForest(set, tinyOptions(2), SkeletonOptions{}, 42));
  }
  static void TearDownTestSuite() {
    delete forest1_;
    delete forest2_;
  }
  static BodyPartForest* forest1_;
  static BodyPartForest* forest2_;
  static std::vector<std::string> messages_;
};
BodyPartForest* TrainedForest::forest1_ = nullptr;
BodyPartForest* TrainedForest::forest2_ = nullptr;
std::vector<std::string> TrainedForest::messages_;

TEST_F(TrainedForest, SameBytesWithOneOrTwoThreads) {
  ASSERT_EQ(forest1_->trees(), 2);
  EXPECT_GT(forest1_->nodes(), 10u);
  EXPECT_EQ(forest1_->withMetadata("").serialize(), forest2_->withMetadata("").serialize());
  // The record names the seed and the options; progress got the calibration and level lines.
  EXPECT_NE(forest1_->metadata().find("\"seed\":42"), std::string::npos);
  EXPECT_NE(forest1_->metadata().find("\"max_depth\":8"), std::string::npos);
  EXPECT_NE(forest1_->metadata().find("\"pixels_per_tree\":["), std::string::npos);
  ASSERT_FALSE(messages_.empty());
  EXPECT_EQ(messages_.front().rfind("calibration:", 0), 0u) << messages_.front();
  EXPECT_NE(messages_[1].find("tree 0 level 0"), std::string::npos) << messages_[1];
  // Another seed gives another forest.
  const BodyPartForest other = trainForest(stepSet(200, 7), tinyOptions(2), SkeletonOptions{}, 43);
  EXPECT_NE(other.withMetadata("").serialize(), forest1_->withMetadata("").serialize());
}

TEST_F(TrainedForest, ClassifiesHeldOutCrops) {
  const TrainingSet test = stepSet(40, 99);
  std::size_t right = 0, total = 0;
  PixelProbabilities probs;
  for (std::size_t i = 0; i < test.size(); ++i) {
    forest1_->classify(test.crops[i], 1, 0, 10.0f, probs);
    ASSERT_EQ(probs.probs.rows, static_cast<int>(probs.pixels.size()));
    ASSERT_EQ(probs.probs.cols, kBodyClasses);
    ASSERT_EQ(probs.probs.rows, cv::countNonZero(test.crops[i].mask));
    for (int r = 0; r < probs.probs.rows; ++r) {
      const float* p = probs.probs.ptr<float>(r);
      float sum = 0;
      int best = 0;
      for (int c = 0; c < kBodyClasses; ++c) {
        sum += p[c];
        if (p[c] > p[best]) best = c;
      }
      ASSERT_NEAR(sum, 1.0f, 1e-5f);
      const cv::Point px = probs.pixels[static_cast<std::size_t>(r)];
      right += best == test.labels[i].at<std::uint8_t>(px.y, px.x);
      ++total;
    }
  }
  EXPECT_GT(static_cast<double>(right) / total, 0.9) << right << " / " << total;
  // stride 2: only pixels with x, y multiples of 2; one tree only works too.
  forest1_->classify(test.crops[0], 2, 1, 10.0f, probs);
  ASSERT_FALSE(probs.pixels.empty());
  for (const auto& p : probs.pixels) EXPECT_TRUE(p.x % 2 == 0 && p.y % 2 == 0);
}

TEST_F(TrainedForest, PushBackLearnedFromJoints) {
  const auto& z = forest1_->pushBack();
  ASSERT_EQ(z.size(), static_cast<std::size_t>(kBodyClasses));
  EXPECT_NEAR(z[kUpper], 0.05f, 1e-4f);  // joint 0.05 m behind the upper surface
  EXPECT_EQ(z[kLower], 0.0f);           // 0.25 m in front of the lower one: clamped to 0
  EXPECT_NEAR(z[5], 0.039f, 1e-6f);     // never seen: Shotton's value
}

TEST_F(TrainedForest, SaveLoadRoundTrip) {
  const std::string path = test::tempDir() + "/forest.rgbf";
  forest1_->save(path);
  const BodyPartForest loaded = BodyPartForest::load(path);
  EXPECT_EQ(loaded.serialize(), forest1_->serialize());
  EXPECT_EQ(loaded.metadata(), forest1_->metadata());
  EXPECT_EQ(loaded.nodes(), forest1_->nodes());
  const TrainingSet test = stepSet(3, 5);
  PixelProbabilities a, b;
  forest1_->classify(test.crops[1], 2, 0, 10.0f, a);
  loaded.classify(test.crops[1], 2, 0, 10.0f, b);
  ASSERT_EQ(a.pixels, b.pixels);
  EXPECT_EQ(cv::norm(a.probs, b.probs, cv::NORM_INF), 0.0);
}

std::uint32_t crc32(const char* d, std::size_t n) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= static_cast<std::uint8_t>(d[i]);
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
  }
  return c ^ 0xFFFFFFFFu;
}
void fixCrc(std::string& b) {
  const std::uint32_t c = crc32(b.data() + 20, b.size() - 24);
  for (int i = 0; i < 4; ++i) b[b.size() - 4 + static_cast<std::size_t>(i)] = static_cast<char>((c >> (8 * i)) & 0xFF);
}

void expectLoadError(const std::string& path, const std::string& bytes, const std::string& what) {
  {
    std::ofstream f(path, std::ios::binary);
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
  try {
    BodyPartForest::load(path);
    ADD_FAILURE() << "no error for " << what;
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(path + ": ", 0), 0u) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos);
  }
}

TEST_F(TrainedForest, CorruptFilesGiveErrorsNamingTheFile) {
  const std::string dir = test::tempDir();
  const std::string good = forest1_->serialize();
  expectLoadError(dir + "/truncated.rgbf", good.substr(0, good.size() - 7), "truncated");
  expectLoadError(dir + "/header.rgbf", good.substr(0, 10), "truncated header");
  std::string flipped = good;
  flipped[good.size() / 2] ^= 0x10;
  expectLoadError(dir + "/flipped.rgbf", flipped, "CRC32 mismatch");
  std::string magic = good;
  magic[0] = 'X';
  expectLoadError(dir + "/magic.rgbf", magic, "magic");
  std::string version = good;
  version[8] = 7;
  expectLoadError(dir + "/version.rgbf", version, "unknown forest version 7");
  // The first node's child pointing back at itself (a cycle), with a valid CRC.
  std::string cycle = good;
  const std::uint32_t meta = static_cast<std::uint32_t>(forest1_->metadata().size());
  const std::size_t first_node = 20 + 12 + 4 * kBodyClasses + 4 + meta + 4 * 2;
  std::memset(&cycle[first_node + 12], 0, 4);
  fixCrc(cycle);
  expectLoadError(dir + "/cycle.rgbf", cycle, "not after the node");
  // A non-finite threshold.
  std::string nan = good;
  const float q = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(&nan[first_node + 8], &q, 4);
  fixCrc(nan);
  expectLoadError(dir + "/nan.rgbf", nan, "not finite");
  // A payload size that disagrees with the file.
  std::string size = good;
  size[12] = static_cast<char>(size[12] + 1);
  expectLoadError(dir + "/size.rgbf", size, "payload bytes");
  // A missing file.
  EXPECT_THROW(BodyPartForest::load(dir + "/absent.rgbf"), Error);
}

TEST(BodyPartForest, EmptyForestAndInvalidTraining) {
  BodyPartForest empty;
  EXPECT_EQ(empty.trees(), 0);
  EXPECT_EQ(empty.nodes(), 0u);
  PixelProbabilities out;
  EXPECT_THROW(empty.classify(blankCrop(4, 4), 2, 0, 10.0f, out), Error);
  EXPECT_THROW(empty.serialize(), Error);
  EXPECT_THROW(BodyPartForest::parse("", "mem"), Error);

  EXPECT_THROW(trainForest(TrainingSet{}, tinyOptions(1), SkeletonOptions{}, 1), Error);
  TrainingSet set = stepSet(3, 1);
  SkeletonTrainOptions bad = tinyOptions(1);
  bad.trees = 0;
  EXPECT_THROW(trainForest(set, bad, SkeletonOptions{}, 1), Error);
  bad = tinyOptions(1);
  bad.max_offset = 5000;  // beyond the int16 offsets of the file
  EXPECT_THROW(trainForest(set, bad, SkeletonOptions{}, 1), Error);
  TrainingSet wrong = set;
  wrong.labels[1] = cv::Mat(2, 2, CV_8UC1, cv::Scalar(0));
  EXPECT_THROW(trainForest(wrong, tinyOptions(1), SkeletonOptions{}, 1), Error);
  wrong = set;
  wrong.labels[0].at<std::uint8_t>(5, 5) = 20;  // not a class
  EXPECT_THROW(trainForest(wrong, tinyOptions(1), SkeletonOptions{}, 1), Error);
  wrong = set;
  for (auto& l : wrong.labels) l.setTo(kNoLabel);
  EXPECT_THROW(trainForest(wrong, tinyOptions(1), SkeletonOptions{}, 1), Error);
}

TEST(BodyPartForest, DefaultModelPathFollowsTheEnvironment) {
  const char* old = std::getenv("RGBDP_MODEL_DIR");
  const std::string saved = old ? old : "";
  ::setenv("RGBDP_MODEL_DIR", "/some/models", 1);
  EXPECT_EQ(defaultModelPath(), "/some/models/skeleton_forest.rgbf");
  ::unsetenv("RGBDP_MODEL_DIR");
  const std::string p = defaultModelPath();
  EXPECT_EQ(p.substr(p.size() - 20), "skeleton_forest.rgbf");
  EXPECT_NE(p, "/some/models/skeleton_forest.rgbf");
  if (old) ::setenv("RGBDP_MODEL_DIR", saved.c_str(), 1);
}

}  // namespace
}  // namespace rgbd_people::pose

namespace rgbd_people::pose {
namespace {

// The hand-written fuzz seeds (fuzz/seeds/skeleton_model) are valid files: two trees (a split root,
// a split right child) and a single-leaf forest.
TEST(BodyPartForest, FuzzSeedsParse) {
  const BodyPartForest two = BodyPartForest::load(test::sourcePath("fuzz/seeds/skeleton_model/two_trees.rgbf"));
  EXPECT_EQ(two.trees(), 2);
  EXPECT_EQ(two.nodes(), 6u);
  EXPECT_EQ(two.metadata(), "{\"seed\":1}");
  // Pixel (1, 1) at 1 m: u = (2, 0) px m probes (3, 1) = 1 m, v = 0: f = 0 < 0.1 -> leaf 0 (class 3);
  // tree 1 is one uniform leaf (13 / 255 per class): class 3 gets (255 + 13) / (255 + 20 x 13).
  PersonCrop c = blankCrop(6, 3);
  c.depth.setTo(1.0f);
  c.mask.setTo(255);
  PixelProbabilities out;
  two.classify(c, 5, 0, 10.0f, out);
  ASSERT_EQ(out.pixels.size(), 2u);  // (0, 0), (5, 0)
  EXPECT_NEAR(out.probs.at<float>(0, 3), 268.0f / 515.0f, 1e-6f);
  two.classify(c, 5, 1, 10.0f, out);  // first tree only
  EXPECT_NEAR(out.probs.at<float>(0, 3), 1.0f, 1e-6f);
  // (5, 0): probe (7, 0) is outside: 10 - 1 = 9 >= 0.1 -> right child: u = (0, -3) -> (5, -3) outside = 10,
  // v = (1, 1) -> (6, 1) outside = 10: f = 0 >= -0.2 -> leaf 2 (class 12).
  two.classify(c, 5, 1, 10.0f, out);
  EXPECT_NEAR(out.probs.at<float>(1, 12), 1.0f, 1e-6f);
  const BodyPartForest one = BodyPartForest::load(test::sourcePath("fuzz/seeds/skeleton_model/one_leaf.rgbf"));
  EXPECT_EQ(one.nodes(), 1u);
  EXPECT_EQ(BodyPartForest::parse(one.serialize(), "mem").serialize(), one.serialize());
}

}  // namespace
}  // namespace rgbd_people::pose
