// Full vehicle: with inertias that remove the pitch and roll coupling (I_y = M a b, I_x = M (t/2)^2,
// a = b, identical corners) and a road without warp, every corner moves exactly as a quarter-car of mass
// M/4 on its own road. With realistic roll inertia the corners couple.
#include "lpvfe/vehicle/full_vehicle.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "lpvfe/vehicle/time_integration.h"

namespace lpvfe::vehicle {
namespace {

using RoadPerCorner = std::function<std::array<double, 4>(double)>;

struct Comparison {
  double worst_z_def_error = 0.0;
  double worst_acceleration_error = 0.0;
  double z_def_scale = 0.0;
  double acceleration_scale = 0.0;
};

Comparison compareWithQuarterCars(const FullVehicleParameters& parameters, const RoadPerCorner& road) {
  const FullVehicle vehicle(parameters);
  std::array<QuarterCar, 4> quarter_cars = {QuarterCar(parameters.corners[0], true), QuarterCar(parameters.corners[1], true),
                                            QuarterCar(parameters.corners[2], true), QuarterCar(parameters.corners[3], true)};
  FullVehicle::State x = FullVehicle::State::Zero();
  std::array<QuarterCar::State, 4> q;
  for (auto& s : q) s.setZero();
  const std::array<double, 4> duty = {0.1, 0.1, 0.1, 0.1};
  auto inputs = [&](double t) {
    FullVehicleInputs in;
    in.z_r = road(t);
    in.d_c = duty;
    return in;
  };
  auto full_rhs = [&](const FullVehicle::State& s, FullVehicle::State& ds, double t) { ds = vehicle.derivative(s, inputs(t)); };
  Comparison result;
  const double dt = 1e-3;
  for (int k = 0; k < 3000; ++k) {
    const double t = k * dt;
    advance(x, t, dt, full_rhs, IntegrationSettings{});
    for (size_t i = 0; i < 4; ++i) {
      auto rhs = [&](const QuarterCar::State& s, QuarterCar::State& ds, double time) {
        ds = quarter_cars[i].derivative(s, CornerInputs{road(time)[i], duty[i], 1.0});
      };
      advance(q[i], t, dt, rhs, IntegrationSettings{});
    }
    const auto full_out = vehicle.outputs(x, inputs(t + dt));
    for (size_t i = 0; i < 4; ++i) {
      const CornerOutputs quarter_out = quarter_cars[i].outputs(q[i], CornerInputs{road(t + dt)[i], duty[i], 1.0});
      result.worst_z_def_error = std::max(result.worst_z_def_error, std::abs(full_out[i].z_def - quarter_out.z_def));
      result.worst_acceleration_error =
          std::max(result.worst_acceleration_error, std::abs(full_out[i].zs_ddot - quarter_out.zs_ddot));
      result.z_def_scale = std::max(result.z_def_scale, std::abs(quarter_out.z_def));
      result.acceleration_scale = std::max(result.acceleration_scale, std::abs(quarter_out.zs_ddot));
    }
  }
  return result;
}

FullVehicleParameters decoupledVehicle() {
  FullVehicleParameters p;  // a = b, identical Soben-car corners
  const double m = p.sprung_mass();
  p.inertia_pitch = m * p.cg_to_front * p.cg_to_rear();
  p.inertia_roll = m * 0.25 * p.track_front * p.track_front;
  return p;
}

double sineRoad(double t) { return 0.004 * std::sin(2.0 * M_PI * 3.0 * t); }

TEST(FullVehicle, LeftRightRoadWithoutWarpBehavesAsFourQuarterCarsWhenRollCouplingIsRemoved) {
  const RoadPerCorner road = [](double t) {
    const double left = sineRoad(t), right = 0.5 * sineRoad(t - 0.05);
    return std::array<double, 4>{left, right, left, right};
  };
  const Comparison c = compareWithQuarterCars(decoupledVehicle(), road);
  EXPECT_LT(c.worst_z_def_error, 1e-9 * c.z_def_scale);
  EXPECT_LT(c.worst_acceleration_error, 1e-9 * c.acceleration_scale);
}

TEST(FullVehicle, FrontOnlyRoadBehavesAsQuarterCarsWithPitchDynamicIndexOne) {
  const RoadPerCorner road = [](double t) { return std::array<double, 4>{sineRoad(t), sineRoad(t), 0.0, 0.0}; };
  FullVehicleParameters defaults;  // the shipped defaults have dynamic index I_y / (M a b) = 1
  EXPECT_NEAR(defaults.inertia_pitch / (defaults.sprung_mass() * defaults.cg_to_front * defaults.cg_to_rear()), 1.0, 1e-3);
  FullVehicleParameters exact = decoupledVehicle();
  // The rear corners should stay exactly at rest; with the exact sign(), the rounding error of
  // z - b theta (~1e-19 m/s) would switch on the full Coulomb force there. A smooth sign is Lipschitz.
  for (auto& corner : exact.corners) corner.damper.smooth_sign_velocity = 1e-3;
  const Comparison c = compareWithQuarterCars(exact, road);
  EXPECT_LT(c.worst_z_def_error, 1e-9 * c.z_def_scale);
  EXPECT_LT(c.worst_acceleration_error, 1e-9 * c.acceleration_scale);
}

TEST(FullVehicle, RealisticRollInertiaCouplesLeftAndRight) {
  const RoadPerCorner road = [](double t) {
    const double left = sineRoad(t);
    return std::array<double, 4>{left, 0.0, left, 0.0};
  };
  const Comparison c = compareWithQuarterCars(FullVehicleParameters{}, road);  // I_x = 0.55 M (t/2)^2
  EXPECT_GT(c.worst_acceleration_error, 0.05 * c.acceleration_scale);
}

TEST(FullVehicle, RejectsImpossibleGeometry) {
  FullVehicleParameters p;
  p.cg_to_front = 0.6;  // beyond the wheelbase
  EXPECT_THROW(FullVehicle{p}, std::invalid_argument);
}

}  // namespace
}  // namespace lpvfe::vehicle
