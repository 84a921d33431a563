// rgbd-people convert <input> --output DIR: any readable input to the project's recording format.
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <iostream>

#include "cli.h"
#include "rgbd_people/config/config.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/io/recording.h"
#ifdef RGBDP_HAVE_ROSBAG
#include "rgbd_people/io/bag.h"
#endif

namespace fs = std::filesystem;

namespace rgbd_people::cli {

namespace {
Intrinsics sameCamera(const Intrinsics& first, const Intrinsics& k, const std::string& source) {
  auto close = [](double a, double b, double scale) { return std::abs(a - b) <= 0.005 * scale; };
  if (k.width != first.width || k.height != first.height || !close(k.fx, first.fx, first.fx) ||
      !close(k.fy, first.fy, first.fy) || !close(k.cx, first.cx, first.width) || !close(k.cy, first.cy, first.height))
    throw Error(source, "intrinsics differ from the first frame's: a recording holds one camera");
  return first;
}
}  // namespace

void addConvert(CLI::App& app, Global& global) {
  CLI::App* cmd = app.add_subcommand("convert", "convert PCD, image pairs or disparity PGM input to a recording folder");
  struct Args {
    std::string input, output, color_format = "png";
    bool force = false;
    SourceFlags flags;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("input", a->input, "file or folder")->required();
  cmd->add_option("-o,--output", a->output, "recording folder to write (replaced only when complete)")->required();
  cmd->add_flag("--force", a->force, "replace --output even when it is a folder with other things than a recording");
  cmd->add_option("--color-format", a->color_format, "png (lossless) or jpg")->check(CLI::IsMember({"png", "jpg"}));
  a->flags.add(*cmd);
  cmd->callback([&global, a] {
    resolveConfig(global);
    const SourceOptions options = a->flags.options(global);
    auto source = openFrameSource(a->input, options);
    // Ground truth of the input, when it has some (a recording's, a bag's truth topic): carried
    // over, so that the converted recording has groundtruth.jsonl and gt/gt.txt too.
    std::map<std::int64_t, FrameTruth> truth;
    if (const auto* rec = dynamic_cast<const RecordingSource*>(source.get())) {
      for (std::size_t i = 0; i < rec->records().size(); ++i)
        if (const FrameTruth* t = rec->truth(i)) truth[rec->records()[i].index] = *t;
    }
#ifdef RGBDP_HAVE_ROSBAG
    if (fs::path(a->input).extension() == ".bag")
      if (!options.ros.bag_truth_topic.empty())
        for (FrameTruth& t : readBagTruth(a->input, options.ros)) truth[t.index] = std::move(t);
#endif
    Frame f;
    if (!source->next(f)) throw Error(a->input, "holds no frames");
    RecordingInfo info;
    info.name = a->input;
    info.created_by = "rgbd-people convert";
    info.frame_id = f.frame_id;
    info.depth_scale = global.config.io.depth_scale;
    info.color_format = a->color_format;
    if (f.hasDepth()) info.depth_intrinsics = f.depth_intrinsics;
    else throw Error(a->input, "has no depth: a recording needs depth frames");
    if (f.hasColor()) info.color_intrinsics = f.color_intrinsics;
    RecordingWriter writer(a->output, info, a->force);
    const std::size_t total = std::min(source->frameCount().value_or(a->flags.frameLimit()), a->flags.frameLimit());
    Progress progress("converting", total, !global.quiet);
    std::size_t n = 0;
    do {
      // Intrinsics estimated per frame (organized PCD clouds) wobble in the last digits; one camera
      // per recording, so frames within 0.5 % of the first frame's intrinsics take them.
      if (f.hasDepth()) f.depth_intrinsics = sameCamera(info.depth_intrinsics, f.depth_intrinsics, f.source);
      if (f.hasColor()) f.color_intrinsics = sameCamera(info.color_intrinsics, f.color_intrinsics, f.source);
      const auto t = truth.find(f.index);
      writer.write(f, t == truth.end() ? nullptr : &t->second);
      progress.update(++n);
    } while (n < a->flags.frameLimit() && source->next(f));
    writer.commit();
    progress.finish();
    spdlog::info("wrote {} frames to {}{}", n, a->output,
                 truth.empty() ? std::string() : " with the input's ground truth (groundtruth.jsonl, gt/gt.txt)");
  });
}

}  // namespace rgbd_people::cli
