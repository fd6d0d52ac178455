#include "lpvfe/vehicle/corner_forces.h"

#include <algorithm>
#include <cmath>

namespace lpvfe::vehicle {

double springForce(const VehicleParameters& vehicle, double z_def) {
  const SpringNonlinearity& spring = vehicle.spring;
  double force = vehicle.corner.k_s * z_def + spring.k_s3 * z_def * z_def * z_def;
  if (spring.bump_stop_gap > 0.0 && spring.bump_stop_k > 0.0) {
    const double excess = std::abs(z_def) - spring.bump_stop_gap;
    if (excess > 0.0) force += std::copysign(spring.bump_stop_k * excess, z_def);
  }
  return force;
}

double tyreForce(const VehicleParameters& vehicle, double z_us, double z_r, double static_tyre_load) {
  const double force = vehicle.corner.k_t * (z_r - z_us);
  if (vehicle.tyre_lift_off) return std::max(force, -static_tyre_load);
  return force;
}

}  // namespace lpvfe::vehicle
