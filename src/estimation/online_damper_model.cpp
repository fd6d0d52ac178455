#include "lpvfe/estimation/online_damper_model.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace lpvfe::estimation {

void checkDuty(double d_c) {
  if (!(d_c >= 0.0 && d_c <= 1.0)) {
    std::ostringstream message;
    message << "PWM duty cycle d_c = " << d_c << " is outside [0, 1] (it is a fraction, not a percentage)";
    throw std::invalid_argument(message.str());
  }
}

OnlineDamperModel::OnlineDamperModel(const vehicle::DamperParameters& damper, const RateOptions& rate, double sample_time)
    : damper_(damper), rate_(rate, sample_time) {
  const double decay = std::exp(-sample_time / damper.tau);
  design_.k_nom = damper.k_nom;
  design_.c_nom = damper.c_nom;
  design_.beta1 = damper.beta1;
  design_.beta2 = damper.beta2;
  design_.limited = std::isfinite(damper.force_max) ? 1 : 0;  // +inf: a damper without a force limit
  design_.force_max = damper.force_max;
  design_.sign_velocity = damper.smooth_sign_velocity;
  design_.decay = decay;
  design_.one_minus_decay = 1.0 - decay;
  design_.ramp_gain = 1.0 - damper.tau / sample_time * (1.0 - decay);
  design_.rate = rate_.kernelDesign();
  reset();
}

void OnlineDamperModel::reset() {
  lpvfe_damper_reset(&state_);
  aligned_ = SensorSample{};
}

double OnlineDamperModel::step(const SensorSample& raw) {
  checkDuty(raw.d_c);
  const lpvfe_input in = toKernel(raw);
  const double force = lpvfe_damper_step(&design_, &state_, &in);
  aligned_ = fromKernel(state_.rate.aligned);
  return force;
}

}  // namespace lpvfe::estimation
