// `lpvfe stress --traces` (workflow::StressCampaignOptions::traces): each case's run is written as
// OUT/traces/<case>.csv, and it is the run the table's metrics came from: the rmse recomputed from the written trace
// over the case's metrics window is the table's, to rounding, for every estimator.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "cli/cli_test_support.h"
#include "lpvfe/io/time_series.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/workflow/design/stress_campaign.h"

namespace lpvfe::workflow {
namespace {

namespace fs = std::filesystem;
using lpvfe::testing::TemporaryDirectory;

// One short fault-free case of the shipped stress drives cut to 5 s, metrics over [2, 5] s.
std::string shortCampaign(const TemporaryDirectory& dir) {
  const std::string drives = std::string(LPVFE_SOURCE_DIR) + "/scenarios/stress/";
  std::ostringstream text;
  text << "calibration = \"" << drives << "calibration-drive.toml\"\n"
       << "estimators = [\"lpv\", \"smo\"]\n"
       << "[[case]]\nname = \"short-fault-free\"\nscenario = \"" << drives << "fault-free.toml\"\n"
       << "set.duration = 5.0\nset.metrics = { window = [2.0, 5.0] }\n";
  return dir.write("short.toml", text.str()).string();
}

double rmseFromTrace(const io::TimeSeries& run, const std::string& estimator, double from, double to) {
  const std::vector<double>& t = run.column("t");
  const std::vector<double>& alpha = run.column("alpha");
  const std::vector<double>& estimate = run.column("alpha_hat_" + estimator);
  double squares = 0.0;
  std::size_t count = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] < from || t[k] > to) continue;
    squares += (estimate[k] - alpha[k]) * (estimate[k] - alpha[k]);
    ++count;
  }
  return std::sqrt(squares / static_cast<double>(count));
}

TEST(StressTraces, EachCaseRunIsWrittenAndGivesTheTablesMetrics) {
  io::setDataDirectory(LPVFE_SOURCE_DIR);
  TemporaryDirectory dir;
  StressCampaignOptions options;
  options.campaign = shortCampaign(dir);
  options.out = (dir.path() / "out").string();
  options.traces = true;
  std::ostringstream log;
  const StressCampaignResult result = runStressCampaign(options, log);
  ASSERT_EQ(result.results.size(), 1u);
  ASSERT_TRUE(result.results[0].error.empty()) << result.results[0].error;

  const fs::path trace = fs::path(options.out) / "traces" / "short-fault-free.csv";
  ASSERT_TRUE(fs::is_regular_file(trace)) << log.str();
  const io::TimeSeries run = io::readTimeSeriesCsv(trace.string());
  EXPECT_EQ(run.rows(), 5001u);  // 5 s at 1 kHz, both ends
  ASSERT_EQ(result.results[0].outcomes.size(), 2u);
  for (const stress::EstimatorOutcome& o : result.results[0].outcomes) {
    EXPECT_NEAR(rmseFromTrace(run, o.estimator, 2.0, 5.0), o.metrics.rmse, 1e-12 * o.metrics.rmse) << o.estimator;
  }

  // Without the option only the table is written.
  options.traces = false;
  options.out = (dir.path() / "plain").string();
  runStressCampaign(options, log);
  EXPECT_TRUE(fs::is_regular_file(fs::path(options.out) / "stress.csv"));
  EXPECT_FALSE(fs::exists(fs::path(options.out) / "traces"));
}

}  // namespace
}  // namespace lpvfe::workflow
