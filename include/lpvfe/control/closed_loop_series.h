#pragma once
// The time series of a recorded closed-loop run (closed_loop_run.h, spec.record = true), with the columns of
// the plant's series (sim/plant_simulation.h: t, z_def, zs_ddot, d_c, F_ER, F_ER_healthy, alpha, z_def_true,
// z_def_dot_true, zs_ddot_true, z_r), so that the estimators of `lpvfe simulate` and every reader of a run
// take it as they take an open-loop run, followed by the controller's own columns:
//   u_request          the law's requested delivered force (after the dissipativity clip), N
//   alpha_hat_control  the controller's estimator's alpha_hat (before the robustness runs' corruption,
//                      closed_loop_run.h), fraction
//   alpha_used         the alpha the duty mapping divided by (1 in nominal mode), fraction
//   verdict_control    the controller's estimator's verdict code (estimation/fault_verdict.h)
// F_ER is the delivered force without a force sensor's noise (the closed loop models no force sensor).
#include <string>

#include "lpvfe/control/closed_loop_run.h"
#include "lpvfe/io/time_series.h"

namespace lpvfe::control {

// Throws std::invalid_argument when the run was not recorded (no traces).
io::TimeSeries closedLoopSeries(const ClosedLoopResult& result, const std::string& source);

}  // namespace lpvfe::control
