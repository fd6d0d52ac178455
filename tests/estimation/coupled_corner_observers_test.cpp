// The full vehicle's four coupled LPV observers: the coupling matrix is the body's own response, the
// correction gives each corner exactly its quarter-car acceleration for exact forces, and on the coupled
// paper-bench body it removes most of the bias the four independent observers have.
#include "lpvfe/estimation/coupled_corner_observers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "estimation_test_support.h"
#include "lpvfe/io/scenario_file.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/sim/estimation_run.h"
#include "lpvfe/sim/metrics.h"
#include "lpvfe/sim/plant_simulation.h"
#include "lpvfe/vehicle/full_vehicle.h"

namespace lpvfe::estimation {
namespace {

constexpr std::size_t kCorners = CoupledCornerObservers::kCorners;

vehicle::FullVehicleParameters benchBody() {
  io::setDataDirectory(LPVFE_SOURCE_DIR);
  return io::loadFullVehicle(io::resolveVehicle("soben-car-full", ""));
}

io::GainsFile benchGains() {
  return test_support::gainsFor(io::loadVehicle(io::resolveVehicle("soben-car-full", "")), 8.4);
}

// The body accelerations above each corner when only corner j's spring is deflected (no damper force, the
// body at rest): the plant's own response to f_j = -k_s z_def_j.
std::array<double, kCorners> responseToSpring(const vehicle::FullVehicle& car, std::size_t j, double z_def) {
  vehicle::FullVehicle::State x = vehicle::FullVehicle::State::Zero();
  x(6 + static_cast<int>(j)) = -z_def;  // z_us_j below the body: z_def_j = 0 - z_us_j
  const auto out = car.outputs(x, vehicle::FullVehicleInputs{});
  std::array<double, kCorners> a{};
  for (std::size_t i = 0; i < kCorners; ++i) a[i] = out[i].zs_ddot;
  return a;
}

TEST(CoupledCornerObservers, CouplingMatrixIsTheBodysOwnResponse) {
  const vehicle::FullVehicleParameters body = benchBody();
  const vehicle::FullVehicle car(body);
  const CoupledCornerObservers observers(benchGains(), body);
  for (std::size_t j = 0; j < kCorners; ++j) {
    const double z_def = 1e-3;
    const double force = -body.corners[j].corner.k_s * z_def;  // on the body (linear spring: no k_s3 in the file)
    const auto a = responseToSpring(car, j, z_def);
    for (std::size_t i = 0; i < kCorners; ++i) {
      EXPECT_NEAR(observers.coupling(static_cast<int>(i), static_cast<int>(j)), a[i] / force,
                  1e-12 * std::abs(observers.coupling(0, 0)))
          << i << " " << j;
    }
  }
}

TEST(CoupledCornerObservers, ExactForcesGiveEachCornerItsQuarterCarAcceleration) {
  const vehicle::FullVehicleParameters body = benchBody();
  const CoupledCornerObservers observers(benchGains(), body);
  const std::array<double, kCorners> force = {3.0, -7.5, 11.0, 0.4};  // N on the body
  std::array<double, kCorners> a{};
  for (std::size_t i = 0; i < kCorners; ++i) {
    for (std::size_t j = 0; j < kCorners; ++j) a[i] += observers.coupling(static_cast<int>(i), static_cast<int>(j)) * force[j];
  }
  for (std::size_t i = 0; i < kCorners; ++i) {
    EXPECT_NEAR(observers.quarterCarAcceleration(i, a, force), force[i] / body.corners[i].corner.m_s, 1e-12) << i;
    // The body really is coupled: the raw acceleration is not the quarter-car one.
    EXPECT_GT(std::abs(a[i] - force[i] / body.corners[i].corner.m_s), 0.1) << i;
  }
  const CoupledCornerObservers independent(benchGains(), body, false);
  for (std::size_t i = 0; i < kCorners; ++i) EXPECT_EQ(independent.quarterCarAcceleration(i, a, force), a[i]);
}

TEST(CoupledCornerObservers, CorrectionRemovesTheCouplingBiasOnTheBench) {
  io::setDataDirectory(LPVFE_SOURCE_DIR);
  sim::Scenario s = io::loadScenario(std::string(LPVFE_SOURCE_DIR) + "/scenarios/paper-bench.toml");
  s.duration = 30.0;  // fault-free part (the fault starts at 45 s)
  const io::TimeSeries plant = sim::simulatePlant(s);
  const io::GainsFile gains = test_support::gainsFor(io::loadVehicle(s.vehicle), test_support::roadModelFor(s));
  double worst_independent = 0.0, worst_coupled = 0.0;
  for (bool compensate : {false, true}) {
    io::TimeSeries run = plant;
    sim::runCoupledLpv(run, gains, io::loadFullVehicle(s.vehicle), VerdictOptions{}, s.dt, compensate);
    for (const char* corner : sim::kCornerSuffixes) {
      const sim::EstimatorMetrics m = sim::computeMetrics(run, "lpv", 10.0, 30.0, INFINITY, INFINITY, corner);
      std::printf("[coupling] %s %s: bias_end %+.4f rmse %.4f\n", compensate ? "coupled    " : "independent", corner,
                  m.bias_end, m.rmse);
      double& worst = compensate ? worst_coupled : worst_independent;
      worst = std::max(worst, std::abs(m.bias_end));
    }
  }
  EXPECT_GT(worst_independent, 0.06);  // measured 0.13 (rear-right)
  EXPECT_LT(worst_coupled, 0.02);
  EXPECT_LT(worst_coupled, 0.3 * worst_independent);
}

}  // namespace
}  // namespace lpvfe::estimation
