// The person classifiers (detect/person_classifier.h) without PCL: the SVM file parser, scores on
// rendered people and walls, boxes leaving the image, bad images; OpenCV's score against detect().
// (PCL's own scores: tests/pcl/person_classifier_crosscheck_test.cpp.)
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>
#include <random>
#include <sstream>
#include <string>

#include "rgbd_people/core/error.h"
#include "rgbd_people/detect/person_classifier.h"
#include "rgbd_people/sim/body.h"
#include "rgbd_people/sim/motion.h"
#include "rgbd_people/sim/scene.h"
#include "rgbd_people/sim/sensor.h"
#include "rgbd_people/sim/truth.h"
#include "support/test_support.h"

using namespace rgbd_people;
using namespace rgbd_people::detect;

namespace {

// A small valid SVM text: a 24x24 window has 36 * 1 * 1 features.
std::string tinySvm(int count = 36, const std::string& extra = "") {
  std::string s = "window_height: 24\nwindow_width: 24\nb: 0.5\nweights: [";
  for (int i = 0; i < count; ++i) s += (i ? ", " : "") + std::to_string(0.01 * (i + 1));
  return s + "]\n" + extra;
}

std::string errorOf(const std::string& text) {
  try {
    parseLinearSvm(text, "svm.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

LinearSvm realSvm() { return loadLinearSvm(test::sharedData(rgbd_people::test::kPclSvm)); }

// One rendered scene: a person standing `dist` m in front of the camera in the lab (or nobody, the
// camera facing the lab's east wall), with its KTP box.
struct Shot {
  cv::Mat bgr;
  cv::Rect2d box;
};

Shot personShot(unsigned seed, double dist) {
  using namespace sim;
  std::mt19937 rng(seed);
  const Scene sc = scene("lab");
  SensorOptions so;
  so.seed = 3;
  KinectSensor sensor(so);
  const BodyShape shape = BodyShape::sample(rng);
  const Clothing clothes = Clothing::sample(rng);
  BodyPose local = standingPose(shape, 1.0, seed);
  local.position = Eigen::Vector2d::Zero();
  const Eigen::Vector2d robot(2.0, 0.0), at(2.0 + dist, 0.0);
  const BodyPose p = placePose(local, at, M_PI);  // facing the camera
  const Pose T_wc = cameraPoseOnRobot(planarPose(robot.x(), robot.y(), 0.0), so);
  const Eigen::Vector3d top = headTop(shape, forwardKinematics(shape, p));
  Shot s;
  s.box = ktpBoxWorld(top, sc.floorNormal(), sc.floorHeight(top.x(), top.y()), T_wc, sensor.intrinsics(), false);
  s.bgr = sensor.capture(sc, bodyPrimitives(shape, clothes, p, 1), T_wc, 0.0).frame.color.clone();
  return s;
}

Shot wallShot() {
  using namespace sim;
  const Scene sc = scene("lab");
  SensorOptions so;
  so.seed = 3;
  KinectSensor sensor(so);
  const Pose T_wc = cameraPoseOnRobot(planarPose(5.5, 1.2, 0.0), so);  // 3 m from the wall at x = 8.5
  const Eigen::Vector3d top(8.4, 1.2, sc.floorHeight(8.4, 1.2) + 1.75);
  Shot s;
  s.box = ktpBoxWorld(top, sc.floorNormal(), sc.floorHeight(8.4, 1.2), T_wc, sensor.intrinsics(), false);
  s.bgr = sensor.capture(sc, {}, T_wc, 0.0).frame.color.clone();
  return s;
}

}  // namespace

// ---- SVM file ------------------------------------------------------------------------------------

TEST(LinearSvm, ReadsPclsFile) {
  RGBDP_REQUIRE_SHARED(rgbd_people::test::kPclSvm);
  const LinearSvm svm = realSvm();
  EXPECT_EQ(svm.window_height, 128);
  EXPECT_EQ(svm.window_width, 64);
  EXPECT_DOUBLE_EQ(svm.bias, 4.1021);
  ASSERT_EQ(svm.weights.size(), 3024u);  // 36 * (64/8 - 2) * (128/8 - 2)
  EXPECT_EQ(svm.weights.front(), 0.14246f);
  EXPECT_EQ(svm.weights.back(), -0.024272f);
}

TEST(LinearSvm, ParsesASmallWindow) {
  const LinearSvm svm = parseLinearSvm(tinySvm(), "tiny");
  EXPECT_EQ(svm.window_height, 24);
  EXPECT_EQ(svm.window_width, 24);
  EXPECT_DOUBLE_EQ(svm.bias, 0.5);
  ASSERT_EQ(svm.weights.size(), 36u);
  EXPECT_FLOAT_EQ(svm.weights[35], 0.36f);
}

TEST(LinearSvm, MalformedInputsAreOneLineErrorsNamingTheFile) {
  const std::string good = tinySvm();
  const auto without = [&](const std::string& key) {
    std::istringstream in(good);
    std::string line, out;
    while (std::getline(in, line))
      if (line.rfind(key + ":", 0) != 0) out += line + "\n";
    return out;
  };
  const std::vector<std::pair<std::string, std::string>> cases{
      {"", "must be a map"},
      {"[1, 2]", "must be a map"},
      {"window_height: [128", "not valid YAML"},
      {without("window_height"), "missing key 'window_height'"},
      {without("window_width"), "missing key 'window_width'"},
      {without("b"), "missing key 'b'"},
      {without("weights"), "missing key 'weights'"},
      {tinySvm(35), "weights has 35 values"},
      {tinySvm(37), "weights has 37 values"},
      {tinySvm(36, "extra: 1\n"), "unknown key 'extra'"},
      {"window_height: 24\nwindow_width: 24\nb: .nan\nweights: [1]\n", "not finite"},
      {"window_height: 24\nwindow_width: 24\nb: 1\nweights: 3\n", "must be a list"},
      {"window_height: 24\nwindow_width: 24\nb: abc\nweights: [1]\n", "'abc' is not a number"},
      {"window_height: 25\nwindow_width: 24\nb: 1\nweights: [1]\n", "multiple of 8"},
      {"window_height: -128\nwindow_width: 64\nb: 1\nweights: [1]\n", "multiple of 8"},
      {"window_height: 1e300\nwindow_width: 64\nb: 1\nweights: [1]\n", "multiple of 8"},
      {"window_height: 24.5\nwindow_width: 24\nb: 1\nweights: [1]\n", "multiple of 8"},
      {"window_height: {a: 1}\nwindow_width: 24\nb: 1\nweights: [1]\n", "must be a number"},
  };
  for (const auto& [text, expected] : cases) {
    const std::string what = errorOf(text);
    EXPECT_EQ(what.rfind("svm.yaml: ", 0), 0u) << "input:\n" << text << "\nerror: " << what;
    EXPECT_NE(what.find(expected), std::string::npos) << "input:\n" << text << "\nerror: " << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
  // NaN and Inf among the weights, with the index named.
  std::string nan = tinySvm();
  nan.replace(nan.find("0.050000"), 8, ".nan");
  EXPECT_NE(errorOf(nan).find("weights[4] is not finite"), std::string::npos) << errorOf(nan);
  std::string inf = tinySvm();
  inf.replace(inf.find("0.050000"), 8, "1e39");
  EXPECT_NE(errorOf(inf).find("weights[4] is beyond float range"), std::string::npos) << errorOf(inf);
}

TEST(LinearSvm, MissingFileAndMakeClassifier) {
  const std::string missing = test::tempDir() + "/none.yaml";
  try {
    loadLinearSvm(missing);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.source(), missing);
  }
  DetectorOptions o;
  o.classifier = ImageClassifier::Pcl;
  EXPECT_THROW(makeClassifier(o), Error);  // no svm_file
  o.svm_file = missing;
  try {
    makeClassifier(o);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.source(), missing);
  }
  o.classifier = ImageClassifier::None;
  EXPECT_EQ(makeClassifier(o), nullptr);
  o.classifier = static_cast<ImageClassifier>(99);
  EXPECT_THROW(makeClassifier(o), Error);
  o.classifier = ImageClassifier::OpenCV;
  o.min_confidence_opencv = 0.7;
  const auto cv = makeClassifier(o);
  ASSERT_NE(cv, nullptr);
  EXPECT_EQ(cv->name(), "opencv");
  EXPECT_EQ(cv->threshold(), 0.7);
  // A tiny SVM of another window size is refused by neither; its classifier scores that window.
  const std::string file = test::tempDir() + "/tiny.yaml";
  std::ofstream(file) << tinySvm();
  o.classifier = ImageClassifier::Pcl;
  o.svm_file = file;
  o.min_confidence_pcl = -1.25;
  const auto p = makeClassifier(o);
  EXPECT_EQ(p->name(), "pcl");
  EXPECT_EQ(p->threshold(), -1.25);
  EXPECT_TRUE(std::isfinite(p->score(cv::Mat(100, 100, CV_8UC3, cv::Scalar(10, 200, 30)), {40, 20, 20, 40})));
  // An SVM whose weights do not fit the window is refused by makePclClassifier.
  LinearSvm bad = parseLinearSvm(tinySvm(), "tiny");
  bad.weights.pop_back();
  EXPECT_THROW(makePclClassifier(bad), Error);
}

// ---- scores --------------------------------------------------------------------------------------

TEST(PersonClassifier, RenderedPeopleAboveThresholdAWallBelow) {
  RGBDP_REQUIRE_SHARED(rgbd_people::test::kPclSvm);
  const auto opencv = makeOpenCvClassifier();
  const auto pcl = makePclClassifier(realSvm());
  EXPECT_EQ(opencv->threshold(), DetectorOptions{}.min_confidence_opencv);
  EXPECT_EQ(pcl->threshold(), DetectorOptions{}.min_confidence_pcl);
  // Three people (seeds fixed; drawn bodies and clothes) at 2.5-3.5 m facing the camera.
  int k = 0;
  for (const auto& [seed, dist] : std::vector<std::pair<unsigned, double>>{{1, 2.5}, {2, 3.0}, {3, 3.5}}) {
    const Shot s = personShot(seed, dist);
    ASSERT_GT(s.box.height, 100) << k;
    const double so = opencv->score(s.bgr, s.box), sp = pcl->score(s.bgr, s.box);
    std::printf("person %d at %.1f m: box h %.0f px, OpenCV %+.3f, PCL %+.3f\n", k, dist, s.box.height, so, sp);
    EXPECT_GT(so, opencv->threshold()) << "person " << k;
    EXPECT_GT(sp, pcl->threshold()) << "person " << k;
    // Deterministic: the same window scores the same, also after other windows (buffers reused).
    EXPECT_EQ(opencv->score(s.bgr, s.box), so);
    EXPECT_EQ(pcl->score(s.bgr, s.box), sp);
    ++k;
  }
  const Shot wall = wallShot();
  const double wo = opencv->score(wall.bgr, wall.box), wp = pcl->score(wall.bgr, wall.box);
  std::printf("wall: box h %.0f px, OpenCV %+.3f, PCL %+.3f\n", wall.box.height, wo, wp);
  EXPECT_LT(wo, opencv->threshold());
  EXPECT_LT(wp, pcl->threshold());
  // A uniform grey image: no gradients at all.
  const cv::Mat grey(480, 640, CV_8UC3, cv::Scalar::all(128));
  EXPECT_LT(opencv->score(grey, {270, 100, 100, 200}), opencv->threshold());
  EXPECT_LT(pcl->score(grey, {270, 100, 100, 200}), pcl->threshold());
}

TEST(PersonClassifier, OpenCvScoreIsWhatDetectReportsForTheWindow) {
  const Shot s = personShot(2, 3.0);
  const auto opencv = makeOpenCvClassifier();
  cv::HOGDescriptor hog;
  hog.setSVMDetector(cv::HOGDescriptor::getDefaultPeopleDetector());
  for (const cv::Rect2d& box : {s.box, cv::Rect2d(s.box.x + 40, s.box.y - 20, s.box.width, s.box.height),
                                cv::Rect2d(100, 50, 60, 120)}) {
    const cv::Mat window = openCvWindow(s.bgr, box);
    ASSERT_EQ(window.size(), cv::Size(64, 128));
    std::vector<cv::Point> found;
    std::vector<double> weights;
    hog.detect(window, found, weights, -1e9, cv::Size(8, 8), cv::Size(0, 0), {cv::Point(0, 0)});
    ASSERT_EQ(weights.size(), 1u);
    EXPECT_NEAR(opencv->score(s.bgr, box), weights[0], 1e-4) << box;
  }
}

TEST(PersonClassifier, OpenCvWindowOfAnInsideBoxIsTheResizedRegion) {
  const Shot s = personShot(2, 3.0);
  for (const cv::Rect2d& box : {s.box, cv::Rect2d(300, 200, 40, 80)}) {  // shrunk (area) and enlarged (linear)
    const int h = static_cast<int>(std::floor(box.height / 0.75 + 0.5));
    const int w = static_cast<int>(std::floor(box.height * 64.0 / 96.0 + 0.5));
    const int x = static_cast<int>(std::floor(box.x + 0.5 * box.width - w / 2 + 0.5));
    const int y = static_cast<int>(std::floor(box.y + 0.5 * box.height - h / 2 + 0.5));
    ASSERT_TRUE((cv::Rect(x, y, w, h) & cv::Rect(0, 0, 640, 480)) == cv::Rect(x, y, w, h));
    const cv::Mat copy = s.bgr(cv::Rect(x, y, w, h)).clone();
    cv::Mat expected;
    cv::resize(copy, expected, cv::Size(64, 128), 0, 0, h > 128 ? cv::INTER_AREA : cv::INTER_LINEAR);
    const cv::Mat got = openCvWindow(s.bgr, box);
    EXPECT_EQ(cv::norm(got, expected, cv::NORM_INF), 0.0) << box;
  }
}

TEST(PersonClassifier, BoxesLeavingTheImageArePaddedWithBlack) {
  RGBDP_REQUIRE_SHARED(rgbd_people::test::kPclSvm);
  const Shot s = personShot(1, 2.5);
  const auto opencv = makeOpenCvClassifier();
  const auto pcl = makePclClassifier(realSvm());
  // Half outside on the left, right, top and bottom; wholly outside; far outside.
  const double w = s.box.width, h = s.box.height;
  for (const cv::Rect2d& box : {cv::Rect2d(-w / 2, 100, w, h), cv::Rect2d(640 - w / 2, 50, w, h),
                                cv::Rect2d(200, -h / 2, w, h), cv::Rect2d(200, 480 - h / 2, w, h),
                                cv::Rect2d(-3 * w, 100, w, h), cv::Rect2d(1e5, -1e5, w, h)}) {
    EXPECT_TRUE(std::isfinite(opencv->score(s.bgr, box))) << box;
    EXPECT_TRUE(std::isfinite(pcl->score(s.bgr, box))) << box;
  }
  // The padded window is black exactly outside the image: the box's left half is past the left edge.
  const cv::Mat window = openCvWindow(s.bgr, {-w / 2, 100, w, h});
  EXPECT_EQ(cv::countNonZero(window(cv::Rect(0, 0, 20, 128)).reshape(1)), 0);
  const std::vector<float> pw = pclWindow(s.bgr, {-w / 2, 100, w, h});
  ASSERT_EQ(pw.size(), 3u * 64 * 128);
  for (int col = 0; col < 20; ++col)
    for (int row = 0; row < 128; ++row) ASSERT_EQ(pw[col * 128 + row], 0.0f) << col << " " << row;
  // A wholly outside box sees only black: PCL's score is then minus the offset.
  EXPECT_NEAR(pcl->score(s.bgr, {-3 * w, 100, w, h}), -realSvm().bias, 1e-5);
  // Degenerate boxes: PCL's NaN for a box of no rounded height; non-finite boxes are errors.
  EXPECT_TRUE(std::isnan(pcl->score(s.bgr, {100, 100, 0.1, 0.2})));
  EXPECT_TRUE(std::isfinite(opencv->score(s.bgr, {100, 100, 0.1, 0.2})));
  EXPECT_THROW(pcl->score(s.bgr, {NAN, 100, w, h}), Error);
  EXPECT_THROW(opencv->score(s.bgr, {100, 100, w, INFINITY}), Error);
  EXPECT_THROW(pcl->score(s.bgr, {100, 100, w, 1e9}), Error);
}

TEST(PersonClassifier, InvalidImagesAreErrors) {
  const auto opencv = makeOpenCvClassifier();
  const auto pcl = makePclClassifier(parseLinearSvm(tinySvm(), "tiny"));
  const cv::Rect2d box(10, 10, 20, 40);
  for (const cv::Mat& bad : {cv::Mat(), cv::Mat(100, 100, CV_8UC1, cv::Scalar(0)), cv::Mat(100, 100, CV_32FC3),
                             cv::Mat(100, 100, CV_8UC4)}) {
    EXPECT_THROW(opencv->score(bad, box), Error);
    EXPECT_THROW(pcl->score(bad, box), Error);
  }
  EXPECT_THROW(pclHog(std::vector<float>(10), 64, 128), Error);
}

// Speed of one window: bench/bench_detect.cpp (BM_PersonWindow).
