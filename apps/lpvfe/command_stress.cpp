// lpvfe stress [CAMPAIGN.toml] [--out DIR] [--quick] [--only A,B] [--no-calibrate] [--check] [--traces] [--json]: runs a
// stress campaign (io/stress_campaign_file.h; default scenarios/stress/stress.toml), each case as
// "calibrate on a healthy drive of that plant, design, estimate" (stress/stress_case.h), writes
// DIR/stress.csv (one row per case and estimator) and checks the targets (stress/stress_targets.h).
// --check: exit 1 when a target is missed.
#include <iostream>

#include "commands.h"
#include "lpvfe/workflow/design/stress_campaign.h"

namespace lpvfe::cli {
namespace {

struct StressCommandOptions {
  workflow::StressCampaignOptions run;
  std::string only;
  bool check = false;
  bool json = false;
};

int runStress(const StressCommandOptions& options) {
  workflow::StressCampaignOptions run = options.run;
  run.only = commaSeparated(options.only);
  const workflow::StressCampaignResult result = workflow::runStressCampaign(run, std::cerr);
  if (options.json) std::cout << io::toJsonLine(workflow::summaryJson(result)) << "\n";
  return options.check && !result.targets.met() ? 1 : 0;
}

}  // namespace

void registerStress(CLI::App& app) {
  static StressCommandOptions options;
  auto* sub = app.add_subcommand("stress", "Run the stress campaign: calibrate, design and estimate on plants that differ from the model");
  sub->add_option("CAMPAIGN", options.run.campaign, "stress campaign file (default scenarios/stress/stress.toml)");
  sub->add_option("--out", options.run.out, "output directory for stress.csv")->capture_default_str();
  sub->add_option("--only", options.only, "comma-separated case names to run");
  sub->add_flag("--quick", options.run.quick, "only the cases marked quick = true (the test suite's subset)");
  sub->add_flag("--no-calibrate", options.run.no_calibrate, "design for the vehicle file's damper (what an uncalibrated user gets)");
  sub->add_flag("--check", options.check, "exit 1 if a target is missed");
  sub->add_option("--decay-rate", options.run.decay_rate,
                  "every design's guaranteed decay rate beta, 1/s, replacing the campaign's (what the guarantee costs)");
  sub->add_flag("--traces", options.run.traces, "also write each case's run with every estimator's columns as OUT/traces/<case>.csv");
  sub->add_flag("--json", options.json, "print a one-line JSON summary on stdout");
  addCommand(sub, [] { return guarded("stress", &options.json, [] { return runStress(options); }); });
}

}  // namespace lpvfe::cli
