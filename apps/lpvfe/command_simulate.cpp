// lpvfe simulate SCENARIO [--gains G] [-o RUN.csv | --no-output] [--json]: runs a scenario file
// (workflow/simulate.h) and writes the time series of docs/interfaces.md (not with --no-output: the metrics
// and the JSON summary only) and the metrics. Without --gains the LPV observer is designed
// with the built-in defaults for the scenario's vehicle and a road model whose frequency is off by the
// scenario's observer.road_frequency_error (the paper's 15 %).
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "lpvfe/io/data_directory.h"
#include "lpvfe/io/scenario_file.h"
#include "lpvfe/workflow/design/default_design.h"
#include "lpvfe/workflow/simulate.h"

namespace lpvfe::cli {
namespace {

struct SimulateCommandOptions {
  std::string scenario;
  workflow::SimulateOptions run;
  bool overwrite_input = false;
  bool no_output = false;  // metrics and summary only: no time series written, not even the default one
  bool json = false;
};

int runSimulate(const SimulateCommandOptions& options) {
  // A built-in name ("paper-sim") is a scenario of the data directories; the summary records it as given.
  const std::string scenario_path = io::resolveDataFile("scenarios", options.scenario, "scenario");
  const sim::Scenario scenario = io::loadScenario(scenario_path);
  workflow::SimulateOptions run = options.run;
  const bool named = !run.output.empty();
  if (!named && !options.no_output) run.output = (std::filesystem::path("out") / (std::filesystem::path(options.scenario).stem().string() + ".csv")).string();
  workflow::refuseUnsafeOutput(scenario, scenario_path, run, named ? "-o" : "the default output", options.overwrite_input);
  // The default out/ directory is created; a directory the user names must exist (a typo is bad input).
  if (!named && !options.no_output) std::filesystem::create_directories(std::filesystem::path(run.output).parent_path());
  run.default_design = [](const workflow::DefaultDesignRequest& request) { return workflow::defaultDesign(request); };
  const workflow::SimulateResult result = workflow::simulate(scenario, run, std::cerr);
  if (options.json) std::cout << workflow::summaryJson(result, scenario, options.scenario, run.output).dump() << "\n";
  return 0;
}

}  // namespace

void registerSimulate(CLI::App& app) {
  static SimulateCommandOptions options;
  auto* sub = app.add_subcommand("simulate", "Simulate a scenario file and write the time series (CSV or MAT)");
  sub->add_option("SCENARIO", options.scenario, "scenario file (TOML), or a built-in scenario's name (paper-sim)")->required();
  sub->add_option("--gains", options.run.gains, "gains file for the LPV observer (default: designed with the defaults)");
  auto* output = sub->add_option("-o,--output", options.run.output, "output time series, .csv or .mat (default out/<scenario>.csv)");
  sub->add_flag("--no-output", options.no_output, "write no time series (the metrics and the JSON summary only)")->excludes(output);
  addAllowEditedGainsFlag(sub, options.run.allow_edited_gains);
  sub->add_flag("--overwrite-input", options.overwrite_input, "allow -o to name the scenario or the gains file itself");
  sub->add_flag("--json", options.json, "print a one-line JSON summary on stdout");
  addCommand(sub, [] { return guarded("simulate", &options.json, [] { return runSimulate(options); }); });
}

}  // namespace lpvfe::cli
