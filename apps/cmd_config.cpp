// rgbd-people config dump | check
#include <iostream>

#include "cli.h"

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
  CLI::App* check = cmd->add_subcommand("check", "validate a config file (unknown keys, types, values)");
  check->add_option("file", *file, "YAML config file")->required();
  check->callback([&global, file] {
    resolveConfig(global);
    Config c = global.config;
    loadConfigFile(*file, c);
    std::cout << *file << ": ok\n";
  });
}

}  // namespace rgbd_people::cli
