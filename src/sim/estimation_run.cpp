#include "lpvfe/sim/estimation_run.h"

namespace lpvfe::sim {

void runEstimators(io::TimeSeries& series, std::vector<std::unique_ptr<estimation::FaultEstimator>>& estimators,
                   const estimation::AlarmOptions& alarm_options, double sample_time, const std::string& suffix) {
  const auto& z_def = series.column("z_def" + suffix);
  const auto& zs_ddot = series.column("zs_ddot" + suffix);
  const auto& d_c = series.column("d_c" + suffix);
  const std::vector<double>* rate = series.has("z_def_dot" + suffix) ? &series.column("z_def_dot" + suffix) : nullptr;
  const std::size_t n = series.rows();
  for (auto& estimator : estimators) {
    estimator->reset();
    estimation::FaultAlarm alarm(alarm_options, sample_time);
    std::vector<double> alpha_hat(n), alarm_on(n), rho(n), updating(n);
    for (std::size_t k = 0; k < n; ++k) {
      estimation::SensorSample sample;
      sample.z_def = z_def[k];
      sample.zs_ddot = zs_ddot[k];
      sample.d_c = d_c[k];
      if (rate != nullptr) sample.z_def_dot = (*rate)[k];
      const estimation::EstimatorOutput out = estimator->step(sample);
      alpha_hat[k] = out.alpha_hat;
      rho[k] = out.rho;
      updating[k] = out.alpha_updating ? 1.0 : 0.0;
      alarm_on[k] = alarm.step(out.alpha_hat, out.alpha_updating).active ? 1.0 : 0.0;
    }
    const std::string name = estimator->name() + suffix;
    series.add("alpha_hat_" + name, std::move(alpha_hat));
    series.add("alarm_" + name, std::move(alarm_on));
    series.add("rho_" + name, std::move(rho));
    series.add("updating_" + name, std::move(updating));
  }
}

}  // namespace lpvfe::sim
