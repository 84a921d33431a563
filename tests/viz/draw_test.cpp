#include "rgbd_people/viz/draw.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "rgbd_people/core/error.h"
#include "rgbd_people/core/atomic_file.h"
#include "support/test_support.h"

namespace fs = std::filesystem;
using namespace rgbd_people;

namespace {

bool hasColor(const cv::Mat& img, const cv::Rect& where, const cv::Scalar& c) {
  const cv::Rect r = where & cv::Rect(0, 0, img.cols, img.rows);
  for (int y = r.y; y < r.y + r.height; ++y)
    for (int x = r.x; x < r.x + r.width; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      if (p[0] == c[0] && p[1] == c[1] && p[2] == c[2]) return true;
    }
  return false;
}

TrackFrame oneTrack(int id) {
  TrackFrame f;
  f.frame = 3;
  Track t;
  t.id = id;
  t.state = TrackState::Validated;
  t.box = cv::Rect2d(100, 120, 80, 200);
  t.distance = 2.4;
  f.tracks.push_back(t);
  return f;
}

}  // namespace

TEST(Draw, ColorForIdIsStableAndDistinct) {
  EXPECT_EQ(colorForId(5), colorForId(5));
  for (int id = 0; id < 20; ++id) {
    const cv::Scalar a = colorForId(id), b = colorForId(id + 1);
    const double d = std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]);
    EXPECT_GT(d, 60.0) << "ids " << id << " and " << id + 1 << " look alike";
    EXPECT_NE(a, cv::Scalar(255, 255, 255));
    EXPECT_NE(a, cv::Scalar(0, 0, 0));
  }
  EXPECT_EQ(colorForId(-1), cv::Scalar(128, 128, 128));
}

TEST(Draw, AnnotatedPngRoundTripHasBoxColourAtTheEdge) {
  cv::Mat img(480, 640, CV_8UC3, cv::Scalar(30, 30, 30));
  drawTracks(img, oneTrack(7));
  DetectionFrame d;
  Detection det;
  det.box = cv::Rect2d(400, 100, 60, 180);
  det.camera_xyz = {0.5, 0.0, 3.0};
  det.confidence = 0.9;
  d.detections.push_back(det);
  det.box = cv::Rect2d(NAN, 0, 10, 10);  // skipped, no crash
  d.detections.push_back(det);
  drawDetections(img, d);

  const std::string path = test::tempDir() + "/annotated.png";
  writeAnnotatedPng(path, img);
  const cv::Mat back = cv::imread(path, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(back.size(), img.size());
  ASSERT_EQ(back.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(back, img, cv::NORM_INF), 0.0);  // PNG is lossless
  // Track 7's colour on its left and bottom edges, not in the middle of the box.
  const cv::Scalar c7 = colorForId(7);
  EXPECT_TRUE(hasColor(back, cv::Rect(98, 200, 5, 10), c7));
  EXPECT_TRUE(hasColor(back, cv::Rect(130, 318, 10, 5), c7));
  EXPECT_FALSE(hasColor(back, cv::Rect(120, 200, 40, 40), c7));
  // Detection box colour at its right edge.
  EXPECT_TRUE(hasColor(back, cv::Rect(457, 200, 6, 10), detectionColor(d.detections[0])));
  // The id label is drawn above the box in the track colour (filled background).
  EXPECT_TRUE(hasColor(back, cv::Rect(100, 100, 40, 18), c7));
}

TEST(Draw, DeletedTracksAreNotDrawnAndGrayImagesAreConverted) {
  cv::Mat img(240, 320, CV_8UC1, cv::Scalar(0));
  TrackFrame f = oneTrack(2);
  f.tracks[0].state = TrackState::Deleted;
  drawTracks(img, f);
  ASSERT_EQ(img.type(), CV_8UC3);
  EXPECT_EQ(cv::countNonZero(img.reshape(1)), 0);
  cv::Mat empty;
  EXPECT_THROW(drawTracks(empty, f), Error);
  cv::Mat wrong(10, 10, CV_32FC1);
  EXPECT_THROW(drawDetections(wrong, DetectionFrame()), Error);
}

TEST(Draw, DepthToColorBlackForMissingRedForNear) {
  cv::Mat depth(2, 3, CV_32FC1);
  depth.at<float>(0, 0) = 1.0f;
  depth.at<float>(0, 1) = 2.0f;
  depth.at<float>(0, 2) = 3.0f;
  depth.at<float>(1, 0) = NAN;
  depth.at<float>(1, 1) = 0.0f;
  depth.at<float>(1, 2) = INFINITY;
  const cv::Mat c = depthToColor(depth);
  ASSERT_EQ(c.type(), CV_8UC3);
  ASSERT_EQ(c.size(), depth.size());
  for (int x = 0; x < 3; ++x) EXPECT_EQ(c.at<cv::Vec3b>(1, x), cv::Vec3b(0, 0, 0)) << x;
  const cv::Vec3b near = c.at<cv::Vec3b>(0, 0), far = c.at<cv::Vec3b>(0, 2);
  EXPECT_GT(near[2], 100);  // red
  EXPECT_LT(near[0], 50);
  EXPECT_GT(far[0], 100);  // blue
  EXPECT_LT(far[2], 50);
  // 16-bit millimetres give the same picture.
  cv::Mat mm(2, 3, CV_16UC1, cv::Scalar(0));
  mm.at<uint16_t>(0, 0) = 1000;
  mm.at<uint16_t>(0, 1) = 2000;
  mm.at<uint16_t>(0, 2) = 3000;
  EXPECT_EQ(cv::norm(depthToColor(mm), c, cv::NORM_INF), 0.0);
  // A fixed range clamps.
  const cv::Mat fixed = depthToColor(depth, 2.0, 3.0);
  EXPECT_EQ(fixed.at<cv::Vec3b>(0, 0), fixed.at<cv::Vec3b>(0, 1));
  EXPECT_THROW(depthToColor(cv::Mat(2, 2, CV_8UC3)), Error);
  // All missing: all black.
  cv::Mat none(4, 4, CV_32FC1, cv::Scalar(NAN));
  EXPECT_EQ(cv::countNonZero(depthToColor(none).reshape(1)), 0);
}

TEST(Draw, WriteAnnotatedPngIsAtomicAndChecksItsArguments) {
  const std::string dir = test::tempDir();
  const std::string path = dir + "/x.png";
  writeFileAtomic(path, "old");
  EXPECT_THROW(writeAnnotatedPng(path, cv::Mat()), Error);
  EXPECT_THROW(writeAnnotatedPng(path, cv::Mat(4, 4, CV_32FC1, cv::Scalar(0))), Error);
  EXPECT_EQ(readFile(path), "old");
  EXPECT_THROW(writeAnnotatedPng(dir + "/x.jpg", cv::Mat(4, 4, CV_8UC3)), Error);
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  EXPECT_EQ(n, 1u);
}

// Pictures a person reads without the docs (issue 21): a key, candidates unlike detections, labels
// inside the image and apart, bones that stand out on any background.
TEST(Draw, KeySaysWhatBoxesAndColoursMean) {
  cv::Mat img(480, 640, CV_8UC3, cv::Scalar(200, 200, 200));
  const std::vector<KeyEntry> key = detectionKey(true);
  ASSERT_EQ(key.size(), 4u);
  EXPECT_NE(key[0].text.find("colour + depth"), std::string::npos);
  EXPECT_NE(key[1].text.find("depth only"), std::string::npos);
  EXPECT_NE(key[3].text.find("under the threshold"), std::string::npos);
  drawKey(img, key);
  // The key sits in the bottom-left corner on a dark panel, with the detection colours as samples.
  EXPECT_LT(cv::mean(img(cv::Rect(0, 420, 120, 60)))[0], 150.0);
  EXPECT_GT(cv::mean(img(cv::Rect(500, 0, 140, 200)))[0], 199.0);  // the rest untouched
  EXPECT_TRUE(hasColor(img, cv::Rect(0, 380, 60, 100), cv::Scalar(0, 200, 0)));
  EXPECT_TRUE(hasColor(img, cv::Rect(0, 380, 60, 100), cv::Scalar(0, 140, 255)));
  EXPECT_EQ(trackKey(true).size(), 5u);
  EXPECT_EQ(skeletonKey().size(), 4u);
  cv::Mat tiny(10, 10, CV_8UC3, cv::Scalar(0, 0, 0));
  EXPECT_NO_THROW(drawKey(tiny, key));  // lines that do not fit are dropped
}

TEST(Draw, RejectedCandidatesAreGreyAndDashedNotLikeDetections) {
  Detection d;
  d.box = cv::Rect2d(100, 100, 60, 180);
  d.confidence = -2.0;
  d.camera_xyz = {0, 0, 3};
  cv::Mat img(480, 640, CV_8UC3, cv::Scalar(30, 30, 30));
  drawRejectedCandidates(img, {d});
  int grey = 0;  // anti-aliased dashes: grey pixels (equal channels, lighter than the background) on the box's top edge
  for (int x = 95; x < 165; ++x) {
    const cv::Vec3b p = img.at<cv::Vec3b>(100, x);
    grey += p[0] == p[1] && p[1] == p[2] && p[0] > 60;
  }
  EXPECT_GT(grey, 10);
  EXPECT_LT(grey, 60);  // dashed, not solid
  EXPECT_FALSE(hasColor(img, cv::Rect(0, 0, 640, 480), detectionColor(d)));
  EXPECT_FALSE(hasColor(img, cv::Rect(0, 0, 640, 480), cv::Scalar(0, 200, 0)));
}

TEST(Draw, LabelsStayInsideTheImageAndApart) {
  DetectionFrame f;
  for (int k = 0; k < 3; ++k) {  // three boxes at nearly the same place, at the image's top edge
    Detection d;
    d.box = cv::Rect2d(600 + k, -5, 60, 180);
    d.camera_xyz = {0, 0, 2.0 + k};
    d.confidence = 0.5;
    d.has_image_confidence = true;
    f.detections.push_back(d);
  }
  cv::Mat img(240, 640, CV_8UC3, cv::Scalar(30, 30, 30));
  drawDetections(img, f);
  // Three filled label backgrounds (box colour) one above the other, not on top of each other.
  std::vector<int> rows_with_label;
  for (int y = 0; y < img.rows; ++y) {
    int filled = 0;
    for (int x = 560; x < 640; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      filled += p[0] == 0 && p[1] == 200 && p[2] == 0;
    }
    if (filled > 30) rows_with_label.push_back(y);
  }
  ASSERT_FALSE(rows_with_label.empty());
  EXPECT_GE(rows_with_label.back() - rows_with_label.front(), 3 * 12) << "labels overlap";
  // Clipped at the right border: still inside (the text background reaches the last column, no further).
  EXPECT_TRUE(hasColor(img, cv::Rect(600, 0, 40, 60), cv::Scalar(0, 200, 0)));
}

TEST(Draw, BonesHaveADarkOutline) {
  Skeleton s(JointSet::Nite15);
  for (std::size_t j = 0; j < s.size(); ++j) {
    s[j].position = {0.02 * double(j) - 0.15, -0.8 + 0.1 * double(j), 3.0};
    s[j].state = JointState::Tracked;
  }
  // On a background of the bone colour itself, the outline keeps the bone visible.
  const cv::Scalar bone(0, 0, 230);
  cv::Mat img(480, 640, CV_8UC3, bone);
  drawSkeleton(img, s, Intrinsics::kinectV1(), bone);
  int dark = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      dark += p[0] + p[1] + p[2] < 60;
    }
  EXPECT_GT(dark, 200);
}
