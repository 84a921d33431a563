// rgbd-people bench track: detection + tracking frame rate on a synthetic-world scenario, ours
// (TrackingPipeline) against OpenPTrack's architecture (PCL's GroundBasedPeopleDetectionApp
// followed by our tracker on its detections), same frames, same process, single thread; side by
// side with the thesis's Table 3.11 (docs/results.md).
#include <spdlog/spdlog.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include "cli.h"
#include "rgbd_people/config/config.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/detect/people_detector.h"
#include "rgbd_people/sim/scenario.h"
#include "rgbd_people/sim/world.h"
#include "rgbd_people/pipeline/tracking_pipeline.h"
#ifdef RGBDP_HAVE_PCL_BASELINE
#include "rgbd_people/baseline/pcl_people.h"
#endif

namespace rgbd_people::cli {

namespace {

double fpsOf(double ms) { return ms > 0 ? 1000.0 / ms : 0.0; }

/// "model name" of /proc/cpuinfo, the cores and the load, for the table's caption.
std::string machine() {
  std::string cpu = "unknown CPU";
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) cpu = line.substr(colon + 2);
      break;
    }
  std::string load;
  std::ifstream l("/proc/loadavg");
  double l1 = 0;
  if (l >> l1) load = fmt::format(", load {:.1f}", l1);
  return fmt::format("{}, {} hardware threads{}", cpu, std::thread::hardware_concurrency(), load);
}

struct Thesis {
  const char* detector;  // Table 3.1 (detector alone, PC1)
  const char* tracking;  // Table 3.11 (detector + tracker, single stream, PC1) / 3.9.6 text
};
Thesis thesisFor(const std::string& depth) {
  if (depth == "vga") return {"14.5", "~13 (3.9.6: about half)"};
  if (depth == "qvga") return {"21.7", "-"};
  return {"28 (28.1)", "26"};
}

}  // namespace

void addBenchTrack(CLI::App& bench, Global& global) {
  CLI::App* cmd = bench.add_subcommand(
      "track", "detection + tracking frame rate on a generated scenario, ours against PCL's detector + our tracker");
  struct Args {
    std::string scenario = "ktp-group-still", baseline, svm;
    std::vector<std::string> depth{"vga", "qqvga"};
    std::uint64_t seed = 1;
    std::size_t frames = 150, start = 120;  // ktp-group-still: the group is in view from about frame 100
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--scenario", a->scenario, "synthetic-world scenario (simulate --list)")->capture_default_str();
  cmd->add_option("--seed", a->seed, "seed of the scenario")->capture_default_str();
  cmd->add_option("--frames", a->frames, "consecutive frames (30 Hz) to time")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--start", a->start, "first frame of the scenario to time (the frames before it are generated, not timed)")->capture_default_str();
  cmd->add_option("--depth", a->depth, "depth resolutions (colour stays VGA): vga, qvga, qqvga")
      ->check(CLI::IsMember({"vga", "qvga", "qqvga"}))
      ->capture_default_str();
  cmd->add_option("--baseline", a->baseline,
                  "pcl (PCL's GroundBasedPeopleDetectionApp + our tracker; default when built with PCL and an SVM is given) or none")
      ->check(CLI::IsMember({"pcl", "none"}));
  cmd->add_option("--svm", a->svm, "PCL's SVM file (../shared/data/pcl-people-svm); both detectors then use it");
  cmd->add_flag("--json", a->json, "print a JSON object per resolution");
  cmd->callback([&global, a] {
    resolveConfig(global);
    Config c = global.config;
    if (!a->svm.empty()) c.detector.svm_file = a->svm;
    std::string baseline = a->baseline;
#ifdef RGBDP_HAVE_PCL_BASELINE
    if (baseline.empty()) {
      baseline = c.detector.svm_file.empty() ? "none" : "pcl";
      if (baseline == "none" && !global.quiet)
        std::cerr << "bench track: no --svm given (PCL's detector needs its SVM): PCL baseline skipped\n";
    }
#else
    if (baseline == "pcl") throw Error("bench track", "this build has no PCL baseline (PCL was not found at configure time)");
    baseline = "none";
#endif
    if (baseline == "pcl") {
      if (c.detector.svm_file.empty())
        throw Error("bench track", "PCL's detector needs its SVM file: --svm FILE (../shared/data/pcl-people-svm)");
      c.detector.classifier = ImageClassifier::Pcl;  // the same classifier on both sides
    }
    // Deduplicate the resolutions, keeping their order.
    std::vector<std::string> depths;
    for (const std::string& d : a->depth)
      if (std::find(depths.begin(), depths.end(), d) == depths.end()) depths.push_back(d);

    // The scenario's frames at full resolution, once, in memory.
    std::vector<Frame> frames;
    std::size_t people_seen = 0;
    {
      sim::WorldSource src(sim::scenario(a->scenario, a->seed), c, a->seed);
      const std::size_t total = src.frameCount().value_or(0);
      if (a->start >= total)
        throw Error("scenario " + a->scenario, fmt::format("has no frames from frame {} (it has {})", a->start, total));
      Frame f;
      std::size_t k = 0;
      while (frames.size() < a->frames && src.next(f)) {
        if (k++ < a->start) continue;
        for (const PersonTruth& p : src.last().truth.persons) people_seen += p.visible_fraction >= 0.5;
        // The world reuses its image buffers: keep a deep copy.
        Frame copy = f;
        copy.color = f.color.clone();
        copy.depth = f.depth.clone();
        copy.points = f.points.clone();
        frames.push_back(std::move(copy));
      }
    }
    if (frames.empty()) throw Error("scenario " + a->scenario, fmt::format("has no frames from frame {}", a->start));

    // The same ground plane for both detectors: ours on the first frame, then fixed (bench detect's rule).
    GroundOptions g = c.ground;
    {
      detect::PeopleDetector probe(c.detector, c.ground);
      const auto r = probe.detect(frames.front());
      if (!r.ground.plane) throw Error("scenario " + a->scenario, "no ground plane found in the first frame");
      const Eigen::Vector4d k = r.ground.plane->coefficients();
      g.mode = GroundMode::Fixed;
      g.coefficients = std::array<double, 4>{k[0], k[1], k[2], k[3]};
    }
    const GroundPlane plane = detect::GroundEstimator(g).update({}).plane.value_or(GroundPlane());
    c.ground = g;

    nlohmann::json results = nlohmann::json::array();
    struct Row {
      std::string depth;
      double detect_ms, track_ms, total_ms, fps, base_detect_ms = 0, base_track_ms = 0, base_total_ms = 0,
                                                base_fps = 0, ratio = 0;
      std::size_t tracks = 0, base_tracks = 0;
    };
    std::vector<Row> rows;
    for (const std::string& depth : depths) {
      if (!global.quiet && !a->json) spdlog::info("bench track: {} frames at {} depth...", frames.size(), depth);
      const double scale = depth == "vga" ? 1.0 : depth == "qvga" ? 0.5 : 0.25;
      std::vector<Frame> scaled;
      scaled.reserve(frames.size());
      for (const Frame& f : frames) scaled.push_back(withDepthScale(f, scale));

      // (a) ours: detection + tracking.
      {  // warm-up (allocations, caches): one untimed frame on a throwaway pipeline
        track::TrackingPipeline warm(c);
        warm.process(scaled.front());
      }
      track::TrackingPipeline pipeline(c);
      std::vector<double> det_ms, trk_ms, tot_ms;
      std::size_t track_sum = 0;
      for (const Frame& f : scaled) {
        const track::PipelineResult r = pipeline.process(f);
        det_ms.push_back(r.detect_ms);
        trk_ms.push_back(r.track_ms);
        tot_ms.push_back(r.detect_ms + r.track_ms);
        for (const Track& t : r.tracks.tracks) track_sum += t.state == TrackState::Validated;
      }
      Row row{depth, median(det_ms), median(trk_ms), median(tot_ms), fpsOf(median(tot_ms))};
      row.tracks = track_sum;
      nlohmann::json j = {{"depth", depth},          {"frames", scaled.size()},
                          {"detect_ms", row.detect_ms}, {"track_ms", row.track_ms},
                          {"total_ms", row.total_ms},   {"fps", row.fps},
                          {"validated_track_frames", track_sum}};

#ifdef RGBDP_HAVE_PCL_BASELINE
      // (b) OpenPTrack's architecture: PCL's detector (its own sampling factor for the lower depth
      // resolutions, on the VGA frame), then our tracker on its detections.
      if (baseline == "pcl") {
        baseline::PclPeopleOptions po = baseline::fromDetectorOptions(c.detector);
        po.sampling_factor = int(std::lround(1.0 / scale));
        baseline::PclPeopleDetector pcl(po);
        pcl.detect(frames.front(), plane.coefficients());  // warm-up, untimed
        track::TrackingPipeline tracking(c);  // its tracking half only (processDetections)
        std::vector<double> bd, bt, bc, btot;
        std::size_t btracks = 0;
        for (const Frame& f : frames) {
          DetectionFrame pd = pcl.detect(f, plane.coefficients());
          bd.push_back(pcl.lastMilliseconds());
          bc.push_back(pcl.lastConversionMilliseconds());
          const track::PipelineResult tr =
              tracking.processDetections(f, std::move(pd), plane, po.min_confidence, c.detector.min_confidence_depth);
          bt.push_back(tr.track_ms);
          btot.push_back(bd.back() + bt.back());
          for (const Track& t : tr.tracks.tracks) btracks += t.state == TrackState::Validated;
        }
        row.base_detect_ms = median(bd);
        row.base_track_ms = median(bt);
        row.base_total_ms = median(btot);
        row.base_fps = fpsOf(row.base_total_ms);
        row.ratio = row.base_fps > 0 ? row.fps / row.base_fps : 0.0;
        row.base_tracks = btracks;
        j["baseline_detect_ms"] = row.base_detect_ms;
        j["baseline_conversion_ms"] = median(bc);
        j["baseline_track_ms"] = row.base_track_ms;
        j["baseline_total_ms"] = row.base_total_ms;
        j["baseline_fps"] = row.base_fps;
        j["ratio"] = row.ratio;
        j["baseline_validated_track_frames"] = btracks;
      }
#endif
      if (baseline != "pcl") {
        j["baseline_fps"] = nullptr;
        j["ratio"] = nullptr;
      }
      const Thesis th = thesisFor(depth);
      j["thesis_detector_fps"] = th.detector;
      j["thesis_tracking_fps"] = th.tracking;
      results.push_back(j);
      rows.push_back(row);
    }

    if (a->json) {
      nlohmann::json out = {{"scenario", a->scenario}, {"seed", a->seed}, {"frames", frames.size()},
                            {"start", a->start},       {"baseline", baseline}, {"machine", machine()},
                            {"resolutions", results}};
      std::cout << out.dump(2) << "\n";
      return;
    }
    std::cout << fmt::format(
        "{} frames of {} (seed {}, from frame {}, {:.1f} people at least half visible per frame), single thread, "
        "colour VGA, ground plane fixed (ours on the first frame)\n",
        frames.size(), a->scenario, a->seed, a->start, double(people_seen) / double(frames.size()));
    std::cout << fmt::format("machine: {}\n", machine());
    std::cout << "| depth | ours detect ms | ours track ms | ours total ms | ours fps |";
    if (baseline == "pcl") std::cout << " PCL + our tracker fps | ratio |";
    std::cout << " thesis detector fps (Table 3.1) | thesis detector + tracker fps (Table 3.11) |\n|---|---|---|---|---|";
    if (baseline == "pcl") std::cout << "---|---|";
    std::cout << "---|---|\n";
    for (const Row& r : rows) {
      const Thesis th = thesisFor(r.depth);
      std::cout << fmt::format("| {} | {:.2f} | {:.3f} | {:.2f} | {:.1f} |", r.depth, r.detect_ms, r.track_ms, r.total_ms,
                               r.fps);
      if (baseline == "pcl") std::cout << fmt::format(" {:.1f} | {:.1f}x |", r.base_fps, r.ratio);
      std::cout << fmt::format(" {} | {} |\n", th.detector, th.tracking);
    }
    if (baseline == "pcl")
      for (const Row& r : rows)
        std::cout << fmt::format("  {}: PCL compute() {:.2f} ms + our tracker {:.3f} ms on its detections (median total {:.2f} ms)\n",
                                 r.depth, r.base_detect_ms, r.base_track_ms, r.base_total_ms);
    std::cout << "thesis: PC1, 3.1 GHz quad-core; Table 3.11 is one stream at QQVGA depth\n";
  });
}

}  // namespace rgbd_people::cli
