#pragma once
// Runs fault estimators over a logged or simulated time series, sample by sample, exactly as they would
// run online, and appends their outputs (DESIGN.md section 4):
//   alpha_hat_<name>   the estimate after each sample
//   alarm_<name>       1 while the fault alarm is raised (fault_alarm.h), else 0
//   rho_<name>         the healthy damper force its damper model computed, N
//   updating_<name>    1 while alpha is being updated, 0 while it is held (|rho| < rho_eps)
// Input columns: t, z_def, zs_ddot, d_c and optionally z_def_dot (a measured rate), all finite (the callers
// check the log first: log_checks.h). `suffix` selects a corner of a full-vehicle run ("_fl", ...).
#include <memory>
#include <string>
#include <vector>

#include "lpvfe/estimation/fault_alarm.h"
#include "lpvfe/estimation/fault_estimator.h"
#include "lpvfe/io/time_series.h"

namespace lpvfe::sim {

void runEstimators(io::TimeSeries& series, std::vector<std::unique_ptr<estimation::FaultEstimator>>& estimators,
                   const estimation::AlarmOptions& alarm, double sample_time, const std::string& suffix = "");

}  // namespace lpvfe::sim
