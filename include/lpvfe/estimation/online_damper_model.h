#pragma once
// The online ER damper model of the paper's Fig 5: from the measured deflection, its rate and the duty
// cycle, the force a healthy damper would deliver, rho = F_ER (N): the estimators' scheduling variable.
//
//   z_def_dot: measured, or estimated from z_def by the RateEstimator (rate_estimator.h), which delays the
//   stream by its delay() samples: rho, and the aligned() sample it belongs to, are those of sample
//   k - delay() (the estimators then run on aligned() so that everything refers to the same instant);
//   F_static = sat(k_nom z_def + c_nom z_def_dot + beta1 d_c^beta2 sign(z_def_dot))    (eq 13, +-force_max)
//   tau F' + F = F_static, discretised exactly for F_static varying linearly over a sample (first-order
//   hold: the deflection and its rate are continuous signals, not staircases), a = e^{-T/tau}:
//   F[k] = a F[k-1] + (1 - a) S0 + (S1 - S0) (1 - (tau/T)(1 - a)),
//   S0 = F_static at t[k-1] (the duty of that interval), S1 = F_static at t[k] with the same duty.
//   A zero-order hold instead lags rho by half a sample, which shows up as an alpha bias of about 1 %.
// sign() is the damper's own (exact, or tanh(v/v0) when its smooth_sign_velocity v0 > 0: docs/paper-notes.md 4.4,
// worth it on a differentiated, noisy rate). No allocation. The per-sample step is the run-time kernel's
// (src/kernel/lpvfe_kernel.c, lpvfe_damper_step), the one the generated C code runs.
#include <cmath>

#include "lpvfe/estimation/fault_estimator.h"
#include "lpvfe/estimation/rate_estimator.h"
#include "lpvfe/vehicle/er_damper.h"

namespace lpvfe::estimation {

class OnlineDamperModel {
 public:
  // Throws std::invalid_argument for invalid rate options or sample time.
  OnlineDamperModel(const vehicle::DamperParameters& damper, const RateOptions& rate, double sample_time);

  void reset();
  // Feeds raw sample k; returns rho of sample k - delay() (aligned()), whose z_def_dot is the rate used.
  double step(const SensorSample& raw);
  const SensorSample& aligned() const { return aligned_; }
  int delay() const { return rate_.delay(); }
  // Std of the rate estimate's noise per metre of white z_def noise std (1/s).
  double rateNoiseGain() const { return std::sqrt(rate_.whiteNoiseGain()); }
  const vehicle::ErDamper& damper() const { return damper_; }
  // The kernel's constants (eq 13, the lag's a = e^{-T/tau} and 1 - (tau/T)(1 - a), the rate estimator's).
  const lpvfe_damper_design& kernelDesign() const { return design_; }

 private:
  vehicle::ErDamper damper_;
  RateEstimator rate_;  // its constants and analysis (the kernel holds its state)
  lpvfe_damper_design design_{};
  lpvfe_damper_state state_{};
  SensorSample aligned_;
};

// Throws std::invalid_argument for a duty cycle outside [0, 1] (the kernel would clamp it; the library
// refuses it, naming it as vehicle::ErDamper does).
void checkDuty(double d_c);

}  // namespace lpvfe::estimation
