#include "lpvfe/vehicle/quarter_car.h"

#include <cmath>

#include "lpvfe/vehicle/corner_forces.h"

namespace lpvfe::vehicle {

QuarterCarMatrices linearQuarterCarMatrices(const CornerParameters& corner) {
  const double m_s = corner.m_s, m_us = corner.m_us, k_s = corner.k_s, k_t = corner.k_t;
  QuarterCarMatrices m;
  // A(2,3) is k_s/m_s (the paper prints "k/m_s").
  m.A << 0, 1, 0, 0,                    //
      -k_s / m_s, 0, k_s / m_s, 0,      //
      0, 0, 0, 1,                       //
      k_s / m_us, 0, -(k_t + k_s) / m_us, 0;
  m.B1 << 0, 0, 0, k_t / m_us;
  m.B2 << 0, -1.0 / m_s, 0, 1.0 / m_us;
  m.C << 1, 0, -1, 0,  //
      -k_s / m_s, 0, k_s / m_s, 0;
  // D2 must equal row 2 of B2 (the paper prints +1/m_s).
  m.D2 << 0, -1.0 / m_s;
  return m;
}

QuarterCarModes quarterCarModes(const CornerParameters& corner) {
  const double a = corner.m_s * corner.m_us;
  const double b = corner.k_s * (corner.m_s + corner.m_us) + corner.k_t * corner.m_s;
  const double c = corner.k_s * corner.k_t;
  const double root = std::sqrt(b * b - 4.0 * a * c);
  // The smaller root by the stable form c / q avoids cancellation.
  const double q = 0.5 * (b + root);
  return {std::sqrt(c / q), std::sqrt(q / a)};
}

QuarterCar::QuarterCar(const VehicleParameters& vehicle, bool nonlinear_terms)
    : vehicle_(vehicle),
      damper_(vehicle.damper),
      static_tyre_load_((vehicle.corner.m_s + vehicle.corner.m_us) * kGravity) {
  if (!nonlinear_terms) {
    vehicle_.spring = SpringNonlinearity{};
    vehicle_.tyre_lift_off = false;
  }
  fastest_rate_ = fastestCornerRate(vehicle_);
}

CornerOutputs QuarterCar::outputs(const State& x, const CornerInputs& input) const {
  CornerOutputs out;
  out.z_def = x(0) - x(2);
  out.z_def_dot = x(1) - x(3);
  out.f_er = x(4);
  out.u_f = input.alpha * x(4);
  out.zs_ddot = (-springForce(vehicle_, out.z_def) - out.u_f) / vehicle_.corner.m_s;
  out.tyre_force = tyreForce(vehicle_, x(2), input.z_r, static_tyre_load_);
  return out;
}

double QuarterCar::storedEnergy(const State& x, double alpha) const {
  const CornerParameters& c = vehicle_.corner;
  const DamperParameters& d = vehicle_.damper;
  const double z_def = x(0) - x(2);
  const double maxwell_damping = d.c_nom - d.tau * d.k_nom;
  const double maxwell_force = x(4) - d.k_nom * z_def;
  return 0.5 * c.m_s * x(1) * x(1) + 0.5 * c.m_us * x(3) * x(3) + 0.5 * c.k_s * z_def * z_def +
         0.5 * c.k_t * x(2) * x(2) +
         alpha * (0.5 * d.k_nom * z_def * z_def + d.tau * maxwell_force * maxwell_force / (2.0 * maxwell_damping));
}

}  // namespace lpvfe::vehicle
