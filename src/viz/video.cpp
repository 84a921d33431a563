// MP4 / AVI video writer on OpenCV's FFmpeg backend, written atomically.
#include "rgbd_people/viz/video.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "rgbd_people/core/error.h"
#include "rgbd_people/core/atomic_file.h"

namespace rgbd_people {

void OutputOptions::validate() const {
  auto need = [](bool ok, const std::string& key, const std::string& problem) {
    if (!ok) throw Error("output", key + ": " + problem);
  };
  need(std::isfinite(video_fps) && video_fps >= 0.1 && video_fps <= 1000, "video_fps", "must lie in [0.1, 1000] Hz");
  need(std::isfinite(topview_pixels_per_metre) && topview_pixels_per_metre > 0, "topview_pixels_per_metre",
       "must be positive");
  need(std::isfinite(topview_margin) && topview_margin >= 0, "topview_margin", "must be >= 0");
}

namespace {

constexpr std::size_t kProbeFrames = 30;  // frames held back to estimate the frame rate
constexpr double kMinFps = 0.1;
constexpr double kMaxFps = 1000.0;

std::string lowerExtension(const std::string& path) {
  const std::size_t dot = path.find_last_of('.');
  const std::size_t slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

/// (n - 1) / (t_last - t_first) for finite, strictly increasing stamps; else `fallback`.
double estimateFps(const std::vector<double>& stamps, double fallback) {
  const std::size_t n = stamps.size();
  if (n < 2) return fallback;
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(stamps[i]) || (i > 0 && !(stamps[i] > stamps[i - 1]))) return fallback;
  const double est = static_cast<double>(n - 1) / (stamps[n - 1] - stamps[0]);
  return std::isfinite(est) && est >= kMinFps && est <= kMaxFps ? est : fallback;
}

}  // namespace

VideoWriter::VideoWriter(const std::string& path, const OutputOptions& options, double fps)
    : path_(path), options_(options) {
  const std::string ext = lowerExtension(path);
  if (ext != ".mp4" && ext != ".avi") throw Error(path, "expected a video path ending in .mp4 (or .avi for MJPEG)");
  if (std::isfinite(fps) && fps > 0.0) {
    if (fps < kMinFps || fps > kMaxFps) throw Error(path, "frame rate " + std::to_string(fps) + " outside [0.1, 1000]");
    fps_ = fps;
  } else if (!(std::isfinite(options.video_fps) && options.video_fps >= kMinFps && options.video_fps <= kMaxFps)) {
    throw Error(path, "output.video_fps must be in [0.1, 1000]");
  }
  file_ = std::make_unique<AtomicFile>(path);
}

VideoWriter::~VideoWriter() {
  // Without commit(): close the codec so the temporary file can be removed by ~AtomicFile.
  if (writer_) writer_->release();
}

void VideoWriter::openCodec() {
  const std::string ext = lowerExtension(path_);
  const std::vector<std::string> candidates =
      ext == ".avi" ? std::vector<std::string>{"MJPG"} : std::vector<std::string>{"avc1", "mp4v"};
  for (const std::string& cc : candidates) {
    auto w = std::make_unique<cv::VideoWriter>();
    try {
      w->open(file_->tempPath(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc(cc[0], cc[1], cc[2], cc[3]), fps_, size_, true);
    } catch (const cv::Exception&) {
      continue;
    }
    if (w->isOpened()) {
      writer_ = std::move(w);
      fourcc_ = cc;
      return;
    }
  }
  std::string tried;
  for (const std::string& cc : candidates) tried += (tried.empty() ? "" : ", ") + cc;
  throw Error(path_, "OpenCV could not open a video encoder (tried FourCC " + tried + " with the FFmpeg backend, " +
                         std::to_string(size_.width) + "x" + std::to_string(size_.height) + ")");
}

void VideoWriter::push(const cv::Mat& bgr) {
  writer_->write(bgr);
  ++count_;
}

void VideoWriter::write(const cv::Mat& image, double stamp) {
  if (committed_) throw Error(path_, "write() after commit()");
  if (image.empty()) throw Error(path_, "empty frame");
  cv::Mat bgr;
  switch (image.type()) {
    case CV_8UC3: bgr = image; break;
    case CV_8UC1: cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR); break;
    case CV_8UC4: cv::cvtColor(image, bgr, cv::COLOR_BGRA2BGR); break;
    default: throw Error(path_, "expected a CV_8UC3 (BGR), CV_8UC1 or CV_8UC4 frame");
  }
  // MPEG-4 / H.264 (4:2:0) need an even size; the encoder would silently crop an odd one, so
  // pad with one black column / row on the right / bottom instead.
  if (lowerExtension(path_) == ".mp4" && (bgr.cols % 2 != 0 || bgr.rows % 2 != 0)) {
    cv::Mat padded;
    cv::copyMakeBorder(bgr, padded, 0, bgr.rows % 2, 0, bgr.cols % 2, cv::BORDER_CONSTANT, cv::Scalar(0, 0, 0));
    bgr = padded;
  }
  if (size_.area() == 0) {
    size_ = bgr.size();
  } else if (bgr.size() != size_) {
    throw Error(path_, "frame " + std::to_string(count_ + pending_.size()) + " is " + std::to_string(bgr.cols) + "x" +
                           std::to_string(bgr.rows) + " but the video is " + std::to_string(size_.width) + "x" +
                           std::to_string(size_.height));
  }
  if (writer_) {
    push(bgr);
    return;
  }
  if (fps_ > 0.0) {
    openCodec();
    push(bgr);
    return;
  }
  pending_.push_back(bgr.clone());
  stamps_.push_back(stamp);
  if (pending_.size() >= kProbeFrames) {
    // Decide the frame rate and flush the held-back frames.
    fps_ = estimateFps(stamps_, options_.video_fps);
    openCodec();
    for (const cv::Mat& m : pending_) push(m);
    pending_.clear();
    stamps_.clear();
  }
}

void VideoWriter::commit() {
  if (committed_) return;
  if (!writer_) {
    if (pending_.empty()) throw Error(path_, "no frame was written");
    // Fewer frames than the probe: estimate from what there is.
    fps_ = estimateFps(stamps_, options_.video_fps);
    openCodec();
    for (const cv::Mat& m : pending_) push(m);
    pending_.clear();
    stamps_.clear();
  }
  writer_->release();
  writer_.reset();
  file_->commit();
  committed_ = true;
}

}  // namespace rgbd_people
