#include "lpvfe/vehicle/hysteretic_plant.h"

namespace lpvfe::vehicle {
namespace {

// FullVehicle's state layout (full_vehicle.h): [z, theta, phi, z', theta', phi', z_us[4], z_us'[4], F_ER[4]].
constexpr int kBody = 0;
constexpr int kBodyRate = 3;
constexpr int kWheel = 6;
constexpr int kWheelRate = 10;
constexpr int kDamperForce = 14;

std::array<HystereticDamper, kCornerCount> makeDampers(const FullVehicleParameters& p, const HysteresisParameters& h) {
  return {HystereticDamper(p.corners[0].damper, h), HystereticDamper(p.corners[1].damper, h),
          HystereticDamper(p.corners[2].damper, h), HystereticDamper(p.corners[3].damper, h)};
}

}  // namespace

HystereticQuarterCar::HystereticQuarterCar(const VehicleParameters& vehicle, bool nonlinear_terms,
                                           const HysteresisParameters& hysteresis)
    : mechanics_(vehicle, nonlinear_terms), damper_(vehicle.damper, hysteresis) {}

HystereticQuarterCar::State HystereticQuarterCar::derivative(const State& x, const CornerInputs& input) const {
  const QuarterCar::State mechanical = x.head<QuarterCar::kStateCount>();
  const double z_def = x(0) - x(2);
  const double z_def_dot = x(1) - x(3);
  const double z = x(kHysteresisState);
  State dx;
  dx.head<QuarterCar::kStateCount>() = mechanics_.derivative(mechanical, input);
  dx(4) = damper_.forceRate(x(4), z_def, z_def_dot, z, input.d_c);  // replaces the ER force law
  dx(kHysteresisState) = damper_.hysteresisRate(z, z_def_dot);
  return dx;
}

CornerOutputs HystereticQuarterCar::outputs(const State& x, const CornerInputs& input) const {
  return mechanics_.outputs(x.head<QuarterCar::kStateCount>(), input);
}

HystereticFullVehicle::HystereticFullVehicle(const FullVehicleParameters& parameters,
                                             const HysteresisParameters& hysteresis)
    : mechanics_(parameters), dampers_(makeDampers(parameters, hysteresis)) {}

HystereticFullVehicle::State HystereticFullVehicle::derivative(const State& x, const FullVehicleInputs& input) const {
  const FullVehicle::State mechanical = x.head<FullVehicle::kStateCount>();
  State dx;
  dx.head<FullVehicle::kStateCount>() = mechanics_.derivative(mechanical, input);
  for (int i = 0; i < kCornerCount; ++i) {
    const double x_i = mechanics_.cornerX(i), y_i = mechanics_.cornerY(i);
    const double z_def = x(kBody) + x_i * x(kBody + 1) - y_i * x(kBody + 2) - x(kWheel + i);
    const double z_def_dot = x(kBodyRate) + x_i * x(kBodyRate + 1) - y_i * x(kBodyRate + 2) - x(kWheelRate + i);
    const double z = x(kHysteresisState + i);
    const HystereticDamper& damper = dampers_[static_cast<size_t>(i)];
    const double d_c = input.d_c[static_cast<size_t>(i)];
    dx(kDamperForce + i) = damper.forceRate(x(kDamperForce + i), z_def, z_def_dot, z, d_c);
    dx(kHysteresisState + i) = damper.hysteresisRate(z, z_def_dot);
  }
  return dx;
}

std::array<CornerOutputs, kCornerCount> HystereticFullVehicle::outputs(const State& x,
                                                                       const FullVehicleInputs& input) const {
  return mechanics_.outputs(x.head<FullVehicle::kStateCount>(), input);
}

}  // namespace lpvfe::vehicle
