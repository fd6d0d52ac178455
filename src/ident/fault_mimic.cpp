// Fault mimic (eq 19): inversion of the static damper map. See fault_mimic.h.
#include "lpvfe/ident/fault_mimic.h"

#include <cmath>
#include <sstream>

#include "ident/lag_model.h"
#include "lpvfe/error.h"
#include "lpvfe/number_text.h"
#include "lpvfe/vehicle/er_damper.h"

namespace lpvfe::ident {
namespace {

void checkLength(const std::vector<double>& values, std::size_t n, const char* name) {
  if (values.size() != n) {
    throw InputError(std::string("fault mimic: ") + name + " has " + std::to_string(values.size()) +
                     " samples, t has " + std::to_string(n));
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(values[i])) {
      throw InputError(std::string("fault mimic: ") + name + " sample " + std::to_string(i + 1) + " is " +
                       numberText(values[i]) + ", not a finite number");
    }
  }
}

void checkFraction(const std::vector<double>& values, const std::vector<double>& t, const char* name) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!(values[i] >= 0.0 && values[i] <= 1.0)) {
      throw InputError(std::string("fault mimic: ") + name + " = " + numberText(values[i]) + " at t = " + numberText(t[i]) +
                       " s is outside [0, 1] (a fraction, not a percentage)");
    }
  }
}

std::vector<double> lagged(const MimicInput& input, const vehicle::DamperParameters& damper,
                           const std::vector<double>& duty) {
  const vehicle::ErDamper model(damper);
  detail::LagModelData data;
  data.t = &input.t;
  data.z = &input.z_def;
  data.v = &input.z_def_dot;
  data.duty = &duty;
  data.chord_viscous = false;  // the same sampled z_def_dot the inversion used
  data.force_max = damper.force_max;
  data.exact_sign = !(damper.smooth_sign_velocity > 0.0);
  data.sign.resize(input.t.size());
  for (std::size_t i = 0; i < input.t.size(); ++i) data.sign[i] = model.sign(input.z_def_dot[i]);
  std::vector<double> force(input.t.size());
  detail::runLagModel(data, damper.k_nom, damper.c_nom, damper.beta1, damper.beta2, damper.tau,
                      [&](std::size_t i, double f) { force[i] = f; });
  return force;
}

}  // namespace

std::string toString(MimicStatus status) {
  switch (status) {
    case MimicStatus::kFeasible: return "feasible";
    case MimicStatus::kWrongSign: return "wrong sign";
    case MimicStatus::kSaturation: return "saturation";
    case MimicStatus::kNoMotion: return "no motion";
  }
  return "feasible";
}

MimicResult mimicFault(const MimicInput& input, const vehicle::DamperParameters& damper) {
  const std::size_t n = input.t.size();
  checkLength(input.t, n, "t");
  checkLength(input.z_def, n, "z_def");
  checkLength(input.z_def_dot, n, "z_def_dot");
  checkLength(input.d_c_bar, n, "d_c_bar");
  checkLength(input.alpha, n, "alpha");
  for (std::size_t i = 1; i < n; ++i) {
    if (!(input.t[i] > input.t[i - 1])) {
      throw InputError("fault mimic: t = " + numberText(input.t[i]) + " s (sample " + std::to_string(i + 1) +
                       ") is not greater than the previous t = " + numberText(input.t[i - 1]) + " s");
    }
  }
  checkFraction(input.d_c_bar, input.t, "d_c_bar");
  checkFraction(input.alpha, input.t, "alpha");
  const vehicle::ErDamper model(damper);

  MimicResult result;
  result.t = input.t;
  result.d_c_bar = input.d_c_bar;
  result.alpha = input.alpha;
  result.d_c.resize(n);
  result.force_target.resize(n);
  result.force_error.resize(n);
  result.status.resize(n);
  double sum_squares = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double z = input.z_def[i], v = input.z_def_dot[i];
    const double target = input.alpha[i] * model.saturatedStaticForce(z, v, input.d_c_bar[i]);
    const vehicle::DutyForForce duty = model.dutyForForce(target, z, v);
    result.d_c[i] = duty.d_c;
    result.force_target[i] = target;
    result.force_error[i] = duty.force_error;
    MimicStatus status = MimicStatus::kFeasible;
    if (!duty.feasible) {
      const double direction = model.sign(v);
      const double passive = damper.k_nom * z + damper.c_nom * v;
      if (direction == 0.0 || damper.beta1 == 0.0) {
        status = MimicStatus::kNoMotion;
      } else if ((target - passive) / direction < 0.0) {
        status = MimicStatus::kWrongSign;
      } else {
        status = MimicStatus::kSaturation;
      }
    }
    result.status[i] = status;
    sum_squares += duty.force_error * duty.force_error;
    if (status == MimicStatus::kFeasible) continue;
    ++result.infeasible;
    if (status == MimicStatus::kWrongSign) ++result.wrong_sign;
    if (status == MimicStatus::kSaturation) ++result.saturation;
    if (status == MimicStatus::kNoMotion) ++result.no_motion;
    result.max_abs_force_error = std::max(result.max_abs_force_error, std::abs(duty.force_error));
    if (i == 0 || result.feasible(i - 1) || result.stretches.empty()) {
      result.stretches.push_back({input.t[i], input.t[i], 0, 0.0});
    }
    InfeasibleStretch& stretch = result.stretches.back();
    stretch.t_end = input.t[i];
    ++stretch.samples;
    if (std::abs(duty.force_error) > std::abs(stretch.worst_force_error)) stretch.worst_force_error = duty.force_error;
  }
  result.rms_force_error = n > 0 ? std::sqrt(sum_squares / static_cast<double>(n)) : 0.0;
  if (n > 0) {
    result.force_nominal = lagged(input, damper, input.d_c_bar);
    result.force_mimic = lagged(input, damper, result.d_c);
  }
  return result;
}

}  // namespace lpvfe::ident
