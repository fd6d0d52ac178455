#include "lpvfe/estimation/online_damper_model.h"

#include <cmath>

namespace lpvfe::estimation {

OnlineDamperModel::OnlineDamperModel(const vehicle::DamperParameters& damper, const DerivativeFilterOptions& filter)
    : damper_(damper),
      filter_(filter),
      decay_(std::exp(-filter.sample_time / damper.tau)),
      ramp_gain_(1.0 - damper.tau / filter.sample_time * (1.0 - decay_)) {}

void OnlineDamperModel::reset() {
  filter_ = DerivativeFilter(filter_.options());
  force_ = 0.0;
  started_ = false;
}

double OnlineDamperModel::step(const SensorSample& sample, double* z_def_dot_used) {
  const double filtered = filter_.step(sample.z_def);  // keep the filter running even when a rate is given
  const double rate = std::isnan(sample.z_def_dot) ? filtered : sample.z_def_dot;
  if (z_def_dot_used != nullptr) *z_def_dot_used = rate;
  if (started_) {
    const double start = damper_.saturatedStaticForce(previous_z_def_, previous_rate_, previous_duty_);
    const double end = damper_.saturatedStaticForce(sample.z_def, rate, previous_duty_);
    force_ = decay_ * force_ + (1.0 - decay_) * start + (end - start) * ramp_gain_;
  }
  started_ = true;
  previous_z_def_ = sample.z_def;
  previous_rate_ = rate;
  previous_duty_ = sample.d_c;
  return force_;
}

}  // namespace lpvfe::estimation
