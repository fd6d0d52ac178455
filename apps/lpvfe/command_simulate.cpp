// lpvfe simulate SCENARIO [-o RUN.csv] [--json]: runs a scenario file's plant, road, PWM, fault and sensors
// and writes the time series of DESIGN.md section 4 (columns: sim/plant_simulation.h).
#include <chrono>
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "lpvfe/io/json.h"
#include "lpvfe/io/scenario_file.h"
#include "lpvfe/io/time_series.h"
#include "lpvfe/sim/plant_simulation.h"

namespace lpvfe::cli {
namespace {

struct SimulateOptions {
  std::string scenario;
  std::string output;
  bool json = false;
};

std::string defaultOutput(const std::string& scenario) {
  return (std::filesystem::path("out") / (std::filesystem::path(scenario).stem().string() + ".csv")).string();
}

int runSimulate(const SimulateOptions& options) {
  const sim::Scenario scenario = io::loadScenario(options.scenario);
  const std::string output = options.output.empty() ? defaultOutput(options.scenario) : options.output;
  // The default out/ directory is created; a directory the user names must exist (a typo is bad input).
  if (options.output.empty()) std::filesystem::create_directories(std::filesystem::path(output).parent_path());
  const auto start = std::chrono::steady_clock::now();
  sim::SimulationOptions simulation;
  double next_report = 10.0;
  simulation.progress = [&](double t) {
    if (t + 1e-9 < next_report) return;
    next_report += 10.0;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cerr << "simulate: t = " << t << " / " << scenario.duration << " s (" << elapsed << " s elapsed)\n";
  };
  const io::TimeSeries series = sim::simulatePlant(scenario, simulation);
  io::writeTimeSeries(series, output);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cerr << "simulate: wrote " << series.rows() << " samples of " << series.names.size() << " columns to "
            << output << " in " << elapsed << " s\n";
  if (!scenario.estimators.empty()) {
    std::cerr << "simulate: note: this version simulates the plant and sensors only; the estimators listed in "
                 "[estimators] are not run by it\n";
  }
  if (options.json) {
    io::Json summary;
    summary["scenario"] = options.scenario;
    summary["output"] = output;
    summary["samples"] = series.rows();
    summary["duration"] = scenario.duration;
    summary["dt"] = scenario.dt;
    summary["wall_time"] = elapsed;
    summary["estimators"] = io::Json::object();
    std::cout << summary.dump() << "\n";
  }
  return 0;
}

}  // namespace

void registerSimulate(CLI::App& app) {
  static SimulateOptions options;
  auto* sub = app.add_subcommand("simulate", "Simulate a scenario file and write the time series (CSV or MAT)");
  sub->add_option("SCENARIO", options.scenario, "scenario file (TOML), e.g. scenarios/paper-sim.toml")->required();
  sub->add_option("-o,--output", options.output, "output time series, .csv or .mat (default out/<scenario>.csv)");
  sub->add_flag("--json", options.json, "print a one-line JSON summary on stdout");
  addCommand(sub, [] { return guarded("simulate", [] { return runSimulate(options); }); });
}

}  // namespace lpvfe::cli
