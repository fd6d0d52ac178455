// The time series of a recorded closed-loop run. See closed_loop_series.h.
#include "lpvfe/control/closed_loop_series.h"

#include <stdexcept>

namespace lpvfe::control {

io::TimeSeries closedLoopSeries(const ClosedLoopResult& result, const std::string& source) {
  const ClosedLoopTraces& r = result.traces;
  if (r.t.empty()) throw std::invalid_argument("closedLoopSeries: the run was not recorded (spec.record = false)");
  io::TimeSeries series;
  series.source = source;
  series.add("t", r.t);
  series.add("z_def", r.z_def_measured);
  series.add("zs_ddot", r.zs_ddot_measured);
  series.add("d_c", r.d_c);
  series.add("F_ER", r.u_f);
  series.add("F_ER_healthy", r.f_er_healthy);
  series.add("alpha", r.alpha);
  series.add("z_def_true", r.z_def);
  series.add("z_def_dot_true", r.z_def_dot);
  series.add("zs_ddot_true", r.zs_ddot);
  series.add("z_r", r.z_r);
  series.add("u_request", r.request);
  series.add("alpha_hat_control", r.alpha_hat);
  series.add("alpha_used", r.alpha_used);
  std::vector<double> verdict(r.verdict.begin(), r.verdict.end());
  series.add("verdict_control", std::move(verdict));
  return series;
}

}  // namespace lpvfe::control
