// lpvfe calibrate --vehicle V --data HEALTHY_LOG [-o V_CALIBRATED] [--fit-csv F] [--map NAME=COLUMN] [--json]:
// the ER damper's parameters from a drive with a healthy damper, measured with the car's own sensors only
// (t, z_def, zs_ddot, d_c, optionally z_def_dot): the force balance gives the damper force,
// F = -(m_s zs_ddot + F_spring(z_def)) with m_s and the spring of V, and the identification fits it
// (ident/damper_calibration.h). Writes V whole with its [damper] table replaced by the calibrated one.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "command_api.h"
#include "commands.h"
#include "log_columns.h"
#include "damper_report.h"
#include "lpvfe/error.h"
#include "lpvfe/ident/damper_calibration.h"
#include "lpvfe/io/atomic_file.h"
#include "lpvfe/io/output_guard.h"
#include "lpvfe/io/json.h"
#include "lpvfe/io/time_series.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/version.h"

namespace lpvfe::cli {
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
      << (calibration.nonlinear_spring ? ", nonlinear [spring]" : "") << ") of " << oneLine(vehicle_path)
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

std::string defaultOutput(const std::string& vehicle_path) {
  return (std::filesystem::path("out") / (std::filesystem::path(vehicle_path).stem().string() + "-calibrated.toml"))
      .string();
}

}  // namespace

int runCalibrate(const CalibrateOptions& options) {
  const std::string vehicle_path = io::resolveVehicle(options.vehicle, "");
  const vehicle::VehicleParameters vehicle = io::loadVehicle(vehicle_path);
  const std::string original = readText(vehicle_path);
  io::TimeSeries series = io::readTimeSeries(options.data);
  applyMaps(series, options.maps);

  ident::CalibrationOptions calibration_options;
  if (options.rate != "estimator" && options.rate != "filter") {
    throw InputError("--rate '" + options.rate + "': expected estimator or filter");
  }
  calibration_options.estimator_rate = options.rate == "estimator";
  calibration_options.identification = ident::calibrationIdentificationDefaults(calibration_options.estimator_rate);
  ident::IdentificationOptions& fit = calibration_options.identification;
  fit.loss = ident::parseRobustLoss(options.loss);
  if (!(options.loss_scale >= 0.0)) throw InputError("--loss-scale must be >= 0 N (0: automatic)");
  fit.loss_scale = options.loss_scale;
  // Not given: the defaults for the rate (the option checks refuse a given value outside the range).
  if (options.max_relative_error > 0.0) fit.max_relative_standard_error = options.max_relative_error;
  if (options.uncertain_sign >= 0.0) fit.uncertain_sign_threshold = options.uncertain_sign;
  fit.prior_source = vehicle_path;
  fit.force_limit = ident::parseForceLimitMode(options.force_limit);
  calibration_options.log.derivative_cutoff_hz = options.derivative_cutoff;
  // The damper table can only be replaced in place if the file has one (checked before the fit).
  ident::replaceDamperTable(original, "[damper]\n", vehicle_path);
  // An output that is an input (the log, or the vehicle file itself) is refused before the fit.
  const std::string output = options.output.empty() ? defaultOutput(vehicle_path) : options.output;
  io::refuseOverwritingInputs(output, "-o", {{"--data", options.data}, {"--vehicle", vehicle_path}}, false);
  io::refuseOverwritingInputs(options.fit_csv, "--fit-csv",
                              {{"--data", options.data}, {"--vehicle", vehicle_path}, {"-o", output}}, false);

  std::cerr << "calibrate: deriving the damper force from " << series.rows() << " samples of " << options.data
            << " with m_s = " << vehicle.corner.m_s << " kg, k_s = " << vehicle.corner.k_s << " N/m of "
            << vehicle_path << "\n";
  const ident::CalibrationResult calibration = ident::calibrateDamper(series, vehicle, calibration_options);
  const ident::IdentificationResult& result = calibration.identification;
  std::cerr << "calibrate: sensor noise from the log: z_def " << shortNumber(calibration.z_def_noise, 3)
            << " m, zs_ddot <= " << shortNumber(calibration.zs_ddot_noise, 3) << " m/s^2: derived force noise about "
            << shortNumber(calibration.force_noise_rss, 3) << " N rss (at most "
            << shortNumber(calibration.force_noise_bound, 3) << " N)\n";
  printIdentification(result, "calibrate", std::cerr);
  requireSomethingIdentified(result, options.data);

  const std::vector<std::string> overriding = cornersOverridingTheDamper(vehicle_path, vehicle.damper);
  for (const std::string& name : overriding) {
    std::cerr << "calibrate: warning: corners." << name
              << " overrides damper values of the base [damper]; the override is kept\n";
  }
  if (options.output.empty()) std::filesystem::create_directories(std::filesystem::path(output).parent_path());
  const std::string text =
      ident::replaceDamperTable(original, calibratedTable(calibration, vehicle_path, options.data, overriding), vehicle_path);
  io::replaceFileAtomically(output, [&](const std::string& temporary) {
    {
      std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
      out << text;
      out.flush();
      out.close();
      if (!out) throw std::runtime_error(temporary + ": could not write the calibrated vehicle file");
    }
    // Every byte on disk (a full disk can cut a write short without the stream noticing), then the damper
    // it reads back as (a failure there is a bug, exit 1).
    if (readText(temporary) != text) {
      throw std::runtime_error(temporary + ": the calibrated vehicle file was not written whole (disk full?)");
    }
    vehicle::VehicleParameters check;
    try {
      check = io::loadVehicle(temporary);
    } catch (const InputError& error) {
      throw std::runtime_error(std::string("the calibrated vehicle file does not read back: ") + error.what());
    }
    const vehicle::DamperParameters& d = result.damper;
    if (check.damper.k_nom != d.k_nom || check.damper.c_nom != d.c_nom || check.damper.beta1 != d.beta1 ||
        check.damper.beta2 != d.beta2 || check.damper.tau != d.tau || check.damper.force_max != d.force_max) {
      throw std::runtime_error("the calibrated vehicle file reads back with other damper values");
    }
  });
  std::cerr << "calibrate: wrote " << output << "\n";
  if (!options.fit_csv.empty()) {
    writeFitSeries(result, options.fit_csv, "F_derived");
    std::cerr << "calibrate: wrote the model-versus-derived-force series to " << options.fit_csv << "\n";
  }
  if (options.json) {
    io::Json summary;
    summary["data"] = options.data;
    summary["vehicle"] = vehicle_path;
    summary["output"] = output;
    summary["m_s"] = calibration.m_s;
    summary["k_s"] = calibration.k_s;
    summary["nonlinear_spring"] = calibration.nonlinear_spring;
    summary["z_def_noise"] = calibration.z_def_noise;
    summary["zs_ddot_noise"] = calibration.zs_ddot_noise;
    summary["force_noise_rss"] = calibration.force_noise_rss;
    summary["force_noise_bound"] = calibration.force_noise_bound;
    summary["corner_damper_overrides"] = overriding;
    addIdentificationJson(result, summary);
    std::cout << io::toJsonLine(summary) << "\n";
  }
  return 0;
}

void registerCalibrate(CLI::App& app) {
  static CalibrateOptions options;
  auto* sub = app.add_subcommand(
      "calibrate", "Calibrate the ER damper model from a healthy drive without a force sensor (force balance)");
  sub->add_option("--vehicle", options.vehicle, "vehicle file (or built-in name) giving m_s and the spring; "
                                                "written again with the calibrated [damper]")
      ->required();
  sub->add_option("--data", options.data,
                  "log of a drive with a healthy damper: t, z_def, zs_ddot, d_c (and z_def_dot if logged), .csv or .mat")
      ->required();
  sub->add_option("-o,--output", options.output,
                  "the calibrated vehicle file to write (default out/<vehicle>-calibrated.toml)");
  sub->add_option("--fit-csv", options.fit_csv, "write t, F_derived, F_model here");
  sub->add_option("--map", options.maps, "rename a log column: NAME=COLUMN (repeatable)");
  sub->add_option("--loss", options.loss, "robust loss: huber (default), cauchy or squared");
  sub->add_option("--loss-scale", options.loss_scale, "robust loss scale, N (default: from a MAD of the initial fit)");
  sub->add_option("--rate", options.rate,
                  "z_def_dot when the log has none: estimator (default: the run-time estimator's centred fit, so the\n"
                  "calibrated model is the one the observer evaluates) or filter (the identification's zero-phase\n"
                  "filter: the physical parameters)")
      ->capture_default_str();
  sub->add_option("--derivative-cutoff", options.derivative_cutoff,
                  "cutoff of the z_def_dot filter (--rate filter), Hz (default: chosen from 50, 100, 150, 200 Hz by the fit)");
  sub->add_option("--max-relative-error", options.max_relative_error,
                  "relative standard error above which a parameter is not identifiable and is kept at the\n"
                  "vehicle file's value (default: 0.5 with --rate estimator, 0.1 with --rate filter)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--uncertain-sign", options.uncertain_sign,
                  "where |z_def_dot| is below this many times its noise, its sign is uncertain, and the model\n"
                  "restarts there from the derived force (0: off; default: off with --rate estimator, 2 with\n"
                  "--rate filter; docs/identification.md)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--force-limit", options.force_limit,
                  "identify (default: no limit or a limit value, from the data) or prior (the file's force_max, held)");
  sub->add_flag("--json", options.json, "print a one-line JSON summary on stdout");
  addCommand(sub, [] { return guarded("calibrate", &options.json, [] { return runCalibrate(options); }); });
}

}  // namespace lpvfe::cli
