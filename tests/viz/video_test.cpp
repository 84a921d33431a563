#include "rgbd_people/viz/video.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "rgbd_people/core/error.h"
#include "rgbd_people/core/atomic_file.h"
#include "support/test_support.h"

namespace fs = std::filesystem;
using namespace rgbd_people;

namespace {

cv::Mat frameImage(int i, cv::Size size = {160, 120}) {
  cv::Mat m(size, CV_8UC3, cv::Scalar(40, 40, 40));
  cv::rectangle(m, cv::Rect(10 + 3 * i, 20, 30, 60), cv::Scalar(0, 0, 255), cv::FILLED);
  return m;
}

int countFrames(const std::string& path, cv::Size* size) {
  cv::VideoCapture cap(path, cv::CAP_FFMPEG);
  if (!cap.isOpened()) return -1;
  int n = 0;
  cv::Mat f;
  while (cap.read(f)) {
    *size = f.size();
    ++n;
  }
  return n;
}

}  // namespace

TEST(Video, Mp4WrittenAndReadBack) {
  const std::string path = test::tempDir() + "/out.mp4";
  VideoWriter w(path);
  for (int i = 0; i < 40; ++i) w.write(frameImage(i), 100.0 + i * 0.1);  // 10 Hz stamps
  EXPECT_FALSE(fs::exists(path));  // nothing at the path before commit
  w.commit();
  EXPECT_EQ(w.frameCount(), 40u);
  EXPECT_EQ(w.fourcc(), "avc1");  // H.264: Debian 12's FFmpeg has libx264
  EXPECT_NEAR(w.fps(), 10.0, 1e-9);
  ASSERT_TRUE(fs::exists(path));
  cv::VideoCapture cap(path, cv::CAP_FFMPEG);
  ASSERT_TRUE(cap.isOpened());
  EXPECT_NEAR(cap.get(cv::CAP_PROP_FPS), 10.0, 0.01);
  cap.release();
  cv::Size size;
  EXPECT_EQ(countFrames(path, &size), 40);
  EXPECT_EQ(size, cv::Size(160, 120));
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(fs::path(path).parent_path())) ++n;
  EXPECT_EQ(n, 1u) << "temporary file left behind";
}

TEST(Video, FewFramesWithoutStampsUseTheConfiguredRate) {
  const std::string path = test::tempDir() + "/short.mp4";
  OutputOptions opt;
  opt.video_fps = 15.0;
  VideoWriter w(path, opt);
  for (int i = 0; i < 5; ++i) w.write(frameImage(i, {161, 121}));  // odd size
  w.commit();
  EXPECT_EQ(w.fps(), 15.0);
  cv::Size size;
  EXPECT_EQ(countFrames(path, &size), 5);
  EXPECT_EQ(size, cv::Size(162, 122));  // padded, not cropped
  cv::VideoCapture cap(path, cv::CAP_FFMPEG);
  cv::Mat f;
  ASSERT_TRUE(cap.read(f));
  // The red box of frame 0 (x 10..39, y 20..79) is there, the padding column is black.
  const cv::Vec3b red = f.at<cv::Vec3b>(50, 25);
  EXPECT_GT(red[2], 200);
  EXPECT_LT(red[0], 60);
  EXPECT_LT(f.at<cv::Vec3b>(60, 161)[2], 30);
}

TEST(Video, ExplicitFpsAndGrayFrames) {
  const std::string path = test::tempDir() + "/gray.mp4";
  VideoWriter w(path, OutputOptions(), 25.0);
  cv::Mat g(48, 64, CV_8UC1, cv::Scalar(128));
  for (int i = 0; i < 3; ++i) w.write(g);
  EXPECT_EQ(w.frameCount(), 3u);  // written straight away
  w.commit();
  cv::Size size;
  EXPECT_EQ(countFrames(path, &size), 3);
  EXPECT_EQ(size, cv::Size(64, 48));
}

TEST(Video, WriterWithoutCommitLeavesExistingFileUntouched) {
  const std::string dir = test::tempDir();
  const std::string path = dir + "/keep.mp4";
  writeFileAtomic(path, "old video");
  {
    VideoWriter w(path, OutputOptions(), 30.0);
    for (int i = 0; i < 10; ++i) w.write(frameImage(i));
  }
  EXPECT_EQ(readFile(path), "old video");
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  EXPECT_EQ(n, 1u);
}

TEST(Video, BadInputThrows) {
  const std::string dir = test::tempDir();
  EXPECT_THROW(VideoWriter(dir + "/a.mkv"), Error);
  EXPECT_THROW(VideoWriter(dir + "/a.mp4", OutputOptions(), 5000.0), Error);
  OutputOptions bad;
  bad.video_fps = 0.0;
  EXPECT_THROW(VideoWriter(dir + "/a.mp4", bad), Error);
  VideoWriter w(dir + "/b.mp4");
  EXPECT_THROW(w.commit(), Error);  // no frame
  w.write(frameImage(0));
  EXPECT_THROW(w.write(frameImage(1, {80, 60})), Error);  // size change
  EXPECT_THROW(w.write(cv::Mat(120, 160, CV_16UC1)), Error);
  EXPECT_THROW(w.write(cv::Mat()), Error);
}

TEST(Video, AviMjpeg) {
  const std::string path = test::tempDir() + "/out.avi";
  VideoWriter w(path, OutputOptions(), 30.0);
  for (int i = 0; i < 4; ++i) w.write(frameImage(i));
  w.commit();
  EXPECT_EQ(w.fourcc(), "MJPG");
  cv::Size size;
  EXPECT_EQ(countFrames(path, &size), 4);
}
