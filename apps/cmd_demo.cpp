// rgbd-people demo: the main job on its built-in default.
//
// Until people detection and tracking exist (their issues), the demo runs the data path end to end
// on a scenario of the synthetic world: it writes the frames as a recording with exact ground truth,
// reads the recording back and checks it against the world, then writes the ground-truth people as
// the tracker's outputs would be written (JSON Lines, MOTChallenge CSV, annotated PNG, MP4, top
// view), and says so.
#include <spdlog/spdlog.h>

#include <cmath>
#include <filesystem>
#include <iostream>

#include "cli.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/io/jsonl.h"
#include "rgbd_people/io/mot.h"
#include "rgbd_people/io/recording.h"
#include "rgbd_people/sim/world.h"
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
  CLI::App* cmd = app.add_subcommand("demo", "run the main job on a built-in scenario and say where its outputs are");
  struct Args {
    std::string output = "rgbd-people-demo";
    std::string scenario = "ktp-group-still";
    std::uint64_t seed = 1;
    std::size_t frames = 240;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("-o,--output", a->output, "output folder")->capture_default_str();
  cmd->add_option("--frames", a->frames, "number of frames to simulate (30 Hz)")->capture_default_str()
      ->check(CLI::Range(1, 3000));
  cmd->add_option("--scenario", a->scenario, "scenario of the synthetic world (rgbd-people simulate --list)")
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "seed of the synthetic world")->capture_default_str();
  cmd->callback([&global, a] {
    resolveConfig(global);
    const fs::path out(a->output);
    const std::string rec_dir = (out / "recording").string();

    // 1. Simulate the scenario and write it as a recording with ground truth.
    const sim::Scenario scenario = sim::scenario(a->scenario, a->seed);
    {
      sim::World world(scenario, global.config, a->seed, a->frames);
      Progress progress("simulating", world.frameCount(), !global.quiet);
      sim::writeWorldRecording(world, rec_dir, [&](std::size_t done, std::size_t) { progress.update(done); });
    }
    sim::WorldSource regenerated(scenario, global.config, a->seed, a->frames);  // the same frames again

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
    std::size_t busiest = 0;
    Progress progress("writing outputs", a->frames, !global.quiet);
    while (source->next(f)) {
      progress.update(static_cast<std::size_t>(f.index) + 1);
      Frame generated;
      if (!regenerated.next(generated)) throw Error(rec_dir, "holds more frames than the world generated");
      for (int v = 0; v < f.depth.rows; v += 7)
        for (int u = 0; u < f.depth.cols; u += 7) {
          const float a_ = f.depth.at<float>(v, u), b = generated.depth.at<float>(v, u);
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
      if (first_annotated.empty() || tf.tracks.size() > busiest) {  // the frame with the most people
        first_annotated = canvas;
        busiest = tf.tracks.size();
      }
      tracks.push_back(std::move(tf));
    }
    jsonl.commit();
    video.commit();
    writeMot(mot_path, tracks);
    writeAnnotatedPng((out / "annotated.png").string(), first_annotated);
    plotTopView((out / "topview.png").string(), tracks, {scenario.robot.start}, global.config.output);

    std::cout << "rgbd-people demo: simulated " << a->frames << " frames (" << rec->info().depth_intrinsics.width << "x" << rec->info().depth_intrinsics.height
              << ", 30 Hz) of scenario " << scenario.name << " (" << scenario.description << ")\n"
              << "  recording (depth, colour, ground truth): " << rec_dir << "\n"
              << "  read back: " << rec->frameCount().value() << " frames, max depth round-trip error "
              << max_depth_error * 1000 << " mm\n"
              << "  ground-truth people as tracks: " << jsonl_path << ", " << mot_path << "\n"
              << "  annotated frame (most people): " << (out / "annotated.png").string() << "\n"
              << "  video: " << video.path() << "\n"
              << "  top view: " << (out / "topview.png").string() << "\n"
              << "The people shown are the scene's ground truth: tracking is not built yet, so this demo exercises\n"
              << "the data path (simulate, record, read, write every output format). People detection is built:\n"
              << "  rgbd-people detect " << rec_dir << " -o detections.jsonl\n";
  });
}

}  // namespace rgbd_people::cli
