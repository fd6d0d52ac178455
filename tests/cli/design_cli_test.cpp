// `lpvfe design` and `lpvfe analyze` from a user's shell: the gains file, the JSON summaries, the paper's
// vertex design reported honestly, and bad input.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <utility>
#include <vector>

#include "cli_test_support.h"
#include "lpvfe/io/gains_file.h"
#include "lpvfe/io/time_series.h"

namespace lpvfe::testing {
namespace {

TEST(DesignCli, DesignWritesAVerifiedGainsFileThatAnalyzeAccepts) {
  TemporaryDirectory scratch;
  const auto gains = scratch.path() / "gains.toml";
  const CommandResult design = runCli("design -o '" + gains.string() + "' --json", scratch);
  ASSERT_EQ(design.exit_code, 0) << design.err;
  const auto summary = nlohmann::json::parse(design.out);
  EXPECT_EQ(summary["scheduling"], "banded");
  EXPECT_EQ(summary["verification"]["failures_in_scope"], 0);
  EXPECT_GE(summary["verification"]["points"], 1001);
  EXPECT_LE(summary["verification"]["worst_hinf_in_scope"].get<double>(), summary["gamma_inf"].get<double>());
  const io::GainsFile file = io::readGainsFile(gains.string());
  EXPECT_DOUBLE_EQ(file.trace_n, summary["trace_n"].get<double>());

  const auto out = scratch.path() / "analysis";
  const CommandResult analyze = runCli("analyze '" + gains.string() + "' --out '" + out.string() + "' --json", scratch);
  ASSERT_EQ(analyze.exit_code, 0) << analyze.err;
  const auto report = nlohmann::json::parse(analyze.out);
  EXPECT_TRUE(report["verification"]["guarantee_holds"].get<bool>());
  // Fig 6 data: rho = 0 is inside the frozen band: reported, not plotted.
  bool saw_frozen_zero = false;
  for (const auto& curve : report["figure_6"]) {
    if (curve["rho"].get<double>() == 0.0) saw_frozen_zero = curve["status"] == "frozen";
  }
  EXPECT_TRUE(saw_frozen_zero);
  const io::TimeSeries sigma = io::readTimeSeries((out / "sigma_road_error.csv").string());
  EXPECT_EQ(sigma.names.size(), 5u);  // omega and four frozen rho values
  const io::TimeSeries verification = io::readTimeSeries((out / "verification.csv").string());
  EXPECT_GE(verification.rows(), 1001u);
}

TEST(DesignCli, PaperVertexDesignIsWrittenAndAnalyzeReportsTheUnobservableMode) {
  TemporaryDirectory scratch;
  const auto config = scratch.write("paper.toml", "[synthesis]\nscheduling = \"paper-vertex\"\n");
  const auto gains = scratch.path() / "paper-gains.toml";
  const CommandResult design = runCli("design --config '" + config.string() + "' -o '" + gains.string() + "'", scratch);
  ASSERT_EQ(design.exit_code, 0) << design.err;
  const CommandResult analyze = runCli("analyze '" + gains.string() + "' --out '" + (scratch.path() / "a").string() + "' --json", scratch);
  ASSERT_EQ(analyze.exit_code, 0) << analyze.err;  // no failure where it claims a guarantee (the vertices)
  const auto report = nlohmann::json::parse(analyze.out);
  EXPECT_GT(report["verification"]["failures_out_of_scope"].get<int>(), 0);
  EXPECT_NE(analyze.err.find("alpha unobservable"), std::string::npos) << analyze.err;
  for (const auto& curve : report["figure_7"]) {
    if (curve["rho"].get<double>() == 0.0) {
      EXPECT_EQ(curve["status"], "unobservable");
    }
  }
}

TEST(DesignCli, BadInputIsExitCodeTwoWithTheKeyNamed) {
  TemporaryDirectory scratch;
  const auto config = scratch.write("bad.toml", "[synthesis]\ndecay_rate = -1.0\n");
  const CommandResult bad_value = runCli("design --config '" + config.string() + "' -o '" + (scratch.path() / "g.toml").string() + "'", scratch);
  EXPECT_EQ(bad_value.exit_code, 2);
  EXPECT_NE(bad_value.err.find("synthesis.decay_rate"), std::string::npos) << bad_value.err;
  EXPECT_FALSE(std::filesystem::exists(scratch.path() / "g.toml"));
  const auto typo = scratch.write("typo.toml", "[synthesis]\ndecay = 2.0\n");
  const CommandResult unknown = runCli("design --config '" + typo.string() + "'", scratch);
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("decay"), std::string::npos) << unknown.err;
  const auto not_gains = scratch.write("x.toml", "a = 1\n");
  const CommandResult analyze = runCli("analyze '" + not_gains.string() + "'", scratch);
  EXPECT_EQ(analyze.exit_code, 2);
  EXPECT_NE(analyze.err.find("x.toml"), std::string::npos) << analyze.err;
}

// Remark 5.2 from the shell: the config key reaches the synthesis, the summary and the gains file, and
// analyze (which rebuilds the design from the file alone) confirms the guarantee.
TEST(DesignCli, AnAllStatesDesignSaysSoAndAnalyzeAcceptsIt) {
  TemporaryDirectory scratch;
  const auto config = scratch.write("all.toml", "[synthesis]\nperformance_output = \"all-states\"\n[verification]\npoints = 51\n");
  const auto gains = scratch.path() / "g.toml";
  const CommandResult design = runCli("design --config '" + config.string() + "' -o '" + gains.string() + "' --json", scratch);
  ASSERT_EQ(design.exit_code, 0) << design.err;
  const auto summary = nlohmann::json::parse(design.out);
  EXPECT_EQ(summary["performance_output"], "all-states");
  EXPECT_GT(summary["gamma_inf_minimum"].get<double>(), 0.0);
  EXPECT_GT(summary["gamma_inf"].get<double>(), summary["gamma_inf_minimum"].get<double>());
  EXPECT_EQ(io::readGainsFile(gains.string()).performance_output, io::PerformanceOutput::kAllStates);
  const CommandResult analyze = runCli("analyze '" + gains.string() + "' --points 51 --out '" + (scratch.path() / "a").string() + "' --json", scratch);
  ASSERT_EQ(analyze.exit_code, 0) << analyze.err;
  EXPECT_TRUE(nlohmann::json::parse(analyze.out)["verification"]["guarantee_holds"].get<bool>());
  const auto bad = scratch.write("bad.toml", "[synthesis]\nperformance_output = \"everything\"\n");
  const CommandResult refused = runCli("design --config '" + bad.string() + "' -o '" + (scratch.path() / "b.toml").string() + "'", scratch);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("synthesis.performance_output"), std::string::npos) << refused.err;
}

TEST(DesignCli, ExportSdpWritesEverySolveInBothForms) {
  TemporaryDirectory scratch;
  const auto config = scratch.write("quick.toml", "[verification]\npoints = 51\n");
  const auto stem = scratch.path() / "sdp.dat-s";
  const CommandResult design = runCli("design --config '" + config.string() + "' -o '" + (scratch.path() / "g.toml").string() +
                                          "' --json --export-sdp '" + stem.string() + "'", scratch);
  ASSERT_EQ(design.exit_code, 0) << design.err;
  const auto summary = nlohmann::json::parse(design.out);
  ASSERT_EQ(summary["sdp_files"].size(), 2u * summary["solves"].get<std::size_t>());
  EXPECT_TRUE(summary["gamma_inf_automatic"].get<bool>());
  EXPECT_LE(summary["trace_n"].get<double>(), 2.0 * summary["trace_n_minimum"].get<double>());
  for (const auto& file : summary["sdp_files"]) {
    const std::string text = readWhole(file.get<std::string>());
    EXPECT_EQ(text.rfind("\"lpvfe lmi problem in SDPA sparse format", 0), 0u) << file;
  }
  EXPECT_TRUE(std::filesystem::exists(scratch.path() / "sdp-1-h2-only.dat-s"));
  EXPECT_TRUE(std::filesystem::exists(scratch.path() / "sdp-1-h2-only.original.dat-s"));
}

TEST(DesignCli, ContradictorySettingsAreExitCodeTwoWithFileAndKey) {
  TemporaryDirectory scratch;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"[synthesis]\ndecay_rate = 20.0\nmax_pole_magnitude = 10.0\n", "synthesis.decay_rate"},
      {"[synthesis]\nrho_max = 10.0\nrho_eps = 12.0\n", "synthesis.rho_eps"},
      {"[synthesis]\nrho_eps = 1e-9\n", "synthesis.rho_eps"},
      {"[synthesis]\nmin_damping_ratio = 1.0\n", "synthesis.min_damping_ratio"},
      // The pole disk |lambda + 5| <= 10 lies right of Re = -20: no eigenvalue can decay at rate 20.
      {"[synthesis]\ndecay_rate = 20.0\npole_disk_center = 5.0\nmax_pole_magnitude = 10.0\n", "synthesis.pole_disk_center"},
      {"[synthesis]\nobjective = \"weighted-sum\"\ngamma_inf = 3.0\n", "synthesis.gamma_inf"},
  };
  int index = 0;
  for (const auto& [text, key] : cases) {
    const auto config = scratch.write("bad" + std::to_string(index++) + ".toml", text);
    const CommandResult r = runCli("design --config '" + config.string() + "' -o '" + (scratch.path() / "g.toml").string() + "'", scratch);
    EXPECT_EQ(r.exit_code, 2) << text << r.err;
    EXPECT_NE(r.err.find(config.filename().string()), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(key), std::string::npos) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(scratch.path() / "g.toml"));
}

TEST(DesignCli, InfeasibleConstraintsSayWhatFailed) {
  TemporaryDirectory scratch;
  const auto config = scratch.write("fast.toml", "[synthesis]\ndecay_rate = 1400.0\n");
  const CommandResult r = runCli("design --config '" + config.string() + "' -o '" + (scratch.path() / "g.toml").string() + "'", scratch);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("decay_rate 1400 1/s with max_pole_magnitude 1500 rad/s cannot be met"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace lpvfe::testing
