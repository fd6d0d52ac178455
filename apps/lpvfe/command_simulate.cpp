// lpvfe simulate SCENARIO [--gains G] [-o RUN.csv] [--json]: runs a scenario file's plant, road, PWM, fault
// and sensors, then the estimators it names on the measured signals (exactly as `lpvfe estimate` runs them
// on a log), and writes the time series of docs/interfaces.md (columns: sim/plant_simulation.h and
// sim/estimation_run.h) and the metrics (sim/metrics.h). Without --gains the LPV observer is designed with
// the built-in defaults for the scenario's vehicle and a road model whose frequency is off by the
// scenario's observer.road_frequency_error (the paper's 15 %).
#include <chrono>
#include <filesystem>
#include <cmath>
#include <iostream>

#include "lpvfe/error.h"

#include "command_api.h"
#include "commands.h"
#include "estimator_setup.h"
#include "gains_loading.h"
#include "run_size.h"
#include "lpvfe/io/output_guard.h"
#include "lpvfe/io/gains_file.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/sim/estimation_run.h"
#include "lpvfe/sim/metrics.h"
#include "lpvfe/vehicle/fault_profile.h"
#include "lpvfe/io/json.h"
#include "lpvfe/io/scenario_file.h"
#include "lpvfe/io/time_series.h"
#include "lpvfe/sim/plant_simulation.h"
#include "lpvfe/sim/verdict_summary.h"

namespace lpvfe::cli {
namespace {

std::string defaultOutput(const std::string& scenario) {
  return (std::filesystem::path("out") / (std::filesystem::path(scenario).stem().string() + ".csv")).string();
}

}  // namespace

int runSimulate(const SimulateOptions& options) {
  const sim::Scenario scenario = io::loadScenario(options.scenario);
  const std::string output = options.output.empty() ? defaultOutput(options.scenario) : options.output;
  io::refuseOverwritingInputs(output, options.output.empty() ? "the default output" : "-o",
                              {{"the scenario", options.scenario}, {"--gains", options.gains}}, options.overwrite_input);
  std::vector<std::string> warnings;
  refuseRunsThatDoNotFit(scenario, options.scenario, output);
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
  io::TimeSeries series = sim::simulatePlant(scenario, simulation);

  // Estimators, per corner for a full vehicle (Remark 4: one quarter-car observer per corner).
  io::Json metrics = io::Json::object();
  if (!scenario.estimators.empty()) {
    io::GainsFile gains;
    if (!options.gains.empty()) {
      gains = loadGains(options.gains, options.allow_edited_gains, "simulate", &warnings);
    } else {
      const std::string corner_vehicle = scenario.vehicle;  // a full-vehicle file also reads as one corner
      const bool sine = scenario.road.kind == vehicle::RoadSpec::Kind::kSine;
      const double frequency = sine ? scenario.road.frequency * (1.0 + scenario.road_frequency_error) : 0.0;
      gains = defaultGains(corner_vehicle, frequency, 2.0 * M_PI * scenario.road.iso_n_min * scenario.road.speed, scenario.dt);
      std::cerr << "simulate: designed the LPV observer with the defaults (" << gains.scheduling << ", road model "
                << gains.road_model << " " << gains.road_parameter << " rad/s)\n";
    }
    if (std::abs(gains.sample_time - scenario.dt) > 1e-9 * scenario.dt) {
      throw InputError(options.gains + ": its sample time " + std::to_string(gains.sample_time) +
                       " s differs from the scenario's dt = " + std::to_string(scenario.dt) + " s");
    }
    const bool full = scenario.plant == sim::PlantModel::kFullVehicle;
    const std::vector<std::string> suffixes = full ? std::vector<std::string>(sim::kCornerSuffixes.begin(), sim::kCornerSuffixes.end())
                                                   : std::vector<std::string>{""};
    // On a full vehicle the LPV observers of the four corners run together, each corner's chassis
    // acceleration corrected for the other corners' forces (estimation/coupled_corner_observers.h).
    std::vector<std::string> per_corner = scenario.estimators;
    if (full && std::erase(per_corner, std::string("lpv")) > 0) {
      sim::runCoupledLpv(series, gains, io::loadFullVehicle(scenario.vehicle), defaultVerdict(), scenario.dt);
    }
    for (std::size_t c = 0; c < suffixes.size(); ++c) {
      auto estimators = makeEstimators(full ? per_corner : scenario.estimators, gains);
      sim::runEstimators(series, estimators, defaultVerdict(), scenario.dt, suffixes[c]);
      const vehicle::FaultProfile fault(full && c < scenario.corner_faults.size() ? scenario.corner_faults[c] : scenario.fault);
      for (const std::string& name : scenario.estimators) {
        const sim::EstimatorMetrics m = sim::computeMetrics(series, name, scenario.metrics_window[0], scenario.metrics_window[1],
                                                            fault.onset(), fault.lastChangeStart(), suffixes[c]);
        io::Json entry = {{"rmse", m.rmse},
                          {"bias_end", m.bias_end},
                          {"settle_time", m.settle_time},
                          {"detect_delay", m.detect_delay},
                          {"false_alarms", m.false_alarms}};
        const sim::VerdictSummary verdicts = sim::summarizeVerdicts(series, name, gains.rho_max, suffixes[c]);
        entry.update(sim::toJson(verdicts));
        for (const std::string& w : sim::verdictWarnings(verdicts, name + suffixes[c], gains.rho_max)) {
          std::cerr << "simulate: warning: " << w << "\n";
        }
        metrics[name + suffixes[c]] = entry;
        std::cerr << "simulate: " << name << suffixes[c] << ": rmse " << m.rmse << ", bias_end " << m.bias_end
                  << ", settle_time " << m.settle_time << " s, detect_delay " << m.detect_delay << " s, false_alarms "
                  << m.false_alarms << "\n";
      }
    }
  }
  io::writeTimeSeries(series, output);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cerr << "simulate: wrote " << series.rows() << " samples of " << series.names.size() << " columns to "
            << output << " in " << elapsed << " s\n";
  if (options.json) {
    io::Json summary;
    summary["scenario"] = options.scenario;
    summary["output"] = output;
    summary["samples"] = series.rows();
    summary["duration"] = scenario.duration;
    summary["dt"] = scenario.dt;
    summary["wall_time"] = elapsed;
    summary["estimators"] = metrics;
    summary["warnings"] = warnings;
    std::cout << summary.dump() << "\n";
  }
  return 0;
}

void registerSimulate(CLI::App& app) {
  static SimulateOptions options;
  auto* sub = app.add_subcommand("simulate", "Simulate a scenario file and write the time series (CSV or MAT)");
  sub->add_option("SCENARIO", options.scenario, "scenario file (TOML), e.g. scenarios/paper-sim.toml")->required();
  sub->add_option("--gains", options.gains, "gains file for the LPV observer (default: designed with the defaults)");
  sub->add_option("-o,--output", options.output, "output time series, .csv or .mat (default out/<scenario>.csv)");
  addAllowEditedGainsFlag(sub, options.allow_edited_gains);
  sub->add_flag("--overwrite-input", options.overwrite_input, "allow -o to name the scenario or the gains file itself");
  sub->add_flag("--json", options.json, "print a one-line JSON summary on stdout");
  addCommand(sub, [] { return guarded("simulate", &options.json, [] { return runSimulate(options); }); });
}

}  // namespace lpvfe::cli
