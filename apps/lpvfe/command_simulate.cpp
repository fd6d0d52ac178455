// lpvfe simulate SCENARIO: runs a scenario file and writes the time series.
#include "commands.h"

namespace lpvfe::cli {

void registerSimulate(CLI::App& app) {
  auto* sub = app.add_subcommand("simulate", "Simulate a scenario file and write the time series");
  static std::string scenario;
  sub->add_option("SCENARIO", scenario, "scenario file (TOML)")->required();
  addCommand(sub, [] { return guarded("simulate", [] { return 1; }); });
}

}  // namespace lpvfe::cli
