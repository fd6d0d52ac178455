// The estimation targets of issue 4 on the shipped scenarios (the nonlinear plants, their sensor noise,
// the observer's road model as `lpvfe simulate` chooses it), shortened where the full run is long: the
// full runs are `lpvfe simulate scenarios/<name>.toml` and their measured values are in docs/estimation.md.
// Each bound has a margin against the target; the measured values are printed.
//   - after the Appendix-A step, alpha_hat within +-0.05 of alpha in under 2 s, and for good;
//   - |bias| <= 0.02 once alpha is constant;
//   - no false alarm on a fault-free ISO 8608 class C road;
//   - the LPV observer beats the sliding-mode baseline on rmse in every paper scenario.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>

#include "estimation_test_support.h"
#include "lpvfe/estimation/baselines.h"
#include "lpvfe/estimation/lpv_observer.h"
#include "lpvfe/io/scenario_file.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/sim/estimation_run.h"
#include "lpvfe/sim/metrics.h"
#include "lpvfe/sim/plant_simulation.h"
#include "lpvfe/vehicle/fault_profile.h"

namespace lpvfe::estimation {
namespace {

sim::Scenario shipped(const std::string& name) {
  io::setDataDirectory(LPVFE_SOURCE_DIR);
  return io::loadScenario(std::string(LPVFE_SOURCE_DIR) + "/scenarios/" + name + ".toml");
}

// Runs the scenario's plant and the named estimators (per corner on a full vehicle, the LPV observers
// coupled as `lpvfe simulate` runs them) and returns the metrics per estimator and corner suffix.
std::map<std::string, sim::EstimatorMetrics> run(const sim::Scenario& s, const std::vector<std::string>& names) {
  io::TimeSeries series = sim::simulatePlant(s);
  const io::GainsFile gains = test_support::gainsFor(io::loadVehicle(s.vehicle), test_support::roadModelFor(s));
  const bool full = s.plant == sim::PlantModel::kFullVehicle;
  std::map<std::string, sim::EstimatorMetrics> metrics;
  const std::vector<std::string> suffixes =
      full ? std::vector<std::string>(sim::kCornerSuffixes.begin(), sim::kCornerSuffixes.end()) : std::vector<std::string>{""};
  for (std::size_t c = 0; c < suffixes.size(); ++c) {
    std::vector<std::unique_ptr<FaultEstimator>> estimators;
    for (const std::string& name : names) {
      if (name == "lpv" && !full) estimators.push_back(std::make_unique<LpvObserver>(gains));
      if (name != "lpv") estimators.push_back(makeBaseline(name, gains.vehicle, gains.sample_time, gains.road_parameter));
    }
    if (c == 0 && full) sim::runCoupledLpv(series, gains, io::loadFullVehicle(s.vehicle), VerdictOptions{}, s.dt);
    sim::runEstimators(series, estimators, VerdictOptions{}, s.dt, suffixes[c]);
    const vehicle::FaultProfile fault(full && c < s.corner_faults.size() ? s.corner_faults[c] : s.fault);
    for (const std::string& name : names) {
      const sim::EstimatorMetrics m = sim::computeMetrics(series, name, s.metrics_window[0], s.metrics_window[1],
                                                          fault.onset(), fault.lastChangeStart(), suffixes[c]);
      std::printf("[targets] %s %s%s: rmse %.4f bias_end %+.4f settle %.3f s detect %.3f s false alarms %d\n",
                  s.source.c_str(), name.c_str(), suffixes[c].c_str(), m.rmse, m.bias_end, m.settle_time, m.detect_delay,
                  m.false_alarms);
      metrics[name + suffixes[c]] = m;
    }
  }
  return metrics;
}

TEST(EstimationTargets, AppendixAStepSettlesFastAndUnbiasedAndBeatsTheSlidingModeEstimator) {
  sim::Scenario s = shipped("paper-appendix-a");  // step 1 -> 0.85 at 25 s
  s.duration = 40.0;
  s.metrics_window = {5.0, 40.0};
  auto m = run(s, {"lpv", "smo"});
  EXPECT_LT(m["lpv"].settle_time, 1.0);  // target 2 s; measured 0.27 s on the full run
  EXPECT_LT(std::abs(m["lpv"].bias_end), 0.01);
  EXPECT_EQ(m["lpv"].false_alarms, 0);
  EXPECT_LT(m["lpv"].detect_delay, 2.0);  // a 15 % loss is flagged after the 1 s persistence
  EXPECT_LT(m["lpv"].rmse, 0.95 * m["smo"].rmse);
}

TEST(EstimationTargets, PaperSimRampIsTrackedUnbiasedAndBetterThanTheSlidingModeEstimator) {
  const sim::Scenario s = shipped("paper-sim");  // ramp 1 -> 0.5 over 25..55 s, duty steps throughout
  auto m = run(s, {"lpv", "smo"});
  EXPECT_LT(std::abs(m["lpv"].bias_end), 0.01);
  EXPECT_LT(m["lpv"].rmse, 0.01);
  EXPECT_EQ(m["lpv"].false_alarms, 0);
  EXPECT_LT(m["lpv"].rmse, 0.9 * m["smo"].rmse);
}

TEST(EstimationTargets, FullVehicleBenchCornersAreUnbiasedWithTheCouplingCorrection) {
  sim::Scenario s = shipped("paper-bench");  // front-left fault 1 -> 0.5 at 45 s; pitch/roll coupled body
  s.duration = 60.0;
  s.metrics_window = {5.0, 60.0};
  auto m = run(s, {"lpv", "smo"});
  double lpv_mean = 0.0, smo_mean = 0.0;
  for (const char* corner : sim::kCornerSuffixes) {
    const std::string lpv = std::string("lpv") + corner;
    EXPECT_LT(std::abs(m[lpv].bias_end), 0.016) << corner;  // target 0.02
    EXPECT_EQ(m[lpv].false_alarms, 0) << corner;
    EXPECT_LT(m[lpv].rmse, 0.03) << corner;
    lpv_mean += m[lpv].rmse / 4.0;
    smo_mean += m[std::string("smo") + corner].rmse / 4.0;
  }
  // Over the car, and on the faulty corner. Not on every corner: the uncorrected SMO's coupling errors
  // happen to cancel on the front-right one, where its 0.3 s output filter (the LPV's is 0.1 s) then gives
  // it the smaller rmse (0.011 against 0.017 on the full run; docs/estimation.md).
  EXPECT_LT(lpv_mean, 0.5 * smo_mean);
  EXPECT_LT(m["lpv_fl"].rmse, m["smo_fl"].rmse);
  EXPECT_LT(m["lpv_fl"].settle_time, 2.0);
  EXPECT_LT(m["lpv_fl"].detect_delay, 2.0);
}

TEST(EstimationTargets, NoFalseAlarmOnAFaultFreeIsoClassCRoad) {
  // The shipped run is 10 min with five duty levels of 2 min; here 2 min with the same levels for 24 s each.
  sim::Scenario s = shipped("iso-c-fault-free");
  s.duration = 120.0;
  s.metrics_window = {5.0, 120.0};
  for (std::size_t i = 0; i < s.pwm.steps.size(); ++i) s.pwm.steps[i].first = 24.0 * static_cast<double>(i);
  auto m = run(s, {"lpv"});
  EXPECT_EQ(m["lpv"].false_alarms, 0);
  EXPECT_LT(std::abs(m["lpv"].bias_end), 0.015);
  EXPECT_LT(m["lpv"].rmse, 0.02);
}

}  // namespace
}  // namespace lpvfe::estimation
