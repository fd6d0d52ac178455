// The three baseline fault estimators (smo, ekf, lti) on simulated quarter-car runs: convergence to a step
// fault on the exact (linear) model without noise, boundedness with the scenarios' sensor noise, exact
// reproducibility after reset(), a full-size corner with default options, argument checks, and the
// structural claims of the headers (exact rho-affine EKF transition, SMO poles and boundary layer).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "estimation/baseline_models.h"
#include "lpvfe/estimation/baselines.h"
#include "lpvfe/estimation/kalman_estimator.h"
#include "lpvfe/estimation/lti_estimator.h"
#include "lpvfe/estimation/sliding_mode_estimator.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/sim/plant_simulation.h"

namespace lpvfe::estimation {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kRoadHz = 5.0;
constexpr double kFaultTime = 4.0;
constexpr double kDuration = 12.0;

vehicle::VehicleParameters sobenCar() {
  io::setDataDirectory(LPVFE_SOURCE_DIR);
  return io::loadVehicle(io::resolveVehicle("soben-car", ""));
}

// A full-size passenger-car corner (the user's own vehicle): written to a vehicle file so that the plant
// simulation reads exactly what the estimators get.
std::string fullSizeVehicleFile() {
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "lpvfe_baselines_full_size.toml";
  std::ofstream file(path);
  file << "[vehicle]\nname = \"full-size\"\nm_s = 300.0\nm_us = 40.0\nk_s = 20000.0\nk_t = 200000.0\n"
          "[damper]\nk_nom = 1000.0\nc_nom = 1500.0\ntau = 0.02\nbeta1 = 1500.0\nbeta2 = 1.0\n"
          "force_max = 4000.0\n";
  return path.string();
}

sim::Scenario stepFaultScenario(const std::string& vehicle_path, bool noise, double road_hz, double amplitude) {
  sim::Scenario scenario;
  scenario.duration = kDuration;
  scenario.dt = 1e-3;
  scenario.vehicle = vehicle_path;
  scenario.plant = sim::PlantModel::kQuarterCarLinear;
  scenario.road.kind = vehicle::RoadSpec::Kind::kSine;
  scenario.road.amplitude = amplitude;
  scenario.road.frequency = road_hz;
  scenario.pwm.kind = vehicle::PwmSpec::Kind::kConstant;
  scenario.pwm.constant = 0.3;
  scenario.fault.kind = vehicle::FaultSpec::Kind::kStep;
  scenario.fault.t_start = kFaultTime;
  scenario.fault.alpha_end = 0.7;
  if (!noise) {
    scenario.sensors.z_def_noise = 0.0;
    scenario.sensors.zs_ddot_noise = 0.0;
  }
  return scenario;
}

// Simulations are the slow part: each distinct run is made once per test program.
const io::TimeSeries& run(const std::string& key, const sim::Scenario& scenario) {
  static std::map<std::string, io::TimeSeries> cache;
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, sim::simulatePlant(scenario)).first;
  return it->second;
}

const io::TimeSeries& sobenRun(bool noise) {
  io::setDataDirectory(LPVFE_SOURCE_DIR);
  return run(noise ? "soben-noisy" : "soben-clean",
             stepFaultScenario(io::resolveVehicle("soben-car", ""), noise, kRoadHz, 0.005));
}

struct Trace {
  std::vector<double> t, alpha, alpha_hat;
  std::vector<EstimatorOutput> outputs;
};

// Feeds a run to an estimator. exact_rate: pass the true deflection rate as a measured one (the online
// damper model is then exact up to its sampling), else the estimator differentiates z_def itself.
Trace feed(FaultEstimator& estimator, const io::TimeSeries& series, bool exact_rate) {
  Trace trace;
  const auto& t = series.column("t");
  const auto& z_def = series.column("z_def");
  const auto& zs = series.column("zs_ddot");
  const auto& d_c = series.column("d_c");
  const auto& rate = series.column("z_def_dot_true");
  const auto& alpha = series.column("alpha");
  for (std::size_t k = 0; k < series.rows(); ++k) {
    SensorSample sample;
    sample.z_def = z_def[k];
    sample.zs_ddot = zs[k];
    sample.d_c = d_c[k];
    if (exact_rate) sample.z_def_dot = rate[k];
    const EstimatorOutput out = estimator.step(sample);
    trace.t.push_back(t[k]);
    trace.alpha.push_back(alpha[k]);
    trace.alpha_hat.push_back(out.alpha_hat);
    trace.outputs.push_back(out);
  }
  return trace;
}

struct ErrorStats {
  double rmse = 0.0, bias = 0.0, max_abs = 0.0;
};

ErrorStats errorBetween(const Trace& trace, double from, double to) {
  ErrorStats stats;
  int count = 0;
  for (std::size_t k = 0; k < trace.t.size(); ++k) {
    if (trace.t[k] < from || trace.t[k] > to) continue;
    const double e = trace.alpha_hat[k] - trace.alpha[k];
    stats.rmse += e * e;
    stats.bias += e;
    stats.max_abs = std::max(stats.max_abs, std::abs(e));
    ++count;
  }
  stats.rmse = std::sqrt(stats.rmse / count);
  stats.bias /= count;
  return stats;
}

void report(const std::string& what, const std::string& name, const ErrorStats& before, const ErrorStats& after) {
  std::printf("[baselines] %-22s %s: before fault rmse %.2e bias %+.2e | after step rmse %.2e bias %+.2e max %.2e\n",
              what.c_str(), name.c_str(), before.rmse, before.bias, after.rmse, after.bias, after.max_abs);
}

class Baselines : public ::testing::TestWithParam<std::string> {};

// Accuracy after settling on the exact model without noise, true rate given. The SMO's limit is its
// boundary layer and equivalent-injection lag (measured: see the printed lines); the Kalman filters' is the
// online damper model's sampling of the continuous F_ER.
double exactTolerance(const std::string& name) { return name == "smo" ? 1e-2 : 1e-2; }

TEST_P(Baselines, ConvergeToTheStepFaultOnTheExactModel) {
  const vehicle::VehicleParameters car = sobenCar();
  const auto estimator = makeBaseline(GetParam(), car, 1e-3, 2 * kPi * kRoadHz);
  EXPECT_EQ(estimator->name(), GetParam());
  const Trace trace = feed(*estimator, sobenRun(false), true);
  const ErrorStats before = errorBetween(trace, 3.0, kFaultTime - 0.01);
  const ErrorStats after = errorBetween(trace, kFaultTime + 2.0, kDuration);
  report("exact, true rate", GetParam(), before, after);
  const double tol = exactTolerance(GetParam());
  EXPECT_LT(before.max_abs, tol);
  EXPECT_LT(after.max_abs, tol);
  EXPECT_LT(std::abs(after.bias), tol / 2);
}

TEST_P(Baselines, ConvergeWithTheirOwnDifferentiatedRate) {
  const auto estimator = makeBaseline(GetParam(), sobenCar(), 1e-3, 2 * kPi * kRoadHz);
  const Trace trace = feed(*estimator, sobenRun(false), false);
  const ErrorStats before = errorBetween(trace, 3.0, kFaultTime - 0.01);
  const ErrorStats after = errorBetween(trace, kFaultTime + 2.0, kDuration);
  report("exact, filtered rate", GetParam(), before, after);
  EXPECT_LT(after.rmse, 0.03);
  EXPECT_LT(std::abs(after.bias), 0.03);
  EXPECT_LT(before.rmse, 0.03);
}

TEST_P(Baselines, StayBoundedAndNearAlphaWithSensorNoise) {
  const auto estimator = makeBaseline(GetParam(), sobenCar(), 1e-3, 2 * kPi * kRoadHz);
  const Trace trace = feed(*estimator, sobenRun(true), false);
  for (double a : trace.alpha_hat) ASSERT_TRUE(std::isfinite(a));
  const ErrorStats before = errorBetween(trace, 3.0, kFaultTime - 0.01);
  const ErrorStats after = errorBetween(trace, kFaultTime + 2.0, kDuration);
  report("noisy, filtered rate", GetParam(), before, after);
  EXPECT_LT(after.rmse, 0.03);
  EXPECT_LT(std::abs(after.bias), 0.02);
  EXPECT_LT(after.max_abs, 0.1);
  // Healthy (alpha = 1) all three read +5..8 % high with noise, after the step (alpha = 0.7) +0.15 %: the
  // bias comes from the online damper model fed a noisy differentiated rate (sign(z_def_dot) chatters near
  // every zero crossing of the rate, docs/paper-notes.md 4.4), not from the estimators: it is absent with the exact
  // rate. The baselines learn alpha from those samples too (the LPV observer holds alpha there:
  // lpv_observer.h); with the causal 70 Hz rate filter they read +3..5 % high before and -0.5 % after.
  EXPECT_LT(before.rmse, 0.10);
  EXPECT_LT(std::abs(before.bias), 0.09);
}

TEST_P(Baselines, ResetReproducesTheRunExactly) {
  const auto estimator = makeBaseline(GetParam(), sobenCar(), 1e-3, 2 * kPi * kRoadHz);
  const io::TimeSeries& series = sobenRun(true);
  const Trace first = feed(*estimator, series, false);
  estimator->reset();
  const Trace second = feed(*estimator, series, false);
  ASSERT_EQ(first.outputs.size(), second.outputs.size());
  for (std::size_t k = 0; k < first.outputs.size(); ++k) {
    ASSERT_EQ(first.outputs[k].alpha_hat, second.outputs[k].alpha_hat) << "sample " << k;
    ASSERT_EQ(first.outputs[k].rho, second.outputs[k].rho) << "sample " << k;
    ASSERT_EQ(first.outputs[k].z_def_dot, second.outputs[k].z_def_dot) << "sample " << k;
    ASSERT_EQ(first.outputs[k].alpha_updating, second.outputs[k].alpha_updating) << "sample " << k;
  }
}

TEST_P(Baselines, HoldAlphaInTheFrozenBandAndReportTheOnlineModel) {
  const auto estimator = makeBaseline(GetParam(), sobenCar(), 1e-3, 2 * kPi * kRoadHz);
  // At rest with d_c = 0 the healthy force is 0: nothing to learn from, alpha stays 1 and is reported held.
  for (int k = 0; k < 200; ++k) {
    const EstimatorOutput out = estimator->step(SensorSample{0.0, 0.0, 0.0});
    EXPECT_FALSE(out.alpha_updating);
    EXPECT_EQ(out.rho, 0.0);
    EXPECT_DOUBLE_EQ(out.alpha_hat, 1.0);
  }
  // During a run the frozen band is visited at every zero crossing of rho, and left again.
  estimator->reset();
  const Trace trace = feed(*estimator, sobenRun(false), true);
  int held = 0, updating = 0;
  for (const EstimatorOutput& out : trace.outputs) (out.alpha_updating ? updating : held)++;
  EXPECT_GT(held, 100);
  EXPECT_GT(updating, 1000);
}

TEST_P(Baselines, FullSizeCornerWorksWithDefaults) {
  const std::string path = fullSizeVehicleFile();
  const vehicle::VehicleParameters car = io::loadVehicle(path);
  const double road_hz = 1.5;
  const io::TimeSeries& series = run("full-size", stepFaultScenario(path, true, road_hz, 0.02));
  const auto estimator = makeBaseline(GetParam(), car, 1e-3, 2 * kPi * road_hz);
  const Trace trace = feed(*estimator, series, false);
  const ErrorStats before = errorBetween(trace, 3.0, kFaultTime - 0.01);
  const ErrorStats after = errorBetween(trace, kFaultTime + 2.0, kDuration);
  report("full-size, noisy", GetParam(), before, after);
  EXPECT_LT(after.rmse, 0.05);
  EXPECT_LT(std::abs(after.bias), 0.04);
  EXPECT_LT(before.rmse, 0.05);
}

// On a random road the baselines are told the LPV observer's first-order road model (baseline_road.h), as
// `estimate` and the stress campaign give it them from the gains file: an ISO 8608 class C road (the 1/5 car's
// geometric scale, as the stress campaign's ISO cases), linear plant, no noise, true rate, a step to 0.7.
// The road model is wrong by construction here (a first-order height against a broadband road), so the
// tolerance is looser than on the exact sine; what it shows is that each estimator follows the fault on a
// road it could not run on before, and does not drift off while healthy.
TEST_P(Baselines, FollowTheStepFaultOnARandomRoadWithTheFirstOrderRoadModel) {
  io::setDataDirectory(LPVFE_SOURCE_DIR);
  sim::Scenario scenario = stepFaultScenario(io::resolveVehicle("soben-car", ""), false, kRoadHz, 0.0);
  scenario.road.kind = vehicle::RoadSpec::Kind::kIso8608;
  scenario.road.iso_class = 'C';
  scenario.road.speed = 14.9;
  scenario.road.iso_n_max = 4.0;
  scenario.road.iso_geometric_scale = 0.2;
  const io::TimeSeries& series = run("iso-c-clean", scenario);
  const double corner = 2 * kPi * scenario.road.iso_n_min * scenario.road.speed;  // stress_case.cpp's choice
  const auto estimator = makeBaseline(GetParam(), sobenCar(), 1e-3, BaselineRoad::firstOrder(corner));
  const Trace trace = feed(*estimator, series, true);
  for (double a : trace.alpha_hat) ASSERT_TRUE(std::isfinite(a));
  const ErrorStats before = errorBetween(trace, 2.0, kFaultTime - 0.01);
  const ErrorStats after = errorBetween(trace, kFaultTime + 2.0, kDuration);
  report("ISO C, first-order", GetParam(), before, after);
  EXPECT_LT(before.rmse, 0.05);
  EXPECT_LT(std::abs(before.bias), 0.03);
  EXPECT_LT(after.rmse, 0.05);
  EXPECT_LT(std::abs(after.bias), 0.03);
}

// The first-order road block is observable through z_r, and with it the sliding motion can be placed as on
// the sine road (the SMO's canonical form would throw on an invariant zero).
TEST(BaselineRoadModel, TheFirstOrderBlockIsAStableJordanBlockObservableThroughTheHeight) {
  const BaselineRoad road = BaselineRoad::firstOrder(0.5);
  const Eigen::Matrix2d A = road.dynamics();
  EXPECT_EQ(A(0, 0), -0.5);
  EXPECT_EQ(A(1, 1), -0.5);
  EXPECT_EQ(A(1, 0), 0.0);
  Eigen::Matrix2d observability;
  observability.row(0) = Eigen::RowVector2d(1.0, 0.0);
  observability.row(1) = Eigen::RowVector2d(1.0, 0.0) * A;
  EXPECT_GT(std::abs(observability.determinant()), 0.5);
  EXPECT_NO_THROW(SlidingModeEstimator(sobenCar(), 1e-3, road));
  const detail::RoadQuarterCar model = detail::roadQuarterCar(sobenCar().corner, road);
  EXPECT_TRUE((model.A.bottomRightCorner<2, 2>() - A).isZero(0.0));
  EXPECT_EQ(model.A(5, 4), 0.0);
  // The sine block is the undamped oscillator [z_r, z_r'].
  const Eigen::Matrix2d sine = BaselineRoad::sine(3.0).dynamics();
  EXPECT_EQ(sine(1, 0), -9.0);
  EXPECT_EQ(sine(0, 1), 1.0);
}

INSTANTIATE_TEST_SUITE_P(AllBaselines, Baselines, ::testing::Values("smo", "ekf", "lti"),
                         [](const auto& param_info) { return param_info.param; });

// --- argument checks ---------------------------------------------------------------------------------------

template <typename Construct>
void expectInvalid(Construct construct, const std::string& needle) {
  try {
    construct();
    ADD_FAILURE() << "no exception; expected one mentioning '" << needle << "'";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find(needle), std::string::npos) << error.what();
  }
}

TEST(BaselineFactory, UnknownNameListsTheKnownOnes) {
  try {
    makeBaseline("ukf", sobenCar(), 1e-3, 30.0);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& error) {
    const std::string text = error.what();
    EXPECT_NE(text.find("'ukf'"), std::string::npos) << text;
    for (const char* known : {"smo", "ekf", "lti"}) EXPECT_NE(text.find(known), std::string::npos) << text;
  }
}

TEST(BaselineArguments, BadCommonArgumentsNameTheValue) {
  const vehicle::VehicleParameters car = sobenCar();
  for (const std::string& name : baselineNames()) {
    expectInvalid([&] { makeBaseline(name, car, -1e-3, 30.0); }, "sample_time (s) = -0.001");
    expectInvalid([&] { makeBaseline(name, car, 1e-3, 0.0); }, "omega_road (rad/s) = 0");
    expectInvalid([&] { makeBaseline(name, car, 1e-3, std::nan("")); }, "omega_road (rad/s) = nan");
    expectInvalid([&] { makeBaseline(name, car, 1e-3, BaselineRoad::firstOrder(-1.0)); }, "road corner (rad/s) = -1");
    vehicle::VehicleParameters bad = car;
    bad.corner.m_s = 0.0;
    expectInvalid([&] { makeBaseline(name, bad, 1e-3, 30.0); }, "m_s (kg) = 0");
    bad = car;
    bad.damper.force_max = -5.0;
    expectInvalid([&] { makeBaseline(name, bad, 1e-3, 30.0); }, "force range (N) = -5");
  }
}

// The band comes from the caller (the gains file's rho_eps): a band above every force holds alpha at 1
// throughout, a narrow one lets it learn most of the time.
TEST(BaselineArguments, TheFrozenBandIsTheOneGiven) {
  const vehicle::VehicleParameters car = sobenCar();
  for (const std::string& name : baselineNames()) {
    for (const double rho_eps : {0.5, 1000.0}) {
      const auto estimator = makeBaseline(name, car, 1e-3, 2 * kPi * kRoadHz, rho_eps);
      int updating = 0;
      double farthest = 0.0;
      for (int k = 0; k < 4000; ++k) {
        SensorSample sample;
        sample.z_def = 0.004 * std::sin(2 * kPi * kRoadHz * k * 1e-3);
        sample.zs_ddot = -(car.corner.k_s * sample.z_def) / car.corner.m_s;
        sample.d_c = 0.2;
        const EstimatorOutput out = estimator->step(sample);
        updating += out.alpha_updating ? 1 : 0;
        farthest = std::max(farthest, std::abs(out.alpha_hat - 1.0));
      }
      if (rho_eps > 100.0) {
        EXPECT_EQ(updating, 0) << name;
        EXPECT_EQ(farthest, 0.0) << name;
      } else {
        EXPECT_GT(updating, 2000) << name;
      }
    }
  }
}

TEST(BaselineArguments, BadOptionsNameTheValue) {
  const vehicle::VehicleParameters car = sobenCar();
  {
    SlidingModeEstimatorOptions o;
    o.injection_margin = 0.5;
    expectInvalid([&] { SlidingModeEstimator(car, 1e-3, 30.0, o); }, "injection_margin = 0.5");
    o = {};
    o.substeps = 0;
    expectInvalid([&] { SlidingModeEstimator(car, 1e-3, 30.0, o); }, "substeps = 0");
    o = {};
    o.boundary_layer = -0.1;
    expectInvalid([&] { SlidingModeEstimator(car, 1e-3, 30.0, o); }, "boundary_layer = -0.1");
    o = {};
    o.equivalent_injection_time = -1e-6;
    expectInvalid([&] { SlidingModeEstimator(car, 1e-3, 30.0, o); }, "equivalent_injection_time (s) = -1e-06");
  }
  {
    KalmanEstimatorOptions o;
    o.alpha_noise_intensity = 0.0;
    expectInvalid([&] { KalmanEstimator(car, 1e-3, 30.0, o); }, "alpha_noise_intensity (1/s) = 0");
    o = {};
    o.zs_ddot_noise = -0.05;
    expectInvalid([&] { KalmanEstimator(car, 1e-3, 30.0, o); }, "zs_ddot_noise (m/s^2) = -0.05");
    o = {};
    o.rho_eps = -1.0;
    expectInvalid([&] { KalmanEstimator(car, 1e-3, 30.0, o); }, "rho_eps (N) = -1");
  }
  {
    LtiEstimatorOptions o;
    o.z_def_noise = 0.0;
    expectInvalid([&] { LtiEstimator(car, 1e-3, 30.0, o); }, "z_def_noise (m) = 0");
    o = {};
    o.alpha_filter_time = std::numeric_limits<double>::infinity();
    expectInvalid([&] { LtiEstimator(car, 1e-3, 30.0, o); }, "alpha_filter_time (s) = inf");
  }
}

// --- structural claims of the headers ----------------------------------------------------------------------

TEST(KalmanEstimatorModel, TransitionIsExactlyAffineInRho) {
  const vehicle::VehicleParameters car = sobenCar();
  const double omega = 2 * kPi * kRoadHz, T = 1e-3;
  const KalmanEstimator ekf(car, T, omega);
  const detail::RoadQuarterCar road = detail::roadQuarterCar(car.corner, BaselineRoad::sine(omega));
  const int order[6] = {0, 1, 2, 3, 5, 6};
  for (double rho : {-21.0, -3.0, 0.0, 7.5, 21.0}) {
    Eigen::Matrix<double, 7, 7> F = Eigen::Matrix<double, 7, 7>::Zero();
    for (int i = 0; i < 6; ++i) {
      for (int j = 0; j < 6; ++j) F(order[i], order[j]) = road.A(i, j);
      F(order[i], 4) = rho * road.B_force(i);
    }
    const Eigen::Matrix<double, 7, 7> expected = (F * T).exp();
    EXPECT_LT((ekf.transition(rho) - expected).norm(), 1e-12 * expected.norm()) << "rho = " << rho;
  }
}

TEST(LtiEstimatorModel, GainIsAStableSteadyStateKalmanGain) {
  const LtiEstimator lti(sobenCar(), 1e-3, 2 * kPi * kRoadHz);
  // The a-posteriori error propagates as (I - K H) Phi: all its eigenvalues inside the unit circle.
  Eigen::Matrix<double, 2, 7> H = Eigen::Matrix<double, 2, 7>::Zero();
  const detail::RoadQuarterCar road = detail::roadQuarterCar(sobenCar().corner, BaselineRoad::sine(2 * kPi * kRoadHz));
  const int order[6] = {0, 1, 2, 3, 5, 6};
  for (int i = 0; i < 6; ++i) H.col(order[i]) = road.C.col(i);
  H.col(4) = road.D;
  const Eigen::Matrix<double, 7, 7> closed = (Eigen::Matrix<double, 7, 7>::Identity() - lti.gain() * H) * lti.transition();
  const double radius = closed.eigenvalues().cwiseAbs().maxCoeff();
  EXPECT_LT(radius, 1.0 - 1e-6);
}

TEST(SlidingModeEstimatorDesign, SlidingMotionIsStableAndTheRunStaysInTheBoundaryLayer) {
  const vehicle::VehicleParameters car = sobenCar();
  SlidingModeEstimator smo(car, 1e-3, 2 * kPi * kRoadHz);
  ASSERT_EQ(smo.slidingPoles().size(), 5);
  for (Eigen::Index i = 0; i < smo.slidingPoles().size(); ++i) EXPECT_LT(smo.slidingPoles()(i).real(), 0.0);
  // Discrete layer gain k h = 0.5 by default (h = T / substeps).
  EXPECT_NEAR(smo.layerGain() * 1e-3 / smo.options().substeps, 0.5, 1e-12);
  const io::TimeSeries& series = sobenRun(false);
  double worst = 0.0;
  const auto& t = series.column("t");
  for (std::size_t k = 0; k < series.rows(); ++k) {
    smo.step(SensorSample{series.column("z_def")[k], series.column("zs_ddot")[k], series.column("d_c")[k],
                          series.column("z_def_dot_true")[k]});
    if (t[k] > 1.0) worst = std::max(worst, smo.lastOutputErrorNorm() / smo.boundaryLayer());
  }
  std::printf("[baselines] smo: worst ||e_y|| / delta after 1 s = %.3f\n", worst);
  EXPECT_LT(worst, 1.0);  // the injection never saturates: it is the linear layer regime throughout
}

}  // namespace
}  // namespace lpvfe::estimation
