#include "lpvfe/estimation/online_damper_model.h"

#include <cmath>

namespace lpvfe::estimation {

OnlineDamperModel::OnlineDamperModel(const vehicle::DamperParameters& damper, const DerivativeFilterOptions& filter)
    : damper_(damper), filter_(filter), decay_(std::exp(-filter.sample_time / damper.tau)) {}

void OnlineDamperModel::reset() {
  filter_ = DerivativeFilter(filter_.options());
  force_ = 0.0;
}

double OnlineDamperModel::step(const SensorSample& sample, double* z_def_dot_used) {
  const double filtered = filter_.step(sample.z_def);  // keep the filter running even when a rate is given
  const double rate = std::isnan(sample.z_def_dot) ? filtered : sample.z_def_dot;
  if (z_def_dot_used != nullptr) *z_def_dot_used = rate;
  const double rho = force_;
  force_ = decay_ * force_ + (1.0 - decay_) * damper_.saturatedStaticForce(sample.z_def, rate, sample.d_c);
  return rho;
}

}  // namespace lpvfe::estimation
