#include "lpvfe/workflow/calibrate.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "lpvfe/error.h"
#include "lpvfe/io/atomic_file.h"
#include "lpvfe/io/output_guard.h"
#include "lpvfe/io/time_series.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/version.h"
#include "lpvfe/workflow/damper_report.h"
#include "lpvfe/workflow/log_columns.h"

namespace lpvfe::workflow {
namespace {

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Corners of the file whose damper overrides the base [damper] (they keep precedence in the full-vehicle view).
std::vector<std::string> cornersOverridingTheDamper(const std::string& path, const vehicle::DamperParameters& base) {
  std::vector<std::string> names;
  const vehicle::FullVehicleParameters full = io::loadFullVehicle(path);
  for (std::size_t i = 0; i < full.corners.size(); ++i) {
    const vehicle::DamperParameters& d = full.corners[i].damper;
    if (d.k_nom != base.k_nom || d.c_nom != base.c_nom || d.beta1 != base.beta1 || d.beta2 != base.beta2 ||
        d.tau != base.tau || d.force_max != base.force_max || d.smooth_sign_velocity != base.smooth_sign_velocity) {
      names.emplace_back(vehicle::kCornerNames[i]);
    }
  }
  return names;
}

std::string calibratedTable(const ident::CalibrationResult& calibration, const std::string& vehicle_path,
                            const std::string& data, const std::vector<std::string>& overriding) {
  const ident::IdentificationResult& result = calibration.identification;
  std::ostringstream out;
  out << damperTable(result, "calibrated");
  out << "# Calibrated by lpvfe calibrate " << kVersion << " from the healthy drive " << oneLine(data)
      << " without a force sensor:\n"
      << "# F_damper = -(m_s zs_ddot + F_spring(z_def)) with m_s = " << shortNumber(calibration.m_s, 6)
      << " kg and the spring (k_s = " << shortNumber(calibration.k_s, 6) << " N/m"
      << (calibration.nonlinear_spring ? ", nonlinear [spring]" : "") << ") of " << oneLine(io::dataFileLabel(vehicle_path))
      << ", alpha = 1,\n"
      << "# fitted by the damper identification (ident/damper_identification.h). A common scale error of m_s and\n"
      << "# k_s scales k_nom, c_nom, beta1, force_max alike (absorbed); a k_s error alone goes into k_nom.\n"
      << "# " << result.samples << " samples; z_def_dot " << oneLine(result.rate_source) << ".\n"
      << commentLine(result.derivative_choice)
      << "# Fit: nrmse " << shortNumber(result.nrmse) << ", fit " << shortNumber(result.fit_percent) << " %, rmse "
      << shortNumber(result.rmse) << " N (the derived force's sensor noise: about "
      << shortNumber(calibration.force_noise_rss, 3) << " N rss, at most " << shortNumber(calibration.force_noise_bound, 3)
      << " N = m_s sigma(zs_ddot) + k_s sigma(z_def)); loss " << result.loss << " (scale "
      << shortNumber(result.loss_scale) << " N); " << result.iterations << " Ceres iterations.\n"
      << "# The previous [damper] values were the prior (what could not be identified keeps them).\n";
  if (!overriding.empty()) {
    std::string list;
    for (const std::string& name : overriding) list += (list.empty() ? "" : ", ") + name;
    out << "# Note: corners." << list << " override damper values; those overrides were kept and still take\n"
        << "# precedence for that corner in the full-vehicle view.\n";
  }
  return out.str();
}

ident::CalibrationOptions calibrationOptions(const CalibrateOptions& options, const std::string& vehicle_path) {
  ident::CalibrationOptions calibration_options;
  if (options.rate != "estimator" && options.rate != "filter") {
    throw InputError("--rate '" + options.rate + "': expected estimator or filter");
  }
  calibration_options.estimator_rate = options.rate == "estimator";
  calibration_options.fix_command = "lpvfe calibrate";  // it has --scale (log_columns.h)
  calibration_options.identification = ident::calibrationIdentificationDefaults(calibration_options.estimator_rate);
  ident::IdentificationOptions& fit = calibration_options.identification;
  fit.loss = ident::parseRobustLoss(options.loss);
  if (!(options.loss_scale >= 0.0)) throw InputError("--loss-scale must be >= 0 N (0: automatic)");
  fit.loss_scale = options.loss_scale;
  // Not given: the defaults for the rate (the option checks refuse a given value outside the range).
  if (options.max_relative_error > 0.0) fit.max_relative_standard_error = options.max_relative_error;
  if (options.uncertain_sign >= 0.0) fit.uncertain_sign_threshold = options.uncertain_sign;
  fit.prior_source = io::dataFileLabel(vehicle_path);
  fit.force_limit = ident::parseForceLimitMode(options.force_limit);
  calibration_options.log.derivative_cutoff_hz = options.derivative_cutoff;
  return calibration_options;
}

// The file written through a temporary, then checked: every byte on disk (a full disk can cut a write short
// without the stream noticing), then the damper it reads back as (a failure there is a bug, exit 1).
void writeCalibratedFile(const std::string& output, const std::string& text, const vehicle::DamperParameters& d) {
  io::replaceFileAtomically(output, [&](const std::string& temporary) {
    {
      std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
      out << text;
      out.flush();
      out.close();
      if (!out) throw std::runtime_error(temporary + ": could not write the calibrated vehicle file");
    }
    if (readText(temporary) != text) {
      throw std::runtime_error(temporary + ": the calibrated vehicle file was not written whole (disk full?)");
    }
    vehicle::VehicleParameters check;
    try {
      check = io::loadVehicle(temporary);
    } catch (const InputError& error) {
      throw std::runtime_error(std::string("the calibrated vehicle file does not read back: ") + error.what());
    }
    if (check.damper.k_nom != d.k_nom || check.damper.c_nom != d.c_nom || check.damper.beta1 != d.beta1 ||
        check.damper.beta2 != d.beta2 || check.damper.tau != d.tau || check.damper.force_max != d.force_max) {
      throw std::runtime_error("the calibrated vehicle file reads back with other damper values");
    }
  });
}

}  // namespace

CalibrateResult calibrate(const CalibrateOptions& options, std::ostream& log) {
  CalibrateResult result;
  result.vehicle_path = io::resolveVehicle(options.vehicle, "");
  const std::string& vehicle_path = result.vehicle_path;
  const vehicle::VehicleParameters vehicle = io::loadVehicle(vehicle_path);
  const std::string original = readText(vehicle_path);
  io::TimeSeries series = io::readTimeSeries(options.data);
  applyMaps(series, options.maps);
  applyScales(series, options.scales);
  applyShifts(series, options.shifts);
  const ident::CalibrationOptions calibration_options = calibrationOptions(options, vehicle_path);
  // The damper table can only be replaced in place if the file has one (checked before the fit).
  ident::replaceDamperTable(original, "[damper]\n", vehicle_path);
  // An output that is an input (the log, or the vehicle file itself) is refused before the fit.
  result.output = options.output.empty()
                      ? (std::filesystem::path("out") / (std::filesystem::path(vehicle_path).stem().string() + "-calibrated.toml")).string()
                      : options.output;
  io::refuseOverwritingInputs(result.output, "-o", {{"--data", options.data}, {"--vehicle", vehicle_path}}, false);
  io::refuseOverwritingInputs(options.fit_csv, "--fit-csv",
                              {{"--data", options.data}, {"--vehicle", vehicle_path}, {"-o", result.output}}, false);

  log << "calibrate: deriving the damper force from " << series.rows() << " samples of " << options.data
      << " with m_s = " << vehicle.corner.m_s << " kg, k_s = " << vehicle.corner.k_s << " N/m of " << io::dataFileLabel(vehicle_path) << "\n";
  result.calibration = ident::calibrateDamper(series, vehicle, calibration_options);
  const ident::CalibrationResult& calibration = result.calibration;
  const ident::IdentificationResult& fit = calibration.identification;
  log << "calibrate: sensor noise from the log: z_def " << shortNumber(calibration.z_def_noise, 3)
      << " m, zs_ddot <= " << shortNumber(calibration.zs_ddot_noise, 3) << " m/s^2: derived force noise about "
      << shortNumber(calibration.force_noise_rss, 3) << " N rss (at most " << shortNumber(calibration.force_noise_bound, 3)
      << " N)\n";
  printIdentification(fit, "calibrate", log);
  requireSomethingIdentified(fit, options.data);

  result.corner_damper_overrides = cornersOverridingTheDamper(vehicle_path, vehicle.damper);
  for (const std::string& name : result.corner_damper_overrides) {
    log << "calibrate: warning: corners." << name << " overrides damper values of the base [damper]; the override is kept\n";
  }
  if (options.output.empty()) std::filesystem::create_directories(std::filesystem::path(result.output).parent_path());
  const std::string text = ident::replaceDamperTable(
      original, calibratedTable(calibration, vehicle_path, options.data, result.corner_damper_overrides), vehicle_path);
  writeCalibratedFile(result.output, text, fit.damper);
  log << "calibrate: wrote " << result.output << "\n";
  if (!options.fit_csv.empty()) {
    writeFitSeries(fit, options.fit_csv, "F_derived");
    log << "calibrate: wrote the model-versus-derived-force series to " << options.fit_csv << "\n";
  }
  return result;
}

io::Json summaryJson(const CalibrateResult& result, const std::string& data) {
  const ident::CalibrationResult& calibration = result.calibration;
  io::Json summary;
  summary["data"] = data;
  summary["vehicle"] = io::dataFileLabel(result.vehicle_path);
  summary["output"] = result.output;
  summary["m_s"] = calibration.m_s;
  summary["k_s"] = calibration.k_s;
  summary["nonlinear_spring"] = calibration.nonlinear_spring;
  summary["z_def_noise"] = calibration.z_def_noise;
  summary["zs_ddot_noise"] = calibration.zs_ddot_noise;
  summary["force_noise_rss"] = calibration.force_noise_rss;
  summary["force_noise_bound"] = calibration.force_noise_bound;
  summary["corner_damper_overrides"] = result.corner_damper_overrides;
  addIdentificationJson(calibration.identification, summary);
  return summary;
}

}  // namespace lpvfe::workflow
