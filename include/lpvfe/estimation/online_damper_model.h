#pragma once
// The online ER damper model of the paper's Fig 5: from the measured deflection, its rate and the duty
// cycle, the force a healthy damper would deliver now, rho = F_ER (N): the estimators' scheduling variable.
//
//   z_def_dot: measured, or the DerivativeFilter of z_def;
//   F_static = sat(k_nom z_def + c_nom z_def_dot + beta1 d_c^beta2 sign(z_def_dot))    (eq 13, +-force_max)
//   tau F' + F = F_static, discretised exactly for F_static held over a sample:
//   F[k+1] = e^{-T/tau} F[k] + (1 - e^{-T/tau}) F_static[k].
// sign() is the damper's own (exact, or tanh(v/v0) when its smooth_sign_velocity v0 > 0: NOTES.md 4.4,
// worth it on a differentiated, noisy rate). No allocation; depends on the standard library only.
#include "lpvfe/estimation/derivative_filter.h"
#include "lpvfe/estimation/fault_estimator.h"
#include "lpvfe/vehicle/er_damper.h"

namespace lpvfe::estimation {

class OnlineDamperModel {
 public:
  OnlineDamperModel(const vehicle::DamperParameters& damper, const DerivativeFilterOptions& filter);

  void reset();
  // The force for the current sample (computed from the previous samples: the lag makes it causal),
  // then advances the model with this sample. Returns rho = F[k] and fills the rate used.
  double step(const SensorSample& sample, double* z_def_dot_used);
  const vehicle::ErDamper& damper() const { return damper_; }

 private:
  vehicle::ErDamper damper_;
  DerivativeFilter filter_;
  double decay_;   // e^{-T/tau}
  double force_ = 0.0;
};

}  // namespace lpvfe::estimation
