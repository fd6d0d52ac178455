// One row of the experiment: its three runs are the closed loops they name, its shares are computed from
// their metrics, and its JSON has the keys issue 13 lists.
#include "lpvfe/control/ftc_experiment.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>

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

namespace lpvfe::control {
namespace {

// The two ISO roads are a full car's 30 and 60 km/h Froude-scaled to the 1/5 car: v / sqrt(5), and the
// same ratio of road frequency to the car's modes (sqrt 5 higher) as the full car at full speed.
TEST(FtcExperiment, TheIsoRoadsAreFroudeScaledFromAFullCar) {
  const std::vector<FtcRoad> roads = ftcRoads();
  ASSERT_EQ(roads.size(), 3u);
  EXPECT_EQ(roads[0].road.kind, vehicle::RoadSpec::Kind::kSine);
  for (const auto& [index, kmh] : {std::pair<std::size_t, double>{1, 30.0}, std::pair<std::size_t, double>{2, 60.0}}) {
    const vehicle::RoadSpec& r = roads[index].road;
    EXPECT_EQ(r.iso_class, 'C');
    const double full_speed = kmh * 1000.0 / 3600.0;
    EXPECT_NEAR(r.speed * std::sqrt(5.0), full_speed, 1e-9);
    // The temporal band the small car meets is the full car's at full speed times sqrt 5.
    EXPECT_NEAR(r.speed * r.iso_n_max, std::sqrt(5.0) * full_speed * 2.83, 1e-9);
    EXPECT_NEAR(r.speed * r.iso_n_min, std::sqrt(5.0) * full_speed * 0.011, 1e-9);
    EXPECT_DOUBLE_EQ(r.iso_geometric_scale, 0.2);
  }
}

// What `reproduce` writes as ftc.json: a row per road and law, every run bounded, the issue's keys.
TEST(FtcExperiment, EveryRowOfTheExperimentIsStableAndHasTheIssuesKeys) {
  const std::vector<FtcRow> rows = runFtcExperiment(testing::sobenPath(), testing::sobenGains(), 3.0,
                                                    std::string(LPVFE_SOURCE_DIR) + "/vehicles/soben-car-full.toml");
  ASSERT_EQ(rows.size(), ftcRoads().size() * ftcLaws().size());
  for (const FtcRow& r : rows) {
    SCOPED_TRACE(r.road + " " + r.controller);
    for (const ClosedLoopResult* run : {&r.healthy, &r.faulty, &r.tolerant}) {
      EXPECT_TRUE(run->finite);
      EXPECT_LT(run->max_abs_state, 0.05);  // m: bounded (the road's heights are millimetres)
      EXPECT_DOUBLE_EQ(run->metrics.duration, 2.0 + 1e-3);  // the last 2 s, both ends counted
    }
  }
  const nlohmann::json json = ftcJson(rows);
  ASSERT_EQ(json.size(), rows.size());
  for (const char* key : {"road", "controller", "healthy", "faulty", "tolerant", "recovered_wk", "recovered_tyre"}) {
    EXPECT_TRUE(json[0].contains(key)) << key;
  }
  EXPECT_THROW(runFtcExperiment(testing::sobenPath(), testing::sobenGains(), 2.0), std::invalid_argument);
}

}  // namespace
}  // namespace lpvfe::control

namespace lpvfe::control {
namespace {

// The figure's traces are the table's runs: recorded, their metrics those runFtcComparison reports, and the
// series' columns the three runs' samples side by side, every stride-th with the last kept.
TEST(FtcExperiment, TheTracesAreTheComparisonsRunsSideBySide) {
  ClosedLoopSpec base;
  base.scenario = testing::sineScenario(3.0, 0.5);
  base.controller.law = ControlLaw::kSkyhook;
  const FtcTraces traces = runFtcTraces(base, testing::sobenGains());
  const FtcRow row = runFtcComparison("sine", base, testing::sobenGains());
  EXPECT_DOUBLE_EQ(traces.healthy.metrics.wk_rms, row.healthy.metrics.wk_rms);
  EXPECT_DOUBLE_EQ(traces.faulty.metrics.tyre_load_ratio, row.faulty.metrics.tyre_load_ratio);
  EXPECT_DOUBLE_EQ(traces.tolerant.metrics.tyre_load_ratio, row.tolerant.metrics.tyre_load_ratio);
  const std::size_t n = traces.healthy.traces.t.size();
  ASSERT_GT(n, 100u);
  const io::TimeSeries series = ftcTraceSeries(traces, "test", 7);
  EXPECT_EQ(series.rows(), (n - 1) / 7 + 1 + ((n - 1) % 7 == 0 ? 0 : 1));
  EXPECT_DOUBLE_EQ(series.column("t").back(), traces.healthy.traces.t.back());
  EXPECT_DOUBLE_EQ(series.column("t")[3], traces.healthy.traces.t[21]);
  EXPECT_DOUBLE_EQ(series.column("tyre_force_f")[3], traces.faulty.traces.tyre_force[21]);
  EXPECT_DOUBLE_EQ(series.column("zs_ddot_t")[3], traces.tolerant.traces.zs_ddot[21]);
  // The healthy run has no fault; the faulty one is not compensated, the tolerant one is (once degraded).
  const auto& alpha = series.column("alpha");
  EXPECT_DOUBLE_EQ(alpha.back(), 0.5);
  const auto& used_f = series.column("alpha_used_f");
  EXPECT_TRUE(std::all_of(used_f.begin(), used_f.end(), [](double a) { return a == 1.0; }));
  const auto& used_t = series.column("alpha_used_t");
  EXPECT_TRUE(std::any_of(used_t.begin(), used_t.end(), [](double a) { return a < 1.0; }));
  ClosedLoopSpec healthy = base;
  healthy.scenario.fault = vehicle::FaultSpec{};
  EXPECT_THROW(runFtcTraces(healthy, testing::sobenGains()), std::invalid_argument);
  EXPECT_THROW(ftcTraceSeries(traces, "test", 0), std::invalid_argument);
}

}  // namespace
}  // namespace lpvfe::control
