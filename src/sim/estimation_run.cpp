#include "lpvfe/sim/estimation_run.h"

#include <array>

#include "lpvfe/estimation/coupled_corner_observers.h"
#include "lpvfe/sim/plant_simulation.h"

namespace lpvfe::sim {

void runEstimators(io::TimeSeries& series, std::vector<std::unique_ptr<estimation::FaultEstimator>>& estimators,
                   const estimation::AlarmOptions& alarm_options, double sample_time, const std::string& suffix) {
  // Copies: series.add() below may reallocate the columns, and a reference would dangle for the next
  // estimator.
  const std::vector<double> z_def = series.column("z_def" + suffix);
  const std::vector<double> zs_ddot = series.column("zs_ddot" + suffix);
  const std::vector<double> d_c = series.column("d_c" + suffix);
  const bool measured_rate = series.has("z_def_dot" + suffix);
  const std::vector<double> rate = measured_rate ? series.column("z_def_dot" + suffix) : std::vector<double>{};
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
      if (measured_rate) sample.z_def_dot = rate[k];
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

void runCoupledLpv(io::TimeSeries& series, const io::GainsFile& gains, const vehicle::FullVehicleParameters& body,
                   const estimation::AlarmOptions& alarm_options, double sample_time, bool compensate) {
  constexpr std::size_t kCorners = estimation::CoupledCornerObservers::kCorners;
  struct CornerColumns {
    const std::vector<double>* z_def;
    const std::vector<double>* zs_ddot;
    const std::vector<double>* d_c;
    const std::vector<double>* rate;  // null without a measured rate
  };
  // Pointers into the series: valid until the first series.add() at the end.
  std::array<CornerColumns, kCorners> in{};
  for (std::size_t c = 0; c < kCorners; ++c) {
    const std::string suffix = kCornerSuffixes[c];
    in[c] = {&series.column("z_def" + suffix), &series.column("zs_ddot" + suffix), &series.column("d_c" + suffix),
             series.has("z_def_dot" + suffix) ? &series.column("z_def_dot" + suffix) : nullptr};
  }
  const std::size_t n = series.rows();
  estimation::CoupledCornerObservers observers(gains, body, compensate);
  std::vector<estimation::FaultAlarm> alarms(kCorners, estimation::FaultAlarm(alarm_options, sample_time));
  std::array<std::vector<double>, kCorners> alpha_hat, alarm_on, rho, updating;
  for (std::size_t c = 0; c < kCorners; ++c) {
    alpha_hat[c].resize(n);
    alarm_on[c].resize(n);
    rho[c].resize(n);
    updating[c].resize(n);
  }
  std::array<estimation::SensorSample, kCorners> samples;
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t c = 0; c < kCorners; ++c) {
      samples[c].z_def = (*in[c].z_def)[k];
      samples[c].zs_ddot = (*in[c].zs_ddot)[k];
      samples[c].d_c = (*in[c].d_c)[k];
      if (in[c].rate != nullptr) samples[c].z_def_dot = (*in[c].rate)[k];
    }
    const auto out = observers.step(samples);
    for (std::size_t c = 0; c < kCorners; ++c) {
      alpha_hat[c][k] = out[c].alpha_hat;
      rho[c][k] = out[c].rho;
      updating[c][k] = out[c].alpha_updating ? 1.0 : 0.0;
      alarm_on[c][k] = alarms[c].step(out[c].alpha_hat, out[c].alpha_updating).active ? 1.0 : 0.0;
    }
  }
  for (std::size_t c = 0; c < kCorners; ++c) {
    const std::string name = std::string("lpv") + kCornerSuffixes[c];
    series.add("alpha_hat_" + name, std::move(alpha_hat[c]));
    series.add("alarm_" + name, std::move(alarm_on[c]));
    series.add("rho_" + name, std::move(rho[c]));
    series.add("updating_" + name, std::move(updating[c]));
  }
}

}  // namespace lpvfe::sim
