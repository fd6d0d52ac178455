// The force range (lpv_observer.h): only the gain schedule is clamped to the design range; the model force
// in the output equation is the damper model's own.
//   - beyond rho_max the observer's error dynamics, rebuilt from the gains file's continuous model and
//     vertex gain (independently of the discrete table), have the edge's eigenvalues: decay rate beta holds
//     for every frozen force up to 3 rho_max;
//   - a plant without a force limit driven to 3 rho_max: alpha_hat unbiased, and the samples beyond the
//     range counted;
//   - the same plant with a model that clips at rho_max (the old behaviour, and the issue's "reverse
//     mistake" in the other direction) is biased: the test above would catch a clipped output equation.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "estimation_test_support.h"
#include "lpvfe/estimation/lpv_observer.h"
#include "lpvfe/io/scenario_file.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/sim/estimation_run.h"
#include "lpvfe/sim/metrics.h"
#include "lpvfe/sim/plant_simulation.h"
#include "lpvfe/sim/verdict_summary.h"
#include "lpvfe/vehicle/fault_profile.h"

namespace lpvfe::estimation {
namespace {

constexpr double kRhoMax = 21.0;  // N: the design range, the Soben-car's eq (22)

// The Soben-car without a force limit (force_max absent), written to a temporary vehicle file.
std::string unlimitedSobenCar() {
  const auto path = std::filesystem::temp_directory_path() / "lpvfe-force-range-unlimited.toml";
  std::ifstream in(std::string(LPVFE_SOURCE_DIR) + "/vehicles/soben-car.toml");
  std::ofstream out(path);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("force_max", 0) == 0) continue;
    if (line.rfind("name", 0) == 0) line = "name = \"soben-car-unlimited\"";
    out << line << "\n";
  }
  return path.string();
}

io::GainsFile designWithRange(const vehicle::VehicleParameters& vehicle, const lpv::RoadModel& road) {
  const lpv::AugmentedModel model = lpv::buildAugmentedModel(vehicle.corner, road);
  lpv::SynthesisSettings settings;
  settings.rho_max = kRhoMax;
  const lpv::ObserverDesign design = lpv::synthesizeObserver(model, kRhoMax, settings);
  EXPECT_TRUE(design.ok());
  return lpv::toGainsFile(design, lpv::verifyDesign(design, 101), vehicle, lpv::GainsExportOptions{});
}

TEST(ForceRange, BeyondTheRangeTheScaledEdgeGainKeepsTheEdgeEigenvalues) {
  const vehicle::VehicleParameters car = io::loadVehicle(unlimitedSobenCar());
  const io::GainsFile gains = designWithRange(car, lpv::sineRoadModel(2 * M_PI * 6.9));
  ASSERT_EQ(gains.rho_max, kRhoMax);
  // The vertex gain at the range's top edge.
  std::size_t top = 0;
  for (std::size_t v = 0; v < gains.vertex_rho.size(); ++v) {
    if (gains.vertex_rho[v] > gains.vertex_rho[top]) top = v;
  }
  ASSERT_DOUBLE_EQ(gains.vertex_rho[top], kRhoMax);
  const Eigen::MatrixXd& L = gains.vertex_gain[top];
  const auto closedLoop = [&](double force, const Eigen::MatrixXd& gain) {
    return Eigen::MatrixXd((gains.A0 + force * gains.A1) - gain * (gains.C0 + force * gains.C1));
  };
  // Eigenvalues sorted by real, then imaginary part, to compare two spectra entry by entry.
  const auto spectrum = [](const Eigen::MatrixXd& M) {
    const Eigen::VectorXcd values = Eigen::EigenSolver<Eigen::MatrixXd>(M).eigenvalues();
    std::vector<std::complex<double>> sorted(values.begin(), values.end());
    std::sort(sorted.begin(), sorted.end(), [](auto a, auto b) { return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag(); });
    return sorted;
  };
  const auto distance = [](const std::vector<std::complex<double>>& a, const std::vector<std::complex<double>>& b) {
    double largest = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) largest = std::max(largest, std::abs(a[i] - b[i]) / std::max(1.0, std::abs(b[i])));
    return largest;
  };
  const auto edge = spectrum(closedLoop(kRhoMax, L));
  double edge_abscissa = -std::numeric_limits<double>::infinity();
  for (const auto& value : edge) edge_abscissa = std::max(edge_abscissa, value.real());
  EXPECT_LE(edge_abscissa, -gains.decay_rate + 1e-6);
  for (const double s : {1.5, 2.0, 3.0}) {
    Eigen::MatrixXd scaled = L;
    scaled.row(gains.alpha_index) /= s;  // L' = T_s^-1 L(rho_max)
    const double with_scaling = distance(spectrum(closedLoop(s * kRhoMax, scaled)), edge);
    const double clamped = distance(spectrum(closedLoop(s * kRhoMax, L)), edge);
    std::printf("[force range] rho = %.1f rho_max: spectrum off the edge's by %.2e (scaled gain), %.2e (edge gain as is)\n",
                s, with_scaling, clamped);
    EXPECT_LT(with_scaling, 1e-9);
    EXPECT_GT(clamped, 1e3 * with_scaling);  // the comparison can tell the two apart
  }
}

struct RangeRun {
  sim::EstimatorMetrics metrics;
  sim::VerdictSummary verdicts;
  double peak_force = 0.0;  // N, the plant's healthy damper force
};

// A plant without a force limit on a 12 Hz, 18 mm road (force up to ~3 rho_max), alpha stepping to
// 0.7 at 8 s; the observer of `gains`.
RangeRun runUnlimitedPlant(const io::GainsFile& gains) {
  io::setDataDirectory(LPVFE_SOURCE_DIR);
  sim::Scenario s = io::loadScenario(std::string(LPVFE_SOURCE_DIR) + "/scenarios/paper-appendix-a.toml");
  s.vehicle = unlimitedSobenCar();
  s.duration = 20.0;
  s.road.frequency = 12.0;
  s.road.amplitude = 0.018;
  s.pwm.kind = vehicle::PwmSpec::Kind::kSteps;
  s.pwm.steps = {{0.0, 0.1}, {6.0, 0.3}, {14.0, 0.2}};
  s.fault.kind = vehicle::FaultSpec::Kind::kStep;
  s.fault.t_start = 8.0;
  s.fault.alpha_end = 0.7;
  s.metrics_window = {2.0, 20.0};
  io::TimeSeries series = sim::simulatePlant(s);
  std::vector<std::unique_ptr<FaultEstimator>> estimators;
  estimators.push_back(std::make_unique<LpvObserver>(gains));
  sim::runEstimators(series, estimators, VerdictOptions{}, s.dt);
  RangeRun run;
  const vehicle::FaultProfile fault(s.fault);
  run.metrics = sim::computeMetrics(series, "lpv", 2.0, 20.0, fault.onset(), fault.lastChangeStart());
  run.verdicts = sim::summarizeVerdicts(series, "lpv", gains.rho_max);
  for (const double f : series.column("F_ER_healthy")) run.peak_force = std::max(run.peak_force, std::abs(f));
  return run;
}

TEST(ForceRange, UnlimitedPlantUpToThreeTimesTheRangeIsEstimatedWithoutBias) {
  const vehicle::VehicleParameters car = io::loadVehicle(unlimitedSobenCar());
  ASSERT_TRUE(std::isinf(car.damper.force_max));
  const io::GainsFile gains = designWithRange(car, lpv::sineRoadModel(2 * M_PI * 12.0 * 1.15));
  const RangeRun run = runUnlimitedPlant(gains);
  std::printf("[force range] unlimited plant, model unclipped: peak force %.1f N (%.2f rho_max), bias_end %+.4f, "
              "rmse %.4f, settle %.3f s, outside range %.3f\n",
              run.peak_force, run.peak_force / kRhoMax, run.metrics.bias_end, run.metrics.rmse, run.metrics.settle_time,
              run.verdicts.outside_design_range);
  EXPECT_GE(run.peak_force, 2.8 * kRhoMax);
  EXPECT_GT(run.verdicts.outside_design_range, 0.1);
  EXPECT_LE(std::abs(run.metrics.bias_end), 0.02);
  EXPECT_LT(run.metrics.settle_time, 2.0);
  EXPECT_EQ(run.metrics.false_alarms, 0);
}

TEST(ForceRange, AModelThatClipsAForceTheDamperDeliversIsBiased) {
  vehicle::VehicleParameters clipped = io::loadVehicle(unlimitedSobenCar());
  clipped.damper.force_max = kRhoMax;
  const io::GainsFile gains = designWithRange(clipped, lpv::sineRoadModel(2 * M_PI * 12.0 * 1.15));
  const RangeRun run = runUnlimitedPlant(gains);
  std::printf("[force range] unlimited plant, model clipped at rho_max: bias_end %+.4f\n", run.metrics.bias_end);
  EXPECT_GT(run.metrics.bias_end, 0.05);
}

}  // namespace
}  // namespace lpvfe::estimation
