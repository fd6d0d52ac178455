// Semi-active control laws and the (fault-tolerant) duty mapping. See semi_active_controller.h.
#include "lpvfe/control/semi_active_controller.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "lpvfe/error.h"

namespace lpvfe::control {
namespace {

constexpr ControlLaw kLaws[] = {ControlLaw::kPassiveSoft, ControlLaw::kPassiveHard, ControlLaw::kSkyhook,
                                ControlLaw::kGroundhook,  ControlLaw::kHybrid,      ControlLaw::kSkyhookAdd};

void reject(const std::string& where, const char* key, double value, const char* rule) {
  std::ostringstream message;
  message << where << ": " << key << " = " << value << " " << rule;
  throw InputError(message.str());
}

// The differentiator's cutoff must lie below the Nyquist frequency of the sample time.
double checkedCutoff(double cutoff_hz, double sample_time, const std::string& where) {
  if (sample_time > 0.0 && !(cutoff_hz < 0.5 / sample_time)) {
    std::ostringstream message;
    message << where << ": rate_cutoff_hz = " << cutoff_hz << " Hz must be below the Nyquist frequency "
            << 0.5 / sample_time << " Hz of the sample time " << sample_time << " s";
    throw InputError(message.str());
  }
  return cutoff_hz;
}

}  // namespace

const char* toString(ControlLaw law) {
  switch (law) {
    case ControlLaw::kPassiveSoft: return "passive_soft";
    case ControlLaw::kPassiveHard: return "passive_hard";
    case ControlLaw::kSkyhook: return "skyhook";
    case ControlLaw::kGroundhook: return "groundhook";
    case ControlLaw::kHybrid: return "hybrid";
    case ControlLaw::kSkyhookAdd: return "sh_add";
  }
  return "skyhook";
}

ControlLaw parseControlLaw(const std::string& name, const std::string& where) {
  for (ControlLaw law : kLaws) {
    if (name == toString(law)) return law;
  }
  std::ostringstream message;
  message << where << ": law = \"" << name
          << "\" is not a control law (passive_soft, passive_hard, skyhook, groundhook, hybrid, sh_add)";
  throw InputError(message.str());
}

void checkControllerSpec(const ControllerSpec& spec, const std::string& where) {
  if (!(spec.soft_duty >= 0.0 && spec.soft_duty <= 1.0)) reject(where, "soft_duty", spec.soft_duty, "must be a fraction in [0, 1]");
  if (!(spec.hard_duty >= spec.soft_duty && spec.hard_duty <= 1.0)) {
    reject(where, "hard_duty", spec.hard_duty, "must be a fraction in [soft_duty, 1]");
  }
  if (!(spec.c_sky >= 0.0) || !std::isfinite(spec.c_sky)) reject(where, "c_sky", spec.c_sky, "N.s/m must be finite and >= 0");
  if (!(spec.c_ground >= 0.0) || !std::isfinite(spec.c_ground)) {
    reject(where, "c_ground", spec.c_ground, "N.s/m must be finite and >= 0");
  }
  if (!(spec.hybrid_sigma >= 0.0 && spec.hybrid_sigma <= 1.0)) reject(where, "hybrid_sigma", spec.hybrid_sigma, "must be in [0, 1]");
  if (!(spec.crossover_hz > 0.0) || !std::isfinite(spec.crossover_hz)) {
    reject(where, "crossover_hz", spec.crossover_hz, "Hz must be finite and > 0");
  }
  if (!(spec.velocity_leak_time > 0.0) || !std::isfinite(spec.velocity_leak_time)) {
    reject(where, "velocity_leak_time", spec.velocity_leak_time, "s must be finite and > 0");
  }
  if (!(spec.rate_cutoff_hz > 0.0) || !std::isfinite(spec.rate_cutoff_hz)) {
    reject(where, "rate_cutoff_hz", spec.rate_cutoff_hz, "Hz must be finite and > 0");
  }
  if (!(spec.alpha_floor > 0.0 && spec.alpha_floor <= 1.0)) reject(where, "alpha_floor", spec.alpha_floor, "must be in (0, 1]");
  if (!(spec.travel_limit > 0.0) || !std::isfinite(spec.travel_limit)) {
    reject(where, "travel_limit", spec.travel_limit, "m must be finite and > 0");
  }
}

DutyCommand dutyForRequest(const vehicle::ErDamper& damper, double request, double z_def, double z_def_dot,
                           double alpha_used, double soft_duty, double hard_duty) {
  const double force_max = damper.parameters().force_max;
  const double wanted = request / alpha_used;
  const double target = std::clamp(wanted, -force_max, force_max);
  const vehicle::DutyForForce inverse = damper.dutyForForce(target, z_def, z_def_dot);
  DutyCommand command;
  command.d_c = std::clamp(inverse.d_c, soft_duty, hard_duty);
  command.achievable = alpha_used * damper.saturatedStaticForce(z_def, z_def_dot, command.d_c);
  command.saturated = target != wanted || !inverse.feasible || command.d_c != inverse.d_c;
  return command;
}

double alphaForMapping(const ControllerSpec& spec, double alpha_hat, estimation::Verdict verdict) {
  if (!spec.fault_tolerant) return 1.0;
  if (verdict != estimation::Verdict::kHealthy && verdict != estimation::Verdict::kDegraded) return 1.0;
  if (!std::isfinite(alpha_hat)) return 1.0;
  return std::clamp(alpha_hat, spec.alpha_floor, 1.0);
}

SemiActiveController::SemiActiveController(const ControllerSpec& spec, const vehicle::DamperParameters& damper,
                                           double sample_time, const std::string& where)
    : spec_((checkControllerSpec(spec, where), spec)),
      damper_(damper),
      sample_time_(sample_time),
      leak_(std::exp(-sample_time / spec.velocity_leak_time)),
      rate_(estimation::DerivativeFilterOptions{sample_time,
                                                checkedCutoff(spec.rate_cutoff_hz, sample_time, where), 0.7}) {}

void SemiActiveController::reset() {
  rate_ = estimation::DerivativeFilter(estimation::DerivativeFilterOptions{sample_time_, spec_.rate_cutoff_hz, 0.7});
  v_s_ = previous_a_ = 0.0;
  started_ = false;
}

ControlOutput SemiActiveController::step(const ControlInput& input) {
  ControlOutput out;
  out.z_def_dot = rate_.step(input.z_def);
  if (started_) v_s_ = leak_ * v_s_ + sample_time_ * (input.zs_ddot + previous_a_) / 2.0;
  started_ = true;
  previous_a_ = input.zs_ddot;
  out.v_s = v_s_;
  out.v_us = v_s_ - out.z_def_dot;
  out.alpha_used = alphaForMapping(spec_, input.alpha_hat, input.verdict);

  // Laws defined by a duty: that duty nominally, the healthy force at it when fault-tolerant.
  double fixed_duty = -1.0;
  switch (spec_.law) {
    case ControlLaw::kPassiveSoft: fixed_duty = spec_.soft_duty; break;
    case ControlLaw::kPassiveHard: fixed_duty = spec_.hard_duty; break;
    case ControlLaw::kSkyhookAdd: {
      const double a = input.zs_ddot, v = v_s_, w = 2.0 * M_PI * spec_.crossover_hz;
      const bool skyhook_band = a * a <= w * w * v * v;
      const bool hard = skyhook_band ? v * out.z_def_dot > 0.0 : a * out.z_def_dot > 0.0;
      fixed_duty = hard ? spec_.hard_duty : spec_.soft_duty;
      break;
    }
    case ControlLaw::kSkyhook: out.request_raw = spec_.c_sky * v_s_; break;
    case ControlLaw::kGroundhook: out.request_raw = -spec_.c_ground * out.v_us; break;
    case ControlLaw::kHybrid:
      out.request_raw = spec_.hybrid_sigma * spec_.c_sky * v_s_ - (1.0 - spec_.hybrid_sigma) * spec_.c_ground * out.v_us;
      break;
  }
  if (fixed_duty >= 0.0) out.request_raw = damper_.saturatedStaticForce(input.z_def, out.z_def_dot, fixed_duty);
  // Dissipativity: a force law's request must oppose the deflection rate. The duty laws request the
  // healthy damper's own force, whose passive part may not (k_nom z_def): it is kept as it is.
  const bool dissipative = out.request_raw * out.z_def_dot >= 0.0;
  out.request = fixed_duty >= 0.0 || dissipative ? out.request_raw : 0.0;
  // A duty law with nothing to compensate (nominal mode, or alpha_used = 1) applies its duty as it is.
  if (fixed_duty >= 0.0 && out.alpha_used == 1.0) {
    out.d_c = fixed_duty;
    return out;
  }
  if (fixed_duty >= 0.0) {
    const DutyCommand tolerant = dutyForRequest(damper_, out.request, input.z_def, out.z_def_dot, out.alpha_used,
                                                spec_.soft_duty, spec_.hard_duty);
    out.d_c = tolerant.d_c;
    out.saturated = tolerant.saturated;
    return out;
  }
  // The nominal duty of the request; with a fault, the duty that makes the faulty damper deliver what the
  // healthy one would have delivered at that duty (the request as the healthy damper meets it: its passive
  // floor and its hardest force included).
  const DutyCommand nominal = dutyForRequest(damper_, out.request, input.z_def, out.z_def_dot, 1.0, spec_.soft_duty,
                                             spec_.hard_duty);
  out.d_c = nominal.d_c;
  out.saturated = nominal.saturated;
  if (out.alpha_used == 1.0) return out;
  const double healthy = damper_.saturatedStaticForce(input.z_def, out.z_def_dot, nominal.d_c);
  const DutyCommand tolerant =
      dutyForRequest(damper_, healthy, input.z_def, out.z_def_dot, out.alpha_used, spec_.soft_duty, spec_.hard_duty);
  out.d_c = tolerant.d_c;
  out.saturated = tolerant.saturated;
  return out;
}

}  // namespace lpvfe::control
