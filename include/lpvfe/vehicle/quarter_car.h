#pragma once
// Quarter-car (one corner) models with the ER damper, in the conventions of docs/paper-notes.md section 1:
//
//   m_s  z_s''  = -F_s(z_def) - u_f
//   m_us z_us'' =  F_s(z_def) + u_f - F_t          u_f = alpha F_ER,  z_def = z_s - z_us
//   tau F_ER'   = sat(k_nom z_def + c_nom z_def' + beta1 d_c^beta2 sign(z_def')) - F_ER
//
// with F_s the suspension spring (linear k_s z_def, or progressive with bump stops) and F_t the tyre
// (k_t (z_us - z_r), optionally unable to pull: lift-off). The linear QoV model of eqs (5)-(9) is
// linearQuarterCarMatrices(); it has no damping term: all damping is inside F_ER.
// State of the simulation model: [z_s, z_s', z_us, z_us', F_ER]; units m, m/s, N.
#include <array>
#include <cstddef>

#include <Eigen/Dense>

#include "lpvfe/vehicle/corner_forces.h"
#include "lpvfe/vehicle/er_damper.h"
#include "lpvfe/vehicle/parameters.h"

namespace lpvfe::vehicle {

// x' = A x + B1 z_r + B2 u_f,  y = [z_def, z_s''] = C x + D2 u_f   (eqs 5-9, signs fixed per docs/paper-notes.md 1).
struct QuarterCarMatrices {
  Eigen::Matrix4d A;
  Eigen::Vector4d B1;
  Eigen::Vector4d B2;
  Eigen::Matrix<double, 2, 4> C;
  Eigen::Vector2d D2;
};
QuarterCarMatrices linearQuarterCarMatrices(const CornerParameters& corner);

// Undamped natural frequencies of the linear QoV (rad/s): the roots of
// m_s m_us w^4 - (k_s (m_s + m_us) + k_t m_s) w^2 + k_s k_t = 0.
struct QuarterCarModes {
  double body = 0.0;       // rad/s
  double wheel_hop = 0.0;  // rad/s
};
QuarterCarModes quarterCarModes(const CornerParameters& corner);

struct CornerInputs {
  double z_r = 0.0;    // road height under the tyre, m
  double d_c = 0.0;    // PWM duty cycle, fraction
  double alpha = 1.0;  // loss-of-effectiveness factor, 1 healthy
};

// What one corner shows at an instant: the sensors' true values and the forces.
struct CornerOutputs {
  double z_def = 0.0;      // m
  double z_def_dot = 0.0;  // m/s
  double zs_ddot = 0.0;    // m/s^2 (of the sprung mass point above this corner)
  double f_er = 0.0;       // damper force the healthy damper would produce (model state), N
  double u_f = 0.0;        // delivered damper force alpha F_ER (what a force sensor measures), N
  double tyre_force = 0.0; // dynamic tyre force on the wheel, N
};

class QuarterCar {
 public:
  static constexpr int kStateCount = 5;
  using State = Eigen::Matrix<double, kStateCount, 1>;
  using Inputs = CornerInputs;
  // One damper whose sign term switches (vehicle/time_integration.h, advancePlant).
  static constexpr std::size_t kSignSwitchCount = 1;

  // `nonlinear_terms` false uses the linear spring and tyre (no bump stop, no lift-off) whatever the
  // parameters say; the damper keeps its own model (its sign term is the point of the paper).
  QuarterCar(const VehicleParameters& vehicle, bool nonlinear_terms);

  // Inline (below): the integrator calls it at every RK4 stage.
  State derivative(const State& x, const CornerInputs& input) const;
  // The derivative with sign(z_def_dot) held at held_sign[0] (the integrator's branch, see ErDamper).
  State derivative(const State& x, const CornerInputs& input, const std::array<double, 1>& held_sign) const;
  // The fastest rate of the dynamics, 1/s (fastestCornerRate): what the integrator's step is sized by.
  double fastestRate() const { return fastest_rate_; }
  // The deflection rate where the damper's sign switches; a constant 1 for a damper whose sign is smooth
  // (never zero, so never located and never taken for a rate at rest).
  std::array<double, 1> deflectionRates(const State& x) const { return {damper_.signJumps() ? x(1) - x(3) : 1.0}; }
  CornerOutputs outputs(const State& x, const CornerInputs& input) const;
  const VehicleParameters& parameters() const { return vehicle_; }
  const ErDamper& damper() const { return damper_; }

  // Energy stored in the passive system, J: kinetic, spring and tyre energy (linear characteristics), plus
  // the damper's own storage. With d_c = 0 and no saturation the damper is F = k_nom z_def + G with
  // tau G' + G = (c_nom - tau k_nom) z_def', i.e. a spring k_nom beside a Maxwell element of damping
  // c' = c_nom - tau k_nom, which stores tau G^2 / (2 c'). With no road input this total cannot increase
  // when c' > 0 (it decreases at the rate alpha G^2 / c'): an invariant for the tests.
  double storedEnergy(const State& x, double alpha) const;

 private:
  VehicleParameters vehicle_;
  ErDamper damper_;
  double static_tyre_load_;
  double fastest_rate_;
};

inline QuarterCar::State QuarterCar::derivative(const State& x, const CornerInputs& input) const {
  return derivative(x, input, {damper_.sign(x(1) - x(3))});
}

inline QuarterCar::State QuarterCar::derivative(const State& x, const CornerInputs& input,
                                                const std::array<double, 1>& held_sign) const {
  const double z_def = x(0) - x(2);
  const double z_def_dot = x(1) - x(3);
  const double spring = springForce(vehicle_, z_def);
  const double tyre = tyreForce(vehicle_, x(2), input.z_r, static_tyre_load_);
  const double u_f = input.alpha * x(4);
  State dx;
  dx(0) = x(1);
  dx(1) = (-spring - u_f) / vehicle_.corner.m_s;
  dx(2) = x(3);
  dx(3) = (spring + u_f + tyre) / vehicle_.corner.m_us;
  dx(4) = damper_.forceRate(x(4), z_def, z_def_dot, input.d_c, held_sign[0]);
  return dx;
}

}  // namespace lpvfe::vehicle
