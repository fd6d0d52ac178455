// Plants with Bouc-Wen dampers: the mechanics are exactly the ER models' (only the damper rows differ),
// the appended z states follow the Bouc-Wen law of each corner's own deflection rate, and on a road the
// state stays in [-1, 1] while the damper force stays within its saturation.
#include "lpvfe/vehicle/hysteretic_plant.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "lpvfe/vehicle/time_integration.h"

namespace lpvfe::vehicle {
namespace {

VehicleParameters nonlinearCar() {
  VehicleParameters v;
  v.spring.k_s3 = 2e6;
  v.spring.bump_stop_gap = 0.01;
  v.spring.bump_stop_k = 5e4;
  v.tyre_lift_off = true;
  return v;
}

TEST(HystereticQuarterCar, MechanicsAreTheQuarterCarsOnlyTheDamperRowsDiffer) {
  const VehicleParameters vehicle = nonlinearCar();
  const HysteresisParameters hysteresis;
  const HystereticQuarterCar plant(vehicle, true, hysteresis);
  const QuarterCar er(vehicle, true);
  HystereticQuarterCar::State x;
  x << 0.003, 0.04, -0.001, -0.02, 5.0, 0.3;
  const CornerInputs input{0.002, 0.35, 0.7};
  const auto dx = plant.derivative(x, input);
  const QuarterCar::State er_dx = er.derivative(x.head<5>(), input);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(dx(i), er_dx(i)) << i;
  const double z_def = x(0) - x(2), z_def_dot = x(1) - x(3);
  const HystereticDamper damper(vehicle.damper, hysteresis);
  EXPECT_EQ(dx(4), damper.forceRate(x(4), z_def, z_def_dot, x(5), input.d_c));
  EXPECT_EQ(dx(5), damper.hysteresisRate(x(5), z_def_dot));
  EXPECT_NE(dx(4), er_dx(4));  // z = 0.3, not sign(z_def_dot) = 1
  const CornerOutputs out = plant.outputs(x, input), er_out = er.outputs(x.head<5>(), input);
  EXPECT_EQ(out.zs_ddot, er_out.zs_ddot);
  EXPECT_EQ(out.u_f, 0.7 * 5.0);
}

TEST(HystereticQuarterCar, OnASineRoadTheStateStaysBoundedAndTheForceSaturates) {
  const VehicleParameters vehicle;  // force_max 21 N
  const HystereticQuarterCar plant(vehicle, true, HysteresisParameters{});
  HystereticQuarterCar::State x = HystereticQuarterCar::State::Zero();
  const double dt = 1e-3;
  double largest_z = 0.0, largest_force = 0.0, smallest_z = 0.0, largest_static = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const double t = k * dt;
    auto rhs = [&](const HystereticQuarterCar::State& s, HystereticQuarterCar::State& ds, double time) {
      ds = plant.derivative(s, CornerInputs{0.01 * std::sin(2.0 * M_PI * 6.0 * time), 0.45, 1.0});
    };
    advance(x, t, dt, rhs, IntegrationSettings{});
    largest_z = std::max(largest_z, x(5));
    smallest_z = std::min(smallest_z, x(5));
    largest_force = std::max(largest_force, std::abs(x(4)));
    largest_static = std::max(largest_static, std::abs(plant.damper().staticForce(x(0) - x(2), x(1) - x(3), x(5), 0.45)));
  }
  EXPECT_LE(largest_z, 1.0 + 1e-9);
  EXPECT_GE(smallest_z, -1.0 - 1e-9);
  // The deflection (millimetres) is many x0 = 0.5 mm: z reaches its bound in both directions.
  EXPECT_GT(largest_z, 0.99);
  EXPECT_LT(smallest_z, -0.99);
  // The static force exceeds force_max = 21 N; the damper force, lagging its saturated value, does not.
  EXPECT_GT(largest_static, 25.0);
  EXPECT_LE(largest_force, 21.0 + 1e-9);
  EXPECT_GT(largest_force, 15.0);
}

TEST(HystereticFullVehicle, MechanicsAreTheFullVehiclesAndEachCornerHasItsOwnState) {
  FullVehicleParameters parameters;
  for (auto& corner : parameters.corners) corner = nonlinearCar();
  parameters.corners[kRearRight].damper.beta1 = 20.0;  // corners may differ
  const HysteresisParameters hysteresis;
  const HystereticFullVehicle plant(parameters, hysteresis);
  const FullVehicle er(parameters);
  HystereticFullVehicle::State x;
  for (int i = 0; i < HystereticFullVehicle::kStateCount; ++i) x(i) = 1e-3 * std::sin(1.0 + i);
  for (int i = 0; i < kCornerCount; ++i) {
    x(14 + i) = 2.0 + i;                                  // F_ER
    x(HystereticFullVehicle::kHysteresisState + i) = 0.2 * i - 0.3;  // z
  }
  FullVehicleInputs input;
  input.z_r = {0.001, -0.002, 0.0005, 0.0};
  input.d_c = {0.1, 0.2, 0.3, 0.4};
  input.alpha = {1.0, 0.5, 1.0, 0.8};
  const auto dx = plant.derivative(x, input);
  const FullVehicle::State er_dx = er.derivative(x.head<18>(), input);
  for (int i = 0; i < 14; ++i) EXPECT_EQ(dx(i), er_dx(i)) << i;
  const auto corners = er.outputs(x.head<18>(), input);  // z_def and its rate per corner, computed independently
  for (int i = 0; i < kCornerCount; ++i) {
    const HystereticDamper damper(parameters.corners[static_cast<size_t>(i)].damper, hysteresis);
    const CornerOutputs& c = corners[static_cast<size_t>(i)];
    const double z = x(HystereticFullVehicle::kHysteresisState + i);
    EXPECT_NEAR(dx(14 + i), damper.forceRate(x(14 + i), c.z_def, c.z_def_dot, z, input.d_c[static_cast<size_t>(i)]),
                1e-9)
        << i;
    EXPECT_NEAR(dx(HystereticFullVehicle::kHysteresisState + i), damper.hysteresisRate(z, c.z_def_dot), 1e-9) << i;
  }
}

}  // namespace
}  // namespace lpvfe::vehicle
