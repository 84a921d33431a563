// rgbd-people detect <input>: people detection on every frame of an input (thesis 3.3-3.4).
#include <spdlog/spdlog.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

#include "cli.h"
#include "detection_report.h"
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
    std::string input, output, images;
    bool all_candidates = false, force = false;
    SourceFlags flags;
    DetectorFlags detector;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("input", a->input, "recording, PCD file/folder, image-pair folder, disparity PGM or ROS bag")->required();
  cmd->add_option("-o,--output", a->output, "detections as JSON Lines (default: standard output)");
  cmd->add_option("--images", a->images, "folder for annotated frames (PNG), replaced only when complete");
  cmd->add_flag("--force", a->force, "replace --images even when it is a folder this tool did not write");
  cmd->add_flag("--all-candidates", a->all_candidates,
                "write every candidate with its confidence, also those under the threshold (for DET curves), and "
                "draw those under it dashed grey on --images");
  a->detector.add(*cmd);
  a->flags.add(*cmd);
  cmd->callback([&global, a] {
    resolveConfig(global);
    Config& c = global.config;
    a->detector.apply(c);
    detect::PeopleDetector detector(c.detector, c.ground);
    auto source = openFrameSource(a->input, a->flags.options(global));
    DetectionsJsonlWriter writer;
    if (!a->output.empty()) writer.open(a->output);
    std::optional<ImageFolder> images;
    if (!a->images.empty()) images.emplace(a->images, a->force);
    const std::size_t limit = a->flags.frameLimit();
    Progress progress("detecting", std::min(source->frameCount().value_or(0), limit), !global.quiet && !a->output.empty());
    Frame f;
    std::size_t frames = 0;
    DetectionReport report;
    std::vector<double> ms;
    while (frames < limit && source->next(f)) {
      const detect::DetectionResult r = detector.detect(f);
      report.add(r, f.index, progress);
      if (r.ground.plane) {
        const Eigen::Vector3d n = r.ground.plane->normal();
        spdlog::debug("frame {}: ground {} (normal {:.3f},{:.3f},{:.3f}, camera {:.2f} m above it, {} inliers), {} candidates, {} people",
                      f.index, detect::toString(r.ground.status), n.x(), n.y(), n.z(), r.ground.plane->offset(),
                      r.ground.inliers, r.candidates.size(), r.frame.detections.size());
      } else {
        spdlog::debug("frame {}: no ground ({})", f.index, r.ground.reason);
      }
      ms.push_back(r.profile.total_ms);
      DetectionFrame out = r.frame;
      out.sensor_id = f.frame_id;
      if (a->all_candidates) {
        out.detections.clear();
        for (const auto& cand : r.candidates) out.detections.push_back(cand.detection);
      }
      if (writer.isOpen()) writer.write(out);
      else std::cout << toJsonLine(out) << "\n";
      if (images) {
        cv::Mat canvas = annotationCanvas(f);
        if (a->all_candidates) {
          std::vector<Detection> rejected;
          for (const auto& cand : r.candidates)
            if (!cand.accepted) rejected.push_back(cand.detection);
          drawRejectedCandidates(canvas, rejected);
        }
        drawDetections(canvas, r.frame);
        drawKey(canvas, detectionKey(a->all_candidates));
        images->write(f.index, canvas);
      }
      progress.update(++frames);
    }
    if (frames == 0) throw Error(a->input, "holds no frames");
    if (images) images->commit();
    if (writer.isOpen()) writer.commit();
    progress.finish();
    const detect::GroundReport& ground = report.ground();
    const std::size_t depth_only = report.depthOnlyFrames();
    spdlog::info("{} frames, {} people detected, median {:.1f} ms per frame; ground: {}{}{}", frames, report.detections(),
                 median(ms), ground.summary(),
                 ground.framesWithoutGround() ? " (" + std::to_string(ground.framesWithoutGround()) + " frames without ground)"
                                              : std::string(),
                 depth_only ? ", depth only in " + std::to_string(depth_only) + " frames" : std::string());
    if (const std::string hint = report.emptyHint(); !hint.empty()) spdlog::warn("{}", hint);
  });
}

}  // namespace rgbd_people::cli
