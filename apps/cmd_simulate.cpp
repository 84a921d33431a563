// rgbd-people simulate: runs a scenario of the synthetic world and writes a recording with ground truth.
#include <spdlog/spdlog.h>

#include <filesystem>
#include <iostream>

#include "cli.h"
#include "rgbd_people/config/config.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/sim/scenario.h"
#include "rgbd_people/sim/world.h"
#ifdef RGBDP_HAVE_ROSBAG
#include "rgbd_people/io/bag.h"
#endif

namespace rgbd_people::cli {

namespace fs = std::filesystem;

void addSimulate(CLI::App& app, Global& global) {
  CLI::App* cmd = app.add_subcommand(
      "simulate", "generate a synthetic RGB-D recording with exact ground truth (docs/simulator.md)");
  struct Args {
    std::string scenario, output, format, topics;
    std::uint64_t seed = 1;
    std::size_t frames = 0;
    int people = 0;
    bool list = false, print = false, force = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--scenario", a->scenario, "built-in scenario name (see --list) or scenario file (.yaml)");
  cmd->add_option("--seed", a->seed, "seed of everything random (bodies, clothes, paths, noise)");
  cmd->add_option("--frames", a->frames, "number of frames (default: the scenario's duration)");
  cmd->add_option("--people", a->people, "number of people where a built-in scenario leaves it free");
  cmd->add_option("-o,--output", a->output, "recording folder (or .bag file) to write (replaced only when complete)");
  cmd->add_option("--format", a->format,
                  "recording (a recording folder) | bag (a ROS 1 bag, docs/ros-bags.md); default: bag when --output "
                  "ends in .bag")
      ->check(CLI::IsMember({"recording", "bag"}));
  cmd->add_option("--topics", a->topics, "bag topics: depth=/a,color=/b,camera_info=/c,points=/d,odometry=/e,imu=/g,truth=/f");
  cmd->add_flag("--list", a->list, "list the built-in scenarios and exit");
  cmd->add_flag("--print", a->print, "print the scenario as a scenario file (YAML) and exit");
  cmd->add_flag("--force", a->force, "replace --output even when it is a folder with other things than a recording");
  cmd->callback([&global, a] {
    if (a->list) {
      resolveConfig(global);
      for (const auto& [name, description] : sim::builtinScenarios()) {
        // How many of its frames show somebody (scripts and robot path only, no rendering).
        const sim::World world(sim::scenario(name, a->seed, a->people), global.config, a->seed, a->frames);
        const std::string frames = std::to_string(world.frameCount()) + " frames, " +
                                   std::to_string(world.framesWithPeopleInView()) + " with people in view";
        std::cout << name << std::string(name.size() < 32 ? 32 - name.size() : 1, ' ') << description << " ["
                  << frames << "]\n";
      }
      return;
    }
    if (a->scenario.empty()) throw Error("simulate", "--scenario NAME|FILE.yaml is required (--list names the built-in ones)");
    resolveConfig(global);
    const sim::Scenario scenario = sim::scenario(a->scenario, a->seed, a->people);
    if (a->print) {
      std::cout << sim::scenarioToYaml(scenario);
      return;
    }
    if (a->output.empty()) throw Error("simulate", "--output DIR is required");
    const bool bag = a->format == "bag" || (a->format.empty() && fs::path(a->output).extension() == ".bag");
    if (!a->topics.empty() && !bag) throw Error("simulate", "--topics is for --format bag");
    sim::World world(scenario, global.config, a->seed, a->frames);
    Progress progress("simulating", world.frameCount(), !global.quiet);
    if (bag) {
#ifdef RGBDP_HAVE_ROSBAG
      RosOptions ros = global.config.ros;
      if (!a->topics.empty()) applyBagTopics(a->topics, ros);
      BagWriter writer(a->output, ros);
      sim::WorldFrame f;
      while (world.next(f)) {
        writer.write(f.sensor.frame, &f.truth);
        progress.update(writer.framesWritten());
      }
      writer.close();
#else
      throw Error(a->output, "ROS bag support is not built (install ROS 1 with scripts/setup.sh and rebuild; docs/ros.md)");
#endif
    } else {
      sim::writeWorldRecording(world, a->output, [&](std::size_t done, std::size_t) { progress.update(done); },
                               a->force);
    }
    progress.finish();
    const std::size_t in_view = world.framesWithPeopleInView();
    spdlog::info("wrote {} frames of scenario {} (seed {}, {} people; {} frames with people in view) to {}",
                 world.frameCount(), scenario.name, a->seed, world.people().size(), in_view, a->output);
    if (in_view * 4 < world.frameCount())
      spdlog::warn("only {} of the {} frames show a person: the scenario's people enter later or stay out of view "
                   "(--frames N for more of its duration; simulate --list gives each scenario's count)",
                   in_view, world.frameCount());
  });
}

}  // namespace rgbd_people::cli
