// rgbd-people skeleton ...: the project's own skeletal tracker (issue 10; docs/skeleton.md).
//   skeleton train   generate the training set from a seed and train the body-part forest
//   skeleton eval    score the estimator and the reference tracker on a generated suite
//   skeleton bench   skeletons per second on one core, with the stage split
#include <spdlog/spdlog.h>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "cli.h"
#include "rgbd_people/config/config.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/pose/forest.h"
#include "rgbd_people/pose/skeleton_estimator.h"
#include "rgbd_people/suites/skeleton_data.h"
#include "json_number.h"

namespace rgbd_people::cli {

namespace {

using json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }


std::string suitesHelp() {
  std::string s = "suite:";
  for (const auto& [name, d] : suites::skeletonSuites()) s += " " + name;
  return s;
}

// The validation views of `skeleton train`: other bodies than the training ones.
int validationFirstBody(const SkeletonTrainOptions& o, int views) {
  return o.first_body_id >= 5000 + views ? 5000 : o.first_body_id + o.images;
}

// Per-pixel accuracy of the forest's most probable class on the labelled crop pixels.
double pixelAccuracy(const pose::BodyPartForest& forest, const pose::TrainingSet& set, const SkeletonOptions& so,
                     std::size_t& pixels) {
  std::size_t right = 0;
  pixels = 0;
  pose::PixelProbabilities probs;
  for (std::size_t i = 0; i < set.size(); ++i) {
    forest.classify(set.crops[i], 1, 0, float(so.background_depth), probs);
    for (std::size_t k = 0; k < probs.pixels.size(); ++k) {
      const cv::Point p = probs.pixels[k];
      const int label = set.labels[i].at<std::uint8_t>(p);
      if (label == pose::kNoLabel) continue;
      cv::Point best;
      cv::minMaxLoc(probs.probs.row(int(k)), nullptr, nullptr, nullptr, &best);
      ++pixels;
      if (best.x == label) ++right;
    }
  }
  return pixels ? double(right) / double(pixels) : 0.0;
}

void addTrain(CLI::App& skeleton, Global& global) {
  CLI::App* cmd = skeleton.add_subcommand("train", "generate the training set from a seed and train the body-part forest");
  struct Args {
    std::uint64_t seed = 1;
    int images = 0, trees = 0, depth = 0, jobs = 0, validation = 300;
    double budget = -1;
    std::string output;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--seed", a->seed, "seed of the generated people, poses and views")->capture_default_str();
  cmd->add_option("--views", a->images, "training views (default: skeleton_train.images)");
  cmd->add_option("--trees", a->trees, "trees (default: skeleton_train.trees)");
  cmd->add_option("--depth", a->depth, "deepest tree level (default: skeleton_train.max_depth)");
  cmd->add_option("--budget-minutes", a->budget, "training time bound (default: skeleton_train.budget_minutes)");
  cmd->add_option("--jobs", a->jobs, "threads (default: skeleton_train.threads)");
  cmd->add_option("--validation", a->validation, "held-out views (other bodies) for the per-pixel accuracy (0: none)")
      ->capture_default_str();
  cmd->add_option("-o,--output", a->output, "model file to write (e.g. models/skeleton_forest.rgbf)")->required();
  cmd->callback([&global, a] {
    resolveConfig(global);
    SkeletonTrainOptions o = global.config.skeleton_train;
    if (a->images > 0) o.images = a->images;
    if (a->trees > 0) o.trees = a->trees;
    if (a->depth > 0) o.max_depth = a->depth;
    if (a->budget >= 0) o.budget_minutes = a->budget;
    if (a->jobs > 0) o.threads = a->jobs;
    if (a->validation < 0 || a->validation > 100000) throw Error("skeleton train", "--validation must lie in [0, 100000]");
    o.validate();
    global.config.skeleton.validate();
    // Also the training's progress: an interrupt stops it between tree levels (no model is written).
    auto info = [&global](const std::string& m) {
      throwIfInterrupted();
      if (!global.quiet) spdlog::info("{}", m);
    };
    const auto t0 = Clock::now();

    std::unique_ptr<Progress> bar;
    auto progress = [&bar, &global](std::size_t done, std::size_t total) {
      if (!bar) bar = std::make_unique<Progress>("skeleton views", total, !global.quiet);
      bar->update(done);
    };
    info("generating " + std::to_string(o.images) + " training views (seed " + std::to_string(a->seed) + ", bodies from " +
         std::to_string(o.first_body_id) + ")");
    pose::TrainingSet set = suites::generateTrainingSet(o, global.config, a->seed, progress);
    bar.reset();
    std::size_t pixels = 0;
    for (const cv::Mat& l : set.labels) pixels += std::size_t(cv::countNonZero(l != pose::kNoLabel));
    const double gen_s = secondsSince(t0);
    info("generated " + std::to_string(set.size()) + " crops, " + std::to_string(pixels) + " labelled pixels in " +
         std::to_string(int(std::lround(gen_s))) + " s (" + std::to_string(1000.0 * gen_s / double(o.images)) +
         " ms per view)");

    const auto t1 = Clock::now();
    const pose::BodyPartForest forest = pose::trainForest(set, o, global.config.skeleton, a->seed, info);
    const double train_s = secondsSince(t1);
    const std::size_t images = set.size();
    set = pose::TrainingSet();  // free the crops before validating
    forest.save(a->output);
    const auto bytes = std::filesystem::file_size(a->output);

    double accuracy = std::nan("");
    std::size_t val_pixels = 0;
    if (a->validation > 0) {
      SkeletonTrainOptions v = o;
      v.images = a->validation;
      v.first_body_id = validationFirstBody(o, a->validation);
      info("validating on " + std::to_string(v.images) + " views of bodies " + std::to_string(v.first_body_id) + "..." +
           std::to_string(v.first_body_id + v.images - 1));
      const pose::TrainingSet val = suites::generateTrainingSet(v, global.config, a->seed, progress);
      bar.reset();
      accuracy = pixelAccuracy(forest, val, global.config.skeleton, val_pixels);
    }
    const double minutes = secondsSince(t0) / 60.0;
    std::printf("skeleton train: %zu images, %zu pixels, %d trees, %zu nodes, %.2f MB, %.1f min (generation %.1f, "
                "training %.1f)\n",
                images, pixels, forest.trees(), forest.nodes(), double(bytes) / 1e6, minutes, gen_s / 60.0,
                train_s / 60.0);
    if (a->validation > 0)
      std::printf("held-out per-pixel accuracy: %.1f %% (%zu pixels of %d views, other bodies)\n", 100.0 * accuracy,
                  val_pixels, a->validation);
    std::printf("model: %s\n", a->output.c_str());
  });
}

json statsJson(const suites::JointErrorStats& s) {
  json j;
  j["mean_error_m"] = number(s.mean_error);
  j["within_10cm"] = s.within;
  j["skeletons"] = s.skeletons;
  j["missing"] = s.missing;
  json per = json::object();
  for (std::size_t i = 0; i < s.mean_error_m.size(); ++i) {
    json p;
    p["mean_error_m"] = number(s.mean_error_m[i]);
    p["within_10cm"] = s.within_10cm[i];
    per[Skeleton::jointName(JointSet::Kinect20, i)] = p;
  }
  j["per_joint"] = per;
  json states = json::object();
  const char* names[3] = {"NotTracked", "Inferred", "Tracked"};
  for (std::size_t st = 0; st < 3; ++st)
    states[names[st]] = {{"joints", s.state_joints[st]}, {"mean_error_m", number(s.state_mean_error_m[st])}};
  j["per_state"] = states;
  return j;
}

std::string cm(double m) {
  if (!std::isfinite(m)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", 100.0 * m);
  return b;
}
std::string pct(double f) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", 100.0 * f);
  return b;
}

void addSkeletonEval(CLI::App& skeleton, Global& global) {
  CLI::App* cmd = skeleton.add_subcommand("eval", "score the estimator and the reference tracker on generated people");
  struct Args {
    suites::SkeletonDataOptions o;
    std::string model;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  a->o.suite = "";
  cmd->add_option("--suite", a->o.suite, suitesHelp())->required();
  cmd->add_option("--seed", a->o.seed, "seed of the generated people")->capture_default_str();
  cmd->add_option("--model", a->model, "forest model file (default: skeleton.model or the shipped one)");
  cmd->add_option("--clips", a->o.clips, "clips (0: the suite's)")->capture_default_str();
  cmd->add_option("--frames", a->o.frames_per_clip, "frames per clip (0: the suite's)")->capture_default_str();
  cmd->add_option("--jobs", a->o.jobs, "threads rendering the views")->capture_default_str();
  cmd->add_flag("--json", a->json, "print the results as JSON");
  cmd->callback([&global, a] {
    resolveConfig(global);
    if (!a->model.empty()) global.config.skeleton.model = a->model;
    std::unique_ptr<Progress> bar;
    a->o.progress = [&bar, &global](std::size_t done, std::size_t total) {
      if (!bar) bar = std::make_unique<Progress>("skeleton eval", total, !global.quiet);
      bar->update(done);
    };
    const suites::SkeletonEvalResult r = suites::runSkeletonSuite(a->o, global.config, [&global](const std::string& m) {
      if (!global.quiet) spdlog::info("{}", m);
    });
    bar.reset();
    if (a->json) {
      json j;
      j["suite"] = r.suite;
      j["seed"] = r.seed;
      j["views"] = r.views;
      j["estimated"] = statsJson(r.estimated);
      j["reference"] = statsJson(r.reference);
      j["ms_per_skeleton"] = r.ms_per_skeleton;
      std::cout << j.dump(2) << "\n";
      return;
    }
    std::printf("Skeleton suite %s (seed %llu): %zu views; estimated %zu skeletons (%zu missing), reference %zu (%zu "
                "missing)\n\n",
                r.suite.c_str(), static_cast<unsigned long long>(r.seed), r.views, r.estimated.skeletons,
                r.estimated.missing, r.reference.skeletons, r.reference.missing);
    std::printf("| joint | estimated error cm | estimated within 10 cm %% | reference error cm | reference within 10 cm %% |\n");
    std::printf("|---|---|---|---|---|\n");
    for (std::size_t i = 0; i < 20; ++i)
      std::printf("| %s | %s | %s | %s | %s |\n", Skeleton::jointName(JointSet::Kinect20, i).c_str(),
                  cm(r.estimated.mean_error_m[i]).c_str(), pct(r.estimated.within_10cm[i]).c_str(),
                  cm(r.reference.mean_error_m[i]).c_str(), pct(r.reference.within_10cm[i]).c_str());
    std::printf("| **all** | %s | %s | %s | %s |\n\n", cm(r.estimated.mean_error).c_str(), pct(r.estimated.within).c_str(),
                cm(r.reference.mean_error).c_str(), pct(r.reference.within).c_str());
    auto states = [](const suites::JointErrorStats& s) {
      std::string out;
      const char* names[3] = {"not tracked", "inferred", "tracked"};
      for (int st = 2; st >= 0; --st)
        out += std::string(st < 2 ? ", " : "") + names[st] + " " + std::to_string(s.state_joints[static_cast<std::size_t>(st)]) +
               " (" + cm(s.state_mean_error_m[static_cast<std::size_t>(st)]) + " cm)";
      return out;
    };
    std::printf("joints by state: estimated %s; reference %s\n", states(r.estimated).c_str(), states(r.reference).c_str());
    std::printf("%.2f ms per skeleton (median, one thread)\n", r.ms_per_skeleton);
  });
}

void addSkeletonBench(CLI::App& skeleton, Global& global) {
  CLI::App* cmd = skeleton.add_subcommand("bench", "skeletons per second on one core (one person at about 2 m)");
  struct Args {
    std::string model;
    int views = 50;
    std::uint64_t seed = 1;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--model", a->model, "forest model file (default: skeleton.model or the shipped one)");
  cmd->add_option("--views", a->views, "generated views timed")->capture_default_str();
  cmd->add_option("--seed", a->seed, "seed of the generated people")->capture_default_str();
  cmd->add_flag("--json", a->json, "print the results as JSON");
  cmd->callback([&global, a] {
    resolveConfig(global);
    if (!a->model.empty()) global.config.skeleton.model = a->model;
    if (a->views < 1 || a->views > 100000) throw Error("skeleton bench", "--views must lie in [1, 100000]");
    pose::SkeletonEstimator estimator(global.config.skeleton);
    suites::SkeletonDataOptions o;
    o.suite = "bench";
    o.seed = a->seed;
    o.clips = a->views;
    o.frames_per_clip = 1;
    const std::vector<suites::SkeletonView> views = suites::generateSkeletonViews(o, global.config);
    std::vector<double> total, classify, proposals, assembly;
    std::size_t skeletons = 0;
    for (int rep = 0; rep < 2; ++rep) {  // the first pass warms the caches up, the second is timed
      for (const suites::SkeletonView& v : views) {
        pose::EstimateDebug d;
        const auto t0 = Clock::now();
        const auto s = estimator.estimate(v.frame, v.mask, -1, std::nullopt, std::nullopt, &d);
        const double ms = 1000.0 * secondsSince(t0);
        if (rep == 0) continue;
        skeletons += s.has_value();
        total.push_back(ms);
        classify.push_back(d.classify_ms);
        proposals.push_back(d.proposals_ms);
        assembly.push_back(d.assembly_ms);
      }
    }
    const double t = median(total);
    if (a->json) {
      json j;
      j["views"] = views.size();
      j["skeletons"] = skeletons;
      j["ms_per_skeleton"] = t;
      j["skeletons_per_second"] = t > 0 ? 1000.0 / t : 0.0;
      j["classify_ms"] = median(classify);
      j["proposals_ms"] = median(proposals);
      j["assembly_ms"] = median(assembly);
      std::cout << j.dump(2) << "\n";
      return;
    }
    std::printf("skeleton bench: %zu views (one person, 1.8-2.2 m, QVGA), %zu skeletons\n", views.size(), skeletons);
    std::printf("median %.2f ms per skeleton = %.0f skeletons per second on one core\n", t, t > 0 ? 1000.0 / t : 0.0);
    std::printf("stages (median ms): classify %.2f, proposals %.2f, assembly %.2f\n", median(classify),
                median(proposals), median(assembly));
  });
}

}  // namespace

void addSkeleton(CLI::App& app, Global& global) {
  CLI::App* skeleton = &commandGroup(app, "skeleton", "the project's own skeletal tracker (docs/skeleton.md)");
  addTrain(*skeleton, global);
  addSkeletonEval(*skeleton, global);
  addSkeletonBench(*skeleton, global);
}

}  // namespace rgbd_people::cli
