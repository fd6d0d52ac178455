// The per-sample verdict (fault_verdict.h): its four states from synthetic alpha_hat streams with known
// timing, its precedence, and on a simulated sticking damper (a 1.5 Hz road at d_c = 0.4: the Coulomb
// force holds the suspension, alpha is not identifiable) "not_excited", never "healthy".
#include <gtest/gtest.h>

#include <cstdio>

#include "estimation_test_support.h"
#include "lpvfe/estimation/fault_verdict.h"
#include "lpvfe/estimation/lpv_observer.h"
#include "lpvfe/io/scenario_file.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/sim/estimation_run.h"
#include "lpvfe/sim/plant_simulation.h"
#include "lpvfe/sim/verdict_summary.h"

namespace lpvfe::estimation {
namespace {

constexpr double kT = 1e-3;

// Steps the verdict `seconds` long with a constant input; returns the last state and the time of the
// first sample with `watched` (or -1).
struct Stream {
  VerdictState last;
  double first_watched = -1.0;
};
Stream feed(FaultVerdict& verdict, double seconds, double alpha_hat, bool updating, Verdict watched, double t0 = 0.0) {
  Stream s;
  const int n = static_cast<int>(seconds / kT + 0.5);
  for (int k = 0; k < n; ++k) {
    s.last = verdict.step(alpha_hat, updating);
    if (s.last.verdict == watched && s.first_watched < 0.0) s.first_watched = t0 + (k + 1) * kT;
  }
  return s;
}

TEST(FaultVerdict, HealthyOnlyOnceTheExcitationWindowHasFilledWithEvidence) {
  FaultVerdict verdict(VerdictOptions{}, kT);
  const Stream s = feed(verdict, 5.0, 1.0, true, Verdict::kHealthy);
  EXPECT_EQ(s.last.verdict, Verdict::kHealthy);
  EXPECT_NEAR(s.first_watched, VerdictOptions{}.alarm.excitation_window, 2 * kT);  // the gate's 2 s window
}

TEST(FaultVerdict, AHeldEstimateIsNotExcitedWhateverItsValue) {
  for (const double alpha_hat : {1.0, 0.5, 1.3}) {
    FaultVerdict verdict(VerdictOptions{}, kT);
    const Stream s = feed(verdict, 10.0, alpha_hat, false, Verdict::kHealthy);
    EXPECT_EQ(s.last.verdict, Verdict::kNotExcited) << alpha_hat;
    EXPECT_LT(s.first_watched, 0.0) << "healthy was reported for a damper never excited";
  }
}

TEST(FaultVerdict, BelowTheMinimumExcitedShareTheVerdictIsNotExcited) {
  // Updated 20 % of the time (below min_excited_fraction = 30 %): never healthy.
  FaultVerdict verdict(VerdictOptions{}, kT);
  bool healthy = false;
  VerdictState last;
  for (int k = 0; k < 10000; ++k) {
    last = verdict.step(1.0, k % 10 < 2);
    healthy = healthy || last.verdict == Verdict::kHealthy;
  }
  EXPECT_FALSE(healthy);
  EXPECT_EQ(last.verdict, Verdict::kNotExcited);
}

TEST(FaultVerdict, ALossRaisesDegradedAfterThePersistence) {
  FaultVerdict verdict(VerdictOptions{}, kT);
  feed(verdict, 3.0, 1.0, true, Verdict::kDegraded);
  const Stream s = feed(verdict, 3.0, 0.7, true, Verdict::kDegraded, 3.0);
  EXPECT_EQ(s.last.verdict, Verdict::kDegraded);
  EXPECT_TRUE(s.last.alarm.active);
  EXPECT_NEAR(s.first_watched - 3.0, VerdictOptions{}.alarm.persistence, 2 * kT);
  // The damper then stops being excited: the last evidence was a fault, so it stays degraded.
  EXPECT_EQ(feed(verdict, 5.0, 0.7, false, Verdict::kDegraded).last.verdict, Verdict::kDegraded);
}

TEST(FaultVerdict, AnEstimatePersistentlyAboveOneIsAModelMismatch) {
  FaultVerdict verdict(VerdictOptions{}, kT);
  feed(verdict, 3.0, 1.0, true, Verdict::kModelMismatch);
  const Stream above = feed(verdict, 3.0, 1.15, true, Verdict::kModelMismatch, 3.0);
  EXPECT_EQ(above.last.verdict, Verdict::kModelMismatch);
  EXPECT_FALSE(above.last.alarm.active);
  EXPECT_NEAR(above.first_watched - 3.0, VerdictOptions{}.alarm.persistence, 2 * kT);
  // 1.05 is within the mismatch threshold (0.1) less its hysteresis: cleared after the persistence.
  EXPECT_EQ(feed(verdict, 3.0, 1.05, true, Verdict::kHealthy).last.verdict, Verdict::kHealthy);
}

TEST(FaultVerdict, CodesAndNamesAreTheDocumentedOnes) {
  EXPECT_STREQ(toString(Verdict::kNotExcited), "not_excited");
  EXPECT_STREQ(toString(Verdict::kHealthy), "healthy");
  EXPECT_STREQ(toString(Verdict::kDegraded), "degraded");
  EXPECT_STREQ(toString(Verdict::kModelMismatch), "model_mismatch");
  EXPECT_EQ(static_cast<int>(Verdict::kModelMismatch), 3);
}

TEST(FaultVerdict, ASimulatedStickingDamperIsNotExcitedNeverHealthy) {
  io::setDataDirectory(LPVFE_SOURCE_DIR);
  sim::Scenario s = io::loadScenario(std::string(LPVFE_SOURCE_DIR) + "/scenarios/paper-appendix-a.toml");
  s.duration = 12.0;
  s.road.frequency = 1.5;
  s.pwm.kind = vehicle::PwmSpec::Kind::kConstant;
  s.pwm.constant = 0.4;
  s.fault.kind = vehicle::FaultSpec::Kind::kNone;
  io::TimeSeries series = sim::simulatePlant(s);
  const io::GainsFile gains = test_support::gainsFor(io::loadVehicle(s.vehicle), 1.5 * 1.15);
  std::vector<std::unique_ptr<FaultEstimator>> estimators;
  estimators.push_back(std::make_unique<LpvObserver>(gains));
  sim::runEstimators(series, estimators, VerdictOptions{}, s.dt);
  const sim::VerdictSummary summary = sim::summarizeVerdicts(series, "lpv", gains.rho_max);
  std::printf("[verdict] sticking damper: excitation %.3f, not_excited %.3f, healthy %.3f, final %s\n", summary.excitation,
              summary.fraction[0], summary.fraction[1], toString(summary.final_verdict));
  EXPECT_LT(summary.excitation, VerdictOptions{}.alarm.min_excited_fraction);
  EXPECT_EQ(summary.final_verdict, Verdict::kNotExcited);
  EXPECT_EQ(summary.fraction[static_cast<std::size_t>(Verdict::kHealthy)], 0.0);
  EXPECT_EQ(summary.fraction[static_cast<std::size_t>(Verdict::kDegraded)], 0.0);
}

}  // namespace
}  // namespace lpvfe::estimation
