// Closed-loop quarter-car runs (plant, sensors, LPV estimator and verdict, controller per sample) with one
// damper at 50 %: what the fault costs under the same controller, what the fault-tolerant mapping wins back,
// and that a wrong estimate (+-0.2) or a wrongly raised alarm does not destabilise the loop.
#include "lpvfe/control/closed_loop_run.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "control_test_support.h"
#include "lpvfe/error.h"

namespace lpvfe::control {
namespace {

// A random road, ISO 8608 class A for the 1/5-scale car (PSD x 0.2) at 14.9 m/s (the paper's bench speed):
// it excites the wheel hop (37 Hz), where the fault costs road holding. 6 s; the metrics over the last 2 s
// (the estimate has converged and the verdict reads degraded after about 2.5 s).
ClosedLoopSpec randomRoadRun(ControlLaw law, double alpha, bool tolerant) {
  ClosedLoopSpec spec;
  spec.scenario = testing::sineScenario(6.0, alpha);
  spec.scenario.road.kind = vehicle::RoadSpec::Kind::kIso8608;
  spec.scenario.road.iso_class = 'A';
  spec.scenario.road.speed = 14.9;
  spec.scenario.road.iso_geometric_scale = 0.2;
  spec.controller.law = law;
  spec.controller.fault_tolerant = tolerant;
  return spec;
}

// The skyhook's healthy and uncompensated faulty runs, which both tests compare with (run once per program).
struct References {
  ClosedLoopResult healthy, faulty;
};
const References& references() {
  static const References r{runClosedLoop(randomRoadRun(ControlLaw::kSkyhook, 1.0, false), testing::sobenGains()),
                            runClosedLoop(randomRoadRun(ControlLaw::kSkyhook, 0.5, false), testing::sobenGains())};
  return r;
}

void print(const char* label, const ClosedLoopResult& r) {
  std::printf("%-28s wk_rms %.4f m/s^2  vdv %.4f  tyre %.4f  travel %.3f  alpha_hat_end %.3f  tolerant %.2f  saturated %.2f\n",
              label, r.metrics.wk_rms, r.metrics.vdv, r.metrics.tyre_load_ratio, r.metrics.travel_used,
              r.alpha_hat_end, r.tolerant_share, r.saturated_share);
}

TEST(ClosedLoop, TheTolerantSkyhookWinsBackRoadHoldingTheFaultCosts) {
  const io::GainsFile& gains = testing::sobenGains();
  const ClosedLoopResult& healthy = references().healthy;
  const ClosedLoopResult& faulty = references().faulty;
  const ClosedLoopResult tolerant = runClosedLoop(randomRoadRun(ControlLaw::kSkyhook, 0.5, true), gains);
  print("skyhook healthy", healthy);
  print("skyhook faulty (50 %)", faulty);
  print("skyhook fault-tolerant", tolerant);
  // The estimate the tolerant run maps with: converged, and used (verdict degraded) over the whole window.
  EXPECT_NEAR(tolerant.alpha_hat_end, 0.5, 0.05);
  EXPECT_GT(tolerant.tolerant_share, 0.99);
  // The fault doubles the dynamic tyre load; the tolerant mode wins back a share of it (measured 0.58 here;
  // 0.41 to 0.65 over other 2 s windows of the same road, docs/control.md: the 0.5 is not reached
  // reliably, because the faulty damper cannot deliver more than alpha force_max = 10.5 N and the healthy
  // one exceeds that about a third of the time on this road).
  EXPECT_GT(faulty.metrics.tyre_load_ratio, 1.5 * healthy.metrics.tyre_load_ratio);
  const double recovered_tyre = recoveredShare(healthy.metrics.tyre_load_ratio, faulty.metrics.tyre_load_ratio,
                                               tolerant.metrics.tyre_load_ratio);
  std::printf("recovered_tyre %.3f\n", recovered_tyre);
  EXPECT_GT(recovered_tyre, 0.4);
  // Comfort: halving this damper does not degrade the W_k-weighted body acceleration (the healthy damper's
  // passive c_nom and yield force beta1 are hard for comfort already), so there is no comfort degradation to
  // win back: the share is undefined (NaN), and the tolerant run stays within 5 % of the healthy one.
  EXPECT_LT(faulty.metrics.wk_rms, 1.02 * healthy.metrics.wk_rms);
  EXPECT_TRUE(std::isnan(recoveredShare(healthy.metrics.wk_rms, faulty.metrics.wk_rms, tolerant.metrics.wk_rms)));
  EXPECT_LT(tolerant.metrics.wk_rms, 1.05 * healthy.metrics.wk_rms);
  EXPECT_LT(tolerant.metrics.travel_used, 1.0);
}

TEST(ClosedLoop, AWrongEstimateOrAWronglyRaisedAlarmDoesNotDestabiliseTheLoop) {
  const io::GainsFile& gains = testing::sobenGains();
  const ClosedLoopResult& healthy = references().healthy;
  const ClosedLoopResult& faulty = references().faulty;
  const double worst_tyre = std::max(healthy.metrics.tyre_load_ratio, faulty.metrics.tyre_load_ratio);
  const double worst_wk = std::max(healthy.metrics.wk_rms, faulty.metrics.wk_rms);
  // alpha_hat - 0.2 = 0.3 is mapped with the floor 0.5 (semi_active_controller.h); the floor is lowered
  // here so that the run sees the error.
  for (double offset : {0.2, -0.2}) {
    ClosedLoopSpec spec = randomRoadRun(ControlLaw::kSkyhook, 0.5, true);
    spec.controller.alpha_floor = 0.3;
    spec.alpha_offset = offset;
    const ClosedLoopResult r = runClosedLoop(spec, gains);
    print(offset > 0 ? "tolerant, alpha_hat + 0.2" : "tolerant, alpha_hat - 0.2", r);
    ASSERT_TRUE(r.finite);
    EXPECT_LT(r.max_abs_state, 0.05);
    EXPECT_LT(r.metrics.travel_used, 1.0);
    // No worse than the worse of healthy and faulty by more than 15 %.
    EXPECT_LT(r.metrics.tyre_load_ratio, 1.15 * worst_tyre) << offset;
    EXPECT_LT(r.metrics.wk_rms, 1.15 * worst_wk) << offset;
  }
  // A healthy damper with an alarm raised wrongly and alpha_hat = 0.7 (0.3 too low, beyond the +-0.2).
  ClosedLoopSpec spec = randomRoadRun(ControlLaw::kSkyhook, 1.0, true);
  spec.verdict_override = estimation::Verdict::kDegraded;
  spec.alpha_offset = -0.3;
  const ClosedLoopResult wrong = runClosedLoop(spec, gains);
  print("healthy, wrong alarm, -0.3", wrong);
  ASSERT_TRUE(wrong.finite);
  EXPECT_LT(wrong.metrics.travel_used, 1.0);
  EXPECT_LT(wrong.metrics.tyre_load_ratio, 1.15 * worst_tyre);
  EXPECT_LT(wrong.metrics.wk_rms, 1.15 * worst_wk);
}

// After a 10 mm (1 - cos) bump at 0.5 s on a flat road, the largest |z_def_dot| from 2.5 s to the end, and
// over the whole run.
struct Decay {
  double peak = 0.0, after = 0.0;
};
Decay bumpRun(ControlLaw law, double alpha, double alpha_seen, double alpha_floor) {
  ClosedLoopSpec spec;
  spec.scenario = testing::sineScenario(3.5, alpha);
  spec.scenario.road.kind = vehicle::RoadSpec::Kind::kBump;
  spec.scenario.road.bump_height = 0.01;
  spec.scenario.road.bump_length = 0.5;
  spec.scenario.road.bump_time = 0.5;
  spec.scenario.road.speed = 5.0;
  spec.controller.law = law;
  spec.controller.fault_tolerant = true;
  spec.controller.alpha_floor = alpha_floor;
  spec.verdict_override = estimation::Verdict::kDegraded;  // a bump alone does not open the excitation gate
  spec.alpha_override = alpha_seen;
  spec.record = true;
  const ClosedLoopResult r = runClosedLoop(spec, testing::sobenGains());
  EXPECT_TRUE(r.finite);
  Decay d;
  for (std::size_t k = 0; k < r.traces.t.size(); ++k) {
    d.peak = std::max(d.peak, std::abs(r.traces.z_def_dot[k]));
    if (r.traces.t[k] > 2.5) d.after = std::max(d.after, std::abs(r.traces.z_def_dot[k]));
  }
  std::printf("bump, %s, alpha %.1f seen as %.1f, floor %.1f: peak |z_def_dot| %.3f m/s, after 2.5 s %.2e m/s\n",
              toString(law), alpha, alpha_seen, alpha_floor, d.peak, d.after);
  return d;
}

TEST(ClosedLoop, AfterABumpTheTolerantLoopComesToRestWithoutALimitCycle) {
  // With the estimate 0.2 off either way, the suspension comes to rest (the sensor noise keeps it moving
  // at about 1e-3 m/s, as it does the healthy passive car) instead of oscillating on. The default floor
  // 0.5 bounds the compensation: alpha 0.5 seen as 0.3 is mapped with 0.5.
  for (const auto& [alpha, seen] : {std::pair{0.5, 0.7}, std::pair{0.5, 0.3}, std::pair{0.7, 0.5}, std::pair{0.7, 0.9}}) {
    const Decay d = bumpRun(ControlLaw::kSkyhook, alpha, seen, ControllerSpec{}.alpha_floor);
    EXPECT_GT(d.peak, 0.1);
    EXPECT_LT(d.after, 1e-2 * d.peak) << alpha << " seen as " << seen;
  }
  // Why the floor: mapped with 0.3 (1 / 0.3 = 3.3 times the healthy force on a damper that needs 2), the
  // compensating yield force, computed from a rate estimate that lags at the wheel hop (37 Hz) and
  // delivered through the damper's 20 ms lag, feeds the wheel-hop mode: a sustained 42 Hz oscillation.
  const Decay unbounded = bumpRun(ControlLaw::kPassiveSoft, 0.5, 0.3, 0.3);
  EXPECT_GT(unbounded.after, 0.05 * unbounded.peak);
}

TEST(ClosedLoop, RefusesAFullVehicleAndAnotherSampleTime) {
  ClosedLoopSpec spec = randomRoadRun(ControlLaw::kSkyhook, 1.0, false);
  spec.scenario.plant = sim::PlantModel::kFullVehicle;
  EXPECT_THROW(runClosedLoop(spec, testing::sobenGains()), InputError);
  spec = randomRoadRun(ControlLaw::kSkyhook, 1.0, false);
  spec.scenario.dt = 0.002;
  EXPECT_THROW(runClosedLoop(spec, testing::sobenGains()), InputError);
  EXPECT_NEAR(recoveredShare(1.0, 2.0, 1.25), 0.75, 1e-15);
  EXPECT_TRUE(std::isnan(recoveredShare(1.0, 1.01, 1.0)));
}

}  // namespace
}  // namespace lpvfe::control
