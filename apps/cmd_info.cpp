// rgbd-people info <input>: what a recording, file or folder holds.
#include <algorithm>
#include <optional>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <regex>

#include <spdlog/spdlog.h>

#include "cli.h"
#include "json_number.h"
#include "rgbd_people/config/config.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/io/disparity_pgm.h"
#include "rgbd_people/io/image_pairs.h"
#include "rgbd_people/io/intrinsics_yaml.h"
#include "rgbd_people/io/pcd.h"
#include "rgbd_people/io/recording.h"
#include "rgbd_people/io/skeleton_io.h"
#ifdef RGBDP_HAVE_ROSBAG
#include "rgbd_people/io/bag.h"
#endif

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;  // keeps the fields in the order they are written

namespace rgbd_people::cli {

namespace {

json intrinsicsJson(const Intrinsics& k) {
  return {{"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy}, {"width", k.width}, {"height", k.height}};
}

std::string kindOf(const FrameSource& s) {
  if (dynamic_cast<const RecordingSource*>(&s)) return "recording";
  if (dynamic_cast<const PcdSource*>(&s)) return "pcd";
  if (dynamic_cast<const ImagePairSource*>(&s)) return "image-pairs";
  if (dynamic_cast<const DisparityPgmSource*>(&s)) return "disparity-pgm";
  if (fs::path(s.name()).extension() == ".bag") return "ros-bag";
  return "frames";
}

// Skeleton inputs: MSR Action3D (*_skeleton3D.txt) and UTKinect-Action3D (joints_sNN_eMM.txt).
enum class SkeletonKind { None, Msr, Utk };

SkeletonKind skeletonKind(const fs::path& p) {
  static const std::regex msr(R"(.*_skeleton3D\.txt)"), utk(R"(joints_s\d+_e\d+\.txt)");
  auto kindOfName = [&](const std::string& n) {
    if (std::regex_match(n, msr)) return SkeletonKind::Msr;
    if (std::regex_match(n, utk)) return SkeletonKind::Utk;
    return SkeletonKind::None;
  };
  if (fs::is_regular_file(p)) return kindOfName(p.filename().string());
  if (fs::is_directory(p)) {
    for (const auto& e : fs::directory_iterator(p)) {
      const SkeletonKind k = kindOfName(e.path().filename().string());
      if (k != SkeletonKind::None) return k;
    }
  }
  return SkeletonKind::None;
}

json skeletonInfo(const std::string& path, SkeletonKind kind, const Global& global) {
  std::vector<SkeletonSequence> seqs;
  const bool folder = fs::is_directory(path);
  if (kind == SkeletonKind::Msr)
    seqs = folder ? readMsrAction3dDataset(path, global.config.io)
                  : std::vector<SkeletonSequence>{readMsrAction3dSkeleton(path, global.config.io)};
  else
    seqs = folder ? readUtkinectDataset(path, "actionLabel.txt", global.config.io)
                  : std::vector<SkeletonSequence>{readUtkinectJoints(path, global.config.io)};
  json out = {{"input", path}, {"kind", kind == SkeletonKind::Msr ? "msr-action3d" : "utkinect-action3d"},
              {"sequences", seqs.size()}};
  std::size_t frames = 0, skeletons = 0, segments = 0;
  json list = json::array();
  for (const SkeletonSequence& s : seqs) {
    std::size_t sk = 0;
    for (const SkeletonFrame& f : s.frames) sk += f.skeletons.size();
    frames += s.frames.size();
    skeletons += sk;
    segments += s.segments.size();
    json item = {{"name", s.name}, {"frames", s.frames.size()}, {"skeletons", sk},
                 {"joint_set", toString(s.joint_set)}};
    if (!s.action.empty()) item["action"] = s.action;
    if (s.subject >= 0) item["subject"] = s.subject;
    if (!s.segments.empty()) item["segments"] = s.segments.size();
    list.push_back(item);
  }
  out["frames"] = frames;
  out["skeletons"] = skeletons;
  out["labelled_segments"] = segments;
  out["per_sequence"] = list;
  return out;
}

json frameInfo(const std::string& path, const SourceOptions& options, std::size_t max_frames, const Global& global) {
  std::unique_ptr<FrameSource> source = openFrameSource(path, options);
  spdlog::debug("{}: opened as {}", path, kindOf(*source));
  json out = {{"input", path}, {"kind", kindOf(*source)}};
  if (auto n = source->frameCount()) out["frame_count"] = *n;
  const std::size_t total = std::min(source->frameCount().value_or(max_frames), max_frames);
  Progress progress("reading", total, !global.quiet);
  Frame f;
  std::size_t n = 0, with_color = 0, with_pose = 0, with_odometry = 0;
  double t0 = 0, t1 = 0, valid_min = 1, valid_max = 0, valid_sum = 0;
  float zmin = INFINITY, zmax = -INFINITY;
  std::vector<float> sample;  // a strided sample of valid depths for the median
  while (n < max_frames && source->next(f)) {
    if (n == 0) {
      t0 = f.stamp;
      if (f.hasDepth()) {
        out["depth_resolution"] = std::to_string(f.depth.cols) + "x" + std::to_string(f.depth.rows);
        out["depth_intrinsics"] = intrinsicsJson(f.depth_intrinsics);
      }
      if (f.hasColor()) {
        out["color_resolution"] = std::to_string(f.color.cols) + "x" + std::to_string(f.color.rows);
        out["color_intrinsics"] = intrinsicsJson(f.color_intrinsics);
      }
      out["organized_cloud"] = f.hasPoints();
      // Where the intrinsics came from and the image size they were calibrated at (issue 21: four
      // numbers hold at the input's own size; six numbers and files name their size).
      std::optional<Intrinsics> given;
      json g;
      if (options.intrinsics) {
        g["from"] = "--intrinsics";
        if (!options.intrinsics_any_size) given = *options.intrinsics;
      } else if (!options.intrinsics_file.empty()) {
        g["from"] = options.intrinsics_file;
        given = readIntrinsicsYaml(options.intrinsics_file);
      }
      if (!g.empty()) {
        const Intrinsics& used = f.hasDepth() ? f.depth_intrinsics : f.color_intrinsics;
        g["calibrated_at"] = given ? std::to_string(given->width) + "x" + std::to_string(given->height)
                                   : std::string("the input's own size (four numbers)");
        if (given && (given->width != used.width || given->height != used.height))
          g["rescaled_to"] = std::to_string(used.width) + "x" + std::to_string(used.height);
        out["intrinsics_given"] = g;
      }
    }
    t1 = f.stamp;
    with_color += f.hasColor();
    with_pose += f.sensor_pose.has_value();
    with_odometry += f.odometry.has_value();
    if (f.hasDepth()) {
      const double frac = static_cast<double>(f.validDepthCount()) / f.depth.total();
      valid_min = std::min(valid_min, frac);
      valid_max = std::max(valid_max, frac);
      valid_sum += frac;
      for (int v = 0; v < f.depth.rows; ++v) {
        const float* row = f.depth.ptr<float>(v);
        for (int u = 0; u < f.depth.cols; ++u) {
          const float z = row[u];
          if (!(z > 0) || !std::isfinite(z)) continue;
          zmin = std::min(zmin, z);
          zmax = std::max(zmax, z);
          if (((u * 7 + v * 13) & 15) == 0) sample.push_back(z);
        }
      }
    }
    ++n;
    progress.update(n);
  }
  out["frames_read"] = n;
  out["time_span"] = {{"first", t0}, {"last", t1}, {"duration", t1 - t0},
                      {"mean_rate_hz", n > 1 && t1 > t0 ? (n - 1) / (t1 - t0) : 0.0}};
  out["frames_with_color"] = with_color;
  out["frames_with_sensor_pose"] = with_pose;
  out["frames_with_odometry"] = with_odometry;
  if (n > 0 && out.contains("depth_resolution")) {
    json d = {{"valid_fraction_mean", valid_sum / n}, {"valid_fraction_min", valid_min},
              {"valid_fraction_max", valid_max}};
    if (!sample.empty()) {
      std::nth_element(sample.begin(), sample.begin() + sample.size() / 2, sample.end());
      d["min_m"] = zmin;
      d["max_m"] = zmax;
      d["median_m"] = sample[sample.size() / 2];
    }
    out["depth"] = d;
  }
  if (const auto* rec = dynamic_cast<const RecordingSource*>(source.get())) {
    const RecordingInfo& info = rec->info();
    out["name"] = info.name;
    out["created_by"] = info.created_by;
    std::size_t persons = 0, skeletons = 0, gt_frames = 0;
    for (std::size_t i = 0; i < rec->records().size(); ++i)
      if (const FrameTruth* t = rec->truth(i)) {
        ++gt_frames;
        persons += t->persons.size();
        for (const PersonTruth& p : t->persons) skeletons += p.skeleton.has_value() + p.tracker_skeleton.has_value();
      }
    out["ground_truth"] = {{"frames", gt_frames}, {"person_instances", persons}, {"skeletons", skeletons},
                           {"actions", rec->actions().size()}};
    if (!info.metadata.empty()) out["metadata"] = info.metadata;
  }
#ifdef RGBDP_HAVE_ROSBAG
  if (const BagLayout* bag = bagLayoutOf(*source)) {
    // Every topic with its type, encoding and count, which ones the reader uses (and which it found
    // by itself), and how far the colour is from the depth it is paired with: computed when the bag
    // was opened.
    const BagLayout& layout = *bag;
    json topics = json::array();
    for (const BagTopic& t : layout.topics) {
      json o = {{"topic", t.topic}, {"type", t.type}, {"messages", t.messages}};
      if (!t.encoding.empty()) o["encoding"] = t.encoding;
      if (!t.role.empty()) o["used_as"] = t.role;
      topics.push_back(o);
    }
    out["bag_topics"] = topics;
    if (!layout.picked.empty()) out["bag_topics_found"] = layout.picked;
    if (layout.ros.bag_points_topic.empty())
      out["color_pairing"] = {{"depth_frames", layout.depth_frames},
                              {"with_color", layout.paired_frames},
                              {"max_pair_interval_s", layout.ros.bag_max_pair_interval},
                              {"median_gap_s", cli::number(layout.median_gap)},
                              {"max_gap_s", cli::number(layout.max_gap)}};
    std::size_t persons = 0;
    const std::vector<FrameTruth> truth = readBagTruth(path, options.ros);
    for (const FrameTruth& t : truth) persons += t.persons.size();
    out["ground_truth"] = {{"frames", truth.size()}, {"person_instances", persons}, {"topic", options.ros.bag_truth_topic}};
  }
#endif
  return out;
}

void printHuman(const json& j, int indent = 0) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    std::cout << std::string(indent, ' ') << it.key() << ":";
    if (it->is_object()) {
      std::cout << "\n";
      printHuman(*it, indent + 2);
    } else if (it->is_array()) {
      std::cout << "\n";
      for (const json& e : *it) std::cout << std::string(indent + 2, ' ') << "- " << e.dump() << "\n";
    } else if (it->is_string()) {
      std::cout << " " << it->get<std::string>() << "\n";
    } else {
      std::cout << " " << it->dump() << "\n";
    }
  }
}

}  // namespace

void addInfo(CLI::App& app, Global& global) {
  CLI::App* cmd = app.add_subcommand("info", "print what a recording, PCD, image-pair folder, PGM or skeleton file holds");
  struct Args {
    std::string input;
    bool json = false;
    SourceFlags flags;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("input", a->input, "file or folder")->required();
  cmd->add_flag("--json", a->json, "print one JSON object instead of text");
  a->flags.add(*cmd);
  cmd->callback([&global, a] {
    resolveConfig(global);
    if (!fs::exists(a->input)) throw Error(a->input, "no such file or folder");
    const SkeletonKind sk = skeletonKind(a->input);
    const json out = sk != SkeletonKind::None ? skeletonInfo(a->input, sk, global)
                                              : frameInfo(a->input, a->flags.options(global), a->flags.frameLimit(), global);
    if (a->json) std::cout << out.dump(2) << "\n";
    else printHuman(out);
  });
}

}  // namespace rgbd_people::cli
