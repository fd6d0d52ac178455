#pragma once
// Electro-rheological damper force model, eqs (12)-(16) of the paper:
//
//   tau dF_ER/dt + F_ER = sat( k_nom z_def + c_nom z_def_dot + beta1 d_c^beta2 sign(z_def_dot) )
//
// F_ER opposes the deflection rate (positive when z_def_dot > 0, docs/paper-notes.md 1). The static force
// (right-hand side) is saturated at +-force_max before the lag, so F_ER itself stays in range (eq 22).
// sign() is the exact sign, or tanh(v / v0) when smooth_sign_velocity = v0 > 0 (docs/paper-notes.md 4.4: the sign of
// a noisy differentiated z_def_dot chatters).
// Units: m, m/s, N, s; d_c is a fraction in [0, 1].
#include <algorithm>
#include <cmath>

#include "lpvfe/vehicle/parameters.h"

namespace lpvfe::vehicle {

// Result of inverting the static map for d_c (eq 19, the fault mimic).
struct DutyForForce {
  double d_c = 0.0;         // the duty cycle, clamped to [0, 1]
  bool feasible = false;    // true when the requested force is produced exactly by a d_c in [0, 1]
  double force_error = 0.0; // produced minus requested static force at the clamped d_c, N
};

// The damper's force range, N: force_max when the damper saturates; for a damper without a force limit
// (force_max = +infinity) the force a healthy damper delivers at full duty and a deflection rate of
// 0.25 m/s, beta1 + 0.25 c_nom (+ k_nom x 0 at zero deflection). It is a scale, not a limit: the default
// scheduling range rho_max of an observer design and the force scale of the baselines.
double forceRange(const DamperParameters& damper);

class ErDamper {
 public:
  explicit ErDamper(const DamperParameters& parameters);

  const DamperParameters& parameters() const { return parameters_; }

  // Defined here, inline: the plant's RK4 calls forceRate at every stage and the calls across
  // translation units were a fifth of the plant's time (the arithmetic is unchanged, so are the results).
  // sign(v), or its smooth version tanh(v / v0).
  double sign(double z_def_dot) const {
    if (parameters_.smooth_sign_velocity > 0.0) return std::tanh(z_def_dot / parameters_.smooth_sign_velocity);
    return static_cast<double>((z_def_dot > 0.0) - (z_def_dot < 0.0));
  }
  // beta1 d_c^beta2, N. Throws std::invalid_argument if d_c is outside [0, 1].
  double controlledForce(double d_c) const {
    if (!(d_c >= 0.0 && d_c <= 1.0)) rejectDuty(d_c);
    // pow(d_c, 1) is d_c exactly; skipping the call for the usual beta2 = 1 changes no result and saves
    // most of the damper model's time.
    return parameters_.beta1 * (parameters_.beta2 == 1.0 ? d_c : std::pow(d_c, parameters_.beta2));
  }
  // The unsaturated static force of eq (13), N.
  double staticForce(double z_def, double z_def_dot, double d_c) const {
    return parameters_.k_nom * z_def + parameters_.c_nom * z_def_dot + controlledForce(d_c) * sign(z_def_dot);
  }
  // The static force clipped to [-force_max, force_max], N.
  double saturatedStaticForce(double z_def, double z_def_dot, double d_c) const {
    return std::clamp(staticForce(z_def, z_def_dot, d_c), -parameters_.force_max, parameters_.force_max);
  }
  // dF_ER/dt of eq (12), N/s.
  double forceRate(double force, double z_def, double z_def_dot, double d_c) const {
    return forceRate(force, z_def, z_def_dot, d_c, sign(z_def_dot));
  }

  // True when sign() is the exact sign: the force rate then jumps by 2 beta1 d_c^beta2 / tau where the
  // deflection rate crosses zero, and the plant's integrator locates that instant (time_integration.h).
  bool signJumps() const { return !(parameters_.smooth_sign_velocity > 0.0); }
  // dF_ER/dt with the value of sign(z_def_dot) given: the integrator holds it over a step that does not
  // cross z_def_dot = 0, so each step integrates one smooth branch of the force law. A damper whose sign is
  // smooth (signJumps() false) ignores `held_sign` and uses tanh(z_def_dot / v0).
  double forceRate(double force, double z_def, double z_def_dot, double d_c, double held_sign) const {
    const double direction = signJumps() ? held_sign : sign(z_def_dot);
    const double stat = parameters_.k_nom * z_def + parameters_.c_nom * z_def_dot + controlledForce(d_c) * direction;
    return (std::clamp(stat, -parameters_.force_max, parameters_.force_max) - force) / parameters_.tau;
  }

  // Inverse of the static map in d_c: the duty that makes staticForce(z_def, z_def_dot, d_c) equal
  // `force`. Infeasible when the controlled part would need the wrong sign, more than beta1, or when
  // sign(z_def_dot) = 0 and the passive part alone differs from the request.
  DutyForForce dutyForForce(double force, double z_def, double z_def_dot) const;

 private:
  [[noreturn]] static void rejectDuty(double d_c);  // the std::invalid_argument of controlledForce
  DamperParameters parameters_;
};

}  // namespace lpvfe::vehicle
