// rgbd-people config dump | check
#include <iostream>
#include <string>
#include <vector>

#include "rgbd_people/core/error.h"

#include "cli.h"
#include "rgbd_people/config/config.h"

namespace rgbd_people::cli {

void addConfig(CLI::App& app, Global& global) {
  CLI::App* cmd = app.add_subcommand("config", "print or check configuration files");
  cmd->require_subcommand(1);
  auto markdown = std::make_shared<bool>(false);
  CLI::App* dump = cmd->add_subcommand("dump", "print every parameter with its value (defaults + --config + --set) as YAML");
  dump->add_flag("--markdown", *markdown, "print the parameter table of docs/parameters.md instead");
  dump->callback([&global, markdown] {
    resolveConfig(global);
    std::cout << (*markdown ? parametersMarkdown() : dumpConfigYaml(global.config));
  });
  auto file = std::make_shared<std::string>();
  CLI::App* check = cmd->add_subcommand(
      "check", "validate a config file: unknown keys and types, then every value against its allowed range");
  check->add_option("file", *file, "YAML config file")->required();
  check->callback([&global, file] {
    resolveConfig(global);
    Config c = global.config;
    loadConfigFile(*file, c);
    const std::vector<std::string> problems = configProblems(c);
    if (problems.empty()) {
      std::cout << *file << ": ok\n";
      return;
    }
    // Every out-of-range value, one line each "<file> (<section>.<key>): <what is allowed>".
    for (std::size_t i = 0; i + 1 < problems.size(); ++i) {
      const std::string& p = problems[i];
      std::cerr << "rgbd-people: error: " << *file << " (" << p.substr(0, p.find(':')) << "):" << p.substr(p.find(':') + 1)
                << "\n";
    }
    const std::string& last = problems.back();
    throw Error(*file + " (" + last.substr(0, last.find(':')) + ")", last.substr(last.find(':') + 2));
  });
}

}  // namespace rgbd_people::cli
