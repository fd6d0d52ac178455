// Plausibility limits of a log from the vehicle. See log_limits.h.
#include "lpvfe/sim/log_limits.h"

#include <algorithm>
#include <cmath>

#include "lpvfe/vehicle/corner_forces.h"
#include "lpvfe/vehicle/quarter_car.h"

namespace lpvfe::sim {
namespace {

// Smallest |z| <= kMaxDeflection (in the direction `sign`) where |springForce| reaches `force`, by bisection
// (the spring force is monotone in the deflection); kMaxDeflection if it never does.
double deflectionAtForce(const vehicle::VehicleParameters& vehicle, double force, double sign) {
  if (std::abs(vehicle::springForce(vehicle, sign * kMaxDeflection)) < force) return kMaxDeflection;
  double low = 0.0, high = kMaxDeflection;
  for (int i = 0; i < 60; ++i) {
    const double middle = 0.5 * (low + high);
    (std::abs(vehicle::springForce(vehicle, sign * middle)) < force ? low : high) = middle;
  }
  return high;
}

}  // namespace

LogLimits plausibilityLimits(const vehicle::VehicleParameters& vehicle) {
  LogLimits limits;
  const double damper = std::isfinite(vehicle.damper.force_max) ? vehicle.damper.force_max : vehicle.damper.beta1;
  const double force = vehicle.corner.m_s * kMaxBodyAcceleration + damper;
  limits.z_def = std::max(deflectionAtForce(vehicle, force, 1.0), deflectionAtForce(vehicle, force, -1.0));
  limits.zs_ddot = kMaxBodyAcceleration;
  limits.z_def_dot = 2.0 * limits.z_def * vehicle::quarterCarModes(vehicle.corner).wheel_hop;
  return limits;
}

}  // namespace lpvfe::sim
