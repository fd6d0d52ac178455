#include "lpvfe/workflow/mimic.h"

#include <algorithm>
#include <filesystem>

#include "lpvfe/error.h"
#include "lpvfe/ident/damper_log.h"
#include "lpvfe/io/time_series.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/vehicle/fault_profile.h"
#include "lpvfe/vehicle/pwm.h"

namespace lpvfe::workflow {
namespace {

void checkFraction(double value, const char* option) {
  if (!(value >= 0.0 && value <= 1.0)) {
    std::string message = option;
    message += " = ";
    message += std::to_string(value);
    message += " is outside [0, 1] (a fraction, not a percentage)";
    throw InputError(message);
  }
}

// The nominal duty cycle and the desired fault at the log's times.
ident::MimicInput mimicInput(const MimicOptions& options, const ident::DamperLog& log) {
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
  return input;
}

io::TimeSeries mimicSeries(const ident::MimicResult& result, const std::string& output) {
  io::TimeSeries out;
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
  return out;
}

}  // namespace

MimicResult mimic(const MimicOptions& options, std::ostream& log) {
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
  const ident::DamperLog damper_log = ident::readDamperLog(options.data, log_options);
  MimicResult run{vehicle_path, options.output, ident::mimicFault(mimicInput(options, damper_log), vehicle.damper)};
  if (run.output.empty()) run.output = (std::filesystem::path("out") / (std::filesystem::path(options.data).stem().string() + "-mimic.csv")).string();
  const std::string& output = run.output;
  const ident::MimicResult& result = run.mimic;
  if (options.output.empty()) std::filesystem::create_directories(std::filesystem::path(output).parent_path());
  io::writeTimeSeries(mimicSeries(result, output), output);
  const std::size_t n = result.t.size();
  const double share = n > 0 ? static_cast<double>(result.infeasible) / static_cast<double>(n) : 0.0;
  log << "mimic: " << n << " samples of " << options.data << ", damper of " << io::dataFileLabel(vehicle_path) << "; z_def_dot "
      << damper_log.rate_source << "\n";
  log << "mimic: " << result.infeasible << " infeasible samples (" << 100.0 * share
      << " %): wrong sign " << result.wrong_sign << ", saturation " << result.saturation << ", no motion "
      << result.no_motion << "; max |force_error| " << result.max_abs_force_error << " N, rms "
      << result.rms_force_error << " N\n";
  const std::size_t shown = std::min<std::size_t>(result.stretches.size(), 10);
  for (std::size_t i = 0; i < shown; ++i) {
    const ident::InfeasibleStretch& s = result.stretches[i];
    log << "mimic:   t = " << s.t_start << " .. " << s.t_end << " s: " << s.samples
        << " samples, worst force_error " << s.worst_force_error << " N\n";
  }
  if (result.stretches.size() > shown) {
    log << "mimic:   ... and " << result.stretches.size() - shown << " more stretches (see " << output << ")\n";
  }
  log << "mimic: wrote " << output << "\n";
  return run;
}

io::Json summaryJson(const MimicResult& run, const std::string& data) {
  const ident::MimicResult& result = run.mimic;
  const std::size_t n = result.t.size();
  const double share = n > 0 ? static_cast<double>(result.infeasible) / static_cast<double>(n) : 0.0;
  io::Json summary;
  summary["data"] = data;
  summary["output"] = run.output;
  summary["vehicle"] = io::dataFileLabel(run.vehicle_path);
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
  return summary;
}

}  // namespace lpvfe::workflow
