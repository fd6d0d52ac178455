// lpvfe identify --data LOG [-o DAMPER.toml] [--prior VEHICLE.toml] [--fit-csv FIG3.csv] [--json]: fits the
// ER damper model (eqs 12-16) to a logged force (ident/damper_identification.h) and writes a vehicle file
// whose [damper] holds the identified values (force_max included: a limit value or "none", see
// ident/damper_identification.h), which `lpvfe design --vehicle` and scenarios accept.
#include <iostream>

#include "commands.h"
#include "lpvfe/workflow/identify.h"

namespace lpvfe::cli {
namespace {

struct IdentifyCommandOptions {
  workflow::IdentifyOptions run;
  bool json = false;
};

int runIdentify(const IdentifyCommandOptions& options) {
  const workflow::IdentifyResult result = workflow::identify(options.run, std::cerr);
  if (options.json) std::cout << io::toJsonLine(workflow::summaryJson(result, options.run.data)) << "\n";
  return 0;
}

}  // namespace

void registerIdentify(CLI::App& app) {
  static IdentifyCommandOptions options;
  auto* sub = app.add_subcommand("identify", "Identify the ER damper parameters (eqs 12-16) from a force log");
  sub->add_option("--data", options.run.data, "log with t, z_def, d_c, F_ER (and optionally z_def_dot), .csv or .mat")
      ->required();
  sub->add_option("-o,--output", options.run.output,
                  "vehicle file to write with the identified [damper] (default out/<log>-damper.toml)");
  sub->add_option("--prior", options.run.prior,
                  "vehicle or damper file giving [vehicle], force_max and the values of what cannot be "
                  "identified (default: the built-in soben-car)");
  sub->add_option("--fit-csv", options.run.fit_csv, "write t, F_measured, F_model (the paper's Fig 3) here");
  sub->add_option("--loss", options.run.loss, "robust loss: huber (default), cauchy or squared");
  sub->add_option("--loss-scale", options.run.loss_scale, "robust loss scale, N (default: from a MAD of the initial fit)");
  sub->add_option("--force-column", options.run.force_column, "the force-sensor column (default F_ER)");
  sub->add_option("--derivative-cutoff", options.run.derivative_cutoff,
                  "cutoff of the z_def_dot filter, Hz (default: chosen from 50, 100, 150, 200 Hz by the fit)");
  sub->add_option("--max-relative-error", options.run.max_relative_error,
                  "relative standard error above which a parameter is not identifiable (default 0.5)");
  sub->add_option("--force-limit", options.run.force_limit,
                  "identify (default: decide between no limit and a limit value from the data) or prior "
                  "(force_max from the prior, held)");
  sub->add_flag("--json", options.json, "print a one-line JSON summary on stdout");
  addCommand(sub, [] { return guarded("identify", &options.json, [] { return runIdentify(options); }); });
}

}  // namespace lpvfe::cli
