// `lpvfe simulate`: the contract of docs/interfaces.md seen from a user's shell: exit codes, messages
// that name the file and the key, the JSON summary, and the time series it writes.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "cli_test_support.h"
#include "lpvfe/io/time_series.h"

namespace lpvfe::testing {
namespace {

const std::string kValidScenario = sineStepScenarioToml({.duration = 0.5, .duty = 0.2, .t_start = 0.25, .alpha_end = 0.7, .metrics_from = 0.0, .estimators = {}});

std::string replaceOnce(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("test setup: '" + from + "' not in the scenario");
  return text.replace(at, from.size(), to);
}

// The Soben-car's vehicle file (vehicles/soben-car.toml), for tests that change one key of it.
const std::string kSobenCarVehicle = R"([vehicle]
m_s = 2.27
m_us = 0.25
k_s = 1396.8
k_t = 12269.81
[damper]
k_nom = 47.2458
c_nom = 59.97
tau = 0.02
beta1 = 35.8
beta2 = 1.0
force_max = 21.0
)";

TEST(SimulateCli, WritesTheTimeSeriesAndAJsonSummary) {
  TemporaryDirectory scratch;
  const auto scenario = scratch.write("run.toml", kValidScenario);
  const auto output = scratch.path() / "run.csv";
  const CommandResult result = runCli("simulate '" + scenario.string() + "' -o '" + output.string() + "' --json", scratch);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const nlohmann::json summary = nlohmann::json::parse(result.out);  // exactly one JSON object on stdout
  EXPECT_EQ(summary["samples"], 501);
  const io::TimeSeries series = io::readTimeSeries(output.string());
  for (const char* name : {"t", "z_def", "zs_ddot", "d_c", "F_ER", "alpha"}) EXPECT_TRUE(series.has(name)) << name;
  EXPECT_EQ(series.names.front(), "t");
  EXPECT_EQ(series.rows(), 501u);
  EXPECT_DOUBLE_EQ(series.column("alpha").front(), 1.0);
  EXPECT_DOUBLE_EQ(series.column("alpha").back(), 0.7);
  EXPECT_DOUBLE_EQ(series.column("d_c")[100], 0.2);
}

// --no-output: the metrics and the summary, no time series anywhere (not even the default out/<scenario>.csv);
// with -o it is a contradiction, refused before any work.
TEST(SimulateCli, NoOutputWritesNoTimeSeriesButTheSummary) {
  TemporaryDirectory scratch;
  const auto scenario = scratch.write("run.toml", kValidScenario);
  const CommandResult result = runShellCommand("cd '" + scratch.path().string() + "' && " + std::string(LPVFE_CLI) +
                                                   " simulate run.toml --no-output --json", scratch);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const nlohmann::json summary = nlohmann::json::parse(result.out);
  EXPECT_TRUE(summary["output"].is_null());
  EXPECT_EQ(summary["samples"], 501);
  EXPECT_TRUE(summary["estimators"].contains("lpv"));
  EXPECT_TRUE(std::isfinite(summary["estimators"]["lpv"]["rmse"].get<double>()));
  EXPECT_FALSE(std::filesystem::exists(scratch.path() / "out")) << "a time series was written";
  const CommandResult both = runCli("simulate '" + scenario.string() + "' --no-output -o '" + (scratch.path() / "x.csv").string() + "'", scratch);
  EXPECT_EQ(both.exit_code, 2) << both.err;
  EXPECT_NE(both.err.find("--no-output"), std::string::npos) << both.err;
  EXPECT_FALSE(std::filesystem::exists(scratch.path() / "x.csv"));
}

struct BadScenario {
  const char* what;
  std::string from, to;
  std::string expected_key;
};

TEST(SimulateCli, RejectsBadScenariosNamingTheFileAndTheKeyWithExitCodeTwo) {
  const std::vector<BadScenario> cases = {
      {"missing key", "duration = 0.5\n", "", "duration"},
      {"wrong type", "amplitude = 0.005", "amplitude = \"five\"", "road.amplitude"},
      {"unknown model", "model = \"quarter-car-nonlinear\"", "model = \"quarter-car-foo\"", "plant.model"},
      {"unknown key", "constant = 0.2", "constnat = 0.2", "constnat"},
      {"percent duty", "constant = 0.2", "constant = 20.0", "pwm.constant"},
  };
  for (const BadScenario& bad : cases) {
    TemporaryDirectory scratch;
    const auto scenario = scratch.write("bad.toml", replaceOnce(kValidScenario, bad.from, bad.to));
    const CommandResult result = runCli("simulate '" + scenario.string() + "' -o '" + (scratch.path() / "x.csv").string() + "'", scratch);
    EXPECT_EQ(result.exit_code, 2) << bad.what << ": " << result.err;
    EXPECT_NE(result.err.find("bad.toml"), std::string::npos) << bad.what << ": " << result.err;
    EXPECT_NE(result.err.find(bad.expected_key), std::string::npos) << bad.what << ": " << result.err;
    EXPECT_FALSE(std::filesystem::exists(scratch.path() / "x.csv")) << bad.what;
  }
}

TEST(SimulateCli, RejectsANegativeMassInTheVehicleFileNamingItAndTheKey) {
  TemporaryDirectory scratch;
  scratch.write("heavy.toml", replaceOnce(kSobenCarVehicle, "m_s = 2.27", "m_s = -2.27"));
  const auto scenario = scratch.write("run.toml", replaceOnce(kValidScenario, "\"soben-car\"", "\"heavy.toml\""));
  const CommandResult result = runCli("simulate '" + scenario.string() + "' -o '" + (scratch.path() / "x.csv").string() + "'", scratch);
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_NE(result.err.find("heavy.toml"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("vehicle.m_s"), std::string::npos) << result.err;
}

TEST(SimulateCli, ADamperLagInTheWrongUnitIsRefusedBeforeAnyOutput) {
  // tau = 2e-9 s, a lag in the wrong unit: the plant would need 1.7 million RK4 steps per sample
  // (the steps are sized by 1/tau, time_integration.h), so simulate refuses it and writes nothing.
  TemporaryDirectory scratch;
  scratch.write("quick-lag.toml", replaceOnce(kSobenCarVehicle, "tau = 0.02", "tau = 2e-9"));
  const auto scenario = scratch.write("run.toml", replaceOnce(kValidScenario, "\"soben-car\"", "\"quick-lag.toml\""));
  const auto output = scratch.path() / "x.csv";
  const CommandResult result = runCli("simulate '" + scenario.string() + "' -o '" + output.string() + "'", scratch);
  EXPECT_NE(result.exit_code, 0) << result.err;
  EXPECT_NE(result.err.find("RK4 steps per sample"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("units"), std::string::npos) << result.err;
  EXPECT_FALSE(std::filesystem::exists(output));
}

TEST(SimulateCli, MissingScenarioFileAndMissingArgumentAreBadInput) {
  TemporaryDirectory scratch;
  const CommandResult missing = runCli("simulate /nonexistent/scenario.toml", scratch);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("/nonexistent/scenario.toml"), std::string::npos) << missing.err;
  const CommandResult no_argument = runCli("simulate", scratch);
  EXPECT_EQ(no_argument.exit_code, 2);
  const CommandResult help = runCli("simulate --help", scratch);
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("SCENARIO"), std::string::npos);
}

}  // namespace
}  // namespace lpvfe::testing
