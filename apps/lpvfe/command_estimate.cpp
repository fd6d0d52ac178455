// lpvfe estimate --gains G --data LOG [-o OUT.csv] [--estimators lpv,...] [--map NAME=COLUMN]... [--fill-gaps N]
//                [--corner C | --full-vehicle VEHICLE] [--json]
// Runs the LPV observer (and any baselines named) on a user's logged data, exactly as online
// (workflow/estimate.h); --full-vehicle runs all four corners, the LPV observers coupled through the body.
#include <iostream>

#include "commands.h"
#include "lpvfe/io/gap_filled_rows.h"
#include "lpvfe/io/output_guard.h"
#include "lpvfe/workflow/estimate.h"
#include "lpvfe/workflow/gains_loading.h"

namespace lpvfe::cli {
namespace {

struct EstimateCommandOptions {
  std::string gains;
  std::string estimators = "lpv";
  workflow::EstimateOptions run;
  bool allow_edited_gains = false;
  bool overwrite_input = false;
  bool json = false;
};

int runEstimate(const EstimateCommandOptions& options) {
  std::vector<std::string> warnings;
  const io::GainsFile gains = workflow::loadGains(options.gains, options.allow_edited_gains, "estimate", std::cerr, &warnings);
  // Before any work: `-o LOG` would replace the user's log with the run.
  io::refuseOverwritingInputs(options.run.output, "-o", {{"--data", options.run.data}, {"--gains", options.gains}},
                              options.overwrite_input);
  workflow::EstimateOptions run = options.run;
  run.estimators = commaSeparated(options.estimators);
  const workflow::EstimateResult result = workflow::estimate(gains, run, std::cerr, warnings);
  if (options.json) std::cout << workflow::summaryJson(result, run.data).dump() << "\n";
  return 0;
}

}  // namespace

void registerEstimate(CLI::App& app) {
  static EstimateCommandOptions options;
  auto* sub = app.add_subcommand("estimate", "Run the fault estimator on logged data (CSV or MAT)");
  sub->add_option("--gains", options.gains, "gains file written by lpvfe design")->required();
  sub->add_option("--data", options.run.data, "log with t, z_def, zs_ddot, d_c [, z_def_dot, alpha] in SI units")->required();
  sub->add_option("-o,--output", options.run.output, "output time series (default out/<log>-estimate.csv)");
  sub->add_option("--estimators", options.estimators, "comma-separated: lpv, smo, ekf, lti")->capture_default_str();
  sub->add_option("--map", options.run.maps, "rename a log column: NAME=COLUMN (repeatable)");
  sub->add_option("--scale", options.run.scales,
                  "multiply a log column into SI units: COLUMN=FACTOR (repeatable), e.g. zs_ddot=9.80665 for g");
  sub->add_option("--shift", options.run.shifts,
                  "move a log column in time: COLUMN=SECONDS (repeatable; > 0 delays it, < 0 brings it earlier),\n"
                  "e.g. zs_ddot=-0.003 for an accelerometer 3 ms late (the sensor-lag warning gives the figure)");
  sub->add_option("--fill-gaps", options.run.fill_gaps,
                  "fill a gap of up to N missing samples (dropped frames) by holding the row before it;\n"
                  "without it a gap refuses the log (0: off)")
      ->capture_default_str()
      ->check(CLI::Range(0, static_cast<int>(io::GapFilledRows::kMaxMissing)));  // as an int: "-1" must not wrap
  sub->add_option("--alarm-threshold", options.run.alarm_threshold, "loss 1 - alpha_hat that raises the fault alarm")
      ->capture_default_str();
  sub->add_option("--alarm-persistence", options.run.alarm_persistence, "s the loss must persist before the alarm")
      ->capture_default_str();
  sub->add_option("--corner", options.run.corner, "corner of a full-vehicle run: fl, fr, rl or rr")
      ->check(CLI::IsMember({"fl", "fr", "rl", "rr"}));
  sub->add_option("--full-vehicle", options.run.full_vehicle,
                  "vehicle file (or built-in name) with a [full_vehicle] table: run all four corners of a\n"
                  "full-vehicle log, the LPV observers corrected for the body's pitch/roll coupling")
      ->excludes("--corner");
  addAllowEditedGainsFlag(sub, options.allow_edited_gains);
  sub->add_flag("--overwrite-input", options.overwrite_input,
                "allow -o to name the log (or the gains file) itself: it is replaced by the run");
  sub->add_flag("--json", options.json, "print a one-line JSON summary on stdout");
  addCommand(sub, [] { return guarded("estimate", &options.json, [] { return runEstimate(options); }); });
}

}  // namespace lpvfe::cli
