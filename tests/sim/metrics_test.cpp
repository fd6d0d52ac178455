// The detection metrics (sim/metrics.h) on hand-made alarm traces, where the answer is known by counting.
#include "lpvfe/sim/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace lpvfe::sim {
namespace {

// 10 samples at 0.1 s (t = 0 .. 0.9), alpha stepping to 0.5 at t = 0.5, the given alarm column.
io::TimeSeries run(const std::vector<double>& alarm) {
  io::TimeSeries series;
  std::vector<double> t, alpha, alpha_hat;
  for (std::size_t k = 0; k < alarm.size(); ++k) {
    t.push_back(0.1 * static_cast<double>(k));
    alpha.push_back(t.back() < 0.5 - 1e-9 ? 1.0 : 0.5);
    alpha_hat.push_back(alpha.back());
  }
  series.add("t", t);
  series.add("alpha", alpha);
  series.add("alpha_hat_lpv", alpha_hat);
  series.add("alarm_lpv", alarm);
  return series;
}

TEST(Metrics, TheDelayRunsToTheFirstAlarmAfterTheOnset) {
  const EstimatorMetrics m = computeMetrics(run({0, 0, 0, 0, 0, 0, 0, 1, 1, 1}), "lpv", 0.0, 0.9, 0.5, 0.5);
  EXPECT_NEAR(m.detect_delay, 0.2, 1e-12);
  EXPECT_EQ(m.false_alarms, 0);
}

TEST(Metrics, AFalseAlarmStillUpAtTheOnsetIsCountedAndReportsTheFault) {
  // Raised at 0.2 s (before the onset: one false alarm) and never dropped: the fault at 0.5 s is reported
  // from its onset (delay 0), so a more sensitive alarm never detects less than a less sensitive one.
  const EstimatorMetrics m = computeMetrics(run({0, 0, 1, 1, 1, 1, 1, 1, 1, 1}), "lpv", 0.0, 0.9, 0.5, 0.5);
  EXPECT_EQ(m.false_alarms, 1);
  EXPECT_NEAR(m.detect_delay, 0.0, 1e-12);
}

TEST(Metrics, AFalseAlarmThatDropsBeforeTheOnsetDetectsNothing) {
  const EstimatorMetrics m = computeMetrics(run({0, 1, 1, 0, 0, 0, 0, 0, 0, 0}), "lpv", 0.0, 0.9, 0.5, 0.5);
  EXPECT_EQ(m.false_alarms, 1);
  EXPECT_TRUE(std::isnan(m.detect_delay));
}

}  // namespace
}  // namespace lpvfe::sim
