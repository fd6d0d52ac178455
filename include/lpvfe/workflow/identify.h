#pragma once
// Identify an ER damper (`lpvfe identify`): the damper model (eqs 12-16) fitted to a logged force
// (ident/damper_identification.h), written as a vehicle file whose [damper] holds the identified values
// (force_max included: a limit value or "none"), each with its provenance in a comment; `lpvfe design
// --vehicle` and scenarios accept the file. Run-time side (BSD).
#include <ostream>
#include <string>

#include "lpvfe/ident/damper_identification.h"
#include "lpvfe/io/json.h"

namespace lpvfe::workflow {

struct IdentifyOptions {
  std::string data;    // log with t, z_def, d_c, the force column (and optionally z_def_dot), .csv or .mat
  std::string output;  // vehicle file written; "" = out/<log stem>-damper.toml, out/ created
  std::string prior;   // vehicle or damper file: [vehicle], force_max and what cannot be identified; "" = soben-car
  std::string fit_csv;  // t, F_measured, F_model (the paper's Fig 3) written here too; "" = not
  std::string loss = "huber";     // huber, cauchy or squared
  double loss_scale = 0.0;        // N, >= 0; 0 = from a MAD of the initial fit
  std::string force_column = "F_ER";
  double derivative_cutoff = 0.0;  // Hz of the z_def_dot filter; 0 = chosen by the fit
  double max_relative_error = 0.5;  // > 0: a parameter with a larger relative standard error is not identifiable
  std::string force_limit = "identify";  // identify | prior
};

struct IdentifyResult {
  std::string prior_path;  // resolved
  std::string output;      // the vehicle file written
  ident::IdentificationResult identification;
};

// The fit's table, the force limit and the files written go to `log` ("identify: ..."). InputError for bad
// options, a bad log, or a log from which nothing could be identified (no file written then). The vehicle
// file and the fit series appear together or not at all.
IdentifyResult identify(const IdentifyOptions& options, std::ostream& log);

// The JSON summary of `lpvfe identify --json`: data, output, prior and the identification's blocks
// (damper_report.h, addIdentificationJson).
io::Json summaryJson(const IdentifyResult& result, const std::string& data);

}  // namespace lpvfe::workflow
