#pragma once
// Runs fault estimators over a logged or simulated time series, sample by sample, exactly as they would
// run online, and appends their outputs (docs/interfaces.md):
//   alpha_hat_<name>   the estimate after each sample
//   alarm_<name>       1 while the fault alarm is raised (fault_alarm.h), else 0
//   rho_<name>         the healthy damper force its damper model computed, N
//   updating_<name>    1 while alpha is being updated, 0 while it is held (|rho| < rho_eps)
//   verdict_<name>     the verdict's code (estimation/fault_verdict.h): 0 not_excited, 1 healthy,
//                      2 degraded, 3 model_mismatch
// Input columns: t, z_def, zs_ddot, d_c and optionally z_def_dot (a measured rate), all finite (the callers
// check the log first: log_checks.h). `suffix` selects a corner of a full-vehicle run ("_fl", ...).
// Row k holds what the estimator reported after sample k: with the centred rate estimate
// (estimation/rate_estimator.h) that is its estimate for the sample delay() rows earlier.
#include <memory>
#include <string>
#include <vector>

#include "lpvfe/estimation/fault_verdict.h"
#include "lpvfe/estimation/fault_estimator.h"
#include "lpvfe/io/gains_file.h"
#include "lpvfe/io/time_series.h"
#include "lpvfe/vehicle/full_vehicle_parameters.h"

namespace lpvfe::sim {

void runEstimators(io::TimeSeries& series, std::vector<std::unique_ptr<estimation::FaultEstimator>>& estimators,
                   const estimation::VerdictOptions& verdict, double sample_time, const std::string& suffix = "");

// The LPV observers of a full vehicle's four corners, run together so that each corner's chassis
// acceleration is corrected for the other corners' forces (estimation/coupled_corner_observers.h; off
// with `compensate` false). Reads the corner columns (z_def_fl, ...) and writes the same columns as
// runEstimators with the suffixes _fl, _fr, _rl, _rr.
void runCoupledLpv(io::TimeSeries& series, const io::GainsFile& gains, const vehicle::FullVehicleParameters& body,
                   const estimation::VerdictOptions& verdict, double sample_time, bool compensate = true);

}  // namespace lpvfe::sim
