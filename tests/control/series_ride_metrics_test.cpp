// The ride metrics of a run's time series (series_ride_metrics.h) and the closed loop's series
// (closed_loop_series.h): the tyre force reconstructed from the wheel's equation of motion is checked
// against the plant's own tyre force, the series has the plant's columns, and the body fit recovers known
// heave, pitch and roll accelerations.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "control_test_support.h"
#include "lpvfe/control/closed_loop_series.h"
#include "lpvfe/control/series_ride_metrics.h"
#include "lpvfe/sim/plant_simulation.h"

namespace lpvfe::control {
namespace {

// A short class A random-road run (the wheel hop is excited), skyhook, one damper at 50 %, recorded.
ClosedLoopSpec recordedRun() {
  ClosedLoopSpec spec;
  spec.scenario = testing::sineScenario(2.0, 0.5);
  spec.scenario.road.kind = vehicle::RoadSpec::Kind::kIso8608;
  spec.scenario.road.iso_class = 'A';
  spec.scenario.road.speed = 14.9;
  spec.scenario.road.iso_geometric_scale = 0.2;
  spec.scenario.metrics_window = {1.0, 2.0};
  spec.controller.law = ControlLaw::kSkyhook;
  spec.record = true;
  return spec;
}

const ClosedLoopResult& recorded() {
  static const ClosedLoopResult run = runClosedLoop(recordedRun(), testing::sobenGains());
  return run;
}

TEST(SeriesRideMetrics, ReconstructedTyreForceMatchesThePlantsOwn) {
  const ClosedLoopResult& run = recorded();
  const io::TimeSeries series = closedLoopSeries(run, "test");
  const std::vector<double> tyre = reconstructedTyreForce(series, "", io::loadVehicle(testing::sobenPath()));
  ASSERT_EQ(tyre.size(), run.traces.tyre_force.size());
  double error2 = 0.0, truth2 = 0.0;
  for (std::size_t k = 1; k + 1 < tyre.size(); ++k) {
    const double e = tyre[k] - run.traces.tyre_force[k];
    error2 += e * e;
    truth2 += run.traces.tyre_force[k] * run.traces.tyre_force[k];
  }
  ASSERT_GT(truth2, 0.0);
  std::printf("tyre force reconstructed from the series: rms error %.4f of the rms tyre force\n", std::sqrt(error2 / truth2));
  // (omega dt)^2 / 6 at the 42 Hz wheel hop is 1.2 %: the difference's error, not a modelling one.
  EXPECT_LT(std::sqrt(error2 / truth2), 0.03);
}

TEST(SeriesRideMetrics, AgreeWithTheClosedLoopsOwnMetrics) {
  const ClosedLoopResult& run = recorded();
  const io::TimeSeries series = closedLoopSeries(run, "test");
  SeriesRideOptions options;
  options.travel_limit = recordedRun().controller.travel_limit;
  options.window_start = 1.0;
  options.window_end = 2.0;
  const RideMetrics m = cornerRideMetrics(series, "", io::loadVehicle(testing::sobenPath()), options);
  const RideMetrics& truth = run.metrics;
  EXPECT_NEAR(m.tyre_load_ratio, truth.tyre_load_ratio, 0.03 * truth.tyre_load_ratio);
  // The rest come from the same true signals.
  EXPECT_NEAR(m.wk_rms, truth.wk_rms, 1e-9 * truth.wk_rms);
  EXPECT_NEAR(m.vdv, truth.vdv, 1e-9 * truth.vdv);
  EXPECT_NEAR(m.travel_used, truth.travel_used, 1e-12);
  EXPECT_NEAR(m.damper_energy, truth.damper_energy, 1e-9 * std::abs(truth.damper_energy));
  EXPECT_DOUBLE_EQ(m.duration, truth.duration);
}

TEST(ClosedLoopSeries, StartsWithThePlantSeriesColumnsThenTheControllers) {
  sim::Scenario open = testing::sineScenario(0.01, 1.0);
  const io::TimeSeries plant = sim::simulatePlant(open);
  const io::TimeSeries closed = closedLoopSeries(recorded(), "test");
  ASSERT_GT(closed.names.size(), plant.names.size());
  for (std::size_t i = 0; i < plant.names.size(); ++i) EXPECT_EQ(closed.names[i], plant.names[i]);
  for (const char* name : {"u_request", "alpha_hat_control", "alpha_used", "verdict_control"}) EXPECT_TRUE(closed.has(name)) << name;
  EXPECT_EQ(closed.rows(), recorded().traces.t.size());
  ClosedLoopResult unrecorded;
  EXPECT_THROW(closedLoopSeries(unrecorded, "test"), std::invalid_argument);
}

TEST(SeriesRideMetrics, BodyFitRecoversHeavePitchAndRoll) {
  const vehicle::FullVehicle car(io::loadFullVehicle(std::string(LPVFE_SOURCE_DIR) + "/vehicles/soben-car-full.toml"));
  io::TimeSeries series;
  const std::size_t n = 200;
  std::vector<double> t(n), heave(n), pitch(n), roll(n);
  for (std::size_t k = 0; k < n; ++k) {
    t[k] = 1e-3 * static_cast<double>(k);
    heave[k] = std::sin(2 * M_PI * 3.0 * t[k]);
    pitch[k] = 2.0 * std::cos(2 * M_PI * 5.0 * t[k]);
    roll[k] = -3.0 * std::sin(2 * M_PI * 7.0 * t[k]);
  }
  series.add("t", t);
  for (int i = 0; i < vehicle::kCornerCount; ++i) {
    std::vector<double> a(n);
    // The rigid body's point above corner i, independently of the fit.
    for (std::size_t k = 0; k < n; ++k) a[k] = heave[k] + car.cornerX(i) * pitch[k] - car.cornerY(i) * roll[k];
    series.add(std::string("zs_ddot_true") + sim::kCornerSuffixes[static_cast<std::size_t>(i)], a);
  }
  const std::array<std::vector<double>, 3> body = bodyAccelerations(series, car);
  for (std::size_t k = 0; k < n; ++k) {
    EXPECT_NEAR(body[0][k], heave[k], 1e-9);
    EXPECT_NEAR(body[1][k], pitch[k], 1e-9);
    EXPECT_NEAR(body[2][k], roll[k], 1e-9);
  }
}

}  // namespace
}  // namespace lpvfe::control
