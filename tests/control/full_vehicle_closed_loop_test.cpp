// The full vehicle's closed loop (full_vehicle_closed_loop.h): with the front-left damper at 50 %, the
// fault-tolerant mode with the allocation wins back part of what the fault costs, and every run stays
// bounded with the front-left estimate off by +-0.2. 6 s runs, the metrics over the last 2 s (the verdict
// reads degraded after about 2.5 s; over 2.5-4 s the tolerant mode is still settling and wins nothing).
#include "lpvfe/control/full_vehicle_closed_loop.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "control_test_support.h"
#include "lpvfe/sim/plant_simulation.h"

namespace lpvfe::control {
namespace {

FullVehicleClosedLoopSpec fullVehicleRun(double alpha_fl, bool tolerant, bool redistribute = true) {
  FullVehicleClosedLoopSpec spec;
  sim::Scenario& s = spec.scenario;
  s.source = "full-vehicle-control-test.toml";
  s.duration = 6.0;
  s.dt = 0.001;
  s.vehicle = std::string(LPVFE_SOURCE_DIR) + "/vehicles/soben-car-full.toml";
  s.plant = sim::PlantModel::kFullVehicle;
  s.road.kind = vehicle::RoadSpec::Kind::kIso8608;  // class A for the 1/5 car at 14.9 m/s (closed_loop_run_test)
  s.road.iso_class = 'A';
  s.road.speed = 14.9;
  s.road.iso_geometric_scale = 0.2;
  s.road.right_track_scale = 0.9;
  s.road.right_track_delay = 0.005;
  s.corner_faults.assign(4, vehicle::FaultSpec{});
  if (alpha_fl < 1.0) {
    s.corner_faults[0].kind = vehicle::FaultSpec::Kind::kStep;
    s.corner_faults[0].t_start = 0.0;
    s.corner_faults[0].alpha_end = alpha_fl;
  }
  s.metrics_window = {4.0, 6.0};
  spec.controller.law = ControlLaw::kSkyhook;
  spec.controller.fault_tolerant = tolerant;
  spec.redistribute = redistribute;
  return spec;
}

struct Runs {
  FullVehicleClosedLoopResult healthy, faulty, corner_only, allocated;
};
const Runs& runs() {
  static const Runs r{runFullVehicleClosedLoop(fullVehicleRun(1.0, false), testing::sobenGains()),
                      runFullVehicleClosedLoop(fullVehicleRun(0.5, false), testing::sobenGains()),
                      runFullVehicleClosedLoop(fullVehicleRun(0.5, true, false), testing::sobenGains()),
                      runFullVehicleClosedLoop(fullVehicleRun(0.5, true, true), testing::sobenGains())};
  return r;
}

void print(const char* name, const FullVehicleClosedLoopResult& r) {
  std::printf("%-12s body wk %.3f pitch %.2f roll %.2f | fl tyre %.3f wk %.3f travel %.3f | fr tyre %.3f rl %.3f rr %.3f | "
              "alpha_hat_fl %.2f allocated %.2f\n",
              name, r.body.wk_rms, r.body.pitch_rms, r.body.roll_rms, r.corners[0].tyre_load_ratio, r.corners[0].wk_rms,
              r.corners[0].travel_used, r.corners[1].tyre_load_ratio, r.corners[2].tyre_load_ratio, r.corners[3].tyre_load_ratio,
              r.alpha_hat_end[0], r.allocated_share);
}

TEST(FullVehicleClosedLoop, TheAllocationWinsBackPartOfTheFrontLeftFaultsTyreLoad) {
  const Runs& r = runs();
  print("healthy", r.healthy);
  print("faulty", r.faulty);
  print("corner-only", r.corner_only);
  print("allocated", r.allocated);
  for (const FullVehicleClosedLoopResult* run : {&r.healthy, &r.faulty, &r.corner_only, &r.allocated}) {
    EXPECT_TRUE(run->finite);
    EXPECT_LT(run->max_abs_state, 0.05);
    for (const RideMetrics& m : run->corners) EXPECT_LT(m.travel_used, 1.0);
  }
  EXPECT_NEAR(r.allocated.alpha_hat_end[0], 0.5, 0.1);  // the estimate the mode uses is right
  EXPECT_GT(r.allocated.allocated_share, 0.5);
  const double healthy = r.healthy.corners[0].tyre_load_ratio, faulty = r.faulty.corners[0].tyre_load_ratio;
  ASSERT_GT(faulty, 1.1 * healthy) << "the fault must cost road holding for the test to mean anything";
  EXPECT_GT(recoveredShare(healthy, faulty, r.allocated.corners[0].tyre_load_ratio), 0.3);  // measured 0.63
  EXPECT_GT(recoveredShare(r.healthy.body.wk_rms, r.faulty.body.wk_rms, r.allocated.body.wk_rms), 0.2);  // measured 0.47
  // What the allocation adds over the corner-by-corner mode: the healthy corners hold the road better.
  EXPECT_LT(r.allocated.corners[1].tyre_load_ratio + r.allocated.corners[3].tyre_load_ratio,
            r.corner_only.corners[1].tyre_load_ratio + r.corner_only.corners[3].tyre_load_ratio);
}

TEST(FullVehicleClosedLoop, StaysBoundedWithTheEstimateOffByPointTwo) {
  const Runs& r = runs();
  for (double offset : {-0.2, 0.2}) {
    FullVehicleClosedLoopSpec spec = fullVehicleRun(0.5, true, true);
    spec.alpha_offset[0] = offset;
    const FullVehicleClosedLoopResult run = runFullVehicleClosedLoop(spec, testing::sobenGains());
    print(offset < 0 ? "offset -0.2" : "offset +0.2", run);
    EXPECT_TRUE(run.finite) << offset;
    EXPECT_LT(run.max_abs_state, 0.05) << offset;
    // No worse than 15 % beyond the worse of healthy and faulty, on the body and at every corner.
    EXPECT_LT(run.body.wk_rms, 1.15 * std::max(r.healthy.body.wk_rms, r.faulty.body.wk_rms)) << offset;
    for (std::size_t i = 0; i < 4; ++i) {
      EXPECT_LT(run.corners[i].tyre_load_ratio, 1.15 * std::max(r.healthy.corners[i].tyre_load_ratio, r.faulty.corners[i].tyre_load_ratio))
          << offset << " corner " << i;
      EXPECT_LT(run.corners[i].travel_used, 1.0) << offset << " corner " << i;
    }
  }
}

// The recorded series gives the run's own metrics back through series_ride_metrics.h (the tyre force
// reconstructed from each wheel's equation of motion, the body from the four corners' accelerations).
TEST(FullVehicleClosedLoop, TheRecordedSeriesGivesTheRunsMetricsBack) {
  FullVehicleClosedLoopSpec spec = fullVehicleRun(0.5, true, true);
  spec.scenario.duration = 1.5;
  spec.scenario.metrics_window = {0.5, 1.5};
  spec.record = true;
  const FullVehicleClosedLoopResult run = runFullVehicleClosedLoop(spec, testing::sobenGains());
  ASSERT_EQ(run.series.rows(), 1501u);
  const vehicle::FullVehicleParameters car = io::loadFullVehicle(spec.scenario.vehicle);
  SeriesRideOptions options;
  options.travel_limit = spec.controller.travel_limit;
  options.window_start = 0.5;
  options.window_end = 1.5;
  for (std::size_t i = 0; i < 4; ++i) {
    const RideMetrics m = cornerRideMetrics(run.series, sim::kCornerSuffixes[i], car.corners[i], options);
    EXPECT_NEAR(m.tyre_load_ratio, run.corners[i].tyre_load_ratio, 0.03 * run.corners[i].tyre_load_ratio) << i;
    EXPECT_NEAR(m.wk_rms, run.corners[i].wk_rms, 1e-9 * run.corners[i].wk_rms) << i;
    EXPECT_NEAR(m.damper_energy, run.corners[i].damper_energy, 1e-9 * std::abs(run.corners[i].damper_energy)) << i;
  }
  const BodyRideMetrics body = bodyRideMetrics(run.series, vehicle::FullVehicle(car), options);
  EXPECT_NEAR(body.wk_rms, run.body.wk_rms, 1e-9 * run.body.wk_rms);
  EXPECT_NEAR(body.roll_rms, run.body.roll_rms, 1e-9 * run.body.roll_rms);
}

}  // namespace
}  // namespace lpvfe::control
