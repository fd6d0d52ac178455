// lpvfe mimic --dc-bar X|--dc-bar-file F --alpha X|--alpha-file F --data LOG [-o OUT.csv] [--vehicle F]
// [--json]: the bench duty cycle d_c(t) that makes a healthy ER damper deliver alpha * F_ER(d_c_bar), eq (19)
// (ident/fault_mimic.h), and a report of every sample where that force cannot be produced.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>

#include "commands.h"
#include "lpvfe/error.h"
#include "lpvfe/ident/damper_log.h"
#include "lpvfe/ident/fault_mimic.h"
#include "lpvfe/io/json.h"
#include "lpvfe/io/time_series.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/vehicle/fault_profile.h"
#include "lpvfe/vehicle/pwm.h"

namespace lpvfe::cli {
namespace {

struct MimicOptions {
  std::optional<double> dc_bar;
  std::string dc_bar_file;
  std::optional<double> alpha;
  std::string alpha_file;
  std::string data;
  std::string output;
  std::string vehicle;
  bool causal = false;
  bool json = false;
};

void checkFraction(double value, const char* option) {
  if (!(value >= 0.0 && value <= 1.0)) {
    std::string message = option;
    message += " = ";
    message += std::to_string(value);
    message += " is outside [0, 1] (a fraction, not a percentage)";
    throw InputError(message);
  }
}

std::string defaultOutput(const std::string& data) {
  return (std::filesystem::path("out") / (std::filesystem::path(data).stem().string() + "-mimic.csv")).string();
}

int runMimic(const MimicOptions& options) {
  if (options.dc_bar.has_value() == !options.dc_bar_file.empty()) {
    throw InputError("give exactly one of --dc-bar X and --dc-bar-file F (the nominal duty cycle)");
  }
  if (options.alpha.has_value() == !options.alpha_file.empty()) {
    throw InputError("give exactly one of --alpha X and --alpha-file F (the desired fault)");
  }
  if (options.dc_bar) checkFraction(*options.dc_bar, "--dc-bar");
  if (options.alpha) checkFraction(*options.alpha, "--alpha");
  const std::string vehicle_path = io::resolveVehicle(options.vehicle.empty() ? "soben-car" : options.vehicle, "");
  const vehicle::VehicleParameters vehicle = io::loadVehicle(vehicle_path);

  ident::DamperLogOptions log_options;
  log_options.require_force = false;
  log_options.require_duty = false;
  log_options.causal_rate = options.causal;
  const ident::DamperLog log = ident::readDamperLog(options.data, log_options);

  ident::MimicInput input;
  input.t = log.t;
  input.z_def = log.z_def;
  input.z_def_dot = log.z_def_dot;
  input.d_c_bar.resize(log.size());
  input.alpha.resize(log.size());
  if (options.dc_bar) {
    std::fill(input.d_c_bar.begin(), input.d_c_bar.end(), *options.dc_bar);
  } else {
    vehicle::PwmSpec spec;
    spec.kind = vehicle::PwmSpec::Kind::kFile;
    spec.file = options.dc_bar_file;
    const vehicle::DutyCycleSignal signal(spec);
    for (std::size_t i = 0; i < log.size(); ++i) input.d_c_bar[i] = signal.at(log.t[i]);
  }
  if (options.alpha) {
    std::fill(input.alpha.begin(), input.alpha.end(), *options.alpha);
  } else {
    vehicle::FaultSpec spec;
    spec.kind = vehicle::FaultSpec::Kind::kFile;
    spec.file = options.alpha_file;
    const vehicle::FaultProfile profile(spec);
    for (std::size_t i = 0; i < log.size(); ++i) input.alpha[i] = profile.alpha(log.t[i]);
  }
  const ident::MimicResult result = ident::mimicFault(input, vehicle.damper);

  io::TimeSeries out;
  const std::string output = options.output.empty() ? defaultOutput(options.data) : options.output;
  out.source = output;
  out.add("t", result.t);
  out.add("d_c_bar", result.d_c_bar);
  out.add("alpha_desired", result.alpha);
  out.add("d_c", result.d_c);
  std::vector<double> feasible(result.t.size()), status(result.t.size());
  for (std::size_t i = 0; i < result.t.size(); ++i) {
    feasible[i] = result.feasible(i) ? 1.0 : 0.0;
    status[i] = static_cast<double>(static_cast<int>(result.status[i]));
  }
  out.add("feasible", std::move(feasible));
  out.add("force_error", result.force_error);
  out.add("status", std::move(status));
  out.add("force_target", result.force_target);
  out.add("F_ER_nominal", result.force_nominal);
  out.add("F_ER_mimic", result.force_mimic);
  if (options.output.empty()) std::filesystem::create_directories(std::filesystem::path(output).parent_path());
  io::writeTimeSeries(out, output);

  const std::size_t n = result.t.size();
  const double share = n > 0 ? static_cast<double>(result.infeasible) / static_cast<double>(n) : 0.0;
  std::cerr << "mimic: " << n << " samples of " << options.data << ", damper of " << vehicle_path << "; z_def_dot "
            << log.rate_source << "\n";
  std::cerr << "mimic: " << result.infeasible << " infeasible samples (" << 100.0 * share
            << " %): wrong sign " << result.wrong_sign << ", saturation " << result.saturation << ", no motion "
            << result.no_motion << "; max |force_error| " << result.max_abs_force_error << " N, rms "
            << result.rms_force_error << " N\n";
  const std::size_t shown = std::min<std::size_t>(result.stretches.size(), 10);
  for (std::size_t i = 0; i < shown; ++i) {
    const ident::InfeasibleStretch& s = result.stretches[i];
    std::cerr << "mimic:   t = " << s.t_start << " .. " << s.t_end << " s: " << s.samples
              << " samples, worst force_error " << s.worst_force_error << " N\n";
  }
  if (result.stretches.size() > shown) {
    std::cerr << "mimic:   ... and " << result.stretches.size() - shown << " more stretches (see " << output << ")\n";
  }
  std::cerr << "mimic: wrote " << output << "\n";
  if (options.json) {
    io::Json summary;
    summary["data"] = options.data;
    summary["output"] = output;
    summary["vehicle"] = vehicle_path;
    summary["samples"] = n;
    summary["infeasible"] = result.infeasible;
    summary["infeasible_fraction"] = share;
    summary["wrong_sign"] = result.wrong_sign;
    summary["saturation"] = result.saturation;
    summary["no_motion"] = result.no_motion;
    summary["max_abs_force_error"] = result.max_abs_force_error;
    summary["rms_force_error"] = result.rms_force_error;
    io::Json stretches = io::Json::array();
    for (std::size_t i = 0; i < std::min<std::size_t>(result.stretches.size(), 100); ++i) {
      const ident::InfeasibleStretch& s = result.stretches[i];
      stretches.push_back({{"t_start", s.t_start}, {"t_end", s.t_end}, {"samples", s.samples},
                           {"worst_force_error", s.worst_force_error}});
    }
    summary["stretches"] = stretches;
    summary["stretch_count"] = result.stretches.size();
    std::cout << io::toJsonLine(summary) << "\n";
  }
  return 0;
}

}  // namespace

void registerMimic(CLI::App& app) {
  static MimicOptions options;
  auto* sub = app.add_subcommand("mimic", "Duty cycle that mimics a damper fault on the bench (eq 19)");
  sub->add_option("--dc-bar", options.dc_bar, "nominal duty cycle d_c_bar, a fraction in [0, 1]");
  sub->add_option("--dc-bar-file", options.dc_bar_file, "nominal duty cycle as a CSV with t, d_c (held)");
  sub->add_option("--alpha", options.alpha, "desired loss of effectiveness alpha in [0, 1]");
  sub->add_option("--alpha-file", options.alpha_file, "desired alpha(t) as a CSV with t, alpha (interpolated)");
  sub->add_option("--data", options.data, "log with t, z_def (and optionally z_def_dot), .csv or .mat")->required();
  sub->add_option("-o,--output", options.output, "output CSV or MAT (default out/<log>-mimic.csv)");
  sub->add_option("--vehicle", options.vehicle, "vehicle file or built-in name giving the damper (default soben-car)");
  sub->add_flag("--causal", options.causal, "derive z_def_dot with the causal (real-time) filter, not zero-phase");
  sub->add_flag("--json", options.json, "print a one-line JSON summary on stdout");
  addCommand(sub, [] { return guarded("mimic", &options.json, [] { return runMimic(options); }); });
}

}  // namespace lpvfe::cli
