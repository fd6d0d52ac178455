#pragma once
// Fault mimic on a test bench (paper section 3.2, eq 19): d_c(t) = F(d_c_bar(t), alpha_desired(t)), the duty
// cycle that makes a healthy ER damper deliver alpha_desired * F_ER(d_c_bar), the force of a damper that has
// lost effectiveness alpha while being commanded d_c_bar.
//
// Where the inversion is done: on the static map, sample by sample,
//   find d_c in [0, 1] with  u(z, v, d_c) = alpha * sat(u(z, v, d_c_bar)),
//   u = k_nom z + c_nom v + beta1 d_c^beta2 S(v)      (ErDamper::dutyForForce inverts it in d_c).
// Why the static map and not the lagged force: the lag tau dF/dt + F = u is linear and the same on both
// sides, so lag(u(d_c)) = lag(alpha u(d_c_bar)) = alpha lag(u(d_c_bar)) = alpha F_ER(d_c_bar) when alpha is
// constant (exactly at the sample instants; between them the bench holds d_c[k] while the exact duty moves
// by O(h): 1e-5 of the force at 1 kHz); when alpha changes, the delivered force follows it through the damper's own lag (the
// force of Fig 13 falls over a fraction of a second, not at once), which is how a real degradation would
// show. Inverting the lagged force instead would need the future of z_def (a non-causal controller).
// The target uses the saturated nominal force: a nominal damper delivers at most force_max, so alpha times
// it is what a faulty one would deliver; with alpha <= 1 it is always within force_max.
//
// A target cannot be produced when the controlled force would need
//   - the wrong sign (alpha < 1 scales the passive part k z + c v too, but the ER fluid only adds a force
//     along S(v): at large |v| the request lies below the passive force): d_c = 0, reason "wrong sign";
//   - more than beta1 (d_c = 1 saturates): reason "saturation";
//   - any force while z_def_dot = 0 (S = 0: the controlled force vanishes): reason "no motion".
// Each such sample is reported with force_error = produced - requested static force (N) at the clamped d_c.
// Units: m, m/s, N, s; d_c, d_c_bar and alpha are fractions in [0, 1].
#include <cstddef>
#include <string>
#include <vector>

#include "lpvfe/vehicle/parameters.h"

namespace lpvfe::ident {

enum class MimicStatus { kFeasible = 0, kWrongSign = 1, kSaturation = 2, kNoMotion = 3 };
std::string toString(MimicStatus status);  // "feasible", "wrong sign", "saturation", "no motion"

struct MimicInput {
  std::vector<double> t;          // s, strictly increasing
  std::vector<double> z_def;      // m
  std::vector<double> z_def_dot;  // m/s
  std::vector<double> d_c_bar;    // nominal duty, fraction in [0, 1]
  std::vector<double> alpha;      // desired loss of effectiveness, in [0, 1]
};

struct InfeasibleStretch {
  double t_start = 0.0, t_end = 0.0;  // s (first and last infeasible sample of the stretch)
  std::size_t samples = 0;
  double worst_force_error = 0.0;     // N, the largest |force_error| in the stretch, with its sign
};

struct MimicResult {
  std::vector<double> t, d_c_bar, alpha, d_c;
  std::vector<double> force_target;   // alpha sat(u(d_c_bar)): requested static force, N
  std::vector<double> force_error;    // u(d_c) - force_target, N (0 up to rounding where feasible)
  std::vector<MimicStatus> status;
  std::vector<double> force_nominal;  // F_ER(d_c_bar) through the lag, N
  std::vector<double> force_mimic;    // F_ER(d_c) through the lag: what the bench damper delivers, N
  // Summary.
  std::size_t infeasible = 0, wrong_sign = 0, saturation = 0, no_motion = 0;
  double max_abs_force_error = 0.0;   // N
  double rms_force_error = 0.0;       // N, over all samples
  std::vector<InfeasibleStretch> stretches;  // consecutive infeasible samples

  bool feasible(std::size_t k) const { return status[k] == MimicStatus::kFeasible; }
};

// Throws lpvfe::InputError for inputs of different lengths, a d_c_bar or alpha outside [0, 1], a
// non-increasing t, or non-finite values; std::invalid_argument for invalid damper parameters.
MimicResult mimicFault(const MimicInput& input, const vehicle::DamperParameters& damper);

}  // namespace lpvfe::ident
