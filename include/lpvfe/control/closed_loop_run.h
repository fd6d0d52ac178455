#pragma once
// A closed-loop quarter-car run (docs/control.md): per sample of the scenario's dt, the plant (the
// scenario's quarter-car, road, fault and plant damper), the sensors (z_def, z_s'' with the scenario's noise),
// the run-time LPV estimator of a gains file with its verdict, and the semi-active controller, whose duty is
// applied over the next sample (zero-order hold; the scenario's [pwm] is not used).
//
// Order within sample k (t = k dt): the plant's outputs at t; the sensors measure them; the controller
// computes d_c[k] from the measurements and the estimator's alpha_hat and verdict after sample k - 1; the
// estimator steps on (z_def[k], z_s''[k], d_c[k]) (its output lags by its rate estimator's delay, 6 samples
// at 1 kHz by default); the metrics take the true values at t; the plant advances to t + dt with d_c[k].
// The estimate the controller sees can be corrupted on purpose (robustness runs): alpha_offset is added to
// alpha_hat (alpha_override, if given, replaces alpha_hat first), and verdict_override replaces the verdict
// (e.g. a wrongly raised "degraded"). The estimator itself always runs on the true data.
// Units: SI (m, m/s, m/s^2, N, s); duties and alpha are fractions.
#include <optional>
#include <vector>

#include "lpvfe/control/ride_metrics.h"
#include "lpvfe/control/semi_active_controller.h"
#include "lpvfe/estimation/fault_verdict.h"
#include "lpvfe/estimation/lpv_observer.h"
#include "lpvfe/io/gains_file.h"
#include "lpvfe/sim/scenario.h"
#include "lpvfe/vehicle/time_integration.h"

namespace lpvfe::control {

struct ClosedLoopSpec {
  sim::Scenario scenario;  // a quarter-car plant (linear or nonlinear); duration, dt, road, fault, sensors
  ControllerSpec controller;
  // (controller.travel_limit is the metrics' travel limit)
  double alpha_offset = 0.0;   // added to alpha_hat before the controller sees it
  std::optional<double> alpha_override;  // replaces alpha_hat (before the offset) for the controller
  std::optional<estimation::Verdict> verdict_override;  // replaces the verdict the controller sees
  estimation::LpvObserverOptions observer;
  estimation::VerdictOptions verdict;
  vehicle::IntegrationSettings integration;
  bool record = false;  // keep the per-sample traces
};

struct ClosedLoopTraces {
  std::vector<double> t, d_c, request, z_def_dot_hat, u_f, z_def, z_def_dot, zs_ddot, tyre_force, alpha, alpha_hat, alpha_used;
  std::vector<int> verdict;
  // The measured (noisy) sensor signals, the healthy damper's force (model state, N) and the road height (m):
  // with the above, the columns of the plant's time series (closed_loop_series.h).
  std::vector<double> z_def_measured, zs_ddot_measured, f_er_healthy, z_r;
};

struct ClosedLoopResult {
  RideMetrics metrics;     // over the scenario's metrics_window
  double alpha_hat_end = 1.0;  // mean alpha_hat over the last fifth of the metrics window
  double tolerant_share = 0.0; // share of the window's samples mapped with alpha_used < 1
  double saturated_share = 0.0;  // share of the window's samples whose request the duty range could not
                                 // meet (below the passive force at the softest duty, or beyond the hardest)
  double max_abs_state = 0.0;  // max |z_s|, |z_us| over the run, m: bounded means stable
  bool finite = true;          // every state stayed finite
  ClosedLoopTraces traces;     // when spec.record
};

// Throws lpvfe::InputError for a full-vehicle scenario, a gains file whose sample time is not the
// scenario's dt, or a bad controller spec (checkControllerSpec, naming the scenario's source).
ClosedLoopResult runClosedLoop(const ClosedLoopSpec& spec, const io::GainsFile& gains);

// The closed-loop spec of a scenario with a [control] table (scenario.control): the scenario and its
// controller, every other member at its default. Throws lpvfe::InputError naming the scenario's file when
// it has no [control] table.
ClosedLoopSpec closedLoopSpec(const sim::Scenario& scenario);

// The share of a fault's degradation of a metric that the tolerant mode wins back:
// (faulty - tolerant) / (faulty - healthy). NaN when the fault does not degrade the metric by more than
// `min_relative_degradation` of the healthy value (faulty - healthy <= that x |healthy|): a share of a
// difference within the run-to-run spread of the metric is not a measurement (1 / a tiny number).
double recoveredShare(double healthy, double faulty, double tolerant, double min_relative_degradation = 0.02);

}  // namespace lpvfe::control
