// rgbd-people demo: the main job on its built-in default.
//
// Simulates a KTP-like scene of the synthetic world as a recording with exact ground truth, runs
// people detection and tracking on it (what `rgbd-people track` does), writes every output (tracks
// as JSON Lines and MOTChallenge CSV, an annotated video and frame, the top view of the
// trajectories with the robot path), scores the tracks against the ground truth (CLEAR MOT, 2D and
// 3D) and says where everything is.
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli.h"
#include "track_run.h"
#include "rgbd_people/config/config.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/eval/detection_eval.h"
#include "rgbd_people/eval/mot_eval.h"
#include "rgbd_people/io/jsonl.h"
#include "rgbd_people/sim/world.h"

namespace fs = std::filesystem;

namespace rgbd_people::cli {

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

    // 2. Detect and track on the recording, as `rgbd-people track` does.
    TrackRunArgs run;
    run.input = rec_dir;
    run.output = (out / "tracks.jsonl").string();
    run.mot = (out / "tracks_mot.txt").string();
    run.video = (out / "demo.mp4").string();
    run.topview = (out / "topview.png").string();
    run.detections = (out / "detections.jsonl").string();
    run.annotated = (out / "annotated.png").string();
    const TrackRunSummary s = runTracking(run, global.config, global.quiet);

    // 3. Score the tracks against the recording's ground truth (thesis 3.9.1).
    const std::vector<FrameTruth> truth = readRecordingTruth(rec_dir);
    const std::vector<TrackFrame> tracks = readTracksJsonl(run.output);
    const std::vector<eval::MotFrame> frames = eval::motFramesFromTracks(tracks, truth, 0.5);
    eval::MotOptions o2, o3;
    o3.mode = eval::MotMode::Position3D;
    const eval::MotMetrics m2 = eval::computeMetrics(eval::accumulate(frames, o2, rec_dir));
    const eval::MotMetrics m3 = eval::computeMetrics(eval::accumulate(frames, o3, rec_dir));
    auto pct = [](double x) {
      char b[16];
      std::snprintf(b, sizeof b, "%.1f %%", 100.0 * x);
      return std::isfinite(x) ? std::string(b) : std::string("-");
    };
    char motp3[32];
    std::snprintf(motp3, sizeof motp3, "%.3f m", m3.motp);

    std::cout << "rgbd-people demo: simulated " << a->frames << " frames (640x480, 30 Hz) of scenario " << scenario.name
              << " (" << scenario.description << ")\n"
              << "  recording (depth, colour, ground truth): " << rec_dir << "\n"
              << "  detected and tracked: " << s.detections << " detections, " << s.tracks << " validated tracks; median "
              << s.median_detect_ms << " ms detection + " << s.median_track_ms << " ms tracking per frame\n"
              << "  against the ground truth: 2D MOTA " << pct(m2.mota) << ", MOTP " << pct(m2.motp_iou) << ", "
              << m2.idsw << " ID switches; 3D MOTA " << pct(m3.mota) << ", MOTP " << (std::isfinite(m3.motp) ? motp3 : "-")
              << "\n"
              << "  tracks: " << run.output << " (JSON Lines), " << run.mot << " (MOTChallenge)\n"
              << "  detections: " << run.detections << "\n"
              << "  annotated frame (most tracks): " << run.annotated << "\n"
              << "  video: " << run.video << "\n"
              << "  top view of the trajectories and the robot path: " << run.topview << "\n"
              << "Next (each runs as printed; a CLI test runs them):\n"
              << "  rgbd-people track " << rec_dir << " --video " << (out / "tracks.mp4").string()
              << "    # your own recordings, bags and image pairs too\n"
              << "  rgbd-people eval mot --gt " << rec_dir << " --pred " << run.mot << "    # CLEAR MOT, IDF1, HOTA\n"
              << "  rgbd-people eval tracking --suite ktp-like    # the KTP-like benchmark (several minutes)\n";
  });
}

}  // namespace rgbd_people::cli
