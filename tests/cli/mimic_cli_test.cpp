// `lpvfe mimic`: writes the duty cycle that mimics a fault, with feasibility and force_error per sample, and a
// summary on stderr and in --json; bad options exit 2.
#include <gtest/gtest.h>

#include <initializer_list>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/cli_test_support.h"
#include "lpvfe/io/time_series.h"

namespace lpvfe::testing {
namespace {

// Joins the pieces by appending (GCC 12 reports a false -Wrestrict on "literal" + std::string temporaries).
std::string join(std::initializer_list<std::string> pieces) {
  std::string text;
  for (const std::string& piece : pieces) text += piece;
  return text;
}

std::string quoted(const std::filesystem::path& path) { return join({"'", path.string(), "'"}); }

std::filesystem::path writeLog(const TemporaryDirectory& scratch) {
  std::ostringstream csv;
  csv.precision(17);
  csv << "t,z_def,z_def_dot\n";
  const double w = 2.0 * 3.141592653589793 * 6.0;
  for (int k = 0; k <= 1000; ++k) {
    const double t = k * 1e-3;
    csv << t << "," << 0.008 * std::sin(w * t) << "," << 0.008 * w * std::cos(w * t) << "\n";
  }
  return scratch.write("log.csv", csv.str());
}

TEST(MimicCli, WritesTheDutyFeasibilityAndForceErrorAndSummarises) {
  TemporaryDirectory scratch;
  const auto log = writeLog(scratch);
  const auto out = scratch.path() / "mimic.csv";
  const CommandResult result =
      runCli(join({"mimic --dc-bar 0.3 --alpha 0.6 --data ", quoted(log), " -o ", quoted(out), " --json"}), scratch);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const nlohmann::json summary = nlohmann::json::parse(result.out);
  const io::TimeSeries series = io::readTimeSeries(out.string());
  for (const char* name : {"t", "d_c_bar", "alpha_desired", "d_c", "feasible", "force_error"}) {
    EXPECT_TRUE(series.has(name)) << name;
  }
  std::size_t infeasible = 0;
  const auto& feasible = series.column("feasible");
  const auto& error = series.column("force_error");
  for (std::size_t k = 0; k < series.rows(); ++k) {
    if (feasible[k] == 0.0) {
      ++infeasible;
      EXPECT_GT(std::abs(error[k]), 0.0);
    } else {
      EXPECT_LT(std::abs(error[k]), 1e-9);
    }
    EXPECT_GE(series.column("d_c")[k], 0.0);
    EXPECT_LE(series.column("d_c")[k], 1.0);
  }
  EXPECT_GT(infeasible, 0u);  // the fast part of each 6 Hz stroke cannot be softened to 60 %
  EXPECT_EQ(summary["infeasible"].get<std::size_t>(), infeasible);
  EXPECT_EQ(summary["samples"].get<std::size_t>(), series.rows());
  EXPECT_GT(summary["wrong_sign"].get<std::size_t>(), 0u);
  EXPECT_NE(result.err.find("infeasible"), std::string::npos) << result.err;
}

TEST(MimicCli, BadOptionsExitWith2) {
  TemporaryDirectory scratch;
  const auto log = writeLog(scratch);
  const CommandResult percent = runCli(join({"mimic --dc-bar 30 --alpha 0.5 --data ", quoted(log)}), scratch);
  EXPECT_EQ(percent.exit_code, 2);
  EXPECT_NE(percent.err.find("--dc-bar"), std::string::npos) << percent.err;
  const CommandResult no_alpha = runCli(join({"mimic --dc-bar 0.3 --data ", quoted(log)}), scratch);
  EXPECT_EQ(no_alpha.exit_code, 2);
  EXPECT_NE(no_alpha.err.find("--alpha"), std::string::npos) << no_alpha.err;
  const CommandResult no_column =
      runCli(join({"mimic --dc-bar 0.3 --alpha 0.5 --data ", quoted(scratch.write("bad.csv", "t,x\n0,1\n"))}), scratch);
  EXPECT_EQ(no_column.exit_code, 2);
  EXPECT_NE(no_column.err.find("z_def"), std::string::npos) << no_column.err;
}

}  // namespace
}  // namespace lpvfe::testing
