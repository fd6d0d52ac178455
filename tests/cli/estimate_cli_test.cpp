// `lpvfe estimate` on logs: it reproduces the in-simulation estimate bit for bit from the CSV simulate
// wrote, and bad logs are refused (or NaN samples held) with the column and row named.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_test_support.h"
#include "lpvfe/io/time_series.h"

namespace lpvfe::testing {
namespace {

const std::string kScenario = sineStepScenarioToml({.duration = 4.0, .duty = 0.25, .t_start = 2.0, .alpha_end = 0.8, .metrics_from = 0.5, .estimators = {"lpv", "smo"}});

struct Fixture {
  TemporaryDirectory scratch;
  std::filesystem::path gains, run;
};

const Fixture& fixture() {
  static Fixture f = [] {
    Fixture x;
    x.gains = x.scratch.path() / "gains.toml";
    x.run = x.scratch.path() / "run.csv";
    const auto scenario = x.scratch.write("s.toml", kScenario);
    EXPECT_EQ(runCli("design -o '" + x.gains.string() + "'", x.scratch).exit_code, 0);
    const CommandResult sim = runCli("simulate '" + scenario.string() + "' --gains '" + x.gains.string() + "' -o '" + x.run.string() + "'", x.scratch);
    EXPECT_EQ(sim.exit_code, 0) << sim.err;
    return x;
  }();
  return f;
}

TEST(EstimateCli, ReproducesTheInSimulationEstimateExactly) {
  const Fixture& f = fixture();
  TemporaryDirectory scratch;
  const auto out = scratch.path() / "est.csv";
  const CommandResult result = runCli("estimate --gains '" + f.gains.string() + "' --data '" + f.run.string() +
                                          "' --estimators lpv,smo -o '" + out.string() + "' --json", scratch);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto summary = nlohmann::json::parse(result.out);
  EXPECT_TRUE(summary["estimators"].contains("lpv"));
  EXPECT_TRUE(summary["estimators"]["lpv"].contains("rmse"));  // the log has the alpha column
  // The log already holds simulate's estimates; estimate replaces them with its own (and says so).
  EXPECT_NE(result.err.find("replacing"), std::string::npos) << result.err;
  const io::TimeSeries simulated = io::readTimeSeries(f.run.string());
  const io::TimeSeries estimated = io::readTimeSeries(out.string());
  for (const char* name : {"alpha_hat_lpv", "alarm_lpv", "alpha_hat_smo"}) {
    ASSERT_TRUE(simulated.has(name)) << name;
    const auto& a = simulated.column(name);
    const auto& b = estimated.column(name);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) ASSERT_EQ(a[k], b[k]) << name << " row " << k;
  }
}

TEST(EstimateCli, FullVehicleLogRunsTheCoupledCornersExactlyAsSimulateDoes) {
  TemporaryDirectory scratch;
  const auto scenario = scratch.write("full.toml", R"(duration = 3.0
dt = 0.001
vehicle = "soben-car-full"
[plant]
model = "full-vehicle"
[road]
kind = "sine"
amplitude = 0.002
frequency = 8.0
speed = 14.9
right_track_scale = 0.9
[pwm]
constant = 0.3
[fault]
kind = "none"
[estimators]
run = ["lpv"]
[metrics]
window = [0.5, 3.0]
)");
  const auto gains = scratch.path() / "gains.toml", run = scratch.path() / "run.csv", out = scratch.path() / "est.csv";
  ASSERT_EQ(runCli("design -o '" + gains.string() + "'", scratch).exit_code, 0);
  const CommandResult sim = runCli("simulate '" + scenario.string() + "' --gains '" + gains.string() + "' -o '" + run.string() + "'", scratch);
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const CommandResult result = runCli("estimate --gains '" + gains.string() + "' --data '" + run.string() +
                                          "' --full-vehicle soben-car-full -o '" + out.string() + "' --json", scratch);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto summary = nlohmann::json::parse(result.out);
  const io::TimeSeries simulated = io::readTimeSeries(run.string());
  const io::TimeSeries estimated = io::readTimeSeries(out.string());
  for (const char* corner : {"_fl", "_fr", "_rl", "_rr"}) {
    EXPECT_TRUE(summary["estimators"].contains(std::string("lpv") + corner)) << corner;
    const std::string name = std::string("alpha_hat_lpv") + corner;
    const auto& a = simulated.column(name);
    const auto& b = estimated.column(name);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) ASSERT_EQ(a[k], b[k]) << name << " row " << k;
  }
  // --corner (one corner, uncoupled) and --full-vehicle exclude each other.
  EXPECT_NE(runCli("estimate --gains '" + gains.string() + "' --data '" + run.string() +
                       "' --full-vehicle soben-car-full --corner fl", scratch).exit_code, 0);
}

std::string csvWith(const io::TimeSeries& log, const std::function<void(std::vector<std::vector<double>>&)>& edit,
                     const TemporaryDirectory& scratch, const std::string& name, const std::vector<std::string>& drop = {}) {
  io::TimeSeries copy;
  copy.source = name;
  std::vector<std::vector<double>> columns = log.columns;
  edit(columns);
  for (std::size_t i = 0; i < log.names.size(); ++i) {
    if (std::find(drop.begin(), drop.end(), log.names[i]) == drop.end()) copy.add(log.names[i], columns[i]);
  }
  const auto path = scratch.path() / name;
  io::writeTimeSeriesCsv(copy, path.string());
  return path.string();
}

TEST(EstimateCli, BadLogsAreRefusedOrHeldWithTheColumnAndRowNamed) {
  const Fixture& f = fixture();
  TemporaryDirectory scratch;
  const io::TimeSeries log = io::readTimeSeries(f.run.string());
  const auto index = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(log.names.begin(), log.names.end(), name) - log.names.begin());
  };
  auto run = [&](const std::string& path) {
    return runCli("estimate --gains '" + f.gains.string() + "' --data '" + path + "' -o '" + (scratch.path() / "o.csv").string() + "' --json", scratch);
  };
  const CommandResult missing = run(csvWith(log, [](auto&) {}, scratch, "missing.csv", {"zs_ddot"}));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("zs_ddot"), std::string::npos) << missing.err;

  const CommandResult backwards = run(csvWith(log, [&](auto& c) { c[index("t")][100] = c[index("t")][98]; }, scratch, "time.csv"));
  EXPECT_EQ(backwards.exit_code, 2);
  EXPECT_NE(backwards.err.find("row 102"), std::string::npos) << backwards.err;  // data row 101 is CSV line 102

  const CommandResult millimetres = run(csvWith(log, [&](auto& c) { for (double& z : c[index("z_def")]) z *= 1000.0; }, scratch, "mm.csv"));
  EXPECT_EQ(millimetres.exit_code, 2);
  EXPECT_NE(millimetres.err.find("metres"), std::string::npos) << millimetres.err;

  const CommandResult percent = run(csvWith(log, [&](auto& c) { for (double& d : c[index("d_c")]) d *= 100.0; }, scratch, "pct.csv"));
  EXPECT_EQ(percent.exit_code, 2);
  EXPECT_NE(percent.err.find("percentage"), std::string::npos) << percent.err;

  const CommandResult nan = run(csvWith(log, [&](auto& c) {
    c[index("zs_ddot")][500] = std::nan("");
    c[index("zs_ddot")][501] = std::nan("");
  }, scratch, "nan.csv"));
  ASSERT_EQ(nan.exit_code, 0) << nan.err;
  const auto summary = nlohmann::json::parse(nan.out);
  EXPECT_EQ(summary["held_samples"]["zs_ddot"]["count"], 2);
  EXPECT_EQ(summary["held_samples"]["zs_ddot"]["first_row"], 502);
  EXPECT_NE(nan.err.find("zs_ddot"), std::string::npos);
}


// Dropped samples (rows missing from the log): refused naming the file's row, filled with --fill-gaps N
// (the row before each gap held), the output back on the full grid and its estimate the clean log's up to
// the first gap and close to it after; a gap longer than N is still refused, naming the file's row.
TEST(EstimateCli, DroppedSamplesAreRefusedOrFilledWithFillGaps) {
  const Fixture& f = fixture();
  TemporaryDirectory scratch;
  const io::TimeSeries log = io::readTimeSeries(f.run.string());
  const std::string dropped = csvWith(log, [](auto& columns) {
    for (auto& c : columns) {
      c.erase(c.begin() + 2000, c.begin() + 2003);  // three samples, then one
      c.erase(c.begin() + 1000);
    }
  }, scratch, "dropped.csv");
  const std::string out = (scratch.path() / "o.csv").string();
  const auto run = [&](const std::string& options) {
    return runCli("estimate --gains '" + f.gains.string() + "' --data '" + dropped + "' -o '" + out + "' --json " + options, scratch);
  };
  const CommandResult refused = run("");
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("column 't', row 1002: sample interval 0.002 s"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("--fill-gaps"), std::string::npos) << refused.err;

  const CommandResult negative = run("--fill-gaps -1");  // not wrapped into a huge unsigned number
  EXPECT_EQ(negative.exit_code, 2);
  EXPECT_NE(negative.err.find("--fill-gaps: Value -1 not in range 0 to 1000"), std::string::npos) << negative.err;

  const CommandResult too_long = run("--fill-gaps 2");
  EXPECT_EQ(too_long.exit_code, 2);
  // the file's row after the three missing samples: data row 2000 (rows 1000 and 2000-2002 are gone)
  EXPECT_NE(too_long.err.find("column 't', row 2001: sample interval 0.004 s"), std::string::npos) << too_long.err;

  const CommandResult filled = run("--fill-gaps 3");
  ASSERT_EQ(filled.exit_code, 0) << filled.err;
  const auto summary = nlohmann::json::parse(filled.out);
  EXPECT_EQ(summary["filled_gaps"]["gaps"], 2);
  EXPECT_EQ(summary["filled_gaps"]["samples"], 4);
  EXPECT_EQ(summary["filled_gaps"]["largest"], 3);
  EXPECT_EQ(summary["filled_gaps"]["first_row"], 1002);
  EXPECT_EQ(summary["samples"], log.rows());
  EXPECT_NE(filled.err.find("2 gaps filled with 4 samples"), std::string::npos) << filled.err;
  const io::TimeSeries estimated = io::readTimeSeries(out);
  const auto& clean = log.column("alpha_hat_lpv");
  const auto& gapped = estimated.column("alpha_hat_lpv");
  ASSERT_EQ(gapped.size(), clean.size());
  for (std::size_t k = 0; k < 1000; ++k) ASSERT_EQ(gapped[k], clean[k]) << "row " << k;
  double largest = 0.0;
  for (std::size_t k = 0; k < clean.size(); ++k) largest = std::max(largest, std::abs(gapped[k] - clean[k]));
  EXPECT_GT(largest, 0.0);   // the held samples do enter the estimate
  EXPECT_LT(largest, 0.02);  // four of 4,000 samples held
  for (std::size_t k = 0; k < clean.size(); ++k) ASSERT_NEAR(estimated.column("t")[k], log.column("t")[k], 1e-12) << k;
}

TEST(EstimateCli, AnAccelerationInGIsRefusedNamingTheColumnAndScaleFixesIt) {
  const Fixture& f = fixture();
  TemporaryDirectory scratch;
  const io::TimeSeries log = io::readTimeSeries(f.run.string());
  const auto zs = static_cast<std::size_t>(std::find(log.names.begin(), log.names.end(), "zs_ddot") - log.names.begin());
  const std::string in_g = csvWith(log, [&](auto& c) { for (double& a : c[zs]) a /= 9.80665; }, scratch, "g.csv");
  const std::string out = (scratch.path() / "o.csv").string();
  const CommandResult refused = runCli("estimate --gains '" + f.gains.string() + "' --data '" + in_g + "' -o '" + out + "'", scratch);
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_NE(refused.err.find("'zs_ddot' looks like it is in g"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("--scale zs_ddot=9.80665"), std::string::npos) << refused.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  const CommandResult fixed = runCli("estimate --gains '" + f.gains.string() + "' --data '" + in_g +
                                         "' --scale zs_ddot=9.80665 -o '" + out + "'", scratch);
  ASSERT_EQ(fixed.exit_code, 0) << fixed.err;
  const auto& original = log.column("alpha_hat_lpv");
  const io::TimeSeries rescaled_run = io::readTimeSeries(out);
  const auto& rescaled = rescaled_run.column("alpha_hat_lpv");
  ASSERT_EQ(original.size(), rescaled.size());
  for (std::size_t k = 0; k < original.size(); ++k) ASSERT_NEAR(original[k], rescaled[k], 1e-9) << "row " << k;
  EXPECT_EQ(runCli("estimate --gains '" + f.gains.string() + "' --data '" + in_g + "' --scale zs_ddot=abc", scratch).exit_code, 2);
}

TEST(EstimateCli, VerdictsAlarmOptionsAndSensorNoiseAreReported) {
  const Fixture& f = fixture();
  TemporaryDirectory scratch;
  const std::string out = (scratch.path() / "o.csv").string();
  const auto run = [&](const std::string& extra) {
    return runCli("estimate --gains '" + f.gains.string() + "' --data '" + f.run.string() + "' -o '" + out + "' --json " + extra, scratch);
  };
  const CommandResult standard = run("");
  ASSERT_EQ(standard.exit_code, 0) << standard.err;
  const auto summary = nlohmann::json::parse(standard.out);
  const auto& lpv = summary["estimators"]["lpv"];
  // alpha steps to 0.8 at 2 s: a 20 % loss, alarmed after the 1 s persistence.
  EXPECT_EQ(lpv["verdict"], "degraded");
  double total = 0.0;
  for (const char* v : {"not_excited", "healthy", "degraded", "model_mismatch"}) total += lpv["verdict_fractions"][v].get<double>();
  EXPECT_NEAR(total, 1.0, 1e-12);
  EXPECT_GT(lpv["excitation"].get<double>(), 0.5);
  EXPECT_EQ(lpv["outside_design_range"].get<double>(), 0.0);  // the Soben-car saturates at rho_max = 21 N
  EXPECT_NEAR(summary["sensor_noise"]["zs_ddot"].get<double>(), 0.05, 0.01);  // the scenario's default noise
  EXPECT_TRUE(summary["warnings"].is_array());
  const io::TimeSeries written = io::readTimeSeries(out);
  ASSERT_TRUE(written.has("verdict_lpv"));
  EXPECT_EQ(written.column("verdict_lpv").back(), 2.0);  // degraded
  EXPECT_EQ(written.column("verdict_lpv").front(), 0.0);  // not_excited before the gate's window has filled

  // A loss of 0.2 is no fault with a threshold of 0.5.
  const CommandResult lenient = run("--alarm-threshold 0.5");
  ASSERT_EQ(lenient.exit_code, 0) << lenient.err;
  EXPECT_EQ(nlohmann::json::parse(lenient.out)["estimators"]["lpv"]["verdict"], "healthy");
  const CommandResult bad = run("--alarm-threshold 1.5");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--alarm-threshold"), std::string::npos) << bad.err;
  EXPECT_EQ(run("--alarm-persistence 0").exit_code, 2);
}

}  // namespace
}  // namespace lpvfe::testing
