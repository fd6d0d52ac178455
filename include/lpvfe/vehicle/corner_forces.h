#pragma once
// Force laws of one suspension corner, shared by the quarter-car and the full vehicle.
//
// All forces are deviations from static equilibrium (gravity and the static preloads cancel), except
// where the tyre lift-off test needs the static tyre load.
//   spring:  F_s = k_s z_def + k_s3 z_def^3 + bump stop  (acts on the sprung mass as -F_s)
//   tyre:    F_t = k_t (z_r - z_us), clipped at -static load when lift-off is modelled (acts on the wheel)
#include <algorithm>
#include <cmath>

#include "lpvfe/vehicle/parameters.h"

namespace lpvfe::vehicle {

inline constexpr double kGravity = 9.81;  // m/s^2

// Suspension spring force for deflection z_def = z_s - z_us, N.
// Inline, as tyreForce: both are evaluated in every derivative of the plant (every RK4 stage, per corner).
inline double springForce(const VehicleParameters& vehicle, double z_def) {
  const SpringNonlinearity& spring = vehicle.spring;
  double force = vehicle.corner.k_s * z_def + spring.k_s3 * z_def * z_def * z_def;
  if (spring.bump_stop_gap > 0.0 && spring.bump_stop_k > 0.0) {
    const double excess = std::abs(z_def) - spring.bump_stop_gap;
    if (excess > 0.0) force += std::copysign(spring.bump_stop_k * excess, z_def);
  }
  return force;
}

// Tyre force on the wheel, N. `static_tyre_load` is the weight the tyre carries at rest (N); with lift-off
// the total tyre force static_tyre_load + F_t cannot become negative (the tyre cannot pull the road).
inline double tyreForce(const VehicleParameters& vehicle, double z_us, double z_r, double static_tyre_load) {
  const double force = vehicle.corner.k_t * (z_r - z_us);
  if (vehicle.tyre_lift_off) return std::max(force, -static_tyre_load);
  return force;
}

// An upper bound on the fastest rate of one corner's dynamics, 1/s: the damper's lag 1/tau, and the wheel on
// its stiffest springs, sqrt((k_t + k_s + bump_stop_k) / m_us) (the wheel hop's bound; the cubic spring term
// is left out). The plants' integrator takes its steps so that step x rate stays small (time_integration.h).
inline double fastestCornerRate(const VehicleParameters& vehicle) {
  const double stiffness = vehicle.corner.k_t + vehicle.corner.k_s + std::max(vehicle.spring.bump_stop_k, 0.0);
  return std::max(1.0 / vehicle.damper.tau, std::sqrt(stiffness / vehicle.corner.m_us));
}

}  // namespace lpvfe::vehicle
