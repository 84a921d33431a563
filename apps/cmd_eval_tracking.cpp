// rgbd-people eval tracking --suite ktp-like: the tracking benchmark on the synthetic world.
#include <spdlog/spdlog.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <iostream>

#include "cli.h"
#include "mot_json.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/suites/tracking_suite.h"

namespace rgbd_people::cli {

namespace {
using json = nlohmann::ordered_json;
// eval mot's object; 2D "motp" is the thesis's mean IoU here, the distance form is "motp_distance".
json metricsJson(const eval::MotMetrics& m) {
  json j = motMetricsJson(m, m.iou_distances);
  j["motp_distance"] = j["motp"];
  if (m.iou_distances) j["motp"] = j["motp_iou"];
  return j;
}
}  // namespace

void addEvalTracking(CLI::App& eval, Global& global) {
  CLI::App* cmd = eval.add_subcommand(
      "tracking", "tracking benchmark on the synthetic world: CLEAR MOT 2D/3D, ablations (docs/tracking-benchmark.md)");
  struct Args {
    suites::TrackingSuiteOptions o;
    std::string report;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--suite", a->o.suite, "suite: ktp-like (5 KTP situations x 4 robot motions) | mount-like (4 camera mounts over a floor that returns no depth, with and without the mount given)")->capture_default_str();
  cmd->add_option("--seed", a->o.seed, "seed of the synthetic world")->capture_default_str();
  cmd->add_option("--frames", a->o.frames, "frames per video (0: each scenario's whole duration)")->capture_default_str();
  cmd->add_option("--ablations", a->o.ablations,
                  "none | tracker (variants replayed on the same detections) | all (also detector variants)")
      ->capture_default_str();
  cmd->add_option("--jobs", a->o.jobs, "videos processed in parallel")->capture_default_str();
  cmd->add_option("--min-visible", a->o.min_visible, "ground-truth people less visible than this are don't care")
      ->capture_default_str();
  cmd->add_flag("!--no-stress", a->o.stress, "skip the multi-sensor stress test");
  cmd->add_flag("--reid", a->o.reid,
                "also run the full method with re-identification of new tracks against lost ones (reid, reid_track sections)");
  cmd->add_option("--report", a->report, "folder for report.md, plots (PNG) and per-video CSV");
  cmd->add_flag("--json", a->json, "print the results as one JSON object");
  cmd->callback([&global, a] {
    resolveConfig(global);
    a->o.log = [&global](const std::string& m) {
      if (!global.quiet) spdlog::info("{}", m);
    };
    const suites::TrackingSuiteResult r = suites::runTrackingSuite(global.config, a->o);
    if (!a->report.empty()) suites::writeTrackingReport(a->report, r);
    if (a->json) {
      json j;
      j["suite"] = r.suite;
      j["seed"] = r.seed;
      j["frames"] = r.frames;
      j["overall"] = metricsJson(r.full().d2);
      j["overall"]["hota"] = hotaJson(r.full().h2);
      j["3d"] = metricsJson(r.full().d3);
      j["3d"]["hota"] = hotaJson(r.full().h3);
      json videos = json::object();
      for (const auto& v : r.full().videos) {
        json v2 = metricsJson(v.d2), v3 = metricsJson(v.d3);
        v2["hota"] = hotaJson(v.h2);
        v3["hota"] = hotaJson(v.h3);
        videos[v.video.scenario] = json{{"2d", v2}, {"3d", v3}};
      }
      j["videos"] = videos;
      json variants = json::array();
      for (std::size_t k = 1; k < r.variants.size(); ++k) {
        const auto& v = r.variants[k];
        json jv{{"group", v.group}, {"name", v.name}, {"2d", metricsJson(v.d2)}, {"3d", metricsJson(v.d3)}};
        jv["2d"]["hota"] = hotaJson(v.h2);
        jv["3d"]["hota"] = hotaJson(v.h3);
        if (v.reid)
          jv["linker"] = json{{"decided", v.linker.decided},         {"relinked", v.linker.relinked},
                              {"no_candidate", v.linker.no_candidate}, {"timed_out", v.linker.timed_out},
                              {"from_occluded", v.linker.from_occluded}, {"held_frames", v.linker.held_frames}};
        variants.push_back(jv);
      }
      j["variants"] = variants;
      if (r.stress) j["stress"] = json{{"keep_fraction", r.stress->keep_fraction}, {"frames_offered", r.stress->frames_offered},
                                       {"frames_processed", r.stress->frames_processed}, {"2d", metricsJson(r.stress->d2)}};
      j["detect_ms"] = r.detect_ms;
      j["track_ms"] = r.track_ms;
      if (a->o.reid)
        j["signatures"] = json{{"computed", r.signatures}, {"median_ms", r.signature_ms}, {"misses", r.signature_misses}};
      std::cout << j.dump(2) << "\n";
    } else {
      std::cout << suites::trackingReportMarkdown(r);
    }
  });
}

}  // namespace rgbd_people::cli
