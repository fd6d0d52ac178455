// lpvfe identify --data LOG [-o DAMPER.toml] [--prior VEHICLE.toml] [--fit-csv FIG3.csv] [--json]: fits the
// ER damper model (eqs 12-16) to a logged force (ident/damper_identification.h) and writes a vehicle file
// whose [damper] holds the identified values, which `lpvfe design --vehicle` and scenarios accept.
#include <charconv>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "command_api.h"
#include "commands.h"
#include "lpvfe/error.h"
#include "lpvfe/ident/damper_identification.h"
#include "lpvfe/io/atomic_file.h"
#include "lpvfe/io/json.h"
#include "lpvfe/io/time_series.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/version.h"

namespace lpvfe::cli {
namespace {

// Shortest text that reads back as the same double, always with a '.' or an exponent so TOML reads a float.
std::string tomlNumber(double value) {
  char buffer[64];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, value).ptr;
  std::string text(buffer, end);
  if (text.find_first_of(".eEni") == std::string::npos) text += ".0";
  return text;
}

std::string shortNumber(double value, int precision = 4) {
  if (std::isnan(value)) return "-";
  std::ostringstream text;
  text.precision(precision);
  text << value;
  return text.str();
}

// A comment must stay on one line.
std::string oneLine(std::string text) {
  for (char& c : text) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return text;
}

// "# text\n", or nothing for an empty text.
std::string commentLine(const std::string& text) {
  if (text.empty()) return {};
  std::string line = "# ";
  line += oneLine(text);
  line += "\n";
  return line;
}

std::string parameterComment(const ident::ParameterEstimate& p) {
  std::string text;
  if (!p.identifiable) {
    text = "NOT identifiable from the log (";
    text += p.reason;
    text += "); ";
    text += p.note;
    return oneLine(text);
  }
  text = "identified: standard error ";
  text += shortNumber(p.standard_error, 3);
  text += " ";
  text += p.unit;
  text += ", 95 % CI [";
  text += shortNumber(p.ci_low, 6);
  text += ", ";
  text += shortNumber(p.ci_high, 6);
  text += "]";
  if (!p.note.empty()) {
    text += "; ";
    text += p.note;
  }
  return oneLine(text);
}

std::string vehicleText(const ident::IdentificationResult& result, const vehicle::VehicleParameters& prior,
                        const std::string& prior_path, const std::string& data) {
  std::ostringstream out;
  out << "# ER damper identified by lpvfe identify " << kVersion << " from " << oneLine(data) << "\n"
      << "# " << result.samples << " samples; z_def_dot " << oneLine(result.rate_source) << ".\n"
      << commentLine(result.derivative_choice)
      << "# Fit: nrmse " << shortNumber(result.nrmse) << ", fit " << shortNumber(result.fit_percent) << " %, rmse "
      << shortNumber(result.rmse) << " N; loss " << result.loss << " (scale " << shortNumber(result.loss_scale)
      << " N); " << result.iterations << " Ceres iterations.\n"
      << "# Ceres: " << oneLine(result.brief_report) << "\n"
      << "# [vehicle], force_max and the rest are copied from the prior " << oneLine(prior_path) << ".\n"
      << "# Units: SI throughout. kg, N/m, N.s/m, s, N.\n\n";
  out << "[vehicle]\n"
      << "name = \"" << prior.name << "-identified\"\n"
      << "m_s = " << tomlNumber(prior.corner.m_s) << "\n"
      << "m_us = " << tomlNumber(prior.corner.m_us) << "\n"
      << "k_s = " << tomlNumber(prior.corner.k_s) << "\n"
      << "k_t = " << tomlNumber(prior.corner.k_t) << "\n\n";
  out << "[damper]\n"
      << "# tau dF/dt + F = k_nom z_def + c_nom z_def_dot + beta1 d_c^beta2 sign(z_def_dot),  |F| <= force_max\n";
  const vehicle::DamperParameters& d = result.damper;
  const std::array<double, ident::kParameterCount> values = {d.k_nom, d.c_nom, d.beta1, d.beta2, d.tau};
  for (std::size_t j = 0; j < ident::kParameterCount; ++j) {
    out << result.parameters[j].name << " = " << tomlNumber(values[j]) << "  # "
        << parameterComment(result.parameters[j]) << "\n";
  }
  out << "force_max = " << tomlNumber(d.force_max) << "  # from the prior, not identified\n";
  if (d.smooth_sign_velocity > 0.0) {
    out << "smooth_sign_velocity = " << tomlNumber(d.smooth_sign_velocity) << "  # from the prior\n";
  }
  if (!prior.spring.is_linear()) {
    out << "\n[spring]  # from the prior\n"
        << "k_s3 = " << tomlNumber(prior.spring.k_s3) << "\n"
        << "bump_stop_gap = " << tomlNumber(prior.spring.bump_stop_gap) << "\n"
        << "bump_stop_k = " << tomlNumber(prior.spring.bump_stop_k) << "\n";
  }
  if (prior.tyre_lift_off) out << "\n[tyre]  # from the prior\nlift_off = true\n";
  return out.str();
}

void printTable(const ident::IdentificationResult& result, std::ostream& err) {
  err << "identify: " << result.samples << " samples; z_def_dot " << result.rate_source << "\n";
  if (!result.derivative_choice.empty()) err << "identify: " << result.derivative_choice << "\n";
  err << "identify: duty levels present while moving:";
  for (double level : result.duty_levels) err << " " << level;
  err << "\n";
  err << std::left << std::setw(8) << "param" << std::setw(14) << "estimate" << std::setw(12) << "std err"
      << std::setw(28) << "95 % CI" << std::setw(12) << "prior"
      << "status\n";
  for (const ident::ParameterEstimate& p : result.parameters) {
    std::string interval = "-";
    if (p.identifiable) {
      interval = "[";
      interval += shortNumber(p.ci_low, 5);
      interval += ", ";
      interval += shortNumber(p.ci_high, 5);
      interval += "]";
    }
    std::string valueText = shortNumber(p.value, 6);
    valueText += " ";
    valueText += p.unit;
    err << std::left << std::setw(8) << p.name << std::setw(14) << valueText
        << std::setw(12) << shortNumber(p.standard_error, 3) << std::setw(28) << interval << std::setw(12)
        << shortNumber(p.prior, 6);
    if (p.identifiable) {
      err << "identified\n";
    } else {
      err << "NOT identifiable: " << p.reason << "\n";
    }
    if (!p.note.empty()) err << "        note: " << p.note << "\n";
  }
  err << "identify: fit " << shortNumber(result.fit_percent) << " %, nrmse " << shortNumber(result.nrmse)
      << ", rmse " << shortNumber(result.rmse) << " N; loss " << result.loss << " (scale "
      << shortNumber(result.loss_scale) << " N); " << result.iterations << " iterations\n";
  err << "identify: Ceres: " << result.brief_report << "\n";
  for (const std::string& warning : result.warnings) err << "identify: warning: " << warning << "\n";
}

io::Json jsonSummary(const ident::IdentificationResult& result, const IdentifyOptions& options,
                     const std::string& output, const std::string& prior_path) {
  io::Json summary;
  summary["data"] = options.data;
  summary["output"] = output;
  summary["prior"] = prior_path;
  summary["samples"] = result.samples;
  summary["rate_source"] = result.rate_source;
  summary["derivative_choice"] = result.derivative_choice;
  summary["loss"] = result.loss;
  summary["loss_scale"] = result.loss_scale;
  io::Json estimates, errors, intervals, identifiable, parameters;
  for (const ident::ParameterEstimate& p : result.parameters) {
    estimates[p.name] = p.value;
    errors[p.name] = p.standard_error;
    intervals[p.name] = io::Json::array({p.ci_low, p.ci_high});
    identifiable[p.name] = p.identifiable;
    io::Json detail;
    detail["estimate"] = p.value;
    detail["unit"] = p.unit;
    detail["prior"] = p.prior;
    detail["identifiable"] = p.identifiable;
    detail["standard_error"] = p.standard_error;
    detail["ci95"] = io::Json::array({p.ci_low, p.ci_high});
    detail["reason"] = p.reason;
    detail["note"] = p.note;
    parameters[p.name] = detail;
  }
  summary["estimates"] = estimates;
  summary["standard_errors"] = errors;
  summary["ci95"] = intervals;
  summary["identifiable"] = identifiable;
  summary["parameters"] = parameters;
  summary["nrmse"] = result.nrmse;
  summary["fit_percent"] = result.fit_percent;
  summary["rmse"] = result.rmse;
  summary["residual_std"] = result.residual_std;
  summary["iterations"] = result.iterations;
  summary["converged"] = result.converged;
  summary["brief_report"] = result.brief_report;
  summary["duty_levels"] = result.duty_levels;
  summary["saturated_fraction"] = result.saturated_fraction;
  summary["warnings"] = result.warnings;
  return summary;
}

std::string defaultOutput(const std::string& data) {
  return (std::filesystem::path("out") / (std::filesystem::path(data).stem().string() + "-damper.toml")).string();
}

}  // namespace

int runIdentify(const IdentifyOptions& options) {
  const std::string prior_path = io::resolveVehicle(options.prior.empty() ? "soben-car" : options.prior, "");
  const vehicle::VehicleParameters prior = io::loadVehicle(prior_path);
  ident::DamperLogOptions log_options;
  log_options.force_column = options.force_column;
  log_options.derivative_cutoff_hz = options.derivative_cutoff;
  const io::TimeSeries series = io::readTimeSeries(options.data);

  ident::IdentificationOptions fit;
  fit.loss = ident::parseRobustLoss(options.loss);
  if (!(options.loss_scale >= 0.0)) throw InputError("--loss-scale must be >= 0 N (0: automatic)");
  fit.loss_scale = options.loss_scale;
  if (!(options.max_relative_error > 0.0)) throw InputError("--max-relative-error must be > 0");
  fit.max_relative_standard_error = options.max_relative_error;
  fit.prior_source = options.prior.empty() ? "built-in soben-car, Table 2" : prior_path;
  std::cerr << "identify: fitting " << series.rows() << " samples of " << options.data << "\n";
  const ident::IdentificationResult result = ident::identifyDamper(series, log_options, prior.damper, fit);
  printTable(result, std::cerr);

  const std::string output = options.output.empty() ? defaultOutput(options.data) : options.output;
  if (options.output.empty()) std::filesystem::create_directories(std::filesystem::path(output).parent_path());
  const std::string text = vehicleText(result, prior, prior_path, options.data);
  io::writeFileAtomically(output, [&](std::ostream& out) { out << text; });
  std::cerr << "identify: wrote " << output << "\n";
  if (!options.fit_csv.empty()) {
    io::TimeSeries fig3;
    fig3.source = options.fit_csv;
    fig3.add("t", result.t);
    fig3.add("F_measured", result.force_measured);
    fig3.add("F_model", result.force_model);
    io::writeTimeSeries(fig3, options.fit_csv);
    std::cerr << "identify: wrote the model-versus-measurement series to " << options.fit_csv << "\n";
  }
  if (options.json) std::cout << io::toJsonLine(jsonSummary(result, options, output, prior_path)) << "\n";
  return 0;
}

void registerIdentify(CLI::App& app) {
  static IdentifyOptions options;
  auto* sub = app.add_subcommand("identify", "Identify the ER damper parameters (eqs 12-16) from a force log");
  sub->add_option("--data", options.data, "log with t, z_def, d_c, F_ER (and optionally z_def_dot), .csv or .mat")
      ->required();
  sub->add_option("-o,--output", options.output,
                  "vehicle file to write with the identified [damper] (default out/<log>-damper.toml)");
  sub->add_option("--prior", options.prior,
                  "vehicle or damper file giving [vehicle], force_max and the values of what cannot be "
                  "identified (default: the built-in soben-car)");
  sub->add_option("--fit-csv", options.fit_csv, "write t, F_measured, F_model (the paper's Fig 3) here");
  sub->add_option("--loss", options.loss, "robust loss: huber (default), cauchy or squared");
  sub->add_option("--loss-scale", options.loss_scale, "robust loss scale, N (default: from a MAD of the initial fit)");
  sub->add_option("--force-column", options.force_column, "the force-sensor column (default F_ER)");
  sub->add_option("--derivative-cutoff", options.derivative_cutoff,
                  "cutoff of the z_def_dot filter, Hz (default: chosen from 50, 100, 150, 200 Hz by the fit)");
  sub->add_option("--max-relative-error", options.max_relative_error,
                  "relative standard error above which a parameter is not identifiable (default 0.5)");
  sub->add_flag("--json", options.json, "print a one-line JSON summary on stdout");
  addCommand(sub, [] { return guarded("identify", [] { return runIdentify(options); }); });
}

}  // namespace lpvfe::cli
