// rgbd-people skeleton draw <input>: detect people, estimate their skeletons, draw them
// (docs/skeleton.md, "Real data").
#include <spdlog/spdlog.h>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli.h"
#include "detection_report.h"
#include "rgbd_people/config/config.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/detect/people_detector.h"
#include "rgbd_people/pose/person_mask.h"
#include "rgbd_people/core/atomic_file.h"
#include "rgbd_people/io/jsonl.h"
#include "rgbd_people/pose/skeleton_estimator.h"
#include "rgbd_people/sim/body.h"
#include "rgbd_people/viz/draw.h"

namespace fs = std::filesystem;

namespace rgbd_people::cli {
namespace {

using Json = nlohmann::ordered_json;

Json number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

// Bones of `s` whose length is outside [0.5, 2] x the standard body's of stature `height` (bones
// with a NotTracked end are not judged): "ElbowLeft-WristLeft 0.61 m (standard 0.25 m)".
std::vector<std::string> implausibleBones(const Skeleton& s, double height) {
  std::vector<std::string> out;
  const sim::BodyShape body = sim::BodyShape::standard(std::clamp(height, 1.0, 2.5));
  const auto& bones = Skeleton::bones(s.jointSet());
  for (std::size_t b = 0; b < bones.size(); ++b) {
    const auto [p, c] = bones[b];
    const Joint& a = s[std::size_t(p)];
    const Joint& j = s[std::size_t(c)];
    if (a.state == JointState::NotTracked || j.state == JointState::NotTracked) continue;
    const double standard = body.boneLength(s.jointSet(), b);
    if (!(standard > 0)) continue;
    const double len = (j.position - a.position).norm();
    if (std::isfinite(len) && len >= 0.5 * standard && len <= 2.0 * standard) continue;
    char text[160];
    std::snprintf(text, sizeof text, "%s-%s %.2f m (standard %.2f m)", Skeleton::jointName(s.jointSet(), std::size_t(p)).c_str(),
                  Skeleton::jointName(s.jointSet(), std::size_t(c)).c_str(), len, standard);
    out.push_back(text);
  }
  return out;
}

}  // namespace

void addSkeletonDraw(CLI::App& app, Global& global) {
  CLI::App* skeleton = &commandGroup(app, "skeleton", "the project's own skeletal tracker (docs/skeleton.md)");
  CLI::App* cmd = skeleton->add_subcommand(
      "draw", "detect people, estimate and draw their skeletons on every frame of an input (docs/skeleton.md)");
  struct Args {
    std::string input, images, output;
    bool force = false;
    SourceFlags flags;
    DetectorFlags detector;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("input", a->input, "recording, PCD file/folder, image-pair folder, disparity PGM or ROS bag")->required();
  cmd->add_option("--images", a->images,
                  "folder for the annotated frames (PNG) and skeletons.jsonl, replaced only when complete")
      ->required();
  cmd->add_flag("--force", a->force, "replace --images even when it is a folder this tool did not write");
  cmd->add_option("-o,--output", a->output, "skeletons as JSON Lines (default: <images>/skeletons.jsonl)");
  a->detector.add(*cmd);
  a->flags.add(*cmd);
  cmd->callback([&global, a] {
    resolveConfig(global);
    Config c = global.config;
    a->detector.apply(c);
    auto source = openFrameSource(a->input, a->flags.options(global));
    detect::PeopleDetector detector(c.detector, c.ground);
    pose::SkeletonEstimator estimator(c.skeleton);
    ImageFolder images(a->images, a->force);
    AtomicFile out(a->output.empty() ? images.file("skeletons.jsonl") : a->output);
    const std::size_t limit = a->flags.frameLimit();
    Progress progress("skeletons", std::min(source->frameCount().value_or(0), limit), !global.quiet);
    Frame f;
    std::size_t frames = 0, skeletons = 0, implausible = 0;
    DetectionReport report;
    std::vector<double> ms;
    while (frames < limit && source->next(f)) {
      const detect::DetectionResult r = detector.detect(f);
      report.add(r, f.index, progress);
      cv::Mat canvas = annotationCanvas(f);
      const Intrinsics& K = f.hasColor() ? f.color_intrinsics : f.depth_intrinsics;
      drawDetections(canvas, r.frame);
      Json line;
      line["frame"] = f.index;
      line["stamp"] = number(f.stamp);
      line["source"] = f.source;
      line["people"] = r.frame.detections.size();
      Json list = Json::array();
      std::size_t frame_skeletons = 0;
      const std::vector<std::optional<Skeleton>> found =
          r.ground.plane ? pose::detectionSkeletons(f, r.frame.detections, *r.ground.plane, estimator, c.skeleton, &ms)
                         : std::vector<std::optional<Skeleton>>();
      for (std::size_t i = 0; i < found.size(); ++i) {
        const Detection& d = r.frame.detections[i];
        const std::optional<Skeleton>& s = found[i];
        if (!s) continue;
        ++frame_skeletons;
        const std::vector<std::string> bad = implausibleBones(*s, d.height);
        for (const std::string& b : bad)
          progress.warn(fmt::format("{}: person {}: bone length outside [0.5, 2] x standard: {}", f.source, i, b));
        implausible += !bad.empty();
        drawSkeleton(canvas, *s, K, colorForId(int(i)));
        Json o;
        o["detection"] = i;
        o["box"] = Json::array({number(d.box.x), number(d.box.y), number(d.box.width), number(d.box.height)});
        o["height"] = number(d.height);
        o["tracked_joints"] = s->trackedCount();
        o["implausible_bones"] = bad;
        o["skeleton"] = Json::parse(skeletonJsonObject(*s));
        list.push_back(std::move(o));
      }
      line["skeletons"] = std::move(list);
      out.writeLine(line.dump());
      skeletons += frame_skeletons;
      spdlog::debug("frame {} ({}): {} people, {} skeletons", f.index, f.source, r.frame.detections.size(), frame_skeletons);
      drawKey(canvas, skeletonKey());
      images.write(f.index, canvas);
      progress.update(++frames);
    }
    if (frames == 0) throw Error(a->input, "holds no frames");
    out.commit();
    images.commit();
    progress.finish();
    if (const std::string hint = report.emptyHint(); !hint.empty()) spdlog::warn("{}", hint);
    spdlog::info("{} frames, {} people, {} skeletons, {} with implausible bone lengths; median {:.1f} ms per skeleton",
                 frames, report.detections(), skeletons, implausible, median(ms));
  });
}

}  // namespace rgbd_people::cli
