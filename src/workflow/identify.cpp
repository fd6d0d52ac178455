#include "lpvfe/workflow/identify.h"

#include <filesystem>
#include <sstream>

#include "lpvfe/error.h"
#include "lpvfe/io/atomic_file.h"
#include "lpvfe/io/output_guard.h"
#include "lpvfe/io/output_transaction.h"
#include "lpvfe/io/time_series.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/version.h"
#include "lpvfe/workflow/damper_report.h"

namespace lpvfe::workflow {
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
      << "# [vehicle] and the rest are copied from the prior " << oneLine(io::dataFileLabel(prior_path)) << "; force_max: "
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

ident::IdentificationOptions fitOptions(const IdentifyOptions& options, const std::string& prior_path) {
  ident::IdentificationOptions fit;
  fit.loss = ident::parseRobustLoss(options.loss);
  if (!(options.loss_scale >= 0.0)) throw InputError("--loss-scale must be >= 0 N (0: automatic)");
  fit.loss_scale = options.loss_scale;
  if (!(options.max_relative_error > 0.0)) throw InputError("--max-relative-error must be > 0");
  fit.max_relative_standard_error = options.max_relative_error;
  fit.prior_source = options.prior.empty() ? "built-in soben-car, Table 2" : io::dataFileLabel(prior_path);
  fit.force_limit = ident::parseForceLimitMode(options.force_limit);
  return fit;
}

}  // namespace

IdentifyResult identify(const IdentifyOptions& options, std::ostream& log) {
  IdentifyResult result;
  result.prior_path = io::resolveVehicle(options.prior.empty() ? "soben-car" : options.prior, "");
  const vehicle::VehicleParameters prior = io::loadVehicle(result.prior_path);
  ident::DamperLogOptions log_options;
  log_options.force_column = options.force_column;
  log_options.derivative_cutoff_hz = options.derivative_cutoff;
  const io::TimeSeries series = io::readTimeSeries(options.data);
  const ident::IdentificationOptions fit = fitOptions(options, result.prior_path);
  log << "identify: fitting " << series.rows() << " samples of " << options.data << "\n";
  result.identification = ident::identifyDamper(series, log_options, prior.damper, fit);
  printIdentification(result.identification, "identify", log);
  requireSomethingIdentified(result.identification, options.data);

  result.output = options.output.empty()
                      ? (std::filesystem::path("out") / (std::filesystem::path(options.data).stem().string() + "-damper.toml")).string()
                      : options.output;
  if (options.output.empty()) std::filesystem::create_directories(std::filesystem::path(result.output).parent_path());
  io::refuseOverwritingInputs(result.output, "-o", {{"--data", options.data}, {"--prior", result.prior_path}}, false);
  io::refuseOverwritingInputs(options.fit_csv, "--fit-csv",
                              {{"--data", options.data}, {"--prior", result.prior_path}, {"-o", result.output}}, false);
  const std::string text = vehicleText(result.identification, prior, result.prior_path, options.data);
  // The damper file and the fit series appear together or not at all (a bad --fit-csv path leaves no
  // damper file, and an old one of either is kept).
  io::OutputTransaction outputs;
  if (!options.fit_csv.empty()) writeFitSeries(result.identification, options.fit_csv, "F_measured");
  io::writeFileAtomically(result.output, [&](std::ostream& out) { out << text; });
  outputs.commit();
  log << "identify: wrote " << result.output << "\n";
  if (!options.fit_csv.empty()) log << "identify: wrote the model-versus-measurement series to " << options.fit_csv << "\n";
  return result;
}

io::Json summaryJson(const IdentifyResult& result, const std::string& data) {
  io::Json summary;
  summary["data"] = data;
  summary["output"] = result.output;
  summary["prior"] = io::dataFileLabel(result.prior_path);
  addIdentificationJson(result.identification, summary);
  return summary;
}

}  // namespace lpvfe::workflow
