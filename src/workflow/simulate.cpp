#include "lpvfe/workflow/simulate.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "lpvfe/control/closed_loop_run.h"
#include "lpvfe/control/closed_loop_series.h"
#include "lpvfe/control/full_vehicle_closed_loop.h"
#include "lpvfe/control/semi_active_controller.h"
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
    log << "simulate: designed the LPV observer with the defaults (" << io::toName(gains.scheduling) << ", road model "
        << io::toName(gains.road_model) << " " << gains.road_parameter << " rad/s)\n";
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

// The ride metrics of every corner (and the body) of an open-loop series, from its columns
// (control/series_ride_metrics.h: the tyre force reconstructed from the wheel's equation of motion).
void addSeriesRide(const sim::Scenario& scenario, SimulateResult& result) {
  control::SeriesRideOptions options;
  options.travel_limit = scenario.control ? scenario.control->travel_limit : control::SeriesRideOptions{}.travel_limit;
  options.window_start = scenario.metrics_window[0];
  options.window_end = scenario.metrics_window[1];
  if (scenario.plant == sim::PlantModel::kFullVehicle) {
    const vehicle::FullVehicleParameters car = io::loadFullVehicle(scenario.vehicle);
    for (std::size_t c = 0; c < sim::kCornerSuffixes.size(); ++c) {
      const std::string suffix = sim::kCornerSuffixes[c];
      result.ride.push_back({suffix.substr(1), control::cornerRideMetrics(result.series, suffix, car.corners[c], options)});
    }
    result.body_ride = control::bodyRideMetrics(result.series, vehicle::FullVehicle(car), options);
    return;
  }
  vehicle::VehicleParameters corner = io::loadVehicle(scenario.vehicle);
  // The linear plant uses the linear spring (vehicle/quarter_car.h).
  if (scenario.plant == sim::PlantModel::kQuarterCarLinear) corner.spring = vehicle::SpringNonlinearity{};
  result.ride.push_back({"", control::cornerRideMetrics(result.series, "", corner, options)});
}

// The closed loop of a scenario with a [control] table: its series, its metrics from the plant's own tyre
// force, and the controller's outcome.
void runClosedLoopScenario(const sim::Scenario& scenario, const io::GainsFile& gains, SimulateResult& result, std::ostream& log) {
  control::ClosedLoopSpec spec = control::closedLoopSpec(scenario);
  spec.record = true;
  const control::ClosedLoopResult run = control::runClosedLoop(spec, gains);
  result.series = control::closedLoopSeries(run, scenario.source);
  result.ride.push_back({"", run.metrics});
  ClosedLoopOutcome outcome;
  outcome.law = control::toString(spec.controller.law);
  outcome.fault_tolerant = spec.controller.fault_tolerant;
  outcome.alpha_hat_end = run.alpha_hat_end;
  outcome.tolerant_share = run.tolerant_share;
  outcome.saturated_share = run.saturated_share;
  outcome.max_abs_state = run.max_abs_state;
  outcome.finite = run.finite;
  log << "simulate: closed loop, " << outcome.law << (outcome.fault_tolerant ? " (fault-tolerant)" : "") << ": wk_rms "
      << run.metrics.wk_rms << " m/s^2, tyre_load_ratio " << run.metrics.tyre_load_ratio << ", travel_used "
      << run.metrics.travel_used << ", alpha_hat_end " << run.alpha_hat_end << "\n";
  if (!run.finite) log << "simulate: warning: the closed loop diverged (a state became infinite or NaN)\n";
  result.closed_loop = outcome;
}

// The full vehicle's closed loop (per corner laws, coupled estimators, the allocation when fault-tolerant).
void runFullVehicleClosedLoopScenario(const sim::Scenario& scenario, const io::GainsFile& gains, SimulateResult& result,
                                      std::ostream& log) {
  control::FullVehicleClosedLoopSpec spec;
  spec.scenario = scenario;
  spec.controller = *scenario.control;
  spec.record = true;
  control::FullVehicleClosedLoopResult run = control::runFullVehicleClosedLoop(spec, gains);
  result.series = std::move(run.series);
  for (std::size_t c = 0; c < sim::kCornerSuffixes.size(); ++c) {
    result.ride.push_back({std::string(sim::kCornerSuffixes[c]).substr(1), run.corners[c]});
  }
  result.body_ride = run.body;
  ClosedLoopOutcome outcome;
  outcome.law = control::toString(spec.controller.law);
  outcome.fault_tolerant = spec.controller.fault_tolerant;
  outcome.alpha_hat_end = *std::min_element(run.alpha_hat_end.begin(), run.alpha_hat_end.end());
  outcome.tolerant_share = run.allocated_share;
  outcome.max_abs_state = run.max_abs_state;
  outcome.finite = run.finite;
  log << "simulate: full-vehicle closed loop, " << outcome.law << (outcome.fault_tolerant ? " (fault-tolerant, allocation)" : "")
      << ": body wk_rms " << run.body.wk_rms << " m/s^2, lowest alpha_hat_end " << outcome.alpha_hat_end << "\n";
  if (!run.finite) log << "simulate: warning: the closed loop diverged (a state became infinite or NaN)\n";
  result.closed_loop = outcome;
}

io::Json rideJson(const control::RideMetrics& m) {
  return {{"wk_rms", m.wk_rms},
          {"vdv", m.vdv},
          {"body_rms", m.body_rms},
          {"tyre_load_ratio", m.tyre_load_ratio},
          {"travel_used", m.travel_used},
          {"z_def_rms", m.z_def_rms},
          {"damper_energy", m.damper_energy},
          {"damper_energy_returned", m.damper_energy_returned}};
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
  std::optional<io::GainsFile> gains;
  if (scenario.control) {
    // The controller's estimator needs its gains before the plant runs.
    gains = observerGains(scenario, options, log, result.warnings);
    if (scenario.plant == sim::PlantModel::kFullVehicle) {
      runFullVehicleClosedLoopScenario(scenario, *gains, result, log);
    } else {
      runClosedLoopScenario(scenario, *gains, result, log);
    }
  } else {
    result.series = sim::simulatePlant(scenario, simulation);
    addSeriesRide(scenario, result);
  }
  if (!scenario.estimators.empty()) {
    if (!gains) gains = observerGains(scenario, options, log, result.warnings);
    result.estimators = runEstimators(scenario, *gains, result.series, log);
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
  summary["output"] = output.empty() ? io::Json(nullptr) : io::Json(output);  // null: no time series written
  summary["samples"] = result.series.rows();
  summary["duration"] = scenario.duration;
  summary["dt"] = scenario.dt;
  summary["wall_time"] = result.wall_time;
  summary["estimators"] = metrics;
  summary["warnings"] = result.warnings;
  io::Json ride = io::Json::object();
  for (const CornerRide& corner : result.ride) ride[corner.corner.empty() ? "corner" : corner.corner] = rideJson(corner.metrics);
  if (result.body_ride) {
    const control::BodyRideMetrics& b = *result.body_ride;
    ride["body"] = {{"wk_rms", b.wk_rms}, {"vdv", b.vdv}, {"heave_rms", b.heave_rms}, {"pitch_rms", b.pitch_rms}, {"roll_rms", b.roll_rms}};
  }
  summary["ride"] = ride;
  if (result.closed_loop) {
    const ClosedLoopOutcome& c = *result.closed_loop;
    summary["control"] = {{"law", c.law},
                          {"fault_tolerant", c.fault_tolerant},
                          {"alpha_hat_end", c.alpha_hat_end},
                          {"tolerant_share", c.tolerant_share},
                          {"saturated_share", c.saturated_share},
                          {"max_abs_state", c.max_abs_state},
                          {"finite", c.finite}};
  } else {
    summary["control"] = nullptr;
  }
  return summary;
}

}  // namespace lpvfe::workflow
