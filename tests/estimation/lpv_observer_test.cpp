// The run-time LPV observer on simulated plants: exact convergence on the linear plant without noise,
// the known spring nonlinearity, the frozen band, and allocation-free, reproducible stepping.
#include "lpvfe/estimation/lpv_observer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "estimation_test_support.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/lpv/gains_export.h"
#include "lpvfe/sim/estimation_run.h"
#include "lpvfe/sim/plant_simulation.h"

namespace lpvfe::estimation {
namespace {

using test_support::gainsFor;

sim::Scenario scenario(sim::PlantModel plant, double duration) {
  io::setDataDirectory(LPVFE_SOURCE_DIR);
  sim::Scenario s;
  s.source = "test";
  s.duration = duration;
  s.dt = 0.001;
  s.vehicle = io::resolveVehicle("soben-car", "");
  s.plant = plant;
  s.road.amplitude = 0.005;
  s.road.frequency = 6.0;
  s.pwm.constant = 0.2;
  s.fault.kind = vehicle::FaultSpec::Kind::kStep;
  s.fault.t_start = 5.0;
  s.fault.alpha_end = 0.7;
  return s;
}

// The Soben-car file with `extra` appended (it ends inside its [damper] table, so damper keys may follow).
std::string vehicleVariant(const std::string& name, const std::string& extra) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ifstream in(io::resolveVehicle("soben-car", ""));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(path) << text << "\n" << extra << "\n";
  return path.string();
}

std::vector<double> runLpv(io::TimeSeries& run, const io::GainsFile& gains, bool use_true_rate) {
  if (use_true_rate) run.add("z_def_dot", run.column("z_def_dot_true"));
  std::vector<std::unique_ptr<FaultEstimator>> estimators;
  estimators.push_back(std::make_unique<LpvObserver>(gains));
  sim::runEstimators(run, estimators, VerdictOptions{}, gains.sample_time);
  return run.column("alpha_hat_lpv");
}

TEST(LpvObserver, ConvergesToAlphaOnTheLinearPlantWithAnExactModelAndNoNoise) {
  sim::Scenario s = scenario(sim::PlantModel::kQuarterCarLinear, 12.0);
  s.sensors.z_def_noise = 0.0;
  s.sensors.zs_ddot_noise = 0.0;
  // The exact sign() jumps by 2 beta1 d_c inside a sample at each zero crossing of the rate, which no
  // sampled damper model can follow (a ripple of +-2e-3 in alpha_hat at twice the road frequency, mean
  // error 3e-5); with a smooth sign in the plant and the model, the model is exact.
  s.vehicle = vehicleVariant("lpvfe-smooth-sign.toml", "smooth_sign_velocity = 0.02");
  const vehicle::VehicleParameters vehicle = io::loadVehicle(s.vehicle);
  io::TimeSeries run = sim::simulatePlant(s);
  std::filesystem::remove(s.vehicle);
  // The exact model: the observer's road model has the road's frequency, its damper model the true rate.
  const std::vector<double> alpha_hat = runLpv(run, gainsFor(vehicle, 6.0), true);
  const auto& t = run.column("t");
  double worst_before = 0.0, worst_after = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    // The start-up transient (the observer's road-model states start at 0) and the step's decay at
    // rate >= beta = 2 1/s: e^{-2 * 4} < 1e-3 of the initial error after 4 s.
    if (t[k] > 4.0 && t[k] < 5.0) worst_before = std::max(worst_before, std::abs(alpha_hat[k] - 1.0));
    if (t[k] > 9.0) worst_after = std::max(worst_after, std::abs(alpha_hat[k] - 0.7));
  }
  EXPECT_LT(worst_before, 1e-3);
  EXPECT_LT(worst_after, 1e-3);
}

TEST(LpvObserver, KnownSpringNonlinearityIsCompensated) {
  // A progressive spring missing from the model biases alpha by dF / rho (docs/paper-notes.md 4.5); known, it does not.
  sim::Scenario s = scenario(sim::PlantModel::kQuarterCarNonlinear, 12.0);
  s.sensors.z_def_noise = 0.0;
  s.sensors.zs_ddot_noise = 0.0;
  vehicle::VehicleParameters vehicle = io::loadVehicle(s.vehicle);
  vehicle.spring.k_s3 = 2e6;  // N/m^3: +2 N at 1 cm beside k_s z = 14 N
  // Simulate with the nonlinear spring through a temporary vehicle file.
  s.vehicle = vehicleVariant("lpvfe-progressive.toml", "[spring]\nk_s3 = 2e6");
  io::TimeSeries run = sim::simulatePlant(s);
  std::filesystem::remove(s.vehicle);
  io::GainsFile gains = gainsFor(vehicle, 6.0);
  io::TimeSeries copy = run;
  const std::vector<double> compensated = runLpv(run, gains, true);
  gains.vehicle.spring.k_s3 = 0.0;  // the observer does not know the spring
  const std::vector<double> uncompensated = runLpv(copy, gains, true);
  auto meanError = [&](const std::vector<double>& a) {
    double sum = 0.0;
    int count = 0;
    for (std::size_t k = 9000; k < a.size(); ++k, ++count) sum += std::abs(a[k] - 0.7);
    return sum / count;
  };
  EXPECT_LT(meanError(compensated), 0.01);
  EXPECT_GT(meanError(uncompensated), 2.0 * meanError(compensated));
}

TEST(LpvObserver, HoldsAlphaInTheFrozenBandAndResetReproducesTheRun) {
  sim::Scenario s = scenario(sim::PlantModel::kQuarterCarNonlinear, 3.0);
  const io::GainsFile gains = gainsFor(io::loadVehicle(s.vehicle), 6.9);
  io::TimeSeries run = sim::simulatePlant(s);
  LpvObserver observer(gains);
  std::vector<double> first;
  double previous = 1.0, previous_rho = 0.0;
  int held = 0;
  for (std::size_t k = 0; k < run.rows(); ++k) {
    const EstimatorOutput out = observer.step({run.column("z_def")[k], run.column("zs_ddot")[k], run.column("d_c")[k]});
    const double internal = observer.state()(4);  // the observer's alpha state (the output is low-passed)
    if (!out.alpha_updating) {
      ASSERT_EQ(internal, previous) << k;  // exactly held
      if (k > 0) {
        // Held only where the interval's rho is in the band or the rate's sign is uncertain.
        const double rate_limit = 3.0 * gains.noise_z_def * std::sqrt(RateEstimator({}, gains.sample_time).whiteNoiseGain());
        ASSERT_TRUE(std::abs(0.5 * (out.rho + previous_rho)) < gains.rho_eps || std::abs(out.z_def_dot) < rate_limit) << k;
      }
      ++held;
    }
    previous = internal;
    previous_rho = out.rho;
    first.push_back(out.alpha_hat);
  }
  EXPECT_GT(held, 10);  // the force crosses zero twice per road period
  observer.reset();
  for (std::size_t k = 0; k < run.rows(); ++k) {
    ASSERT_EQ(observer.step({run.column("z_def")[k], run.column("zs_ddot")[k], run.column("d_c")[k]}).alpha_hat, first[k]);
  }
}

// The built tables are memoised (lpv_observer.cpp): equal gains and options share one build, and any
// difference in an input makes a new one. A fresh build after eviction runs bit for bit as the shared one.
TEST(LpvObserver, ObserversOfEqualGainsShareOneBuildAndAnyChangeMakesANewOne) {
  sim::Scenario s = scenario(sim::PlantModel::kQuarterCarNonlinear, 2.0);
  const io::GainsFile gains = gainsFor(io::loadVehicle(s.vehicle), 6.9);
  const io::GainsFile copy = gains;  // another object, the same content
  const LpvObserver first(gains), second(copy);
  ASSERT_TRUE(first.schedule().smooth) << first.schedule().reason;
  EXPECT_EQ(first.kernelDesign().phi, second.kernelDesign().phi);
  EXPECT_EQ(first.kernelDesign().smooth_blocks, second.kernelDesign().smooth_blocks);

  io::GainsFile changed = gains;
  changed.phi[3](0, 0) = std::nextafter(changed.phi[3](0, 0), 1e9);  // one table entry by one ulp
  const LpvObserver other(changed);
  EXPECT_NE(other.kernelDesign().phi, first.kernelDesign().phi);
  const int n = gains.states();
  EXPECT_EQ(other.kernelDesign().phi[3 * n * n], changed.phi[3](0, 0));

  LpvObserverOptions bounds;
  bounds.alpha_max = 1.1;  // an option that only the kernel design holds
  const LpvObserver bounded(gains, bounds);
  EXPECT_NE(bounded.kernelDesign().phi, first.kernelDesign().phi);
  EXPECT_EQ(bounded.kernelDesign().alpha_max, 1.1);

  // Evict the shared build (the memo holds 8) and build again: new tables, the same run.
  for (int i = 1; i <= 9; ++i) {
    LpvObserverOptions evict;
    evict.smooth_tolerance = 1e-6 * (1.0 + 0.01 * i);
    const LpvObserver filler(gains, evict);
  }
  LpvObserver rebuilt(gains), shared(first);
  EXPECT_NE(rebuilt.kernelDesign().phi, first.kernelDesign().phi);
  const io::TimeSeries run = sim::simulatePlant(s);
  for (std::size_t k = 0; k < run.rows(); ++k) {
    const SensorSample sample{run.column("z_def")[k], run.column("zs_ddot")[k], run.column("d_c")[k]};
    ASSERT_EQ(rebuilt.step(sample).alpha_hat, shared.step(sample).alpha_hat) << k;
  }
}

}  // namespace
}  // namespace lpvfe::estimation
