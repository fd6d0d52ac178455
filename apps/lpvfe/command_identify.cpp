// lpvfe identify --data LOG [-o DAMPER.toml] [--prior VEHICLE.toml] [--fit-csv FIG3.csv] [--json]: fits the
// ER damper model (eqs 12-16) to a logged force (ident/damper_identification.h) and writes a vehicle file
// whose [damper] holds the identified values (force_max included: a limit value or "none", see
// ident/damper_identification.h), which `lpvfe design --vehicle` and scenarios accept.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "command_api.h"
#include "commands.h"
#include "lpvfe/io/output_guard.h"
#include "damper_report.h"
#include "lpvfe/error.h"
#include "lpvfe/ident/damper_identification.h"
#include "lpvfe/io/atomic_file.h"
#include "lpvfe/io/json.h"
#include "lpvfe/io/output_transaction.h"
#include "lpvfe/io/time_series.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/version.h"

namespace lpvfe::cli {
namespace {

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
      << "# [vehicle] and the rest are copied from the prior " << oneLine(prior_path) << "; force_max: "
      << oneLine(forceLimitText(result.force_limit)) << ".\n"
      << "# Units: SI throughout. kg, N/m, N.s/m, s, N.\n\n";
  out << "[vehicle]\n"
      << "name = \"" << prior.name << "-identified\"\n"
      << "m_s = " << tomlNumber(prior.corner.m_s) << "\n"
      << "m_us = " << tomlNumber(prior.corner.m_us) << "\n"
      << "k_s = " << tomlNumber(prior.corner.k_s) << "\n"
      << "k_t = " << tomlNumber(prior.corner.k_t) << "\n\n";
  out << damperTable(result, "identified");
  if (!prior.spring.is_linear()) {
    out << "\n[spring]  # from the prior\n"
        << "k_s3 = " << tomlNumber(prior.spring.k_s3) << "\n"
        << "bump_stop_gap = " << tomlNumber(prior.spring.bump_stop_gap) << "\n"
        << "bump_stop_k = " << tomlNumber(prior.spring.bump_stop_k) << "\n";
  }
  if (prior.tyre_lift_off) out << "\n[tyre]  # from the prior\nlift_off = true\n";
  return out.str();
}

io::Json jsonSummary(const ident::IdentificationResult& result, const IdentifyOptions& options,
                     const std::string& output, const std::string& prior_path) {
  io::Json summary;
  summary["data"] = options.data;
  summary["output"] = output;
  summary["prior"] = prior_path;
  addIdentificationJson(result, summary);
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
  fit.force_limit = ident::parseForceLimitMode(options.force_limit);
  std::cerr << "identify: fitting " << series.rows() << " samples of " << options.data << "\n";
  const ident::IdentificationResult result = ident::identifyDamper(series, log_options, prior.damper, fit);
  printIdentification(result, "identify", std::cerr);
  requireSomethingIdentified(result, options.data);

  const std::string output = options.output.empty() ? defaultOutput(options.data) : options.output;
  if (options.output.empty()) std::filesystem::create_directories(std::filesystem::path(output).parent_path());
  io::refuseOverwritingInputs(output, "-o", {{"--data", options.data}, {"--prior", prior_path}}, false);
  io::refuseOverwritingInputs(options.fit_csv, "--fit-csv", {{"--data", options.data}, {"--prior", prior_path}, {"-o", output}}, false);
  const std::string text = vehicleText(result, prior, prior_path, options.data);
  // The damper file and the fit series appear together or not at all (a bad --fit-csv path leaves no
  // damper file, and an old one of either is kept).
  io::OutputTransaction outputs;
  if (!options.fit_csv.empty()) writeFitSeries(result, options.fit_csv, "F_measured");
  io::writeFileAtomically(output, [&](std::ostream& out) { out << text; });
  outputs.commit();
  std::cerr << "identify: wrote " << output << "\n";
  if (!options.fit_csv.empty()) std::cerr << "identify: wrote the model-versus-measurement series to " << options.fit_csv << "\n";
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
  sub->add_option("--force-limit", options.force_limit,
                  "identify (default: decide between no limit and a limit value from the data) or prior "
                  "(force_max from the prior, held)");
  sub->add_flag("--json", options.json, "print a one-line JSON summary on stdout");
  addCommand(sub, [] { return guarded("identify", &options.json, [] { return runIdentify(options); }); });
}

}  // namespace lpvfe::cli
