// The workflow layer called directly (what the CLI and the Python bindings call): a simulated fault is
// recovered by the estimate workflow on the simulated log, the result structs say what the CLI prints for
// the same input, and a design passes its own verification.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>

#include "cli/cli_test_support.h"
#include "lpvfe/error.h"
#include "lpvfe/io/scenario_file.h"
#include "lpvfe/io/time_series.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/workflow/design/analyze.h"
#include "lpvfe/workflow/design/default_design.h"
#include "lpvfe/workflow/design/design.h"
#include "lpvfe/workflow/estimate.h"
#include "lpvfe/workflow/simulate.h"

namespace lpvfe::workflow {
namespace {

using lpvfe::testing::TemporaryDirectory;

// Built-in vehicles (soben-car) are found in the source tree, as the CLI finds them.
class SourceDataDirectory : public ::testing::Environment {
 public:
  void SetUp() override { io::setDataDirectory(LPVFE_SOURCE_DIR); }
};
::testing::Environment* const kSourceDataDirectory = ::testing::AddGlobalTestEnvironment(new SourceDataDirectory);

// The appendix-A scenario (a step of alpha from 1 to 0.85 at 25 s, sine road, duty steps) cut to 40 s,
// the LPV observer alone: long enough for the estimate to settle after the step, short under ASan.
sim::Scenario stepScenario() {
  sim::Scenario scenario = io::loadScenario(std::string(LPVFE_SOURCE_DIR) + "/scenarios/paper-appendix-a.toml");
  scenario.duration = 40.0;
  scenario.metrics_window = {5.0, 40.0};
  scenario.estimators = {"lpv"};
  return scenario;
}

// One default design for every test of the file (about 0.2 s in Release).
const io::GainsFile& stepGains() {
  static const io::GainsFile gains = defaultDesign(defaultDesignRequest(stepScenario()));
  return gains;
}

// The step scenario simulated into `output`, its LPV observer designed by default (stepGains).
SimulateResult simulateStep(const std::string& output, std::ostream& log) {
  SimulateOptions options;
  options.output = output;
  options.default_design = [](const DefaultDesignRequest&) { return stepGains(); };
  return simulate(stepScenario(), options, log);
}

TEST(SimulateWorkflow, RecoversTheSimulatedStepFault) {
  const TemporaryDirectory dir;
  const std::string output = (dir.path() / "run.csv").string();
  std::ostringstream log;
  const SimulateResult result = simulateStep(output, log);
  ASSERT_EQ(result.estimators.size(), 1u);
  EXPECT_EQ(result.estimators[0].label, "lpv");
  EXPECT_LT(result.estimators[0].metrics.rmse, 0.05);
  const std::vector<double>& alpha_hat = result.series.column("alpha_hat_lpv");
  EXPECT_NEAR(alpha_hat.back(), 0.85, 0.03);
  EXPECT_NE(log.str().find("simulate: designed the LPV observer with the defaults"), std::string::npos);
  // The file written is the series returned.
  EXPECT_EQ(io::readTimeSeries(output).column("alpha_hat_lpv").size(), alpha_hat.size());
}

TEST(EstimateWorkflow, OnTheSimulatedLogRecoversTheFaultAsTheSimulationDid) {
  const TemporaryDirectory dir;
  std::ostringstream log;
  EstimateOptions options;
  options.data = (dir.path() / "log.csv").string();
  const SimulateResult simulated = simulateStep(options.data, log);
  options.output = (dir.path() / "estimate.csv").string();
  const EstimateResult result = estimate(stepGains(), options, log);
  ASSERT_EQ(result.run.estimators.size(), 1u);
  const auto& lpv = result.run.estimators[0];
  ASSERT_TRUE(lpv.metrics.has_value());  // the log carries alpha
  EXPECT_NEAR(lpv.alpha_hat_end, 0.85, 0.03);
  EXPECT_EQ(result.run.report.rows, simulated.series.rows());
  // The same estimator on the same samples: the same estimate, sample for sample.
  EXPECT_EQ(io::readTimeSeries(options.output).column("alpha_hat_lpv"), simulated.series.column("alpha_hat_lpv"));
  EXPECT_EQ(lpv.alpha_hat_end, simulated.series.column("alpha_hat_lpv").back());
}

TEST(EstimateWorkflow, ItsSummaryIsWhatTheCliPrints) {
  const TemporaryDirectory dir;
  std::ostringstream log;
  EstimateOptions options;
  options.data = (dir.path() / "log.csv").string();
  simulateStep(options.data, log);
  const std::string gains_path = (dir.path() / "gains.toml").string();
  io::writeGainsFile(stepGains(), gains_path);

  options.output = (dir.path() / "workflow.csv").string();
  options.estimators = {"lpv", "smo"};
  const io::Json summary = summaryJson(estimate(io::readGainsFile(gains_path), options, log), options.data);

  const auto cli = lpvfe::testing::runCli("estimate --gains '" + gains_path + "' --data '" + options.data + "' -o '" +
                                              (dir.path() / "cli.csv").string() + "' --estimators lpv,smo --json",
                                          dir);
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  io::Json printed = io::Json::parse(cli.out);
  printed["output"] = options.output;  // the one difference asked for
  EXPECT_EQ(printed.dump(), io::Json::parse(io::toJsonLine(summary)).dump());
  EXPECT_EQ(lpvfe::testing::readWhole(dir.path() / "cli.csv"), lpvfe::testing::readWhole(options.output));
}

TEST(EstimateWorkflow, RefusesABadAlarmThresholdNamingTheOption) {
  EstimateOptions options;
  options.data = "unused.csv";
  options.alarm_threshold = 1.5;
  std::ostringstream log;
  try {
    const TemporaryDirectory dir;
    options.data = dir.write("log.csv", "t,z_def,zs_ddot,d_c\n0,0,0,0.2\n0.001,0,0,0.2\n").string();
    estimate(stepGains(), options, log);
    FAIL() << "no InputError";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("--alarm-threshold 1.5 must lie in"), std::string::npos) << error.what();
  }
}

TEST(DesignWorkflow, TheDefaultDesignPassesItsVerificationAndAnalysis) {
  const TemporaryDirectory dir;
  DesignOptions options;
  options.output = (dir.path() / "gains.toml").string();
  std::ostringstream log;
  const DesignResult result = design(options, log);
  ASSERT_TRUE(result.ok()) << log.str();
  EXPECT_EQ(result.report.failures_in_scope, 0);
  EXPECT_GT(result.report.points.size(), 100u);
  EXPECT_GT(result.design.gamma_inf, 0.0);
  EXPECT_NEAR(result.gains.gamma_inf, result.design.gamma_inf, 1e-12 * result.design.gamma_inf);
  const io::Json summary = summaryJson(result, options.output);
  EXPECT_EQ(summary["verification"]["failures_in_scope"], 0);
  EXPECT_EQ(summary["gains"], options.output);

  // The file written reads back, and its gains pass the independent analysis.
  const io::GainsFile gains = io::readGainsFile(options.output);
  AnalyzeOptions analyze_options{(dir.path() / "analysis").string(), 51};
  const AnalyzeResult analysis = analyze(gains, analyze_options);
  EXPECT_TRUE(analysis.guaranteeHolds());
  EXPECT_GE(analysis.report.points.size(), 51u);  // the grid, and the band edges
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "analysis" / "sigma_noise.csv"));

  // The certified bounds travel in the file, bit for bit, and analyze checks against them: with the H-inf
  // bound set to half the worst frozen norm it finds failures (the synthesis level gamma_inf alone, 50x
  // looser, would pass); without certified bounds (a file from before they were stored) it holds.
  ASSERT_TRUE(result.design.certified.ok());
  EXPECT_EQ(gains.certified_h2, result.design.certified.h2);
  EXPECT_EQ(gains.certified_hinf, result.design.certified.hinf);
  const io::Json analysis_summary = summaryJson(analysis, gains, options.output, analyze_options);
  EXPECT_EQ(analysis_summary["certified_hinf"].get<double>(), gains.certified_hinf);
  // The rate-bounded bound (rho of one sign, at the damper's own rate 2 force_max / tau), from the file alone.
  const io::Json& rate_bounded = analysis_summary["rate_bounded_hinf"];
  ASSERT_TRUE(rate_bounded.is_object()) << analysis_summary.dump();
  EXPECT_DOUBLE_EQ(rate_bounded["rate_bound"].get<double>(), 2.0 * gains.vehicle.damper.force_max / gains.vehicle.damper.tau);
  EXPECT_GE(rate_bounded["bound"].get<double>(), rate_bounded["worst_frozen"].get<double>());
  EXPECT_LE(rate_bounded["ratio"].get<double>(), 3.0);
  EXPECT_LT(rate_bounded["bound"].get<double>(), gains.certified_hinf);
  AnalyzeOptions bad_rate = analyze_options;
  bad_rate.rate_bound = -1.0;
  EXPECT_THROW(checkAnalyzeOptions(bad_rate), InputError);
  io::GainsFile tightened = gains;
  tightened.certified_hinf = 0.5 * analysis.report.worst_hinf_in_scope;
  ASSERT_GT(tightened.gamma_inf, analysis.report.worst_hinf_in_scope);
  EXPECT_FALSE(analyze(tightened, analyze_options).guaranteeHolds());
  io::GainsFile uncertified = gains;
  uncertified.certified_h2 = uncertified.certified_hinf = std::numeric_limits<double>::infinity();
  const AnalyzeResult against_synthesis = analyze(uncertified, analyze_options);
  EXPECT_TRUE(against_synthesis.guaranteeHolds());
  EXPECT_TRUE(summaryJson(against_synthesis, uncertified, options.output, analyze_options)["certified_hinf"].is_null());
}

// Remark 5.1's front from a gains file alone: the synthesis bounds trade along it (trace(N) falls and
// gamma_inf rises with theta), every design's frozen norms stay below its certified bounds, and the front is
// written whole. For this design the frozen norms hardly move (docs/synthesis.md, "Objectives").
TEST(DesignWorkflow, AnalyzeSolvesTheParetoFrontWithEachDesignsFrozenNorms) {
  const TemporaryDirectory dir;
  DesignOptions options;
  options.output = (dir.path() / "gains.toml").string();
  std::ostringstream log;
  ASSERT_TRUE(design(options, log).ok()) << log.str();
  const io::GainsFile gains = io::readGainsFile(options.output);
  AnalyzeOptions analyze_options{(dir.path() / "analysis").string(), 21};
  analyze_options.pareto_points = 4;
  analyze_options.pareto_verification_points = 41;
  const AnalyzeResult analysis = analyze(gains, analyze_options);
  ASSERT_EQ(analysis.pareto.size(), 4u);
  for (std::size_t i = 0; i < analysis.pareto.size(); ++i) {
    const ParetoFrontPoint& p = analysis.pareto[i];
    ASSERT_TRUE(p.ok) << p.status;
    EXPECT_EQ(p.failures_in_scope, 0) << p.theta;
    // Each frozen norm below the tighter bound (a certification that fails leaves the synthesis's: +inf).
    EXPECT_LE(p.worst_frozen_h2, std::min(p.certified_h2, std::sqrt(p.trace_n)) * (1.0 + 1e-6)) << p.theta;
    EXPECT_LE(p.worst_frozen_hinf, std::min(p.certified_hinf, p.gamma_inf) * (1.0 + 1e-6)) << p.theta;
    if (i > 0) {
      EXPECT_LT(p.trace_n, analysis.pareto[i - 1].trace_n);
      EXPECT_GT(p.gamma_inf, analysis.pareto[i - 1].gamma_inf);
    }
  }
  const io::TimeSeries csv = io::readTimeSeriesCsv((dir.path() / "analysis" / "pareto.csv").string());
  ASSERT_EQ(csv.rows(), 4u);
  EXPECT_DOUBLE_EQ(csv.column("trace_n")[2], analysis.pareto[2].trace_n);
  const io::Json summary = summaryJson(analysis, gains, options.output, analyze_options);
  ASSERT_EQ(summary["pareto"].size(), 4u);
  EXPECT_DOUBLE_EQ(summary["pareto"][3]["worst_frozen_hinf"].get<double>(), analysis.pareto[3].worst_frozen_hinf);
  // Settings the synthesis refuses (an edited file's damping ratio of 1) give points without a design, each
  // saying why, not an internal error.
  io::GainsFile edited = gains;
  edited.min_damping_ratio = 1.0;
  AnalyzeOptions two_points = analyze_options;
  two_points.pareto_points = 2;
  for (const ParetoFrontPoint& p : analyze(edited, two_points).pareto) {
    EXPECT_FALSE(p.ok);
    EXPECT_NE(p.status.find("min_damping_ratio"), std::string::npos) << p.status;
  }
  AnalyzeOptions one_point = analyze_options;
  one_point.pareto_points = 1;
  EXPECT_THROW(checkAnalyzeOptions(one_point), InputError);
  analyze_options.pareto_points = 0;
  EXPECT_TRUE(summaryJson(analyze(gains, analyze_options), gains, options.output, analyze_options)["pareto"].is_null());
}

TEST(DesignWorkflow, ContradictingSettingsAreBadInputNamingFileAndKey) {
  const TemporaryDirectory dir;
  DesignOptions options;
  options.config = dir.write("design.toml", "[synthesis]\nrho_max = 10.0\nrho_eps = 12.0\n").string();
  std::ostringstream log;
  try {
    design(options, log);
    FAIL() << "no InputError";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find(options.config + ": key 'synthesis.rho_eps'"), std::string::npos) << message;
  }
}

// One set of defaults (io/design_choices.h): the built-in design config maps to the synthesis settings'
// own defaults, field by field, and both are io::kDesignDefaults.
TEST(DesignWorkflow, TheBuiltInConfigGivesTheDefaultSynthesisSettings) {
  const lpv::SynthesisSettings from_config = synthesisSettings(io::DesignConfig{});
  const lpv::SynthesisSettings built_in;
  const io::DesignDefaults& d = io::kDesignDefaults;
  for (const lpv::SynthesisSettings* s : {&from_config, &built_in}) {
    EXPECT_EQ(s->scheduling, d.scheduling);
    EXPECT_EQ(s->objective, d.objective);
    EXPECT_EQ(s->rho_max, d.rho_max);
    EXPECT_EQ(s->rho_eps, d.rho_eps);
    EXPECT_EQ(s->decay_rate, d.decay_rate);
    EXPECT_EQ(s->max_pole_magnitude, d.max_pole_magnitude);
    EXPECT_EQ(s->gamma_inf, d.gamma_inf);
    EXPECT_EQ(s->gamma_inf_factor, d.gamma_inf_factor);
    EXPECT_EQ(s->theta, d.theta);
    EXPECT_EQ(s->solver.margin, d.margin);
    EXPECT_EQ(s->pole_disk_center, d.pole_disk_center);
    EXPECT_EQ(s->min_damping_ratio, d.min_damping_ratio);
    EXPECT_EQ(s->performance_output, d.performance_output);
    EXPECT_EQ(s->force_reference, 0.0);  // not a design-config key: the scaling follows rho_max
  }
  EXPECT_EQ(lpv::kDefaultVerificationPoints, d.verification_points);
  EXPECT_EQ(AnalyzeOptions{}.points, d.verification_points);
}

}  // namespace
}  // namespace lpvfe::workflow
