#pragma once
// A hysteretic ER damper for simulated plants: the ER damper of eqs (12)-(16) with its ideal Coulomb term
// beta1 d_c^beta2 sign(z_def_dot) replaced by a Bouc-Wen hysteretic term beta1 d_c^beta2 z:
//
//   F_static = k_nom z_def + c_nom z_def_dot + beta1 d_c^beta2 z
//   x0 z_dot = A z_def_dot - beta |z_def_dot| |z|^(n-1) z - gamma z_def_dot |z|^n       A = beta + gamma
//   tau dF_ER/dt + F_ER = sat(F_static)            (the same lag and saturation at +-force_max as ErDamper)
//
// Why: the estimators' damper model (and the observer design) assumes the ideal sign of eq (12), whose
// force flips the instant the deflection rate changes sign. A real ER fluid yields: after a reversal the
// controlled force needs a deflection of the order of the yield deflection x0 to rebuild. Simulating the
// plant with this damper tests an estimator against a plant that breaks its model on purpose
// (docs/vehicle-models.md, "Plants that differ from the model").
//
// The Bouc-Wen state z is dimensionless. With A = beta + gamma, beta > 0 and -beta < gamma <= beta, the
// interval [-1, 1] is invariant: at z = +-1 the rate is 0 while loading and points inwards while unloading,
// so |z| <= 1 whenever |z(0)| <= 1, and under a large one-way deflection z tends to +-(A/(beta+gamma))^(1/n)
// = +-1. The hysteretic force's amplitude is therefore the ER model's beta1 d_c^beta2, and as x0 -> 0 the
// model tends to the ER model (z -> sign(z_def_dot)). Fixing A = beta + gamma loses nothing: A's other role,
// the initial slope A / x0 of z against the deflection, is x0's. z depends on the path of z_def only, not on
// its speed (rate independence): the loop is the same at any frequency.
// Standard parameters (the defaults): beta = gamma = 0.5 (so A = 1), n = 2, x0 = 0.5 mm. Then, loading
// (z_def_dot > 0) from z < 0, z rises linearly by dz = dz_def / x0 (beta and gamma cancel for z < 0), and
// for z >= 0 it follows dz / dz_def = (1 - z^2) / x0, i.e. z = tanh((z_def - z_def_at_z0) / x0).
// Units: m, m/s, N, s; z and d_c dimensionless (d_c in [0, 1]).
#include "lpvfe/vehicle/er_damper.h"
#include "lpvfe/vehicle/parameters.h"

namespace lpvfe::vehicle {

// The Bouc-Wen parameters ([plant.hysteresis] of a scenario file).
struct HysteresisParameters {
  double x0 = 5e-4;    // yield deflection, m: the deflection over which z rebuilds after a reversal
  double n = 2.0;      // sharpness of the transition (>= 1; large n: a sharp yield)
  double beta = 0.5;   // shape, > 0
  double gamma = 0.5;  // shape, -beta < gamma <= beta (gamma = beta: linear rise of z until it crosses 0)
  double a() const { return beta + gamma; }  // A of the Bouc-Wen equation
};

class HystereticDamper {
 public:
  // Throws std::invalid_argument for damper parameters ErDamper rejects, or unless x0 > 0, n >= 1,
  // beta > 0 and -beta < gamma <= beta (all finite).
  HystereticDamper(const DamperParameters& damper, const HysteresisParameters& hysteresis);

  const DamperParameters& parameters() const { return damper_.parameters(); }
  const HysteresisParameters& hysteresis() const { return hysteresis_; }

  // dz/dt of the Bouc-Wen state, 1/s.
  double hysteresisRate(double z, double z_def_dot) const;
  // The unsaturated static force, N: k_nom z_def + c_nom z_def_dot + beta1 d_c^beta2 z.
  // Throws std::invalid_argument if d_c is outside [0, 1].
  double staticForce(double z_def, double z_def_dot, double z, double d_c) const;
  // The static force clipped to [-force_max, force_max], N.
  double saturatedStaticForce(double z_def, double z_def_dot, double z, double d_c) const;
  // dF_ER/dt, N/s.
  double forceRate(double force, double z_def, double z_def_dot, double z, double d_c) const;

 private:
  ErDamper damper_;  // parameters, their validation and the controlled force beta1 d_c^beta2
  HysteresisParameters hysteresis_;
};

}  // namespace lpvfe::vehicle
