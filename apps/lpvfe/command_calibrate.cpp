// lpvfe calibrate --vehicle V --data HEALTHY_LOG [-o V_CALIBRATED] [--fit-csv F] [--map NAME=COLUMN]
// [--scale COLUMN=FACTOR] [--shift COLUMN=SECONDS] [--json]:
// the ER damper's parameters from a drive with a healthy damper, measured with the car's own sensors only
// (t, z_def, zs_ddot, d_c, optionally z_def_dot): the force balance gives the damper force,
// F = -(m_s zs_ddot + F_spring(z_def)) with m_s and the spring of V, and the identification fits it
// (ident/damper_calibration.h). Writes V whole with its [damper] table replaced by the calibrated one.
#include <iostream>

#include "commands.h"
#include "lpvfe/workflow/calibrate.h"

namespace lpvfe::cli {
namespace {

struct CalibrateCommandOptions {
  workflow::CalibrateOptions run;
  bool json = false;
};

int runCalibrate(const CalibrateCommandOptions& options) {
  const workflow::CalibrateResult result = workflow::calibrate(options.run, std::cerr);
  if (options.json) std::cout << io::toJsonLine(workflow::summaryJson(result, options.run.data)) << "\n";
  return 0;
}

}  // namespace

void registerCalibrate(CLI::App& app) {
  static CalibrateCommandOptions options;
  auto* sub = app.add_subcommand(
      "calibrate", "Calibrate the ER damper model from a healthy drive without a force sensor (force balance)");
  sub->add_option("--vehicle", options.run.vehicle, "vehicle file (or built-in name) giving m_s and the spring; "
                                                "written again with the calibrated [damper]")
      ->required();
  sub->add_option("--data", options.run.data,
                  "log of a drive with a healthy damper: t, z_def, zs_ddot, d_c (and z_def_dot if logged), .csv or .mat")
      ->required();
  sub->add_option("-o,--output", options.run.output,
                  "the calibrated vehicle file to write (default out/<vehicle>-calibrated.toml)");
  sub->add_option("--fit-csv", options.run.fit_csv, "write t, F_derived, F_model here");
  sub->add_option("--map", options.run.maps, "rename a log column: NAME=COLUMN (repeatable)");
  sub->add_option("--scale", options.run.scales,
                  "multiply a log column into SI units: COLUMN=FACTOR (repeatable), e.g. zs_ddot=9.80665 for g");
  sub->add_option("--shift", options.run.shifts,
                  "move a log column in time: COLUMN=SECONDS (repeatable; > 0 delays it, < 0 brings it earlier),\n"
                  "e.g. zs_ddot=-0.003 for an accelerometer 3 ms late");
  sub->add_option("--loss", options.run.loss, "robust loss: huber (default), cauchy or squared");
  sub->add_option("--loss-scale", options.run.loss_scale, "robust loss scale, N (default: from a MAD of the initial fit)");
  sub->add_option("--rate", options.run.rate,
                  "z_def_dot when the log has none: estimator (default: the run-time estimator's centred fit, so the\n"
                  "calibrated model is the one the observer evaluates) or filter (the identification's zero-phase\n"
                  "filter: the physical parameters)")
      ->capture_default_str();
  sub->add_option("--derivative-cutoff", options.run.derivative_cutoff,
                  "cutoff of the z_def_dot filter (--rate filter), Hz (default: chosen from 50, 100, 150, 200 Hz by the fit)");
  sub->add_option("--max-relative-error", options.run.max_relative_error,
                  "relative standard error above which a parameter is not identifiable and is kept at the\n"
                  "vehicle file's value (default: 0.5 with --rate estimator, 0.1 with --rate filter)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--uncertain-sign", options.run.uncertain_sign,
                  "where |z_def_dot| is below this many times its noise, its sign is uncertain, and the model\n"
                  "restarts there from the derived force (0: off; default: off with --rate estimator, 2 with\n"
                  "--rate filter; docs/identification.md)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--force-limit", options.run.force_limit,
                  "identify (default: no limit or a limit value, from the data) or prior (the file's force_max, held)");
  sub->add_flag("--json", options.json, "print a one-line JSON summary on stdout");
  addCommand(sub, [] { return guarded("calibrate", &options.json, [] { return runCalibrate(options); }); });
}

}  // namespace lpvfe::cli
