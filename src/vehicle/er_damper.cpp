#include "lpvfe/vehicle/er_damper.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace lpvfe::vehicle {

double forceRange(const DamperParameters& damper) {
  constexpr double kReferenceRate = 0.25;  // m/s
  return std::isfinite(damper.force_max) ? damper.force_max : damper.beta1 + kReferenceRate * damper.c_nom;
}

ErDamper::ErDamper(const DamperParameters& parameters) : parameters_(parameters) {
  if (!(parameters.tau > 0.0) || !(parameters.force_max > 0.0) || !(parameters.beta2 > 0.0) ||
      parameters.beta1 < 0.0 || parameters.smooth_sign_velocity < 0.0) {
    std::ostringstream message;
    message << "ER damper parameters out of range: tau = " << parameters.tau
            << " s and force_max = " << parameters.force_max << " N and beta2 = " << parameters.beta2
            << " must be > 0; beta1 = " << parameters.beta1 << " N and smooth_sign_velocity = "
            << parameters.smooth_sign_velocity << " m/s must be >= 0";
    throw std::invalid_argument(message.str());
  }
}

void ErDamper::rejectDuty(double d_c) {
  std::ostringstream message;
  message << "PWM duty cycle d_c = " << d_c << " is outside [0, 1] (it is a fraction, not a percentage)";
  throw std::invalid_argument(message.str());
}

DutyForForce ErDamper::dutyForForce(double force, double z_def, double z_def_dot) const {
  const double passive = parameters_.k_nom * z_def + parameters_.c_nom * z_def_dot;
  const double direction = sign(z_def_dot);
  DutyForForce result;
  // Controlled magnitude needed: beta1 d_c^beta2 = (force - passive) / sign.
  const double needed = direction != 0.0 ? (force - passive) / direction : 0.0;
  if (direction == 0.0 || parameters_.beta1 == 0.0) {
    result.d_c = 0.0;
  } else {
    const double ratio = std::clamp(needed / parameters_.beta1, 0.0, 1.0);
    result.d_c = std::pow(ratio, 1.0 / parameters_.beta2);
  }
  result.force_error = staticForce(z_def, z_def_dot, result.d_c) - force;
  // Feasible when the clamp did not bind: the residual is at rounding level of the forces involved.
  const double scale = std::abs(force) + std::abs(passive) + parameters_.beta1;
  result.feasible = std::abs(result.force_error) <= 1e-12 * std::max(scale, 1.0);
  return result;
}

}  // namespace lpvfe::vehicle
