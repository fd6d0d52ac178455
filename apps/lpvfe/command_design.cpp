// lpvfe design [--vehicle F] [--config F] [-o GAINS] [--json] [--export-sdp FILE]: synthesises the LPV
// observer for a vehicle (lpv/observer_synthesis.h), verifies it independently on a dense rho grid
// (lpv/verification.h) and writes the gains file (io/gains_file.h). A design whose verification fails where
// it claims its guarantee is not written (exit 1). Settings that contradict each other are bad input (exit
// 2, naming the file and key). --export-sdp FILE writes every SDP the design solves, in solve order k, as
// FILE-<k>-<what>.dat-s (exactly as handed to CSDP: scaled) and FILE-<k>-<what>.original.dat-s (the
// caller's variables and units); a trailing ".dat-s" of FILE is dropped first (docs/synthesis.md).
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <vector>

#include "command_api.h"
#include "commands.h"
#include "lpvfe/vehicle/er_damper.h"
#include "lpvfe/error.h"
#include "lpvfe/io/design_config.h"
#include "lpvfe/io/json.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/lpv/gains_export.h"

namespace lpvfe::cli {
namespace {

lpv::SynthesisSettings settingsFrom(const io::DesignConfig& c) {
  lpv::SynthesisSettings s;
  s.scheduling = c.scheduling == "banded" ? lpv::Scheduling::kBanded : lpv::Scheduling::kPaperVertex;
  s.objective = c.objective == "fixed-hinf" ? lpv::Objective::kFixedHinf : lpv::Objective::kWeightedSum;
  s.gamma_inf = c.gamma_inf;
  s.gamma_inf_factor = c.gamma_inf_factor;
  s.theta = c.theta;
  s.rho_max = c.rho_max;
  s.rho_eps = c.rho_eps;
  s.decay_rate = c.decay_rate;
  s.max_pole_magnitude = c.max_pole_magnitude;
  s.solver.margin = c.margin;
  s.pole_disk_center = c.pole_disk_center;
  s.min_damping_ratio = c.min_damping_ratio;
  return s;
}

std::string number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

// Cross-key checks the config reader cannot make alone (some values resolve against the vehicle).
void checkSettings(const io::DesignConfig& config, const lpv::SynthesisSettings& s, double force_range) {
  const std::string file = config.source.empty() ? std::string("the built-in design settings") : config.source;
  const auto fail = [&](const std::string& key, const std::string& what) {
    throw InputError(file + ": key 'synthesis." + key + "' " + what);
  };
  const double rho_max = s.rho_max > 0.0 ? s.rho_max : force_range;
  const double rho_eps = s.rho_eps > 0.0 ? s.rho_eps : 0.1 * rho_max;
  if (s.scheduling == lpv::Scheduling::kBanded) {
    if (rho_eps >= rho_max)
      fail("rho_eps", "(" + number(rho_eps) + " N) must be below rho_max (" + number(rho_max) + " N): the design interval [rho_eps, rho_max] is empty");
    if (rho_eps < 1e-6 * rho_max)
      fail("rho_eps", "(" + number(rho_eps) + " N) is below 1e-6 rho_max (" + number(rho_max) + " N): a degenerate rho grid reaching rho = 0, where alpha is unobservable");
  }
  if (s.max_pole_magnitude > 0.0 && s.pole_disk_center == 0.0 && s.decay_rate >= s.max_pole_magnitude)
    fail("decay_rate", "(" + number(s.decay_rate) + " 1/s) must be below max_pole_magnitude (" + number(s.max_pole_magnitude) +
                           " rad/s): no eigenvalue can have real part < -decay_rate and modulus < max_pole_magnitude");
  if (s.objective == lpv::Objective::kWeightedSum && s.gamma_inf > 0.0)
    fail("gamma_inf", "(" + number(s.gamma_inf) + " 1/m) is set but objective = \"weighted-sum\" makes gamma_inf a variable: remove one of them");
}

// The hook of --export-sdp: FILE-<k>-<what>.dat-s as solved and .original.dat-s in the caller's scaling.
lpv::SolveHook exportHook(const std::string& file, std::vector<std::string>& written) {
  std::string stem = file;
  const std::string suffix = ".dat-s";
  if (stem.size() > suffix.size() && stem.compare(stem.size() - suffix.size(), suffix.size(), suffix) == 0)
    stem.resize(stem.size() - suffix.size());
  return [stem, &written](const std::string& name, const lmi::Problem& problem, const lmi::SolverOptions& solver) {
    const std::string as_solved = stem + "-" + name + ".dat-s", original = stem + "-" + name + ".original.dat-s";
    problem.exportSdpa(as_solved, lmi::SdpaForm::kAsSolved, solver);
    problem.exportSdpa(original, lmi::SdpaForm::kOriginal, solver);
    written.push_back(as_solved);
    written.push_back(original);
  };
}

// --export-sdp FILE of the `design` subcommand ("" = none). Not in DesignOptions: `reproduce` builds those
// by aggregate initialisation and never exports.
std::string& exportSdpFile() {
  static std::string file;
  return file;
}

double seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int runDesign(const DesignOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const std::string vehicle_file = io::resolveVehicle(options.vehicle, "");
  const vehicle::VehicleParameters vehicle = io::loadVehicle(vehicle_file);
  const io::DesignConfig config = options.config.empty() ? io::DesignConfig{} : io::loadDesignConfig(options.config);
  const lpv::RoadModel road = config.road_kind == "sine" ? lpv::sineRoadModel(2.0 * M_PI * config.road_frequency)
                                                         : lpv::firstOrderRoadModel(config.road_corner);
  const lpv::AugmentedModel model = lpv::buildAugmentedModel(
      vehicle.corner, road, lpv::NoiseWeights{config.noise_z_def, config.noise_zs_ddot, config.noise_road, config.noise_force});
  lpv::SynthesisSettings settings = settingsFrom(config);
  if (settings.rho_max > vehicle.damper.force_max) {
    throw InputError((config.source.empty() ? std::string("design") : config.source) + ": key 'synthesis.rho_max' (" +
                     std::to_string(settings.rho_max) + " N) exceeds the damper's force_max (" +
                     std::to_string(vehicle.damper.force_max) + " N in " + vehicle_file + ")");
  }
  checkSettings(config, settings, vehicle::forceRange(vehicle.damper));
  std::cerr << "design: " << vehicle.name << " (" << vehicle_file << "), " << lpv::toString(settings.scheduling)
            << " scheduling, " << lpv::toString(settings.objective) << ", road model " << road.name << "\n";
  std::vector<std::string> exported;
  if (!exportSdpFile().empty()) {
    const std::filesystem::path parent = std::filesystem::path(exportSdpFile()).parent_path();
    if (!parent.empty() && !std::filesystem::is_directory(parent))
      throw InputError("--export-sdp " + exportSdpFile() + ": directory " + parent.string() + " does not exist");
  }
  lpv::ObserverDesign design;
  try {
    design = lpv::synthesizeObserver(model, vehicle::forceRange(vehicle.damper), settings,
                                     exportSdpFile().empty() ? lpv::SolveHook{} : exportHook(exportSdpFile(), exported));
  } catch (const std::invalid_argument& error) {  // a setting the checks above did not catch
    throw InputError((config.source.empty() ? std::string("design settings") : config.source) + ": " + error.what());
  }
  for (const std::string& file : exported) std::cerr << "design: wrote " << file << "\n";
  std::cerr << "design: " << design.summary.BriefReport() << " (" << design.solves << " solves)\n";
  if (!design.ok()) {
    std::cerr << "design: failed: " << design.failure << "\n";
    return 1;
  }
  std::cerr << "design: verifying on " << config.verification_points << " frozen rho values (" << seconds(start) << " s)\n";
  const lpv::VerificationReport report = lpv::verifyDesign(design, config.verification_points);
  lpv::GainsExportOptions export_options;
  export_options.sample_time = config.sample_time;
  export_options.vehicle_file = vehicle_file;
  const io::GainsFile gains = lpv::toGainsFile(design, report, vehicle, export_options);

  std::cerr << "design: trace(N) = " << design.trace_n << " (||T_nu||_2 <= " << design.gammaH2()
            << "), gamma_inf = " << design.gamma_inf << " 1/m";
  if (design.trace_n_minimum > 0.0)
    std::cerr << " (automatic: the smallest level with trace(N) <= " << settings.gamma_inf_factor << " x its minimum "
              << design.trace_n_minimum << "; every level > 0 is reachable, the smallest reachable is "
              << design.gamma_inf_minimum << ")";
  if (design.certified.ok())
    std::cerr << "\ndesign: certified for these gains (own Lyapunov matrix each): ||T_nu||_2 <= " << design.certified.h2
              << " (" << design.certified.h2 / report.worst_h2_in_scope << " x the worst frozen), ||T_dw||_inf <= "
              << design.certified.hinf << " 1/m (" << design.certified.hinf / report.worst_hinf_in_scope << " x)";
  std::cerr << "\ndesign: verification: " << report.failures_in_scope << " failures where guaranteed, "
            << report.failures_out_of_scope << " outside; worst decay in scope " << -report.worst_abscissa_in_scope
            << " 1/s (beta = " << design.settings.decay_rate << ")\n"
            << "design: " << design.guarantee() << "\n";
  if (!report.guaranteeHolds()) {
    std::cerr << "design: the independent verification contradicts the LMI certificate at " << report.failures_in_scope
              << " points; the gains are not written (see lpvfe analyze on a paper-vertex design for the table)\n";
    return 1;
  }
  if (options.output == DesignOptions{}.output) std::filesystem::create_directories("out");
  io::writeGainsFile(gains, options.output);
  std::cerr << "design: wrote " << options.output << " (FOH table of " << gains.rho_grid.size()
            << " rho points, interpolation error " << gains.interpolation_error << ") in " << seconds(start) << " s\n";
  if (options.json) {
    io::Json j;
    j["gains"] = options.output;
    j["vehicle"] = vehicle.name;
    j["scheduling"] = lpv::toString(design.settings.scheduling);
    j["objective"] = lpv::toString(design.settings.objective);
    j["rho_max"] = design.settings.rho_max;
    j["rho_eps"] = gains.rho_eps;
    j["decay_rate"] = design.settings.decay_rate;
    j["trace_n"] = design.trace_n;
    j["gamma_h2"] = design.gammaH2();
    j["gamma_inf"] = design.gamma_inf;
    j["gamma_inf_minimum"] = design.gamma_inf_minimum;
    j["gamma_inf_automatic"] = design.trace_n_minimum > 0.0;
    j["trace_n_minimum"] = design.trace_n_minimum;
    j["margin"] = design.settings.solver.margin;
    j["solves"] = design.solves;
    // Bound over the worst frozen norm in scope: how conservative each certificate is (1 = tight).
    j["h2_bound_ratio"] = report.worst_h2_in_scope > 0.0 ? design.gammaH2() / report.worst_h2_in_scope : 0.0;
    j["hinf_bound_ratio"] = report.worst_hinf_in_scope > 0.0 ? design.gamma_inf / report.worst_hinf_in_scope : 0.0;
    // The delivered gains' own bounds (lpv/certified_bounds.h; null if not certified) and their ratios.
    j["certified_h2"] = design.certified.ok() ? io::Json(design.certified.h2) : io::Json();
    j["certified_hinf"] = design.certified.ok() ? io::Json(design.certified.hinf) : io::Json();
    j["certified_h2_ratio"] = design.certified.ok() && report.worst_h2_in_scope > 0.0 ? io::Json(design.certified.h2 / report.worst_h2_in_scope) : io::Json();
    j["certified_hinf_ratio"] = design.certified.ok() && report.worst_hinf_in_scope > 0.0 ? io::Json(design.certified.hinf / report.worst_hinf_in_scope) : io::Json();
    j["sdp_files"] = exported;
    j["solver"] = {{"status", lmi::toString(design.summary.status)},
                   {"iterations", design.summary.iterations},
                   {"primal_objective", design.summary.primal_objective},
                   {"dual_objective", design.summary.dual_objective},
                   {"relative_gap", design.summary.relative_gap},
                   {"wall_time", design.summary.wall_time_seconds}};
    j["verification"] = {{"points", report.points.size()},
                         {"failures_in_scope", report.failures_in_scope},
                         {"failures_out_of_scope", report.failures_out_of_scope},
                         {"worst_abscissa_in_scope", report.worst_abscissa_in_scope},
                         {"worst_h2_in_scope", report.worst_h2_in_scope},
                         {"worst_hinf_in_scope", report.worst_hinf_in_scope}};
    j["guarantee"] = design.guarantee();
    std::cout << j.dump() << "\n";
  }
  return 0;
}

void registerDesign(CLI::App& app) {
  static DesignOptions options;
  auto* sub = app.add_subcommand("design", "Synthesise and verify the LPV observer; write its gains file");
  sub->add_option("--vehicle", options.vehicle, "vehicle file or built-in name")->capture_default_str();
  sub->add_option("--config", options.config, "design configuration (TOML; designs/default.toml lists every key)");
  sub->add_option("-o,--output", options.output, "gains file to write")->capture_default_str();
  sub->add_flag("--json", options.json, "print a one-line JSON summary on stdout");
  sub->add_option("--export-sdp", exportSdpFile(),
                  "write every SDP solved as FILE-<k>-<what>.dat-s (as solved) and .original.dat-s (SDPA sparse format)");
  addCommand(sub, [] { return guarded("design", &options.json, [] { return runDesign(options); }); });
}

}  // namespace lpvfe::cli
