#pragma once
// Run a scenario (`lpvfe simulate`): the scenario's plant, road, PWM, fault and sensors, then the estimators
// it names on the measured signals, per corner for a full vehicle (Remark 4: one quarter-car observer per
// corner, the LPV observers coupled through the body), and the metrics of each (sim/metrics.h) over the
// scenario's metrics window. Run-time side (BSD): the LPV observer's gains come from a gains file or, when
// none is given, from the caller's `default_design` (the design workflow's defaultDesign, GPL side).
#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "lpvfe/control/ride_metrics.h"
#include "lpvfe/control/series_ride_metrics.h"
#include "lpvfe/io/gains_file.h"
#include "lpvfe/io/json.h"
#include "lpvfe/io/time_series.h"
#include "lpvfe/sim/metrics.h"
#include "lpvfe/sim/scenario.h"
#include "lpvfe/sim/verdict_summary.h"

namespace lpvfe::workflow {

// What the default LPV observer is designed for when a scenario runs without a gains file: the scenario's
// vehicle and sample time, and a road model off by the scenario's observer.road_frequency_error (the
// paper's 15 %): a sine of road_frequency_hz (Hz, > 0), or for 0 the first-order model with road_corner
// (rad/s, 2 pi n_min v of an ISO 8608 road).
struct DefaultDesignRequest {
  std::string vehicle_file;
  double road_frequency_hz = 0.0;
  double road_corner = 0.0;
  double sample_time = 0.0;
};
DefaultDesignRequest defaultDesignRequest(const sim::Scenario& scenario);

struct SimulateOptions {
  std::string gains;                // gains file of the LPV observer; "" = designed by default_design
  std::string output;               // time series written (.csv or .mat, atomically); "" = not written
  bool allow_edited_gains = false;  // use a gains file whose digest no longer matches, with a warning
  // Called once, after the plant ran, when the scenario names estimators and `gains` is "".
  std::function<io::GainsFile(const DefaultDesignRequest&)> default_design;
};

// One estimator on one corner: label = name + corner suffix ("lpv", "smo_fl").
struct EstimatorOutcome {
  std::string label;
  sim::EstimatorMetrics metrics;
  sim::VerdictSummary verdicts;
};

// The ride metrics of one corner (control/ride_metrics.h); corner "" for a quarter car, "fl" ... "rr".
struct CornerRide {
  std::string corner;
  control::RideMetrics metrics;
};

// What a closed-loop run (a scenario with a [control] table, docs/control.md) adds: the controller's own
// estimator's outcome (control/closed_loop_run.h).
struct ClosedLoopOutcome {
  std::string law;
  bool fault_tolerant = false;
  double alpha_hat_end = 1.0;    // mean alpha_hat of the controller's estimator over the window's last fifth
                                 // (full vehicle: the lowest corner's)
  double tolerant_share = 0.0;   // share of the window's samples mapped with alpha_used < 1 (full vehicle:
                                 // that went through the allocation)
  double saturated_share = 0.0;  // share of the window's samples whose request the duty range could not meet
                                 // (quarter car only; 0 on the full vehicle)
  double max_abs_state = 0.0;    // m: bounded means stable
  bool finite = true;
};

struct SimulateResult {
  io::TimeSeries series;  // columns of sim/plant_simulation.h and sim/estimation_run.h
  std::vector<EstimatorOutcome> estimators;  // in the scenario's order, corner by corner
  std::vector<std::string> warnings;         // the gains file's load warnings
  double wall_time = 0.0;                    // s, from the start of the plant to the written output
  // The ride metrics over the metrics window (docs/control.md), open or closed loop: per corner, and on the
  // full vehicle the body's (heave at the centre of gravity, pitch, roll).
  std::vector<CornerRide> ride;
  std::optional<control::BodyRideMetrics> body_ride;
  std::optional<ClosedLoopOutcome> closed_loop;  // when the scenario has a [control] table
};

// The checks `lpvfe simulate` makes before any work: options.output is none of the inputs (unless
// overwrite_input; `output_name` names it in the message, e.g. "-o"), and the run fits in memory and on the
// output's file system (run_size.h). InputError otherwise.
void refuseUnsafeOutput(const sim::Scenario& scenario, const std::string& scenario_path, const SimulateOptions& options,
                        const std::string& output_name, bool overwrite_input);

// Runs `scenario`: open loop with the [pwm] duty, or, when the scenario has a [control] table, the closed
// loop of plant, sensors, LPV estimator and semi-active controller (control/closed_loop_run.h, or
// control/full_vehicle_closed_loop.h on a full vehicle; the observer's gains as for the estimators), whose
// series has the plant's columns plus the controller's (control/closed_loop_series.h). Progress ("simulate: t = ..."), the designed
// observer, each estimator's metrics, the verdicts' warnings and the written file go to `log`. InputError
// for a gains file whose sample time differs from the scenario's dt, or an unknown estimator.
SimulateResult simulate(const sim::Scenario& scenario, const SimulateOptions& options, std::ostream& log);

// The JSON summary of `lpvfe simulate --json` (docs/interfaces.md): scenario, output, samples, duration, dt,
// wall_time, estimators (rmse, bias_end, settle_time, detect_delay, false_alarms and the verdict figures per
// label), warnings, ride ({"corner": metrics} for a quarter car; {"fl", "fr", "rl", "rr", "body"} for a full
// vehicle; the metrics by their ride_metrics.h names), and control (law, fault_tolerant, alpha_hat_end,
// tolerant_share, saturated_share, max_abs_state, finite) or null for an open-loop run.
io::Json summaryJson(const SimulateResult& result, const sim::Scenario& scenario, const std::string& scenario_path,
                     const std::string& output);

}  // namespace lpvfe::workflow
