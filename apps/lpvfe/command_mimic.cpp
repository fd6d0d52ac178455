// lpvfe mimic --dc-bar X|--dc-bar-file F --alpha X|--alpha-file F --data LOG [-o OUT.csv] [--vehicle F]
// [--json]: the bench duty cycle d_c(t) that makes a healthy ER damper deliver alpha * F_ER(d_c_bar), eq (19)
// (ident/fault_mimic.h), and a report of every sample where that force cannot be produced.
#include <iostream>

#include "commands.h"
#include "lpvfe/workflow/mimic.h"

namespace lpvfe::cli {
namespace {

struct MimicCommandOptions {
  workflow::MimicOptions run;
  bool json = false;
};

int runMimic(const MimicCommandOptions& options) {
  const workflow::MimicResult result = workflow::mimic(options.run, std::cerr);
  if (options.json) std::cout << io::toJsonLine(workflow::summaryJson(result, options.run.data)) << "\n";
  return 0;
}

}  // namespace

void registerMimic(CLI::App& app) {
  static MimicCommandOptions options;
  auto* sub = app.add_subcommand("mimic", "Duty cycle that mimics a damper fault on the bench (eq 19)");
  sub->add_option("--dc-bar", options.run.dc_bar, "nominal duty cycle d_c_bar, a fraction in [0, 1]");
  sub->add_option("--dc-bar-file", options.run.dc_bar_file, "nominal duty cycle as a CSV with t, d_c (held)");
  sub->add_option("--alpha", options.run.alpha, "desired loss of effectiveness alpha in [0, 1]");
  sub->add_option("--alpha-file", options.run.alpha_file, "desired alpha(t) as a CSV with t, alpha (interpolated)");
  sub->add_option("--data", options.run.data, "log with t, z_def (and optionally z_def_dot), .csv or .mat")->required();
  sub->add_option("-o,--output", options.run.output, "output CSV or MAT (default out/<log>-mimic.csv)");
  sub->add_option("--vehicle", options.run.vehicle, "vehicle file or built-in name giving the damper (default soben-car)");
  sub->add_flag("--causal", options.run.causal, "derive z_def_dot with the causal (real-time) filter, not zero-phase");
  sub->add_flag("--json", options.json, "print a one-line JSON summary on stdout");
  addCommand(sub, [] { return guarded("mimic", &options.json, [] { return runMimic(options); }); });
}

}  // namespace lpvfe::cli
