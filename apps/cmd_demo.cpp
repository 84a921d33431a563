// rgbd-people demo: the main job on its built-in default.
//
// Until people detection and tracking exist (their issues), the demo runs the data path end to end
// on a built-in rendered scene: it writes the frames as a recording with exact ground truth, reads
// the recording back and checks it, then writes the ground-truth people as the tracker's outputs
// would be written (JSON Lines, MOTChallenge CSV, annotated PNG, MP4, top view), and says so.
#include <spdlog/spdlog.h>

#include <cmath>
#include <filesystem>
#include <iostream>

#include "cli.h"
#include "demo_scene.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/io/jsonl.h"
#include "rgbd_people/io/mot.h"
#include "rgbd_people/io/recording.h"
#include "rgbd_people/viz/draw.h"
#include "rgbd_people/viz/topview.h"
#include "rgbd_people/viz/video.h"

namespace fs = std::filesystem;

namespace rgbd_people::cli {

namespace {

TrackFrame truthAsTracks(const FrameTruth& truth, std::int64_t frame, double stamp) {
  TrackFrame tf;
  tf.frame = frame;
  tf.stamp = stamp;
  for (const PersonTruth& p : truth.persons) {
    Track t;
    t.id = p.id;
    t.state = TrackState::Validated;
    t.world_xyz = p.centroid_world;
    t.box = p.box;
    t.height = p.height;
    t.confidence = 1.0;
    t.visible = !p.occluded;
    t.distance = p.centroid_camera.norm();
    tf.tracks.push_back(t);
  }
  return tf;
}

}  // namespace

void addDemo(CLI::App& app, Global& global) {
  CLI::App* cmd = app.add_subcommand("demo", "run the main job on the built-in scene and say where its outputs are");
  struct Args {
    std::string output = "rgbd-people-demo";
    std::size_t frames = 60;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("-o,--output", a->output, "output folder")->capture_default_str();
  cmd->add_option("--frames", a->frames, "number of frames to render (30 Hz)")->capture_default_str()
      ->check(CLI::Range(1, 3000));
  cmd->callback([&global, a] {
    resolveConfig(global);
    const fs::path out(a->output);
    const std::string rec_dir = (out / "recording").string();

    // 1. Render the built-in scene and write it as a recording with ground truth.
    RecordingInfo info;
    info.name = "built-in demo scene";
    info.created_by = "rgbd-people demo";
    info.depth_intrinsics = info.color_intrinsics = Intrinsics::kinectV1();
    info.depth_scale = global.config.io.depth_scale;
    info.metadata["scene"] = "room 7 x 6 m, three walkers, Kinect v1 at 1.1 m";
    {
      RecordingWriter writer(rec_dir, info);
      Progress progress("rendering", a->frames, !global.quiet);
      for (std::size_t i = 0; i < a->frames; ++i) {
        const DemoFrame d = renderDemoFrame(static_cast<std::int64_t>(i));
        writer.write(d.frame, &d.truth, &d.person_mask);
        progress.update(i + 1);
      }
      writer.commit();
    }

    // 2. Read it back through the generic reader and check it against what was rendered.
    auto source = openFrameSource(rec_dir);
    auto* rec = dynamic_cast<RecordingSource*>(source.get());
    if (!rec || rec->frameCount() != a->frames) throw Error(rec_dir, "demo recording did not read back whole");
    double max_depth_error = 0;
    std::vector<TrackFrame> tracks;
    const std::string jsonl_path = (out / "tracks.jsonl").string(), mot_path = (out / "tracks_mot.txt").string();
    TracksJsonlWriter jsonl(jsonl_path);
    VideoWriter video((out / "demo.mp4").string(), global.config.output);
    Frame f;
    cv::Mat first_annotated;
    Progress progress("writing outputs", a->frames, !global.quiet);
    while (source->next(f)) {
      progress.update(static_cast<std::size_t>(f.index) + 1);
      const DemoFrame d = renderDemoFrame(f.index);
      for (int v = 0; v < f.depth.rows; v += 7)
        for (int u = 0; u < f.depth.cols; u += 7) {
          const float a_ = f.depth.at<float>(v, u), b = d.frame.depth.at<float>(v, u);
          if (std::isnan(a_) != std::isnan(b)) throw Error(f.source, "depth validity changed in the round trip");
          if (!std::isnan(b)) max_depth_error = std::max(max_depth_error, static_cast<double>(std::abs(a_ - b)));
        }
      const FrameTruth* truth = rec->truth(static_cast<std::size_t>(f.index));
      if (!truth) throw Error(rec_dir, "ground truth missing for frame " + std::to_string(f.index));
      TrackFrame tf = truthAsTracks(*truth, f.index, f.stamp);
      jsonl.write(tf);
      cv::Mat canvas = f.color.clone();
      drawTracks(canvas, tf);
      video.write(canvas, f.stamp);
      if (first_annotated.empty()) first_annotated = canvas;
      tracks.push_back(std::move(tf));
    }
    jsonl.commit();
    video.commit();
    writeMot(mot_path, tracks);
    writeAnnotatedPng((out / "frame0000.png").string(), first_annotated);
    plotTopView((out / "topview.png").string(), tracks, {Eigen::Vector2d(0, 0)}, global.config.output);

    std::cout << "rgbd-people demo: rendered " << a->frames << " frames (640x480, 30 Hz) of the built-in scene with "
              << "three walking people\n"
              << "  recording (depth, colour, ground truth): " << rec_dir << "\n"
              << "  read back: " << rec->frameCount().value() << " frames, max depth round-trip error "
              << max_depth_error * 1000 << " mm\n"
              << "  ground-truth people as tracks: " << jsonl_path << ", " << mot_path << "\n"
              << "  annotated first frame: " << (out / "frame0000.png").string() << "\n"
              << "  video: " << video.path() << "\n"
              << "  top view: " << (out / "topview.png").string() << "\n"
              << "The people shown are the scene's ground truth: detection and tracking are not built yet, so this\n"
              << "demo exercises the data path (render, record, read, write every output format).\n";
  });
}

}  // namespace rgbd_people::cli
