// lpvfe analyze GAINS [--out DIR] [--points N] [--rate-bound N/S] [--pareto N] [--json]: verifies a gains file on its own, prints the
// verification as a table and writes the CSV data behind the paper's Figs 6 and 7 (workflow/design/analyze.h).
#include <iostream>

#include "commands.h"
#include "lpvfe/workflow/design/analyze.h"
#include "lpvfe/workflow/gains_loading.h"

namespace lpvfe::cli {
namespace {

struct AnalyzeCommandOptions {
  std::string gains;
  workflow::AnalyzeOptions run;
  bool allow_edited_gains = false;
  bool json = false;
};

int runAnalyze(const AnalyzeCommandOptions& options) {
  workflow::checkAnalyzeOptions(options.run);
  const io::GainsFile gains = workflow::loadGains(options.gains, options.allow_edited_gains, "analyze", std::cerr);
  const workflow::AnalyzeResult result = workflow::analyze(gains, options.run);
  workflow::printAnalysis(result, gains, options.gains, options.run, options.json ? std::cerr : std::cout);
  if (options.json) std::cout << workflow::summaryJson(result, gains, options.gains, options.run).dump() << "\n";
  return result.guaranteeHolds() ? 0 : 1;
}

}  // namespace

void registerAnalyze(CLI::App& app) {
  static AnalyzeCommandOptions options;
  auto* sub = app.add_subcommand("analyze", "Verify a gains file on a dense rho grid and write the data of Figs 6-7");
  sub->add_option("GAINS", options.gains, "gains file written by lpvfe design")->required();
  sub->add_option("--out", options.run.out, "directory for the CSV data")->capture_default_str();
  sub->add_option("--points", options.run.points, "number of frozen rho values to check")->capture_default_str();
  sub->add_option("--rate-bound", options.run.rate_bound,
                  "N/s: bound on |d rho/dt| for the rate-bounded H-inf bound (banded designs); 0: the damper's own, 2 force_max / tau")
      ->capture_default_str();
  sub->add_option("--pareto", options.run.pareto_points,
                  "also solve the weighted-sum Pareto front at this many theta values and write OUT/pareto.csv (0: none)")
      ->capture_default_str();
  addAllowEditedGainsFlag(sub, options.allow_edited_gains);
  sub->add_flag("--json", options.json, "print a one-line JSON summary on stdout (the table goes to stderr)");
  addCommand(sub, [] { return guarded("analyze", &options.json, [] { return runAnalyze(options); }); });
}

}  // namespace lpvfe::cli
