#pragma once
// Nonlinear full vehicle: 7 mechanical DOF (heave z, pitch theta, roll phi of a rigid body, four wheels)
// plus the four ER damper force states. It is what the paper validates its quarter-car estimators on.
//
//   M z''       = sum_i f_i              f_i = -F_s,i(z_def,i) - alpha_i F_ER,i   (force on the body)
//   I_y theta'' = sum_i x_i f_i          z_s,i = z + x_i theta - y_i phi          (small angles)
//   I_x phi''   = sum_i -y_i f_i
//   m_us,i z_us,i'' = F_s,i + alpha_i F_ER,i + F_t,i
//   tau_i F_ER,i'   = sat(k_nom z_def,i + c_nom z_def,i' + beta1 d_c,i^beta2 sign(z_def,i')) - F_ER,i
//
// Nonlinear terms: the dampers, progressive springs and bump stops, tyre lift-off (per corner parameters).
// Corner order: front-left, front-right, rear-left, rear-right (full_vehicle_parameters.h).
// State: [z, theta, phi, z', theta', phi', z_us[4], z_us'[4], F_ER[4]] (18), units m, rad, m/s, rad/s, N.
#include <array>

#include <Eigen/Dense>

#include "lpvfe/vehicle/full_vehicle_parameters.h"
#include "lpvfe/vehicle/quarter_car.h"

namespace lpvfe::vehicle {

struct FullVehicleInputs {
  std::array<double, kCornerCount> z_r{};    // road height under each tyre, m
  std::array<double, kCornerCount> d_c{};    // duty cycle per damper
  std::array<double, kCornerCount> alpha{1.0, 1.0, 1.0, 1.0};
};

class FullVehicle {
 public:
  static constexpr int kStateCount = 18;
  using State = Eigen::Matrix<double, kStateCount, 1>;
  using Inputs = FullVehicleInputs;
  // Four dampers whose sign terms switch (vehicle/time_integration.h, advancePlant).
  static constexpr std::size_t kSignSwitchCount = kCornerCount;

  explicit FullVehicle(const FullVehicleParameters& parameters);

  State derivative(const State& x, const FullVehicleInputs& input) const;
  // The derivative with sign(z_def_dot,i) held at held_signs[i] (the integrator's branch, see ErDamper).
  State derivative(const State& x, const FullVehicleInputs& input, const std::array<double, kCornerCount>& held_signs) const;
  // The fastest rate of any corner's dynamics, 1/s (fastestCornerRate): what the integrator's step is sized by.
  double fastestRate() const { return fastest_rate_; }
  // The deflection rate of each corner, where its damper's sign switches; a constant 1 for a damper whose
  // sign is smooth (never zero, so never located and never taken for a rate at rest).
  std::array<double, kCornerCount> deflectionRates(const State& x) const;
  std::array<CornerOutputs, kCornerCount> outputs(const State& x, const FullVehicleInputs& input) const;
  const FullVehicleParameters& parameters() const { return parameters_; }
  // Longitudinal (x_i) and lateral (y_i) position of corner i relative to the centre of gravity, m.
  double cornerX(int corner) const { return corner_x_[static_cast<size_t>(corner)]; }
  double cornerY(int corner) const { return corner_y_[static_cast<size_t>(corner)]; }

 private:
  // z_def_dot of corner i: the body's rate at the corner minus the wheel's.
  double cornerRate(const State& x, std::size_t i) const;
  // Forces of every corner at state x; the body accelerations follow from them.
  struct CornerForces {
    std::array<double, kCornerCount> z_def{}, z_def_dot{}, spring{}, delivered{}, tyre{};
  };
  CornerForces cornerForces(const State& x, const FullVehicleInputs& input) const;
  Eigen::Vector3d bodyAccelerations(const CornerForces& forces) const;

  FullVehicleParameters parameters_;
  std::array<ErDamper, kCornerCount> dampers_;
  std::array<double, kCornerCount> corner_x_{}, corner_y_{}, static_tyre_load_{};
  double fastest_rate_ = 0.0;
};

}  // namespace lpvfe::vehicle
