#include "lpvfe/estimation/online_damper_model.h"

#include <cmath>

namespace lpvfe::estimation {

OnlineDamperModel::OnlineDamperModel(const vehicle::DamperParameters& damper, const RateOptions& rate, double sample_time)
    : damper_(damper),
      rate_(rate, sample_time),
      decay_(std::exp(-sample_time / damper.tau)),
      ramp_gain_(1.0 - damper.tau / sample_time * (1.0 - decay_)) {
  reset();
}

void OnlineDamperModel::reset() {
  rate_.reset();
  force_ = 0.0;
  started_ = false;
  aligned_ = SensorSample{};
}

double OnlineDamperModel::step(const SensorSample& raw) {
  aligned_ = rate_.step(raw);
  const SensorSample& sample = aligned_;
  const double rate = sample.z_def_dot;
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
