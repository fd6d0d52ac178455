#include "lpvfe/sim/estimation_run.h"

#include <array>

#include "lpvfe/estimation/coupled_corner_observers.h"
#include "lpvfe/sim/plant_simulation.h"

namespace lpvfe::sim {
namespace {

// One corner's sensor columns, copied: series.add() reallocates the columns, so a reference would dangle
// once the first estimator's outputs are added.
struct SensorColumns {
  SensorColumns(const io::TimeSeries& series, const std::string& suffix)
      : z_def(series.column("z_def" + suffix)),
        zs_ddot(series.column("zs_ddot" + suffix)),
        d_c(series.column("d_c" + suffix)),
        rate(series.has("z_def_dot" + suffix) ? series.column("z_def_dot" + suffix) : std::vector<double>{}) {}
  estimation::SensorSample at(std::size_t k) const {
    estimation::SensorSample sample;
    sample.z_def = z_def[k];
    sample.zs_ddot = zs_ddot[k];
    sample.d_c = d_c[k];
    if (!rate.empty()) sample.z_def_dot = rate[k];
    return sample;
  }
  std::vector<double> z_def, zs_ddot, d_c, rate;  // rate empty without a measured one
};

// One estimator's output columns, its alarm and its verdict.
struct OutputColumns {
  OutputColumns(std::size_t n, const estimation::VerdictOptions& options, double sample_time)
      : verdict(options, sample_time), alpha_hat(n), alarm_on(n), rho(n), updating(n), verdict_code(n) {}
  void record(std::size_t k, const estimation::EstimatorOutput& out) {
    alpha_hat[k] = out.alpha_hat;
    rho[k] = out.rho;
    updating[k] = out.alpha_updating ? 1.0 : 0.0;
    const estimation::VerdictState state = verdict.step(out.alpha_hat, out.alpha_updating);
    alarm_on[k] = state.alarm.active ? 1.0 : 0.0;
    verdict_code[k] = static_cast<double>(static_cast<int>(state.verdict));
  }
  void addTo(io::TimeSeries& series, const std::string& name) {
    series.add("alpha_hat_" + name, std::move(alpha_hat));
    series.add("alarm_" + name, std::move(alarm_on));
    series.add("rho_" + name, std::move(rho));
    series.add("updating_" + name, std::move(updating));
    series.add("verdict_" + name, std::move(verdict_code));
  }
  estimation::FaultVerdict verdict;
  std::vector<double> alpha_hat, alarm_on, rho, updating, verdict_code;
};

}  // namespace

void runEstimators(io::TimeSeries& series, std::vector<std::unique_ptr<estimation::FaultEstimator>>& estimators,
                   const estimation::VerdictOptions& verdict_options, double sample_time, const std::string& suffix) {
  const SensorColumns in(series, suffix);
  const std::size_t n = series.rows();
  for (auto& estimator : estimators) {
    estimator->reset();
    OutputColumns out(n, verdict_options, sample_time);
    for (std::size_t k = 0; k < n; ++k) out.record(k, estimator->step(in.at(k)));
    out.addTo(series, estimator->name() + suffix);
  }
}

void runCoupledLpv(io::TimeSeries& series, const io::GainsFile& gains, const vehicle::FullVehicleParameters& body,
                   const estimation::VerdictOptions& verdict_options, double sample_time, bool compensate) {
  constexpr std::size_t kCorners = estimation::CoupledCornerObservers::kCorners;
  std::vector<SensorColumns> in;
  std::vector<OutputColumns> out;
  const std::size_t n = series.rows();
  for (std::size_t c = 0; c < kCorners; ++c) {
    in.emplace_back(series, kCornerSuffixes[c]);
    out.emplace_back(n, verdict_options, sample_time);
  }
  estimation::CoupledCornerObservers observers(gains, body, compensate);
  std::array<estimation::SensorSample, kCorners> samples;
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t c = 0; c < kCorners; ++c) samples[c] = in[c].at(k);
    const auto outputs = observers.step(samples);
    for (std::size_t c = 0; c < kCorners; ++c) out[c].record(k, outputs[c]);
  }
  for (std::size_t c = 0; c < kCorners; ++c) out[c].addTo(series, std::string("lpv") + kCornerSuffixes[c]);
}

}  // namespace lpvfe::sim
