// `lpvfe report RUN`: the standard plots of a simulate run and of an estimate run.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>

#include "cli_test_support.h"
#include "report/png_check.h"

namespace lpvfe::testing {
namespace {

namespace fs = std::filesystem;

const std::string kScenario = sineStepScenarioToml({.duration = 1.0, .duty = 0.2, .t_start = 0.5, .alpha_end = 0.7, .metrics_from = 0.0, .estimators = {"lpv", "smo"}});

// A design with a coarse verification grid (fast under the sanitizers) and a run simulated with it.
class ReportCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scratch_ = new TemporaryDirectory;
    const auto config = scratch_->write("design.toml", "[road_model]\nkind = \"sine\"\nfrequency = 6.9\n[verification]\npoints = 51\n");
    const auto scenario = scratch_->write("run.toml", kScenario);
    gains_ = scratch_->path() / "gains.toml";
    run_ = scratch_->path() / "run.csv";
    design_ = new CommandResult(runCli("design --config '" + config.string() + "' -o '" + gains_.string() + "'", *scratch_));
    simulate_ = new CommandResult(
        runCli("simulate '" + scenario.string() + "' --gains '" + gains_.string() + "' -o '" + run_.string() + "'", *scratch_));
  }
  static void TearDownTestSuite() {
    delete design_;
    delete simulate_;
    delete scratch_;
  }
  static TemporaryDirectory* scratch_;
  static fs::path gains_, run_;
  static CommandResult* design_;
  static CommandResult* simulate_;
};
TemporaryDirectory* ReportCli::scratch_ = nullptr;
fs::path ReportCli::gains_, ReportCli::run_;
CommandResult* ReportCli::design_ = nullptr;
CommandResult* ReportCli::simulate_ = nullptr;

void expectFigures(const fs::path& out, const std::vector<std::string>& names) {
  for (const std::string& name : names) {
    const PngStats png = pngStats((out / (name + ".png")).string());
    ASSERT_TRUE(png.decoded) << name << ": " << png.error;
    EXPECT_TRUE(looksLikeAPlot(png)) << name;
    for (const char* ext : {".svg", ".csv", ".gp"}) EXPECT_TRUE(fs::is_regular_file(out / (name + ext))) << name << ext;
  }
  const std::string html = readWhole(out / "index.html");
  std::size_t images = 0;
  for (std::size_t at = html.find("<img src=\"data:image/png;base64,"); at != std::string::npos;
       at = html.find("<img src=\"data:image/png;base64,", at + 1)) {
    ++images;
  }
  EXPECT_EQ(images, names.size());
}

TEST_F(ReportCli, DrawsASimulateRun) {
  ASSERT_EQ(design_->exit_code, 0) << design_->err;
  ASSERT_EQ(simulate_->exit_code, 0) << simulate_->err;
  const fs::path out = scratch_->path() / "sim-report";
  const CommandResult result = runCli("report '" + run_.string() + "' --out '" + out.string() + "' --gains '" + gains_.string() + "' --json", *scratch_);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const nlohmann::json summary = nlohmann::json::parse(result.out);
  EXPECT_EQ(summary["figures"], nlohmann::json::array({"alpha", "forces", "outputs", "rho", "alarms"}));
  EXPECT_GT(summary["rho_eps"].get<double>(), 0.0);
  expectFigures(out, {"alpha", "forces", "outputs", "rho", "alarms"});
  // The alpha figure's data: the truth and both estimators.
  const std::string header = readWhole(out / "alpha.csv").substr(0, readWhole(out / "alpha.csv").find('\n'));
  EXPECT_EQ(header, "t,alpha,alpha_hat_lpv,alpha_hat_smo");
  // The frozen band is drawn at the gains file's rho_eps.
  const std::string script = readWhole(out / "rho.gp");
  EXPECT_NE(script.find("frozen band"), std::string::npos);
}

TEST_F(ReportCli, DrawsAnEstimateRunOfALogWithoutTheSimulationTruth) {
  ASSERT_EQ(simulate_->exit_code, 0) << simulate_->err;
  // A log as a user would have it: the measured columns only, then `estimate` on it.
  const auto est = scratch_->path() / "estimate.csv";
  const CommandResult estimate = runCli("estimate --gains '" + gains_.string() + "' --data '" + run_.string() +
                                            "' --estimators lpv -o '" + est.string() + "'", *scratch_);
  ASSERT_EQ(estimate.exit_code, 0) << estimate.err;
  const fs::path out = scratch_->path() / "est-report";
  const CommandResult result = runCli("report '" + est.string() + "' --out '" + out.string() + "' --json", *scratch_);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const nlohmann::json summary = nlohmann::json::parse(result.out);
  EXPECT_GT(summary["rho_eps"].get<double>(), 0.0) << "the band read off the run";
  std::vector<std::string> names;
  for (const auto& n : summary["figures"]) names.push_back(n.get<std::string>());
  EXPECT_EQ(names, (std::vector<std::string>{"alpha", "forces", "outputs", "rho", "alarms"}));
  expectFigures(out, names);
}

TEST_F(ReportCli, BadInputIsExitTwoAndWritesNothing) {
  ASSERT_EQ(simulate_->exit_code, 0) << simulate_->err;
  const auto other = scratch_->write("other.csv", "t,x\n0,1\n1,2\n");
  const fs::path out = scratch_->path() / "other-report";
  CommandResult result = runCli("report '" + other.string() + "' --out '" + out.string() + "'", *scratch_);
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("other.csv"), std::string::npos) << result.err;
  EXPECT_FALSE(fs::exists(out));
  const auto file = scratch_->write("a-file", "x");
  result = runCli("report '" + run_.string() + "' --out '" + (file / "r").string() + "'", *scratch_);
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_NE(result.err.find((file / "r").string()), std::string::npos) << result.err;
}

}  // namespace
}  // namespace lpvfe::testing
