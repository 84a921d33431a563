#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <filesystem>
#include <cstdio>
#include <sstream>

#include "cli.h"
#include "rgbd_people/config/config.h"
#include "rgbd_people/core/atomic_file.h"
#include "detection_report.h"
#include "rgbd_people/viz/draw.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include "rgbd_people/core/error.h"

namespace fs = std::filesystem;

namespace rgbd_people::cli {

namespace {
volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void onInterrupt(int) { g_interrupted = 1; }
}  // namespace

void installInterruptHandlers() {
  std::signal(SIGINT, onInterrupt);
  std::signal(SIGTERM, onInterrupt);
}

void resolveConfig(Global& global) {
  spdlog::set_level(global.quiet ? spdlog::level::warn : global.verbose ? spdlog::level::debug : spdlog::level::info);
  if (!global.config_file.empty()) loadConfigFile(global.config_file, global.config);
  for (const std::string& s : global.overrides) setParameter(global.config, s);
}

void SourceFlags::add(CLI::App& app, bool with_max_frames) {
  app.add_option("--intrinsics", intrinsics, "camera intrinsics fx,fy,cx,cy[,width,height] (pixels)");
  app.add_option("--intrinsics-file", intrinsics_file, "YAML intrinsics file (docs/formats-images.md)");
  app.add_option("--associations", associations, "TUM RGB-D associations file for an image-pair folder");
  app.add_flag("--rotate90", rotate90, "disparity PGM: undo the Freiburg sensors' 90 degree mounting");
  app.add_option("--topics", topics,
                 "ROS bag topics: depth=/a,color=/b,camera_info=/c,points=/d,odometry=/e,imu=/f (defaults: ros.bag_*_topic; "
                 "docs/ros-bags.md)");
  if (with_max_frames) app.add_option("--max-frames", max_frames, "read at most this many frames (0: all)");
}

void DetectorFlags::add(CLI::App& app) {
  app.add_option("--ground", ground, "fixed ground plane a,b,c,d in the camera frame (any sign convention)");
  app.add_option("--camera-height", camera_height,
                 "camera height above the floor, m: the ground when no floor is visible (docs/detection-ground.md)");
  app.add_option("--camera-pitch", camera_pitch, "with --camera-height: camera pitch, degrees (positive: looking up)");
  app.add_option("--camera-roll", camera_roll,
                 "with --camera-height: camera roll, degrees (positive: turned clockwise seen from behind)");
  app.add_option("--svm", svm, "linear SVM in PCL's format: classify with PCL's HOG variant");
  app.add_option("--min-confidence", min_confidence, "confidence threshold of the active classifier");
}

void DetectorFlags::apply(Config& c) const {
  if (!ground.empty()) {
    if (!std::isnan(camera_height)) throw Error("--ground " + ground, "give either --ground or --camera-height, not both");
    c.ground.mode = GroundMode::Fixed;
    setOption(c.ground, "--ground", "coefficients", ground);
  }
  if ((!std::isnan(camera_pitch) || !std::isnan(camera_roll)) && std::isnan(camera_height) && !c.ground.hasMount())
    throw Error("--camera-pitch", "needs --camera-height (the camera's height above the floor)");
  if (!std::isnan(camera_height)) {
    if (!(camera_height > 0)) throw Error(fmt::format("--camera-height {:g}", camera_height), "must be a positive height in metres");
    c.ground.camera_height = camera_height;
  }
  if (!std::isnan(camera_pitch)) c.ground.camera_pitch_deg = camera_pitch;
  if (!std::isnan(camera_roll)) c.ground.camera_roll_deg = camera_roll;
  c.ground.validate();
  if (!svm.empty()) {
    c.detector.classifier = ImageClassifier::Pcl;
    c.detector.svm_file = svm;
  }
  if (!std::isnan(min_confidence)) {
    if (c.detector.classifier == ImageClassifier::Pcl) c.detector.min_confidence_pcl = min_confidence;
    else if (c.detector.classifier == ImageClassifier::OpenCV) c.detector.min_confidence_opencv = min_confidence;
    else c.detector.min_confidence_depth = min_confidence;
  }
}

void applyBagTopics(const std::string& spec, RosOptions& ros) {
  const std::string source = "--topics " + spec;
  std::stringstream s(spec);
  std::string item;
  while (std::getline(s, item, ',')) {
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos) throw Error(source, "'" + item + "' is not key=topic");
    const std::string key = item.substr(0, eq), topic = item.substr(eq + 1);
    if (key == "depth") ros.bag_depth_topic = topic;
    else if (key == "color" || key == "colour") ros.bag_color_topic = topic;
    else if (key == "camera_info") ros.bag_camera_info_topic = topic;
    else if (key == "points") ros.bag_points_topic = topic;
    else if (key == "odometry" || key == "odom") ros.bag_odometry_topic = topic;
    else if (key == "truth") ros.bag_truth_topic = topic;
    else if (key == "imu") ros.bag_imu_topic = topic;
    else throw Error(source, "unknown key '" + key + "' (expected depth, color, camera_info, points, odometry, imu or truth)");
  }
  ros.validate();
}

SourceOptions SourceFlags::options(const Global& global) const {
  SourceOptions o;
  o.io = global.config.io;
  o.intrinsics_file = intrinsics_file;
  o.associations_file = associations;
  o.rotate90 = rotate90;
  o.ros = global.config.ros;
  if (!topics.empty()) applyBagTopics(topics, o.ros);
  if (!intrinsics.empty()) {
    std::vector<double> v;
    std::stringstream s(intrinsics);
    std::string item;
    while (std::getline(s, item, ',')) {
      try {
        std::size_t used = 0;
        v.push_back(std::stod(item, &used));
        if (used != item.size()) throw std::invalid_argument(item);
      } catch (const std::exception&) {
        throw Error("--intrinsics " + intrinsics, "'" + item + "' is not a number");
      }
    }
    if (v.size() != 4 && v.size() != 6) throw Error("--intrinsics " + intrinsics, "expected fx,fy,cx,cy[,width,height]");
    Intrinsics k = Intrinsics::kinectV1();
    k.fx = v[0], k.fy = v[1], k.cx = v[2], k.cy = v[3];
    if (v.size() == 6) k.width = static_cast<int>(v[4]), k.height = static_cast<int>(v[5]);
    k.validate("--intrinsics " + intrinsics);
    o.intrinsics = k;
    // Four numbers are the images' own intrinsics at whatever size they have: never rescaled as if
    // calibrated at the Kinect's 640x480 (issue 21). Six numbers name the calibrated size.
    o.intrinsics_any_size = v.size() == 4;
  }
  return o;
}

Progress::Progress(std::string label, std::size_t total, bool enabled)
    : label_(std::move(label)), total_(total), enabled_(enabled && total > 1 && ::isatty(STDERR_FILENO)) {}

Progress::~Progress() { finish(); }

void Progress::finish() {
  if (enabled_ && last_percent_ != 101) std::fprintf(stderr, "\n");
  enabled_ = false;
}

void Progress::warn(const std::string& message) {
  if (enabled_ && last_percent_ != 101) {
    std::fprintf(stderr, "\r\033[K");
    last_percent_ = 101;  // redrawn at the next update
  }
  spdlog::warn("{}", message);
}

ImageFolder::ImageFolder(const std::string& folder, bool force)
    : folder_(std::make_unique<AtomicFolder>(folder, ".rgbd-people-images", "a folder of annotated frames", force)) {}

void ImageFolder::write(std::int64_t index, const cv::Mat& image) {
  char name[32];
  std::snprintf(name, sizeof name, "%06lld.png", static_cast<long long>(index));
  writeAnnotatedPng(file(name), image);
}

std::string ImageFolder::file(const std::string& name) const { return (fs::path(folder_->tempPath()) / name).string(); }

void ImageFolder::commit() { folder_->commit(); }

void DetectionReport::add(const detect::DetectionResult& r, std::int64_t frame, Progress& progress) {
  if (const std::string w = ground_.add(r.ground, frame); !w.empty()) progress.warn(w);
  depth_only_ += r.ground.plane && !r.image_used;  // frames without ground were not classified
  detections_ += r.frame.detections.size();
}

std::string DetectionReport::emptyHint() const {
  const std::size_t frames = ground_.frames(), with_ground = frames - ground_.framesWithoutGround();
  if (detections_ > 0 || frames == 0) return "";
  if (with_ground == 0)
    return "nobody detected: no frame had a ground plane; give the camera's height above the floor (--camera-height H) "
           "or the floor plane (--ground a,b,c,d); docs/detection-ground.md";
  std::string why = "nobody detected in the " + std::to_string(with_ground) + " frames with a ground plane";
  if (depth_only_ == with_ground)
    why += "; every frame was classified on depth only (no colour, or colour darker than detector.min_luminance)";
  return why + "; is a person in view, 1.3-2.3 m tall (detector.min_height / max_height)? --all-candidates "
               "(detect) writes the candidates under the threshold";
}

CLI::App& commandGroup(CLI::App& app, const std::string& name, const std::string& description) {
  for (CLI::App* sub : app.get_subcommands([&name](CLI::App* s) { return s->get_name() == name; })) return *sub;
  CLI::App* group = app.add_subcommand(name, description);
  group->require_subcommand(1);
  return *group;
}

void throwIfInterrupted() {
  if (g_interrupted) throw Interrupted{};
}

void Progress::update(std::size_t done) {
  if (g_interrupted) throw Interrupted{};
  if (!enabled_) return;
  const std::size_t percent = total_ ? done * 100 / total_ : 100;
  if (percent == last_percent_) return;
  last_percent_ = percent;
  const int width = 30, filled = static_cast<int>(percent * width / 100);
  std::fprintf(stderr, "\r%s [%s%s] %3zu%% (%zu/%zu)", label_.c_str(), std::string(filled, '#').c_str(),
               std::string(width - filled, ' ').c_str(), percent, done, total_);
  std::fflush(stderr);
}

Frame withDepthScale(const Frame& f, double scale) {
  if (scale == 1.0) return f;
  Frame out = f;
  cv::Mat z;
  if (f.hasDepth()) {
    z = f.depth;
  } else {  // organized points only: take z
    std::vector<cv::Mat> ch;
    cv::split(f.points, ch);
    z = ch[2];
  }
  cv::resize(z, out.depth, cv::Size(), scale, scale, cv::INTER_NEAREST);
  out.points.release();
  const Intrinsics& base = f.depth_intrinsics.valid() ? f.depth_intrinsics : f.color_intrinsics;
  out.depth_intrinsics = base.scaled(scale);
  return out;
}

cv::Mat annotationCanvas(const Frame& f) {
  if (f.hasColor()) return f.color.clone();
  cv::Mat d8, canvas;
  f.depth.convertTo(d8, CV_8U, 255.0 / 8.0);
  cv::cvtColor(d8, canvas, cv::COLOR_GRAY2BGR);
  return canvas;
}

}  // namespace rgbd_people::cli
