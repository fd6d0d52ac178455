// The projection of alpha onto [alpha_min, alpha_max] (LpvObserverOptions): on a damper that sticks and
// slips (a 4 Hz, 5.6 mm road at duty 0.15-0.3, the case that ended 1.0-1.45 above the truth in the robustness
// campaign) the unbounded estimate leaves the interval and the projected one never does; where the estimate
// stays inside, the projection changes nothing, bit for bit; and the banded design's Lyapunov matrix is
// block-diagonal in (rest, alpha), which is what makes the clamp the projection in its metric.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include "estimation_test_support.h"
#include "lpvfe/estimation/lpv_observer.h"
#include "lpvfe/io/scenario_file.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/sim/estimation_run.h"
#include "lpvfe/sim/plant_simulation.h"

namespace lpvfe::estimation {
namespace {

// The stick-slip drive: the soben car on a 4 Hz, 5.6 mm sine; duty 0.3 from 8 s makes the damper stick, 0.2
// from 16 s lets it slip a few percent of the time (alpha updated in about 10 % of the samples).
sim::Scenario stickSlipDrive() {
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "lpvfe-alpha-projection-drive.toml";
  {
    std::ofstream out(path);
    out << "duration = 30.0\ndt = 0.001\nvehicle = \"soben-car\"\n"
           "[plant]\nmodel = \"quarter-car-nonlinear\"\n"
           "[road]\nkind = \"sine\"\namplitude = 0.0056\nfrequency = 4.0\n"
           "[pwm]\nsteps = [[0.0, 0.15], [8.0, 0.30], [16.0, 0.20]]\n"
           "[sensors]\nz_def_noise = 1.2e-4\nzs_ddot_noise = 0.06\nseed = 5\n"
           "[observer]\nroad_frequency_error = 0.15\n";
  }
  io::setDataDirectory(LPVFE_SOURCE_DIR);
  sim::Scenario s = io::loadScenario(path.string());
  std::filesystem::remove(path);
  return s;
}

std::vector<double> alphaHat(const sim::Scenario& s, const io::GainsFile& gains, const LpvObserverOptions& options) {
  io::TimeSeries series = sim::simulatePlant(s);
  std::vector<std::unique_ptr<FaultEstimator>> estimators;
  estimators.push_back(std::make_unique<LpvObserver>(gains, options));
  sim::runEstimators(series, estimators, VerdictOptions{}, s.dt);
  return series.column("alpha_hat_lpv");
}

LpvObserverOptions unbounded() {
  LpvObserverOptions o;
  o.alpha_min = 1.0;  // min > max: the projection is off
  o.alpha_max = 0.0;
  return o;
}

TEST(AlphaProjection, KeepsTheEstimateOfADamperThatSticksAndSlipsInsideItsBounds) {
  const sim::Scenario s = stickSlipDrive();
  const io::GainsFile gains = test_support::gainsFor(io::loadVehicle(s.vehicle), test_support::roadModelFor(s));
  const std::vector<double> free_run = alphaHat(s, gains, unbounded());
  const std::vector<double> projected = alphaHat(s, gains, LpvObserverOptions{});
  const auto [free_min, free_max] = std::minmax_element(free_run.begin(), free_run.end());
  const auto [lo, hi] = std::minmax_element(projected.begin(), projected.end());
  std::printf("[projection] stick-slip drive: unbounded alpha_hat in [%.3f, %.3f], projected in [%.3f, %.3f]\n", *free_min,
              *free_max, *lo, *hi);
  const LpvObserverOptions defaults;
  EXPECT_GT(*free_max, defaults.alpha_max + 0.1) << "the drive no longer drives the unbounded estimate out: the test shows nothing";
  EXPECT_GE(*lo, defaults.alpha_min);
  EXPECT_LE(*hi, defaults.alpha_max);
  // The truth is 1: the bound only moves the estimate towards it.
  EXPECT_LE(std::abs(projected.back() - 1.0), std::abs(free_run.back() - 1.0));
}

TEST(AlphaProjection, ChangesNothingWhereTheEstimateStaysInside) {
  io::setDataDirectory(LPVFE_SOURCE_DIR);
  sim::Scenario s = io::loadScenario(std::string(LPVFE_SOURCE_DIR) + "/scenarios/stress/step.toml");
  s.duration = 14.0;
  const io::GainsFile gains = test_support::gainsFor(io::loadVehicle(s.vehicle), test_support::roadModelFor(s));
  const std::vector<double> free_run = alphaHat(s, gains, unbounded());
  const std::vector<double> projected = alphaHat(s, gains, LpvObserverOptions{});
  ASSERT_LT(*std::max_element(free_run.begin(), free_run.end()), LpvObserverOptions{}.alpha_max);
  ASSERT_GT(*std::min_element(free_run.begin(), free_run.end()), LpvObserverOptions{}.alpha_min);
  EXPECT_EQ(free_run, projected);
}

TEST(AlphaProjection, TheBandedLyapunovMatrixIsBlockDiagonalSoTheClampNeverIncreasesV) {
  const sim::Scenario s = stickSlipDrive();
  const vehicle::VehicleParameters v = io::loadVehicle(s.vehicle);
  const lpv::AugmentedModel model = lpv::buildAugmentedModel(v.corner, test_support::roadModelFor(s));
  const lpv::ObserverDesign design = lpv::synthesizeObserver(model, vehicle::forceRange(v.damper), lpv::SynthesisSettings{});
  ASSERT_TRUE(design.ok());
  const Eigen::MatrixXd& P = design.P;
  const int a = model.alpha_index;
  for (int i = 0; i < P.rows(); ++i) {
    if (i != a) {
      EXPECT_EQ(P(a, i), 0.0) << "P couples alpha with state " << i;
    }
  }
  // V(e) = e'Pe for errors whose alpha part the clamp moves towards a truth inside the bounds.
  std::mt19937_64 random(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> truth(0.0, 1.0), estimate(-1.0, 3.0);
  const LpvObserverOptions bounds;
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::VectorXd x = Eigen::VectorXd::NullaryExpr(P.rows(), [&] { return 1e-3 * normal(random); });
    Eigen::VectorXd x_hat = x + Eigen::VectorXd::NullaryExpr(P.rows(), [&] { return 1e-3 * normal(random); });
    x(a) = truth(random);
    x_hat(a) = estimate(random);
    Eigen::VectorXd projected = x_hat;
    projected(a) = std::clamp(x_hat(a), bounds.alpha_min, bounds.alpha_max);
    const double v_before = (x - x_hat).dot(P * (x - x_hat));
    const double v_after = (x - projected).dot(P * (x - projected));
    EXPECT_LE(v_after, v_before * (1.0 + 1e-12)) << "trial " << trial;
  }
}

}  // namespace
}  // namespace lpvfe::estimation
