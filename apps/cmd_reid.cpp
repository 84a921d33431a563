// rgbd-people reid ...: short-term re-identification (thesis 4.1; docs/reid.md).
#include "cli.h"

namespace rgbd_people::cli {

void addReid(CLI::App& app, Global& global) {
  (void)global;
  auto* reid = app.add_subcommand("reid", "re-identification: evaluate, benchmark, enrol and identify people");
  reid->require_subcommand(1);
}

}  // namespace rgbd_people::cli
