// `lpvfe identify`: on a log written by `lpvfe simulate scenarios/bench-identification.toml` (shortened) it
// writes a vehicle file that io::loadVehicle reads back with the identified values; bad logs exit 2 naming
// the column and the row.
#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/cli_test_support.h"
#include "lpvfe/io/time_series.h"
#include "lpvfe/io/vehicle_file.h"

namespace lpvfe::testing {
namespace {

// Joins the pieces by appending (GCC 12 reports a false -Wrestrict on "literal" + std::string temporaries).
std::string join(std::initializer_list<std::string> pieces) {
  std::string text;
  for (const std::string& piece : pieces) text += piece;
  return text;
}

std::string quoted(const std::filesystem::path& path) { return join({"'", path.string(), "'"}); }

// Replaces the whole line that starts with `key` (std::regex trips GCC 12's -Wmaybe-uninitialized under ASan).
std::string replaceLine(std::string text, const std::string& key, const std::string& line) {
  std::size_t start = text.rfind(join({"\n", key}));
  start = start == std::string::npos ? 0 : start + 1;
  if (text.compare(start, key.size(), key) != 0) return text;
  const std::size_t end = text.find('\n', start);
  return text.replace(start, end == std::string::npos ? std::string::npos : end - start, line);
}

// The shipped bench scenario, shortened, with the vehicle given as a path (the test runs anywhere).
std::string benchScenario(const std::string& duration_line) {
  const std::filesystem::path source(LPVFE_SOURCE_DIR);
  std::string scenario = readWhole(source / "scenarios/bench-identification.toml");
  scenario = replaceLine(scenario, "duration = ", duration_line);
  return replaceLine(scenario, "vehicle = ", join({"vehicle = \"", (source / "vehicles/soben-car.toml").string(), "\""}));
}

TEST(IdentifyCli, FitsASimulatedBenchLogAndWritesAVehicleFileThatLoadsBack) {
  TemporaryDirectory scratch;
  // The shipped scenario, shortened to 8 s (the duty still takes two levels, 0.1 and 0.25).
  const std::string scenario = benchScenario("duration = 8.0");
  const auto scenario_path = scratch.write("bench.toml", scenario);
  const auto log = scratch.path() / "bench.csv";
  const CommandResult simulated = runCli(join({"simulate ", quoted(scenario_path), " -o ", quoted(log)}), scratch);
  ASSERT_EQ(simulated.exit_code, 0) << simulated.err;

  const auto damper_file = scratch.path() / "damper.toml";
  const auto fig3 = scratch.path() / "fig3.csv";
  const CommandResult result = runCli(join({"identify --data ", quoted(log), " -o ", quoted(damper_file), " --fit-csv ", quoted(fig3), " --json"}), scratch);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const nlohmann::json summary = nlohmann::json::parse(result.out);
  EXPECT_NE(result.err.find("k_nom"), std::string::npos) << result.err;  // the table on stderr

  const vehicle::VehicleParameters identified = io::loadVehicle(damper_file.string());
  EXPECT_EQ(identified.damper.k_nom, summary["estimates"]["k_nom"].get<double>());
  EXPECT_EQ(identified.damper.c_nom, summary["estimates"]["c_nom"].get<double>());
  EXPECT_EQ(identified.damper.beta1, summary["estimates"]["beta1"].get<double>());
  EXPECT_EQ(identified.damper.beta2, summary["estimates"]["beta2"].get<double>());
  EXPECT_EQ(identified.damper.tau, summary["estimates"]["tau"].get<double>());
  // force_max is identified (the 4 mm road clips the static force around every stroke's peak): 21 N.
  EXPECT_EQ(summary["force_limit"]["status"].get<std::string>(), "identified");
  EXPECT_EQ(identified.damper.force_max, summary["estimates"]["force_max"].get<double>());
  EXPECT_NEAR(identified.damper.force_max, 21.0, 0.03 * 21.0);
  EXPECT_EQ(identified.corner.k_s, 1396.80);  // [vehicle] copied from the prior
  for (const char* name : {"k_nom", "c_nom", "beta1", "beta2", "tau"}) {
    SCOPED_TRACE(name);
    EXPECT_TRUE(summary["identifiable"][name].get<bool>());
    EXPECT_TRUE(summary["standard_errors"][name].is_number());
    EXPECT_EQ(summary["ci95"][name].size(), 2u);
  }
  // The simulated damper is Table 2's: the dominant terms come back closely.
  EXPECT_NEAR(identified.damper.c_nom, 59.97, 0.05 * 59.97);
  EXPECT_NEAR(identified.damper.beta1, 35.8, 0.05 * 35.8);
  EXPECT_NEAR(identified.damper.tau, 0.020, 0.05 * 0.020);
  EXPECT_GT(summary["fit_percent"].get<double>(), 90.0);
  EXPECT_GT(summary["nrmse"].get<double>(), 0.0);
  // Comments carry the uncertainties.
  EXPECT_NE(readWhole(damper_file).find("95 % CI"), std::string::npos);

  const io::TimeSeries series = io::readTimeSeries(fig3.string());
  EXPECT_EQ(series.names, (std::vector<std::string>{"t", "F_measured", "F_model"}));
}

TEST(IdentifyCli, ForceNoiseHasItsOwnStreamAndLeavesTheOtherSensorsUnchanged) {
  TemporaryDirectory scratch;
  const std::string scenario = benchScenario("duration = 2.0");
  const auto noisy = scratch.write("noisy.toml", scenario);
  const auto clean = scratch.write("clean.toml", replaceLine(scenario, "force_noise = ", "force_noise = 0.0"));
  ASSERT_EQ(runCli(join({"simulate ", quoted(noisy), " -o ", quoted(scratch.path() / "noisy.csv")}), scratch).exit_code, 0);
  ASSERT_EQ(runCli(join({"simulate ", quoted(clean), " -o ", quoted(scratch.path() / "clean.csv")}), scratch).exit_code, 0);
  const io::TimeSeries a = io::readTimeSeries((scratch.path() / "noisy.csv").string());
  const io::TimeSeries b = io::readTimeSeries((scratch.path() / "clean.csv").string());
  EXPECT_EQ(a.column("z_def"), b.column("z_def"));
  EXPECT_EQ(a.column("zs_ddot"), b.column("zs_ddot"));
  EXPECT_EQ(a.column("F_ER_healthy"), b.column("F_ER_healthy"));
  double sum = 0.0;
  for (std::size_t k = 0; k < a.rows(); ++k) {
    const double e = a.column("F_ER")[k] - b.column("F_ER")[k];
    sum += e * e;
  }
  EXPECT_NEAR(std::sqrt(sum / static_cast<double>(a.rows())), 0.3, 0.03);
}

TEST(IdentifyCli, ConstantDutyReportsBeta2AsNotIdentifiableInTheFileAndTheJson) {
  TemporaryDirectory scratch;
  std::ostringstream csv;
  csv << "t,z_def,d_c,F_ER\n";
  for (int k = 0; k <= 3000; ++k) {  // a damper force of pure viscous and Coulomb parts, no lag to speak of
    const double t = k * 1e-3;
    const double z = 0.005 * std::sin(2.0 * 3.141592653589793 * 2.0 * t);
    const double v = 0.005 * 2.0 * 3.141592653589793 * 2.0 * std::cos(2.0 * 3.141592653589793 * 2.0 * t);
    const double f = 47.0 * z + 60.0 * v + 35.8 * 0.2 * (v > 0 ? 1.0 : -1.0) + 0.05 * std::sin(1234.5 * t);
    csv << t << "," << z << ",0.2," << f << "\n";
  }
  const auto log = scratch.write("constant.csv", csv.str());
  const auto damper_file = scratch.path() / "damper.toml";
  const CommandResult result = runCli(join({"identify --derivative-cutoff 50 --data ", quoted(log), " -o ", quoted(damper_file), " --json"}), scratch);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const nlohmann::json summary = nlohmann::json::parse(result.out);
  EXPECT_FALSE(summary["identifiable"]["beta2"].get<bool>());
  EXPECT_TRUE(summary["standard_errors"]["beta2"].is_null());
  EXPECT_EQ(summary["estimates"]["beta2"].get<double>(), 1.0);  // the prior's
  EXPECT_NE(readWhole(damper_file).find("NOT identifiable"), std::string::npos);
  EXPECT_NE(result.err.find("NOT identifiable"), std::string::npos);
}

TEST(IdentifyCli, BadLogsExitWith2AndNameTheColumnAndRow) {
  TemporaryDirectory scratch;
  std::string rows = "t,z_def,d_c,F_ER\n";
  for (int k = 0; k < 30; ++k) rows += std::to_string(k * 1e-3) + ",0.001,0.2,1.0\n";
  std::string with_nan = rows;
  with_nan.replace(with_nan.find("0.003000,0.001"), 14, "0.003000,nan");
  const CommandResult nan = runCli(join({"identify --data ", quoted(scratch.write("nan.csv", with_nan))}), scratch);
  EXPECT_EQ(nan.exit_code, 2);
  EXPECT_NE(nan.err.find("'z_def'"), std::string::npos) << nan.err;
  EXPECT_NE(nan.err.find("row 5"), std::string::npos) << nan.err;

  std::string percent = rows;
  percent.replace(percent.find("0.002000,0.001,0.2"), 18, "0.002000,0.001,20");
  const CommandResult pct = runCli(join({"identify --data ", quoted(scratch.write("percent.csv", percent))}), scratch);
  EXPECT_EQ(pct.exit_code, 2);
  EXPECT_NE(pct.err.find("'d_c'"), std::string::npos) << pct.err;
  EXPECT_NE(pct.err.find("row 4"), std::string::npos) << pct.err;
  EXPECT_NE(pct.err.find("percentage"), std::string::npos) << pct.err;

  const CommandResult missing = runCli(join({"identify --data ", quoted(scratch.write("missing.csv", "t,z_def,d_c\n0,0,0\n"))}), scratch);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("F_ER"), std::string::npos) << missing.err;

  std::string backwards = rows;
  backwards.replace(backwards.find("0.004000,"), 9, "0.001000,");
  const CommandResult time = runCli(join({"identify --data ", quoted(scratch.write("time.csv", backwards))}), scratch);
  EXPECT_EQ(time.exit_code, 2);
  EXPECT_NE(time.err.find("'t'"), std::string::npos) << time.err;
  EXPECT_NE(time.err.find("row 6"), std::string::npos) << time.err;

  const CommandResult loss = runCli(join({"identify --loss l1 --data ", quoted(scratch.write("ok.csv", rows))}), scratch);
  EXPECT_EQ(loss.exit_code, 2);

  // A force that is 0 throughout (and z_def that moves): nothing to identify, exit 2 with the reason, and
  // no vehicle file that would only repeat the prior.
  std::string zero = "t,z_def,d_c,F_ER\n";
  for (int k = 0; k < 400; ++k) {
    zero += std::to_string(k * 1e-3) + "," + std::to_string(0.004 * std::sin(2.0 * 3.141592653589793 * 6.0 * k * 1e-3)) +
            ",0.2,0\n";
  }
  const auto written = scratch.path() / "zero-damper.toml";
  const CommandResult constant =
      runCli(join({"identify --derivative-cutoff 50 --data ", quoted(scratch.write("zero.csv", zero)), " -o ", quoted(written)}), scratch);
  EXPECT_EQ(constant.exit_code, 2) << constant.err;
  EXPECT_NE(constant.err.find("nothing could be identified"), std::string::npos) << constant.err;
  EXPECT_NE(constant.err.find("the force is constant"), std::string::npos) << constant.err;
  EXPECT_FALSE(std::filesystem::exists(written));
}

}  // namespace
}  // namespace lpvfe::testing
