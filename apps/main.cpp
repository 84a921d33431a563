// rgbd-people: the command-line tool. Each subcommand lives in its own cmd_*.cpp.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "cli.h"
#include "rgbd_people/config/config.h"
#include "rgbd_people/core/error.h"
#ifdef RGBDP_HAVE_ROSBAG
#include "rgbd_people/io/bag.h"
#endif

namespace {

std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

/// The name of `names` closest to `word`, when within a third of its length in edits; else "".
std::string closest(const std::string& word, const std::vector<std::string>& names) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(1, word.size() / 3) + 1;
  for (const std::string& n : names) {
    const std::size_t d = editDistance(word, n);
    if (d < best_d) best_d = d, best = n;
  }
  return best;
}

/// A command-line mistake as the README's one line: the command, CLI11's message, a suggestion for a
/// misspelt command or option, and where the help is. Exit status 2 (a usage error).
int usageError(const CLI::App& app, const CLI::ParseError& e, int argc, char** argv) {
  const CLI::App* cur = &app;
  std::string path = "rgbd-people";
  std::vector<std::string> chain;  // the subcommands given, outermost first
  for (;;) {
    const std::vector<const CLI::App*> used = cur->get_subcommands([](const CLI::App* s) { return s->parsed(); });
    if (used.empty()) break;
    cur = used.front();
    chain.push_back(cur->get_name());
    path += " " + cur->get_name();
  }
  std::vector<std::string> commands, options;
  for (const CLI::App* s : cur->get_subcommands([](const CLI::App*) { return true; })) commands.push_back(s->get_name());
  for (const CLI::App* a = cur; a; a = a->get_parent())
    for (const CLI::Option* o : a->get_options())
      for (const std::string& n : o->get_lnames()) options.push_back("--" + n);
  std::string hint;
  for (int i = 1; i < argc && hint.empty(); ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--", 0) == 0) {
      const std::string name = arg.substr(0, arg.find('='));
      if (std::find(options.begin(), options.end(), name) == options.end()) {
        const std::string c = closest(name, options);
        hint = "unknown option " + name + (c.empty() ? "" : " (did you mean " + c + "?)");
      }
    } else if (!commands.empty() && !arg.empty() && arg[0] != '-' &&
               std::find(chain.begin(), chain.end(), arg) == chain.end() &&
               std::find(commands.begin(), commands.end(), arg) == commands.end() &&
               (i == 1 || std::string(argv[i - 1]).rfind("-", 0) != 0)) {
      const std::string c = closest(arg, commands);
      hint = "unknown command '" + arg + "'" + (c.empty() ? "" : " (did you mean '" + c + "'?)");
    }
  }
  std::string message = e.what();
  std::replace(message.begin(), message.end(), '\n', ' ');
  const std::string command = chain.empty() ? "" : path.substr(std::string("rgbd-people ").size()) + ": ";
  std::fprintf(stderr, "rgbd-people: error: %s%s; see %s --help\n", command.c_str(),
               hint.empty() ? message.c_str() : hint.c_str(), path.c_str());
  return 2;
}

}  // namespace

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
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);  // --help, --version
    return usageError(app, e, argc, argv);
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
