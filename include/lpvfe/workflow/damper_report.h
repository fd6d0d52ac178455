#pragma once
// What `lpvfe identify` and `lpvfe calibrate` share in their outputs: the [damper] table of a vehicle file
// with each value's provenance in a comment, the table on stderr and the JSON blocks (estimates,
// standard_errors, ci95, identifiable, parameters, force_limit, fit quality).
#include <ostream>
#include <string>

#include "lpvfe/ident/damper_identification.h"
#include "lpvfe/io/json.h"

namespace lpvfe::workflow {

// Shortest text that reads back as the same double, always with a '.' or an exponent so TOML reads a float.
std::string tomlNumber(double value);
// %g with `precision` digits; "-" for NaN, "none" for +infinity.
std::string shortNumber(double value, int precision = 4);
// A comment must stay on one line.
std::string oneLine(std::string text);
// "# text\n", or nothing for an empty text.
std::string commentLine(const std::string& text);

// "21.03 N [20.9, 21.2]", "none", "none (never reached)", "21 N (prior)".
std::string forceLimitText(const ident::ForceLimitEstimate& limit);

// The [damper] table: "[damper]", the model equation, one line per parameter with a comment saying how it
// was obtained (`how` names the method, e.g. "identified" or "calibrated from the force balance"), then
// force_max (a number, or "none" for no limit) and smooth_sign_velocity if the prior has one.
std::string damperTable(const ident::IdentificationResult& result, const std::string& how);

// The per-parameter table and the force limit, on `err`, each line prefixed by "<command>: ".
// InputError naming `data` when no damper parameter could be identified (each one's reason), so that
// identify and calibrate stop with exit 2 before writing a file that would only repeat the prior.
void requireSomethingIdentified(const ident::IdentificationResult& result, const std::string& data);

void printIdentification(const ident::IdentificationResult& result, const std::string& command, std::ostream& err);

// Adds to `summary`: samples, rate_source, derivative_choice, loss, loss_scale, estimates (with force_max: a
// number or "none"), standard_errors, ci95, identifiable, parameters, force_limit, nrmse, fit_percent, rmse,
// residual_std, iterations, converged, brief_report, duty_levels, saturated_fraction, warnings.
void addIdentificationJson(const ident::IdentificationResult& result, io::Json& summary);

// The fit figure's series (t, <measured_name>, F_model) written to `path` (--fit-csv; the paper's Fig 3).
void writeFitSeries(const ident::IdentificationResult& result, const std::string& path, const std::string& measured_name);

}  // namespace lpvfe::workflow
