#pragma once
// Calibrate an ER damper (`lpvfe calibrate`): its parameters from a drive with a healthy damper, measured
// with the car's own sensors only (t, z_def, zs_ddot, d_c, optionally z_def_dot). The force balance gives
// the damper force, F = -(m_s zs_ddot + F_spring(z_def)) with m_s and the spring of the vehicle file, and the
// identification fits it (ident/damper_calibration.h). Writes the vehicle file whole with its [damper] table
// replaced by the calibrated one, checked by reading it back. Run-time side (BSD).
#include <ostream>
#include <string>
#include <vector>

#include "lpvfe/ident/damper_calibration.h"
#include "lpvfe/io/json.h"

namespace lpvfe::workflow {

struct CalibrateOptions {
  std::string vehicle;  // vehicle file or built-in name: m_s, the spring, and the file rewritten
  std::string data;     // the healthy drive's log, .csv or .mat
  std::string output;   // "" = out/<vehicle stem>-calibrated.toml, out/ created
  std::string fit_csv;  // t, F_derived, F_model written here too; "" = not
  std::vector<std::string> maps;    // NAME=COLUMN (log_columns.h)
  std::vector<std::string> scales;  // COLUMN=FACTOR, after the maps (log_columns.h)
  std::vector<std::string> shifts;  // COLUMN=SECONDS, after the scales (log_columns.h)
  std::string loss = "huber";
  double loss_scale = 0.0;         // N, >= 0; 0 = automatic
  double derivative_cutoff = 0.0;  // Hz (rate = "filter"); 0 = chosen by the fit
  double max_relative_error = 0.0;  // 0: ident::calibrationIdentificationDefaults(rate)
  std::string force_limit = "identify";  // identify | prior
  std::string rate = "estimator";  // estimator | filter (ident/damper_calibration.h, estimator_rate)
  double uncertain_sign = -1.0;    // x the rate noise, 0: off; < 0: the defaults for the rate
};

struct CalibrateResult {
  std::string vehicle_path;  // resolved
  std::string output;        // the calibrated vehicle file written
  ident::CalibrationResult calibration;
  std::vector<std::string> corner_damper_overrides;  // corners whose own damper values were kept
};

// The derived force's noise, the fit's table and the files written go to `log` ("calibrate: ...").
// InputError for bad options or log, a vehicle file without a [damper] table, an output that is an input,
// or nothing identified.
CalibrateResult calibrate(const CalibrateOptions& options, std::ostream& log);

// The JSON summary of `lpvfe calibrate --json`.
io::Json summaryJson(const CalibrateResult& result, const std::string& data);

}  // namespace lpvfe::workflow
