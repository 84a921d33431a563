#include <spdlog/spdlog.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <sstream>

#include "cli.h"
#include "rgbd_people/config/config.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include "rgbd_people/core/error.h"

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

void SourceFlags::add(CLI::App& app) {
  app.add_option("--intrinsics", intrinsics, "camera intrinsics fx,fy,cx,cy[,width,height] (pixels)");
  app.add_option("--intrinsics-file", intrinsics_file, "YAML intrinsics file (docs/formats-images.md)");
  app.add_option("--associations", associations, "TUM RGB-D associations file for an image-pair folder");
  app.add_flag("--rotate90", rotate90, "disparity PGM: undo the Freiburg sensors' 90 degree mounting");
  app.add_option("--topics", topics,
                 "ROS bag topics: depth=/a,color=/b,camera_info=/c,points=/d,odometry=/e (defaults: ros.bag_*_topic; "
                 "docs/ros-bags.md)");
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
    else throw Error(source, "unknown key '" + key + "' (expected depth, color, camera_info, points, odometry or truth)");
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

Progress::~Progress() {
  if (enabled_) std::fprintf(stderr, "\n");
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
