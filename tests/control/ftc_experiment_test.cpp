// One row of the experiment: its three runs are the closed loops they name, its shares are computed from
// their metrics, and its JSON has the keys issue 13 lists.
#include "lpvfe/control/ftc_experiment.h"

#include <gtest/gtest.h>

#include <cmath>

#include "control_test_support.h"

namespace lpvfe::control {
namespace {

TEST(FtcExperiment, ARowComparesTheThreeRunsAndWritesTheIssuesKeys) {
  ClosedLoopSpec base;
  base.scenario = testing::sineScenario(3.0, 0.5);
  base.controller.law = ControlLaw::kGroundhook;
  const FtcRow row = runFtcComparison("sine 6 Hz", base, testing::sobenGains());
  // The healthy run is the closed loop without the fault, the faulty one without compensation.
  ClosedLoopSpec healthy = base;
  healthy.scenario.fault = vehicle::FaultSpec{};
  EXPECT_DOUBLE_EQ(row.healthy.metrics.wk_rms, runClosedLoop(healthy, testing::sobenGains()).metrics.wk_rms);
  EXPECT_DOUBLE_EQ(row.faulty.metrics.tyre_load_ratio, runClosedLoop(base, testing::sobenGains()).metrics.tyre_load_ratio);
  EXPECT_DOUBLE_EQ(row.faulty.tolerant_share, 0.0);
  EXPECT_GT(row.tolerant.tolerant_share, 0.0);
  const double tyre = (row.faulty.metrics.tyre_load_ratio - row.tolerant.metrics.tyre_load_ratio) /
                      (row.faulty.metrics.tyre_load_ratio - row.healthy.metrics.tyre_load_ratio);
  if (row.faulty.metrics.tyre_load_ratio > 1.02 * row.healthy.metrics.tyre_load_ratio) {
    EXPECT_DOUBLE_EQ(row.recovered_tyre, tyre);
  } else {
    EXPECT_TRUE(std::isnan(row.recovered_tyre));
  }
  const nlohmann::json json = ftcJson({row});
  ASSERT_EQ(json.size(), 1u);
  for (const char* key : {"road", "controller", "healthy", "faulty", "tolerant", "recovered_wk", "recovered_tyre"}) {
    EXPECT_TRUE(json[0].contains(key)) << key;
  }
  EXPECT_EQ(json[0]["controller"], "groundhook");
  EXPECT_EQ(json[0]["road"], "sine 6 Hz");
  EXPECT_DOUBLE_EQ(json[0]["tolerant"]["wk_rms"].get<double>(), row.tolerant.metrics.wk_rms);
  // On this road the fault improves comfort (docs/control.md): no share, null in JSON.
  EXPECT_TRUE(json[0]["recovered_wk"].is_null());
  healthy.scenario.fault = vehicle::FaultSpec{};
  EXPECT_THROW(runFtcComparison("x", healthy, testing::sobenGains()), std::invalid_argument);
}

}  // namespace
}  // namespace lpvfe::control
