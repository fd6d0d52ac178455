#include "lpvfe/vehicle/full_vehicle.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "lpvfe/vehicle/corner_forces.h"

namespace lpvfe::vehicle {
namespace {
constexpr int kBody = 0;         // z, theta, phi
constexpr int kBodyRate = 3;     // z', theta', phi'
constexpr int kWheel = 6;        // z_us[4]
constexpr int kWheelRate = 10;   // z_us'[4]
constexpr int kDamperForce = 14; // F_ER[4]

std::array<ErDamper, kCornerCount> makeDampers(const FullVehicleParameters& p) {
  return {ErDamper(p.corners[0].damper), ErDamper(p.corners[1].damper), ErDamper(p.corners[2].damper),
          ErDamper(p.corners[3].damper)};
}
}  // namespace

FullVehicle::FullVehicle(const FullVehicleParameters& parameters)
    : parameters_(parameters), dampers_(makeDampers(parameters)) {
  const double a = parameters.cg_to_front, b = parameters.cg_to_rear();
  if (!(a > 0.0) || !(b > 0.0) || !(parameters.track_front > 0.0) || !(parameters.track_rear > 0.0) ||
      !(parameters.inertia_pitch > 0.0) || !(parameters.inertia_roll > 0.0)) {
    std::ostringstream message;
    message << "full vehicle '" << parameters.name << "': need 0 < cg_to_front (" << a << ") < wheelbase ("
            << parameters.wheelbase << ") and positive tracks and inertias";
    throw std::invalid_argument(message.str());
  }
  corner_x_ = {a, a, -b, -b};
  corner_y_ = {0.5 * parameters.track_front, -0.5 * parameters.track_front, 0.5 * parameters.track_rear,
               -0.5 * parameters.track_rear};
  for (size_t i = 0; i < kCornerCount; ++i) {
    const CornerParameters& c = parameters.corners[i].corner;
    static_tyre_load_[i] = (c.m_s + c.m_us) * kGravity;
    fastest_rate_ = std::max(fastest_rate_, fastestCornerRate(parameters.corners[i]));
  }
}

double FullVehicle::cornerRate(const State& x, std::size_t i) const {
  const double z_s_dot = x(kBodyRate) + corner_x_[i] * x(kBodyRate + 1) - corner_y_[i] * x(kBodyRate + 2);
  return z_s_dot - x(kWheelRate + static_cast<int>(i));
}

FullVehicle::CornerForces FullVehicle::cornerForces(const State& x, const FullVehicleInputs& input) const {
  CornerForces f;
  for (size_t i = 0; i < kCornerCount; ++i) {
    const int k = static_cast<int>(i);
    const double z_s = x(kBody) + corner_x_[i] * x(kBody + 1) - corner_y_[i] * x(kBody + 2);
    f.z_def[i] = z_s - x(kWheel + k);
    f.z_def_dot[i] = cornerRate(x, i);
    f.spring[i] = springForce(parameters_.corners[i], f.z_def[i]);
    f.delivered[i] = input.alpha[i] * x(kDamperForce + k);
    f.tyre[i] = tyreForce(parameters_.corners[i], x(kWheel + k), input.z_r[i], static_tyre_load_[i]);
  }
  return f;
}

Eigen::Vector3d FullVehicle::bodyAccelerations(const CornerForces& f) const {
  Eigen::Vector3d generalized = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < kCornerCount; ++i) {
    const double on_body = -f.spring[i] - f.delivered[i];
    generalized(0) += on_body;
    generalized(1) += corner_x_[i] * on_body;
    generalized(2) += -corner_y_[i] * on_body;
  }
  return {generalized(0) / parameters_.sprung_mass(), generalized(1) / parameters_.inertia_pitch,
          generalized(2) / parameters_.inertia_roll};
}

FullVehicle::State FullVehicle::derivative(const State& x, const FullVehicleInputs& input) const {
  std::array<double, kCornerCount> signs{};
  for (size_t i = 0; i < kCornerCount; ++i) signs[i] = dampers_[i].sign(cornerRate(x, i));
  return derivative(x, input, signs);
}

std::array<double, kCornerCount> FullVehicle::deflectionRates(const State& x) const {
  std::array<double, kCornerCount> rates{};
  for (size_t i = 0; i < kCornerCount; ++i) rates[i] = dampers_[i].signJumps() ? cornerRate(x, i) : 1.0;
  return rates;
}

FullVehicle::State FullVehicle::derivative(const State& x, const FullVehicleInputs& input,
                                           const std::array<double, kCornerCount>& held_signs) const {
  const CornerForces f = cornerForces(x, input);
  State dx;
  dx.segment<3>(kBody) = x.segment<3>(kBodyRate);
  dx.segment<3>(kBodyRate) = bodyAccelerations(f);
  for (size_t i = 0; i < kCornerCount; ++i) {
    const int k = static_cast<int>(i);
    dx(kWheel + k) = x(kWheelRate + k);
    dx(kWheelRate + k) = (f.spring[i] + f.delivered[i] + f.tyre[i]) / parameters_.corners[i].corner.m_us;
    dx(kDamperForce + k) = dampers_[i].forceRate(x(kDamperForce + k), f.z_def[i], f.z_def_dot[i], input.d_c[i], held_signs[i]);
  }
  return dx;
}

std::array<CornerOutputs, kCornerCount> FullVehicle::outputs(const State& x, const FullVehicleInputs& input) const {
  const CornerForces f = cornerForces(x, input);
  const Eigen::Vector3d body = bodyAccelerations(f);
  std::array<CornerOutputs, kCornerCount> out;
  for (size_t i = 0; i < kCornerCount; ++i) {
    out[i].z_def = f.z_def[i];
    out[i].z_def_dot = f.z_def_dot[i];
    // The accelerometer above corner i sees heave plus the pitch and roll contributions (Remark 4 coupling).
    out[i].zs_ddot = body(0) + corner_x_[i] * body(1) - corner_y_[i] * body(2);
    out[i].f_er = x(kDamperForce + static_cast<int>(i));
    out[i].u_f = f.delivered[i];
    out[i].tyre_force = f.tyre[i];
  }
  return out;
}

}  // namespace lpvfe::vehicle
