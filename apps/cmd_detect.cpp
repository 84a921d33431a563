// rgbd-people detect <input>: people detection on every frame of an input (thesis 3.3-3.4).
#include <spdlog/spdlog.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <filesystem>
#include <iostream>
#include <map>

#include "cli.h"
#include "rgbd_people/config/config.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/detect/people_detector.h"
#include "rgbd_people/io/jsonl.h"
#include "rgbd_people/viz/draw.h"

namespace fs = std::filesystem;

namespace rgbd_people::cli {

void addDetect(CLI::App& app, Global& global) {
  CLI::App* cmd = app.add_subcommand("detect", "detect people in every frame of an input (docs/detection.md)");
  struct Args {
    std::string input, output, images, ground, svm;
    double min_confidence = std::numeric_limits<double>::quiet_NaN();
    bool all_candidates = false;
    std::size_t max_frames = static_cast<std::size_t>(-1);
    SourceFlags flags;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("input", a->input, "recording, PCD file/folder, image-pair folder or disparity PGM")->required();
  cmd->add_option("-o,--output", a->output, "detections as JSON Lines (default: standard output)");
  cmd->add_option("--images", a->images, "folder for annotated frames (PNG)");
  cmd->add_option("--ground", a->ground, "fixed ground plane a,b,c,d in the camera frame (any sign convention)");
  cmd->add_option("--svm", a->svm, "linear SVM in PCL's format: classify with PCL's HOG variant");
  cmd->add_option("--min-confidence", a->min_confidence, "confidence threshold of the active classifier");
  cmd->add_flag("--all-candidates", a->all_candidates,
                "write every candidate with its confidence, also those under the threshold (for DET curves)");
  cmd->add_option("--max-frames", a->max_frames, "process at most this many frames");
  a->flags.add(*cmd);
  cmd->callback([&global, a] {
    resolveConfig(global);
    Config& c = global.config;
    if (!a->ground.empty()) {
      c.ground.mode = GroundMode::Fixed;
      setOption(c.ground, "--ground", "coefficients", a->ground);
    }
    if (!a->svm.empty()) {
      c.detector.classifier = ImageClassifier::Pcl;
      c.detector.svm_file = a->svm;
    }
    if (!std::isnan(a->min_confidence)) {
      if (c.detector.classifier == ImageClassifier::Pcl) c.detector.min_confidence_pcl = a->min_confidence;
      else if (c.detector.classifier == ImageClassifier::OpenCV) c.detector.min_confidence_opencv = a->min_confidence;
      else c.detector.min_confidence_depth = a->min_confidence;
    }
    detect::PeopleDetector detector(c.detector, c.ground);
    auto source = openFrameSource(a->input, a->flags.options(global));
    DetectionsJsonlWriter writer;
    if (!a->output.empty()) writer.open(a->output);
    if (!a->images.empty()) fs::create_directories(a->images);
    Progress progress("detecting", std::min(source->frameCount().value_or(0), a->max_frames), !global.quiet && !a->output.empty());
    Frame f;
    std::size_t frames = 0, detections = 0, depth_only = 0;
    std::map<std::string, std::size_t> ground_status;
    std::vector<double> ms;
    while (frames < a->max_frames && source->next(f)) {
      const detect::DetectionResult r = detector.detect(f);
      ++ground_status[detect::toString(r.ground.status)];
      if (r.ground.plane) {
        const Eigen::Vector3d n = r.ground.plane->normal();
        spdlog::debug("frame {}: ground {} (normal {:.3f},{:.3f},{:.3f}, camera {:.2f} m above it, {} inliers), {} candidates, {} people",
                      f.index, detect::toString(r.ground.status), n.x(), n.y(), n.z(), r.ground.plane->offset(),
                      r.ground.inliers, r.candidates.size(), r.frame.detections.size());
      } else {
        spdlog::debug("frame {}: no ground ({})", f.index, r.ground.reason);
      }
      depth_only += !r.image_used;
      ms.push_back(r.profile.total_ms);
      DetectionFrame out = r.frame;
      out.sensor_id = f.frame_id;
      if (a->all_candidates) {
        out.detections.clear();
        for (const auto& cand : r.candidates) out.detections.push_back(cand.detection);
      }
      detections += r.frame.detections.size();
      if (writer.isOpen()) writer.write(out);
      else std::cout << toJsonLine(out) << "\n";
      if (!a->images.empty()) {
        cv::Mat canvas = annotationCanvas(f);
        drawDetections(canvas, r.frame);
        char name[32];
        std::snprintf(name, sizeof name, "%06lld.png", static_cast<long long>(f.index));
        writeAnnotatedPng((fs::path(a->images) / name).string(), canvas);
      }
      progress.update(++frames);
    }
    if (frames == 0) throw Error(a->input, "holds no frames");
    if (writer.isOpen()) writer.commit();
    std::string statuses;
    for (const auto& [s, n] : ground_status) statuses += (statuses.empty() ? "" : ", ") + s + " " + std::to_string(n);
    spdlog::info("{} frames, {} people detected, median {:.1f} ms per frame; ground: {}{}", frames, detections,
                 median(ms), statuses,
                 depth_only ? ", depth only in " + std::to_string(depth_only) + " frames" : std::string());
  });
}

}  // namespace rgbd_people::cli
