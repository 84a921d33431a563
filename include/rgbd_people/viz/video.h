// Writing annotated frames as an MP4 video.
#pragma once

#include <cstddef>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "rgbd_people/viz/options.h"

namespace cv {
class VideoWriter;
}

namespace rgbd_people {

class AtomicFile;

/// Writes frames to an MP4 file (OpenCV's FFmpeg backend: H.264 "avc1", which browsers play, else
/// MPEG-4 Part 2 "mp4v" when the installed FFmpeg has no H.264 encoder; fourcc() says which)
/// or, for a path ending in ".avi", to Motion-JPEG AVI. The file is written under AtomicFile's
/// temporary name (same extension) and appears at `path` only on commit(); a writer destroyed
/// without commit() leaves no file and an existing file untouched.
///
/// Frame rate: `fps` when > 0; otherwise estimated from the stamps passed to write() (the first
/// frames are held back until 30 frames or commit(): fps = (n - 1) / (t_last - t_first) when the
/// stamps are finite and increasing), else OutputOptions::video_fps.
class VideoWriter {
 public:
  explicit VideoWriter(const std::string& path, const OutputOptions& options = OutputOptions(), double fps = 0.0);
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  /// Appends a frame (CV_8UC3 BGR; CV_8UC1 and CV_8UC4 are converted). All frames must have the
  /// size of the first. For MP4 an odd width or height is padded to even with one black column /
  /// row on the right / bottom (4:2:0 encoders need even sizes). Throws Error(path, ...).
  void write(const cv::Mat& image, double stamp = std::numeric_limits<double>::quiet_NaN());
  /// Writes the held-back frames, closes the video and renames it onto `path`. Throws
  /// Error(path, ...) when no frame was written or no codec could be opened.
  void commit();

  std::size_t frameCount() const { return count_; }
  /// The frame rate in use (0 until decided).
  double fps() const { return fps_; }
  /// The FourCC that opened ("mp4v", "avc1", "MJPG"; empty until opened).
  const std::string& fourcc() const { return fourcc_; }
  const std::string& path() const { return path_; }

 private:
  void openCodec();
  void push(const cv::Mat& bgr);

  std::string path_;
  OutputOptions options_;
  double fps_ = 0.0;
  std::string fourcc_;
  std::unique_ptr<AtomicFile> file_;
  std::unique_ptr<cv::VideoWriter> writer_;
  std::vector<cv::Mat> pending_;
  std::vector<double> stamps_;
  cv::Size size_;
  std::size_t count_ = 0;
  bool committed_ = false;
};

}  // namespace rgbd_people
