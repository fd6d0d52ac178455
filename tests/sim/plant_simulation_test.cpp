// The scenario runner: sampling, held inputs, sensor noise statistics, physical consistency of the
// recorded columns, and the full vehicle's corner columns and rear-axle delay.
#include "lpvfe/sim/plant_simulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/vehicle/parameters.h"

namespace lpvfe::sim {
namespace {

Scenario shortScenario() {
  io::setDataDirectory(LPVFE_SOURCE_DIR);
  Scenario s;
  s.source = "test";
  s.duration = 2.0;
  s.dt = 0.001;
  s.vehicle = io::resolveVehicle("soben-car", "");
  s.plant = PlantModel::kQuarterCarNonlinear;
  s.road.amplitude = 0.005;
  s.road.frequency = 6.0;
  s.pwm.constant = 0.2;
  s.fault.kind = vehicle::FaultSpec::Kind::kStep;
  s.fault.t_start = 1.0;
  s.fault.alpha_end = 0.6;
  return s;
}

double standardDeviation(const std::vector<double>& v) {
  const double mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  double sum = 0.0;
  for (double x : v) sum += (x - mean) * (x - mean);
  return std::sqrt(sum / static_cast<double>(v.size() - 1));
}

TEST(PlantSimulation, QuarterCarColumnsAreConsistentWithTheModel) {
  const Scenario scenario = shortScenario();
  const io::TimeSeries run = simulatePlant(scenario);
  ASSERT_EQ(run.rows(), 2001u);
  EXPECT_DOUBLE_EQ(run.column("t")[1000], 1.0);
  const vehicle::VehicleParameters p = io::loadVehicle(scenario.vehicle);
  const auto& z_def = run.column("z_def_true");
  const auto& acceleration = run.column("zs_ddot_true");
  const auto& delivered = run.column("F_ER");
  const auto& healthy = run.column("F_ER_healthy");
  const auto& alpha = run.column("alpha");
  for (std::size_t k = 0; k < run.rows(); ++k) {
    // Newton on the sprung mass (linear Soben-car spring): m_s z_s'' = -k_s z_def - alpha F_ER.
    ASSERT_NEAR(p.corner.m_s * acceleration[k], -p.corner.k_s * z_def[k] - delivered[k], 1e-9);
    ASSERT_NEAR(delivered[k], alpha[k] * healthy[k], 1e-12);
  }
  EXPECT_DOUBLE_EQ(alpha[999], 1.0);
  EXPECT_DOUBLE_EQ(alpha[1000], 0.6);
  // The road moves the suspension: the deflection is millimetres, not micrometres (no sticking).
  EXPECT_GT(*std::max_element(z_def.begin(), z_def.end()), 2e-3);
}

TEST(PlantSimulation, SensorNoiseHasTheSpecifiedStandardDeviation) {
  Scenario scenario = shortScenario();
  scenario.duration = 20.0;
  const io::TimeSeries run = simulatePlant(scenario);
  std::vector<double> z_noise, a_noise;
  for (std::size_t k = 0; k < run.rows(); ++k) {
    z_noise.push_back(run.column("z_def")[k] - run.column("z_def_true")[k]);
    a_noise.push_back(run.column("zs_ddot")[k] - run.column("zs_ddot_true")[k]);
  }
  EXPECT_NEAR(standardDeviation(z_noise), scenario.sensors.z_def_noise, 0.03 * scenario.sensors.z_def_noise);
  EXPECT_NEAR(standardDeviation(a_noise), scenario.sensors.zs_ddot_noise, 0.03 * scenario.sensors.zs_ddot_noise);
}

TEST(PlantSimulation, FullVehicleRecordsEveryCornerAndDelaysTheRearAxle) {
  Scenario scenario = shortScenario();
  scenario.vehicle = io::resolveVehicle("soben-car-full", "");
  scenario.plant = PlantModel::kFullVehicle;
  scenario.road.speed = 14.9;
  scenario.corner_faults = {scenario.fault, vehicle::FaultSpec{}, vehicle::FaultSpec{}, vehicle::FaultSpec{}};
  const io::TimeSeries run = simulatePlant(scenario);
  for (const char* suffix : kCornerSuffixes) EXPECT_TRUE(run.has(std::string("z_def") + suffix)) << suffix;
  EXPECT_DOUBLE_EQ(run.column("alpha_fl").back(), 0.6);
  EXPECT_DOUBLE_EQ(run.column("alpha_rr").back(), 1.0);
  // Rear road = front road delayed by wheelbase / speed (0.52 / 14.9 = 34.9 ms).
  const double delay = io::loadFullVehicle(scenario.vehicle).wheelbase / scenario.road.speed;
  const double t = 1.5;
  const auto k = static_cast<std::size_t>(std::llround(t / scenario.dt));
  const double expected = scenario.road.amplitude * std::sin(2.0 * M_PI * scenario.road.frequency * (t - delay));
  EXPECT_NEAR(run.column("z_r_rl")[k], expected, 1e-12);
  EXPECT_NEAR(run.column("z_r_fl")[k], scenario.road.amplitude * std::sin(2.0 * M_PI * scenario.road.frequency * t), 1e-12);
}

}  // namespace
}  // namespace lpvfe::sim
