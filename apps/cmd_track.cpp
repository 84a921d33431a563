// rgbd-people track <input>: people detection and tracking in one run (thesis 3.3-3.7).
#include <spdlog/spdlog.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <set>

#include "cli.h"
#include "detection_report.h"
#include "track_run.h"
#include "rgbd_people/config/config.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/io/jsonl.h"
#include "rgbd_people/io/mot.h"
#include "rgbd_people/pipeline/tracking_pipeline.h"
#include "rgbd_people/viz/draw.h"
#include "rgbd_people/viz/topview.h"
#include "rgbd_people/viz/video.h"

namespace fs = std::filesystem;

namespace rgbd_people::cli {

TrackRunSummary runTracking(const TrackRunArgs& a, const Config& config, bool quiet) {
  track::TrackingPipeline pipeline(config);
  if (a.skeletons) pipeline.enableSkeletons(true);
  pipeline.setLogger([](const std::string& m) { spdlog::warn("{}", m); });
  auto source = openFrameSource(a.input, a.source_options);
  TracksJsonlWriter jsonl;
  if (!a.output.empty()) jsonl.open(a.output);
  DetectionsJsonlWriter detections;
  if (!a.detections.empty()) detections.open(a.detections);
  MotWriter mot;
  if (!a.mot.empty()) mot.open(a.mot);
  std::unique_ptr<VideoWriter> video;
  if (!a.video.empty()) video = std::make_unique<VideoWriter>(a.video, config.output);
  std::optional<ImageFolder> images;
  if (!a.images.empty()) images.emplace(a.images, a.force);
  DetectionReport report;
  MotTrackFilter filter;  // what the MOT file reports: validated tracks, occluded ones included
  filter.include_new = false;

  TrackRunSummary s;
  std::vector<TrackFrame> all;
  std::vector<Eigen::Vector2d> robot;
  std::vector<double> detect_ms, track_ms, skeleton_ms;
  std::set<int> ids;
  Progress progress("tracking", std::min(source->frameCount().value_or(0), a.max_frames), !quiet && !a.output.empty());
  Frame f;
  while (s.frames < a.max_frames && source->next(f)) {
    // Detection, tracking, skeletons and (reid_track.enabled) re-identification of lost tracks.
    track::PipelineResult r = pipeline.process(f);
    report.add(r.detection, f.index, progress);
    detect_ms.push_back(r.detect_ms);
    track_ms.push_back(r.track_ms);
    if (a.skeletons) skeleton_ms.push_back(r.skeleton_ms);
    s.skeletons += std::size_t(r.skeletons);
    if (r.world_known) robot.push_back(r.world_from_camera.translation().head<2>());
    for (const Track& t : r.tracks.tracks)
      if (t.state == TrackState::Validated) ids.insert(t.id);
    if (jsonl.isOpen()) jsonl.write(r.tracks);
    else if (a.output.empty() && a.print) std::cout << toJsonLine(r.tracks) << "\n";
    if (detections.isOpen()) {
      DetectionFrame d = r.detection.frame;
      d.frame = f.index;
      d.stamp = f.stamp;
      d.sensor_id = f.frame_id;
      detections.write(d);
    }
    if (mot.isOpen()) mot.write(r.tracks, filter);
    if (video || images || !a.annotated.empty()) {
      cv::Mat canvas = annotationCanvas(f);
      drawTracks(canvas, r.tracks);
      const Intrinsics& K = f.hasColor() ? f.color_intrinsics : f.depth_intrinsics;
      for (const Track& t : r.tracks.tracks)
        if (t.skeleton && t.state != TrackState::Deleted) drawSkeleton(canvas, *t.skeleton, K, colorForId(t.id));
      drawKey(canvas, trackKey(a.skeletons));
      if (video) video->write(canvas, f.stamp);
      if (images) images->write(f.index, canvas);
      if (!a.annotated.empty() && (s.annotated.empty() || r.tracks.tracks.size() > s.busiest)) {
        s.annotated = canvas;
        s.busiest = r.tracks.tracks.size();
      }
    }
    all.push_back(std::move(r.tracks));
    progress.update(++s.frames);
  }
  if (s.frames == 0) throw Error(a.input, "holds no frames");
  // The images first: if one cannot be written, the streamed outputs are not committed either.
  if (!a.topview.empty()) plotTopView(a.topview, all, robot, config.output);
  if (!a.annotated.empty() && !s.annotated.empty()) writeAnnotatedPng(a.annotated, s.annotated);
  if (images) images->commit();
  if (jsonl.isOpen()) jsonl.commit();
  if (detections.isOpen()) detections.commit();
  if (mot.isOpen()) mot.commit();
  if (video) {
    video->commit();
    if (video->fourcc() == "mp4v")
      spdlog::warn("{}: written as MPEG-4 Part 2 (mp4v): this FFmpeg has no H.264 encoder, and browsers may not play it",
                   a.video);
  }
  s.median_detect_ms = median(detect_ms);
  s.median_track_ms = median(track_ms);
  s.median_skeleton_ms = median(skeleton_ms);
  s.tracks = ids.size();
  s.stats = pipeline.tracker().stats();
  s.detections = report.detections();
  s.depth_only = report.depthOnlyFrames();
  s.ground = report.ground().summary();
  s.empty_hint = report.emptyHint();
  return s;
}

void addTrack(CLI::App& app, Global& global) {
  CLI::App* cmd = app.add_subcommand("track", "detect and track people in every frame of an input (docs/tracking.md)");
  struct Args {
    TrackRunArgs run;
    SourceFlags flags;
    DetectorFlags detector;
    std::string appearance, skeletons;
    bool reid = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("input", a->run.input, "recording, PCD file/folder, image-pair folder or disparity PGM")->required();
  cmd->add_option("-o,--output", a->run.output, "tracks per frame as JSON Lines (default: standard output)");
  cmd->add_option("--mot", a->run.mot, "validated tracks as MOTChallenge CSV (frame,id,box,conf,x,y,z)");
  cmd->add_option("--video", a->run.video, "annotated video (MP4, or Motion-JPEG for .avi) with ids and distances");
  cmd->add_option("--topview", a->run.topview, "top view of all trajectories and the robot path (PNG)");
  cmd->add_option("--detections", a->run.detections, "the detections too, as JSON Lines");
  cmd->add_option("--appearance", a->appearance, "tracker appearance term: online | fixed | bhattacharyya | none");
  cmd->add_option("--images", a->run.images, "folder for the annotated frames (PNG), replaced only when complete");
  cmd->add_flag("--force", a->run.force, "replace --images even when it is a folder this tool did not write");
  cmd->add_option("--skeletons", a->skeletons,
                  "estimate a skeleton per track and write it with the track: estimated (the project's own skeletal "
                  "tracker, the only source of a live run; also when given alone; docs/skeleton.md, \"In tracking\")")
      ->expected(0, 1)
      ->default_str("estimated");
  cmd->add_flag("--reid", a->reid, "re-identify new tracks against recently lost ones by colour (reid_track.enabled)");
  a->detector.add(*cmd);
  a->flags.add(*cmd);
  cmd->callback([&global, a] {
    resolveConfig(global);
    Config c = global.config;
    a->detector.apply(c);
    a->run.max_frames = a->flags.frameLimit();
    if (!a->skeletons.empty() && a->skeletons != "estimated")
      throw Error("--skeletons " + a->skeletons,
                  "track estimates skeletons itself: estimated (the input's recorded tracker skeletons are for "
                  "action recognize and reid)");
    a->run.skeletons = !a->skeletons.empty();
    if (!a->appearance.empty()) setOption(c.tracker, "--appearance", "appearance", a->appearance);
    if (a->reid) c.reid_track.enabled = true;
    a->run.source_options = a->flags.options(global);
    a->run.print = true;
    const TrackRunSummary s = runTracking(a->run, c, global.quiet);
    spdlog::info("{} frames, {} detections, {} validated tracks; median {:.1f} ms detection + {:.2f} ms tracking per frame"
                 " ({:.1f} fps){}{}",
                 s.frames, s.detections, s.tracks, s.median_detect_ms, s.median_track_ms,
                 1000.0 / std::max(1e-3, s.median_detect_ms + s.median_track_ms),
                 s.stats.late_frames ? ", " + std::to_string(s.stats.late_frames) + " late frames dropped" : std::string(),
                 s.stats.invalid_detections ? ", " + std::to_string(s.stats.invalid_detections) + " invalid detections dropped"
                                            : std::string());
    spdlog::info("ground: {}; depth only in {} of {} frames", s.ground, s.depth_only, s.frames);
    if (!s.empty_hint.empty()) spdlog::warn("{}", s.empty_hint);
    if (a->run.skeletons)
      spdlog::info("{} skeletons, median {:.1f} ms skeleton estimation per frame", s.skeletons, s.median_skeleton_ms);
  });
}

}  // namespace rgbd_people::cli
