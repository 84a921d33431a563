// rgbd-people: the command-line tool. Each subcommand lives in its own cmd_*.cpp.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <iostream>

#include "cli.h"
#include "rgbd_people/config/config.h"
#include "rgbd_people/core/error.h"
#ifdef RGBDP_HAVE_ROSBAG
#include "rgbd_people/io/bag.h"
#endif

int main(int argc, char** argv) {
  using namespace rgbd_people;
#ifdef RGBDP_HAVE_ROSBAG
  registerBagSupport();  // openFrameSource() reads .bag files (docs/ros-bags.md)
#endif
  Config config;  // defaults (docs/parameters.md), then --config, then --set
  cli::Global global(config);
  CLI::App app{"rgbd-people: people detection, tracking, re-identification and action recognition on RGB-D data"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("rgbd-people ") + RGBDP_VERSION);
  app.add_flag("-q,--quiet", global.quiet, "only print warnings and errors");
  app.add_flag("-v,--verbose", global.verbose, "print debugging detail");
  app.add_option("--config", global.config_file, "YAML config file (rgbd-people config dump prints one)");
  app.add_option("--set", global.overrides, "override one parameter: section.key=value (repeatable)");
  app.fallthrough();

  cli::addInfo(app, global);
  cli::addConfig(app, global);
  cli::addConvert(app, global);
  cli::addDemo(app, global);
  cli::addSimulate(app, global);
  cli::addDetect(app, global);
  cli::addTrack(app, global);
  cli::addReid(app, global);
  cli::addBench(app, global);
  cli::addEval(app, global);
  cli::addAction(app, global);
  cli::addActionRecognize(app, global);  // after addAction (the "action" group)
  cli::addActionBench(app, global);       // creates the "action" group when absent
  cli::addSkeleton(app, global);
  cli::addSkeletonDraw(app, global);  // after addSkeleton (the "skeleton" group)

  auto logger = spdlog::stderr_color_mt("rgbd-people");
  logger->set_pattern("%^%l%$: %v");
  spdlog::set_default_logger(logger);
  cli::installInterruptHandlers();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const cli::Interrupted&) {
    std::fprintf(stderr, "rgbd-people: interrupted; unfinished outputs were discarded\n");
    return 130;
  } catch (const Error& e) {
    std::fprintf(stderr, "rgbd-people: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rgbd-people: internal error: %s\n", e.what());
    return 3;
  }
  return 0;
}
