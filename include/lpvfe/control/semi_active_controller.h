#pragma once
// Semi-active control laws for one ER damper, and the (fault-tolerant) mapping of a requested force to a
// PWM duty cycle (docs/control.md).
//
// Signals: only what a production car measures, the suspension deflection z_def (m) and the body (sprung
// mass) acceleration z_s'' (m/s^2) at the corner, the same sensors as the estimator, plus the estimator's
// alpha_hat and verdict. From them, per sample (sample time T):
//   z_def_dot_hat  the causal Tustin differentiator of estimation/derivative_filter.h (70 Hz, zeta 0.7)
//   v_s            the body velocity, a leaky integral of z_s'' (trapezoidal rule, leak e^{-T/tau_leak}):
//                  v_s[k] = e^{-T/tau_leak} v_s[k-1] + T (z_s''[k] + z_s''[k-1]) / 2, i.e. 1/(s + 1/tau_leak):
//                  an integrator above 1/(2 pi tau_leak) (0.16 Hz for 1 s) that forgets an accelerometer
//                  offset b instead of drifting (bias b tau_leak)
//   v_us           the wheel velocity, v_s - z_def_dot_hat (z_def = z_s - z_us)
// Laws: the requested delivered force u (N, the sign convention of F_ER: positive when z_def_dot > 0, the
// body feels -u and the wheel +u, docs/conventions.md):
//   passive_soft / passive_hard  a fixed duty (soft_duty / hard_duty); the request is the healthy damper's
//                  static force at that duty (used only by the fault-tolerant mapping)
//   skyhook        u = c_sky v_s              (the body feels -c_sky v_s, a damper to the sky)
//   groundhook     u = -c_ground v_us         (the wheel feels -c_ground v_us)
//   hybrid         u = sigma c_sky v_s - (1 - sigma) c_ground v_us (comfort / road holding by sigma)
//   sh_add         mixed skyhook / acceleration-driven damping (Savaresi and Spelta 2007), on-off:
//                  hard if (z_s''^2 <= alpha_c^2 v_s^2 and v_s z_def_dot_hat > 0) or
//                          (z_s''^2 >  alpha_c^2 v_s^2 and z_s'' z_def_dot_hat > 0), else soft;
//                  alpha_c = 2 pi crossover_hz (skyhook below it, ADD above); hard / soft are hard_duty /
//                  soft_duty, and the request is the healthy damper's static force at that duty
// Dissipativity: a semi-active damper can only take energy out, u z_def_dot >= 0 (the force on the body
// -u has the sign of -z_def_dot); a request with u z_def_dot_hat < 0 is clipped to 0 (the softest the
// damper can be). (The duty laws' request is the healthy damper's own static force, not clipped.) The ER fluid's controlled force beta1 d_c^beta2 sign(z_def_dot) is always dissipative;
// what the damper delivers also has its passive part k_nom z_def + c_nom z_def_dot and the lag tau, which the
// controller cannot remove (ride_metrics.h counts the energy returned).
// Duty mapping: d_c = the inverse of the static damper map (ErDamper::dutyForForce, eq 19 the other way
// round) for the target u / alpha_used at (z_def, z_def_dot_hat), the target limited to +-force_max (the
// static force saturates there), then d_c clamped to [soft_duty, hard_duty]. Nominal mode: alpha_used = 1.
// Fault-tolerant mode: alpha_used = clamp(alpha_hat, alpha_floor, 1) when the verdict is healthy or
// degraded, else 1 (not_excited, model_mismatch: the estimate is not trusted). With alpha_used < 1 the
// target is the force the healthy damper would deliver under the same law (its static force at the nominal
// duty: the passive floor and the hardest force included), divided by alpha_used and mapped again. The
// damper delivers alpha sat(static force), so with alpha_hat = alpha and a feasible target the faulty
// damper delivers the healthy damper's force. The laws defined by a duty (passive, sh_add) use their duty directly in nominal mode (and
// whenever alpha_used = 1), and map their request (the healthy force at that duty) when alpha_used < 1.
// Allocation-free after construction.
#include <string>

#include "lpvfe/estimation/derivative_filter.h"
#include "lpvfe/estimation/fault_verdict.h"
#include "lpvfe/sim/scenario.h"
#include "lpvfe/vehicle/er_damper.h"

namespace lpvfe::control {

// The laws and the spec are the scenario's pure data (sim/scenario.h, the [control] table).
using ControlLaw = sim::ControlLaw;
using ControllerSpec = sim::ControlSpec;
// "passive_soft", "passive_hard", "skyhook", "groundhook", "hybrid", "sh_add".
const char* toString(ControlLaw law);
// Throws lpvfe::InputError (naming `where`) for an unknown name.
ControlLaw parseControlLaw(const std::string& name, const std::string& where);

// Throws lpvfe::InputError (message starting with `where`, which names the file) for values out of range.
void checkControllerSpec(const ControllerSpec& spec, const std::string& where);

// The duty for a requested delivered force (N) at (z_def m, z_def_dot m/s) when the damper's effectiveness
// is taken to be `alpha_used` (in (0, 1]): see above. `achievable` is alpha_used times the healthy static
// force at the returned duty (N); `saturated` is true when the target could not be met in the duty range.
struct DutyCommand {
  double d_c = 0.0;
  double achievable = 0.0;
  bool saturated = false;
};
DutyCommand dutyForRequest(const vehicle::ErDamper& damper, double request, double z_def, double z_def_dot,
                           double alpha_used, double soft_duty, double hard_duty);

// The alpha the tolerant mapping uses (see above); 1 when `fault_tolerant` is false.
double alphaForMapping(const ControllerSpec& spec, double alpha_hat, estimation::Verdict verdict);

struct ControlInput {
  double z_def = 0.0;    // measured, m
  double zs_ddot = 0.0;  // measured, m/s^2
  double alpha_hat = 1.0;
  estimation::Verdict verdict = estimation::Verdict::kNotExcited;
};

struct ControlOutput {
  double d_c = 0.0;           // the duty to apply over the next sample, fraction
  double request = 0.0;       // the law's force after the dissipativity clip, N
  double request_raw = 0.0;   // before it, N
  double z_def_dot = 0.0;     // the controller's deflection-rate estimate, m/s
  double v_s = 0.0;           // body velocity estimate, m/s
  double v_us = 0.0;          // wheel velocity estimate, m/s
  double alpha_used = 1.0;    // the alpha of the mapping
  bool saturated = false;
};

class SemiActiveController {
 public:
  // Throws lpvfe::InputError for a bad spec (checkControllerSpec with `where`), std::invalid_argument for a
  // bad sample time.
  SemiActiveController(const ControllerSpec& spec, const vehicle::DamperParameters& damper, double sample_time,
                       const std::string& where = "controller");
  void reset();
  ControlOutput step(const ControlInput& input);
  const ControllerSpec& spec() const { return spec_; }

 private:
  ControllerSpec spec_;
  vehicle::ErDamper damper_;
  double sample_time_, leak_;
  estimation::DerivativeFilter rate_;
  double v_s_ = 0.0, previous_a_ = 0.0;
  bool started_ = false;
};

}  // namespace lpvfe::control
