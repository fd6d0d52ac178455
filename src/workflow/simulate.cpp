#include "lpvfe/workflow/simulate.h"

#include <chrono>
#include <cmath>

#include "lpvfe/error.h"
#include "lpvfe/estimation/estimator_factory.h"
#include "lpvfe/io/output_guard.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/sim/estimation_run.h"
#include "lpvfe/sim/plant_simulation.h"
#include "lpvfe/vehicle/fault_profile.h"
#include "lpvfe/workflow/gains_loading.h"
#include "lpvfe/workflow/run_size.h"
#include "lpvfe/workflow/verdict_defaults.h"

namespace lpvfe::workflow {
namespace {

double since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

io::GainsFile observerGains(const sim::Scenario& scenario, const SimulateOptions& options, std::ostream& log,
                            std::vector<std::string>& warnings) {
  io::GainsFile gains;
  if (!options.gains.empty()) {
    gains = loadGains(options.gains, options.allow_edited_gains, "simulate", log, &warnings);
  } else {
    if (!options.default_design) throw std::invalid_argument("simulate: no gains file and no default design");
    gains = options.default_design(defaultDesignRequest(scenario));
    log << "simulate: designed the LPV observer with the defaults (" << gains.scheduling << ", road model "
        << gains.road_model << " " << gains.road_parameter << " rad/s)\n";
  }
  if (std::abs(gains.sample_time - scenario.dt) > 1e-9 * scenario.dt) {
    throw InputError(options.gains + ": its sample time " + std::to_string(gains.sample_time) +
                     " s differs from the scenario's dt = " + std::to_string(scenario.dt) + " s");
  }
  return gains;
}

// The estimators of every corner over the simulated series, their columns added to it, and their metrics.
std::vector<EstimatorOutcome> runEstimators(const sim::Scenario& scenario, const io::GainsFile& gains,
                                            io::TimeSeries& series, std::ostream& log) {
  const bool full = scenario.plant == sim::PlantModel::kFullVehicle;
  const std::vector<std::string> suffixes = full ? std::vector<std::string>(sim::kCornerSuffixes.begin(), sim::kCornerSuffixes.end())
                                                 : std::vector<std::string>{""};
  // On a full vehicle the LPV observers of the four corners run together, each corner's chassis
  // acceleration corrected for the other corners' forces (estimation/coupled_corner_observers.h).
  std::vector<std::string> per_corner = scenario.estimators;
  if (full && std::erase(per_corner, std::string("lpv")) > 0) {
    sim::runCoupledLpv(series, gains, io::loadFullVehicle(scenario.vehicle), defaultVerdict(), scenario.dt);
  }
  std::vector<EstimatorOutcome> outcomes;
  for (std::size_t c = 0; c < suffixes.size(); ++c) {
    auto estimators = estimation::makeEstimators(full ? per_corner : scenario.estimators, gains);
    sim::runEstimators(series, estimators, defaultVerdict(), scenario.dt, suffixes[c]);
    const vehicle::FaultProfile fault(full && c < scenario.corner_faults.size() ? scenario.corner_faults[c] : scenario.fault);
    for (const std::string& name : scenario.estimators) {
      EstimatorOutcome outcome{name + suffixes[c],
                               sim::computeMetrics(series, name, scenario.metrics_window[0], scenario.metrics_window[1],
                                                   fault.onset(), fault.lastChangeStart(), suffixes[c]),
                               sim::summarizeVerdicts(series, name, gains.rho_max, suffixes[c])};
      for (const std::string& w : sim::verdictWarnings(outcome.verdicts, outcome.label, gains.rho_max)) {
        log << "simulate: warning: " << w << "\n";
      }
      const sim::EstimatorMetrics& m = outcome.metrics;
      log << "simulate: " << outcome.label << ": rmse " << m.rmse << ", bias_end " << m.bias_end << ", settle_time "
          << m.settle_time << " s, detect_delay " << m.detect_delay << " s, false_alarms " << m.false_alarms << "\n";
      outcomes.push_back(std::move(outcome));
    }
  }
  return outcomes;
}

}  // namespace

DefaultDesignRequest defaultDesignRequest(const sim::Scenario& scenario) {
  const bool sine = scenario.road.kind == vehicle::RoadSpec::Kind::kSine;
  // A full-vehicle file also reads as one corner.
  return {scenario.vehicle, sine ? scenario.road.frequency * (1.0 + scenario.road_frequency_error) : 0.0,
          2.0 * M_PI * scenario.road.iso_n_min * scenario.road.speed, scenario.dt};
}

void refuseUnsafeOutput(const sim::Scenario& scenario, const std::string& scenario_path, const SimulateOptions& options,
                        const std::string& output_name, bool overwrite_input) {
  io::refuseOverwritingInputs(options.output, output_name, {{"the scenario", scenario_path}, {"--gains", options.gains}},
                              overwrite_input);
  refuseRunsThatDoNotFit(scenario, scenario_path, options.output);
}

SimulateResult simulate(const sim::Scenario& scenario, const SimulateOptions& options, std::ostream& log) {
  const auto start = std::chrono::steady_clock::now();
  sim::SimulationOptions simulation;
  double next_report = 10.0;
  simulation.progress = [&](double t) {
    if (t + 1e-9 < next_report) return;
    next_report += 10.0;
    log << "simulate: t = " << t << " / " << scenario.duration << " s (" << since(start) << " s elapsed)\n";
  };
  SimulateResult result;
  result.series = sim::simulatePlant(scenario, simulation);
  if (!scenario.estimators.empty()) {
    const io::GainsFile gains = observerGains(scenario, options, log, result.warnings);
    result.estimators = runEstimators(scenario, gains, result.series, log);
  }
  if (!options.output.empty()) io::writeTimeSeries(result.series, options.output);
  result.wall_time = since(start);
  if (!options.output.empty()) {
    log << "simulate: wrote " << result.series.rows() << " samples of " << result.series.names.size() << " columns to "
        << options.output << " in " << result.wall_time << " s\n";
  }
  return result;
}

io::Json summaryJson(const SimulateResult& result, const sim::Scenario& scenario, const std::string& scenario_path,
                     const std::string& output) {
  io::Json metrics = io::Json::object();
  for (const EstimatorOutcome& e : result.estimators) {
    const sim::EstimatorMetrics& m = e.metrics;
    io::Json entry = {{"rmse", m.rmse},
                      {"bias_end", m.bias_end},
                      {"settle_time", m.settle_time},
                      {"detect_delay", m.detect_delay},
                      {"false_alarms", m.false_alarms}};
    entry.update(sim::toJson(e.verdicts));
    metrics[e.label] = entry;
  }
  io::Json summary;
  summary["scenario"] = scenario_path;
  summary["output"] = output;
  summary["samples"] = result.series.rows();
  summary["duration"] = scenario.duration;
  summary["dt"] = scenario.dt;
  summary["wall_time"] = result.wall_time;
  summary["estimators"] = metrics;
  summary["warnings"] = result.warnings;
  return summary;
}

}  // namespace lpvfe::workflow
