// rgbd-people bench detect: our detector and PCL's GroundBasedPeopleDetectionApp on the same frames,
// in the same process, single thread; per-frame medians and their ratio (docs/results.md).
#include <spdlog/spdlog.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli.h"
#include "rgbd_people/config/config.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/detect/people_detector.h"
#include "rgbd_people/io/jsonl.h"
#include "rgbd_people/sim/scenario.h"
#include "rgbd_people/sim/world.h"
#ifdef RGBDP_HAVE_PCL_BASELINE
#include "rgbd_people/baseline/pcl_people.h"
#endif

namespace rgbd_people::cli {

namespace {

double peakRssMb() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return 0.0;
}

}  // namespace

void addBench(CLI::App& app, Global& global) {
  CLI::App* bench = app.add_subcommand("bench", "speed benchmarks against the released implementations");
  bench->require_subcommand(1);
  addBenchTrack(*bench, global);
  CLI::App* cmd = bench->add_subcommand(
      "detect", "time our people detector and PCL's GroundBasedPeopleDetectionApp on the same frames");
  struct Args {
    std::vector<std::string> inputs;
    std::string baseline = "pcl", scenario, depth = "vga", write_detections;
    std::uint64_t seed = 1;
    std::size_t frames = 30;
    int repeat = 3;
    bool json = false, profile = false;
    SourceFlags flags;
    DetectorFlags detector;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("inputs", a->inputs, "recordings, PCD files or folders, image-pair folders");
  cmd->add_option("--scenario", a->scenario, "also time frames of a synthetic-world scenario (simulate --list)");
  cmd->add_option("--seed", a->seed, "seed of --scenario");
  cmd->add_option("--baseline", a->baseline, "pcl (PCL's GroundBasedPeopleDetectionApp) or none")
      ->check(CLI::IsMember({"pcl", "none"}));
  cmd->add_option("--frames", a->frames, "frames per input")->capture_default_str();
  cmd->add_option("--repeat", a->repeat, "runs per frame (the median is kept)")->capture_default_str()->check(CLI::Range(1, 100));
  cmd->add_option("--depth", a->depth, "depth resolution for our detector: vga, qvga, qqvga (colour stays)")
      ->check(CLI::IsMember({"vga", "qvga", "qqvga"}));
  cmd->add_flag("--json", a->json, "print a JSON summary");
  cmd->add_option("--write-detections", a->write_detections,
                  "folder: every candidate of both detectors as ours.jsonl and pcl.jsonl (first input), for eval detect");
  cmd->add_flag("--profile", a->profile, "print our time per stage");
  // The ground of both detectors: --ground, else ours on each input's first frame (with --camera-height
  // as its prior); --svm: PCL's SVM file, used by both.
  a->detector.add(*cmd);
  a->flags.add(*cmd, /*max_frames=*/false);  // --frames is the count per input here
  cmd->callback([&global, a] {
    resolveConfig(global);
    Config c = global.config;
    a->detector.apply(c);
    if (a->inputs.empty() && a->scenario.empty()) throw Error("bench detect", "give inputs or --scenario NAME");
    if (a->baseline == "pcl") {
      if (c.detector.svm_file.empty())
        throw Error("bench detect", "PCL's detector needs its SVM file: --svm FILE (../shared/data/pcl-people-svm)");
      c.detector.classifier = ImageClassifier::Pcl;  // the same classifier on both sides
    }
#ifndef RGBDP_HAVE_PCL_BASELINE
    if (a->baseline == "pcl") throw Error("bench detect", "this build has no PCL baseline (PCL was not found at configure time)");
#endif
    const double depth_scale = a->depth == "vga" ? 1.0 : a->depth == "qvga" ? 0.5 : 0.25;
    // Frames of every input, in memory.
    struct Input {
      std::string name;
      std::vector<Frame> frames;
    };
    std::vector<Input> inputs;
    for (const std::string& path : a->inputs) {
      auto src = openFrameSource(path, a->flags.options(global));
      Input in{path, {}};
      Frame f;
      while (in.frames.size() < a->frames && src->next(f)) in.frames.push_back(f);
      if (in.frames.empty()) throw Error(path, "holds no frames");
      inputs.push_back(std::move(in));
    }
    if (!a->scenario.empty()) {
      sim::WorldSource src(sim::scenario(a->scenario, a->seed), c, a->seed);
      Input in{"scenario " + a->scenario, {}};
      Frame f;
      // Every 5th frame with at least one fully visible person in it.
      while (in.frames.size() < a->frames && src.next(f)) {
        bool visible = false;
        for (const PersonTruth& p : src.last().truth.persons) visible = visible || p.visible_fraction > 0.9;
        if (visible && f.index % 5 == 0) in.frames.push_back(f);
      }
      if (in.frames.empty()) throw Error("scenario " + a->scenario, "no frame with a fully visible person");
      inputs.push_back(std::move(in));
    }
    std::vector<double> ours_ms, pcl_ms, conv_ms;
    std::vector<double> st_points, st_voxel, st_ground, st_cluster, st_sub, st_classify;
    std::size_t n_frames = 0, ours_dets = 0, pcl_dets = 0, matched = 0;
    nlohmann::json per_input = nlohmann::json::array();
    DetectionsJsonlWriter ours_out, pcl_out;
    if (!a->write_detections.empty()) {
      std::filesystem::create_directories(a->write_detections);
      ours_out.open(a->write_detections + "/ours.jsonl");
      if (a->baseline == "pcl") pcl_out.open(a->write_detections + "/pcl.jsonl");
    }
    bool first_input = true;
    for (const Input& in : inputs) {
      if (!global.quiet && !a->json)
        spdlog::info("bench detect: {}: {} frames x {} runs{}...", in.name, in.frames.size(), a->repeat,
                     a->baseline == "pcl" ? ", ours and PCL's" : "");
      // The same ground plane for both: given, or ours on the first frame.
      GroundOptions g = c.ground;
      if (g.mode != GroundMode::Fixed) {
        detect::PeopleDetector probe(c.detector, c.ground);
        const auto r = probe.detect(in.frames.front());
        if (!r.ground.plane)
          throw Error(in.name, "no ground plane found in the first frame: give --camera-height H or --ground a,b,c,d");
        const Eigen::Vector4d k = r.ground.plane->coefficients();
        g.mode = GroundMode::Fixed;
        g.coefficients = std::array<double, 4>{k[0], k[1], k[2], k[3]};
      }
      const GroundPlane plane = detect::GroundEstimator(g).update({}).plane.value_or(GroundPlane());
      detect::PeopleDetector ours(c.detector, g);
#ifdef RGBDP_HAVE_PCL_BASELINE
      std::unique_ptr<baseline::PclPeopleDetector> pcl;
      if (a->baseline == "pcl") {
        baseline::PclPeopleOptions po = baseline::fromDetectorOptions(c.detector);
        po.sampling_factor = int(std::lround(1.0 / depth_scale));  // PCL's own way to lower the depth resolution
        pcl = std::make_unique<baseline::PclPeopleDetector>(po);
      }
#endif
      std::vector<double> in_ours, in_pcl;
      for (const Frame& frame : in.frames) {
        const Frame scaled = withDepthScale(frame, depth_scale);
        std::vector<double> o, p, cv_;
        detect::DetectionResult r;
        for (int k = 0; k < a->repeat; ++k) {
          r = ours.detect(scaled);
          o.push_back(r.profile.total_ms);
        }
        ours_ms.push_back(median(o));
        in_ours.push_back(ours_ms.back());
        st_points.push_back(r.profile.points_ms);
        st_voxel.push_back(r.profile.voxel_ms);
        st_ground.push_back(r.profile.ground_ms);
        st_cluster.push_back(r.profile.cluster_ms);
        st_sub.push_back(r.profile.subcluster_ms);
        st_classify.push_back(r.profile.classify_ms);
        ours_dets += r.frame.detections.size();
        if (first_input && ours_out.isOpen()) {
          DetectionFrame all = r.frame;
          all.detections.clear();
          for (const auto& cand : r.candidates) all.detections.push_back(cand.detection);
          ours_out.write(all);
        }
#ifdef RGBDP_HAVE_PCL_BASELINE
        if (pcl) {
          DetectionFrame pd;
          for (int k = 0; k < a->repeat; ++k) {
            pd = pcl->detect(frame, plane.coefficients());
            p.push_back(pcl->lastMilliseconds());
            cv_.push_back(pcl->lastConversionMilliseconds());
          }
          pcl_ms.push_back(median(p));
          conv_ms.push_back(median(cv_));
          in_pcl.push_back(pcl_ms.back());
          pcl_dets += pd.detections.size();
          if (first_input && pcl_out.isOpen()) {
            DetectionFrame all = pd;
            all.frame = frame.index;
            all.stamp = frame.stamp;
            all.detections = pcl->lastCandidates();
            pcl_out.write(all);
          }
          std::vector<bool> used(pd.detections.size(), false);
          for (const Detection& d : r.frame.detections)
            for (std::size_t i = 0; i < pd.detections.size(); ++i) {
              const Eigen::Vector3d diff = d.camera_xyz - pd.detections[i].camera_xyz;
              if (!used[i] && std::hypot(diff.x(), diff.z()) < 0.3) {
                used[i] = true;
                ++matched;
                break;
              }
            }
        }
#endif
        ++n_frames;
      }
      first_input = false;
      per_input.push_back({{"input", in.name}, {"frames", in.frames.size()}, {"ours_ms_median", median(in_ours)},
                           {"pcl_ms_median", median(in_pcl)}});
    }
    if (ours_out.isOpen()) ours_out.commit();
    if (pcl_out.isOpen()) pcl_out.commit();
    const double ours_med = median(ours_ms), pcl_med = median(pcl_ms);
    const double speedup = ours_med > 0 && pcl_med > 0 ? pcl_med / ours_med : 0.0;
    if (a->json) {
      nlohmann::json j = {{"frames", n_frames},
                          {"depth", a->depth},
                          {"ours_ms_median", ours_med},
                          {"ours_fps", ours_med > 0 ? 1000.0 / ours_med : 0.0},
                          {"ours_detections", ours_dets},
                          {"inputs", per_input},
                          {"peak_rss_mb", peakRssMb()},
                          {"profile_ms_median",
                           {{"points", median(st_points)}, {"voxel", median(st_voxel)}, {"ground", median(st_ground)},
                            {"clustering", median(st_cluster)}, {"subclustering", median(st_sub)},
                            {"hog", median(st_classify)}}}};
      if (a->baseline == "pcl") {
        j["pcl_ms_median"] = pcl_med;
        j["pcl_conversion_ms_median"] = median(conv_ms);
        j["speedup"] = speedup;
        j["pcl_detections"] = pcl_dets;
        j["matched_detections"] = matched;
      }
      std::cout << j.dump(2) << "\n";
      return;
    }
    std::cout << fmt::format("{} frames, our depth {}, single thread, median of {} runs per frame\n", n_frames, a->depth,
                             a->repeat);
    std::cout << fmt::format("  ours: {:8.2f} ms/frame ({:.1f} fps), {} detections\n", ours_med,
                             ours_med > 0 ? 1000.0 / ours_med : 0.0, ours_dets);
    if (a->baseline == "pcl")
      std::cout << fmt::format("  PCL : {:8.2f} ms/frame in compute() (+{:.2f} ms building its cloud), {} detections, "
                               "{} matched within 0.3 m\n  speedup: {:.2f}x\n",
                               pcl_med, median(conv_ms), pcl_dets, matched, speedup);
    if (a->profile)
      std::cout << fmt::format("  our stages (median ms): points {:.2f}, voxel {:.2f}, ground {:.2f}, clustering {:.2f}, "
                               "sub-clustering {:.2f}, HOG {:.2f}\n",
                               median(st_points), median(st_voxel), median(st_ground), median(st_cluster),
                               median(st_sub), median(st_classify));
    std::cout << fmt::format("  peak RSS {:.0f} MB\n", peakRssMb());
  });
}

}  // namespace rgbd_people::cli
