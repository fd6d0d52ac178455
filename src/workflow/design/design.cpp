#include "lpvfe/workflow/design/design.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "lpvfe/error.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/lpv/augmented_model.h"
#include "lpvfe/vehicle/er_damper.h"

namespace lpvfe::workflow {
namespace {

// Cross-key checks the config reader cannot make alone (some values resolve against the vehicle). The
// messages are built in a stream: GCC 12 warns falsely (-Wrestrict) on long "literal" + std::string chains.
void checkSettings(const io::DesignConfig& config, const lpv::SynthesisSettings& s, double force_range) {
  const std::string file = config.source.empty() ? std::string("the built-in design settings") : config.source;
  std::ostringstream what;
  const auto fail = [&](const std::string& key) {
    std::ostringstream message;
    message << file << ": key 'synthesis." << key << "' " << what.str();
    throw InputError(message.str());
  };
  const double rho_max = s.rho_max > 0.0 ? s.rho_max : force_range;
  const double rho_eps = s.rho_eps > 0.0 ? s.rho_eps : 0.1 * rho_max;
  if (s.scheduling == lpv::Scheduling::kBanded) {
    if (rho_eps >= rho_max) {
      what << "(" << rho_eps << " N) must be below rho_max (" << rho_max << " N): the design interval [rho_eps, rho_max] is empty";
      fail("rho_eps");
    }
    if (rho_eps < 1e-6 * rho_max) {
      what << "(" << rho_eps << " N) is below 1e-6 rho_max (" << rho_max
           << " N): a degenerate rho grid reaching rho = 0, where alpha is unobservable";
      fail("rho_eps");
    }
  }
  if (s.max_pole_magnitude > 0.0 && s.pole_disk_center == 0.0 && s.decay_rate >= s.max_pole_magnitude) {
    what << "(" << s.decay_rate << " 1/s) must be below max_pole_magnitude (" << s.max_pole_magnitude
         << " rad/s): no eigenvalue can have real part < -decay_rate and modulus < max_pole_magnitude";
    fail("decay_rate");
  }
  if (s.objective == lpv::Objective::kWeightedSum && s.gamma_inf > 0.0) {
    what << "(" << s.gamma_inf << " 1/m) is set but objective = \"weighted-sum\" makes gamma_inf a variable: remove one of them";
    fail("gamma_inf");
  }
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

double seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Cross-key checks against the vehicle, then the synthesis; an SDP export directory that does not exist is
// bad input before any solve.
lpv::ObserverDesign synthesize(const io::DesignConfig& config, DesignResult& result, const DesignOptions& options,
                               std::ostream& log) {
  const lpv::RoadModel road = config.road_kind == io::RoadKind::kSine ? lpv::sineRoadModel(2.0 * M_PI * config.road_frequency)
                                                                      : lpv::firstOrderRoadModel(config.road_corner);
  const lpv::AugmentedModel model = lpv::buildAugmentedModel(
      result.vehicle.corner, road, lpv::NoiseWeights{config.noise_z_def, config.noise_zs_ddot, config.noise_road, config.noise_force});
  const lpv::SynthesisSettings& settings = result.settings;
  if (settings.rho_max > result.vehicle.damper.force_max) {
    throw InputError((config.source.empty() ? std::string("design") : config.source) + ": key 'synthesis.rho_max' (" +
                     std::to_string(settings.rho_max) + " N) exceeds the damper's force_max (" +
                     std::to_string(result.vehicle.damper.force_max) + " N in " + io::dataFileLabel(result.vehicle_file) + ")");
  }
  checkSettings(config, settings, vehicle::forceRange(result.vehicle.damper));
  log << "design: " << result.vehicle.name << " (" << io::dataFileLabel(result.vehicle_file) << "), " << io::toName(settings.scheduling)
      << " scheduling, " << io::toName(settings.objective) << ", road model " << io::toName(road.kind) << "\n";
  if (!options.export_sdp.empty()) {
    const std::filesystem::path parent = std::filesystem::path(options.export_sdp).parent_path();
    if (!parent.empty() && !std::filesystem::is_directory(parent))
      throw InputError("--export-sdp " + options.export_sdp + ": directory " + parent.string() + " does not exist");
  }
  try {
    return lpv::synthesizeObserver(model, vehicle::forceRange(result.vehicle.damper), settings,
                                   options.export_sdp.empty() ? lpv::SolveHook{} : exportHook(options.export_sdp, result.sdp_files));
  } catch (const std::invalid_argument& error) {  // a setting the checks above did not catch
    throw InputError((config.source.empty() ? std::string("design settings") : config.source) + ": " + error.what());
  }
}

void logBounds(const DesignResult& result, std::ostream& log) {
  const lpv::ObserverDesign& design = result.design;
  const lpv::VerificationReport& report = result.report;
  log << "design: trace(N) = " << design.trace_n << " (||T_nu||_2 <= " << design.gammaH2()
      << "), gamma_inf = " << design.gamma_inf << " 1/m";
  if (design.trace_n_minimum > 0.0) {
    log << " (automatic: the smallest level with trace(N) <= " << result.settings.gamma_inf_factor << " x its minimum "
        << design.trace_n_minimum << "; ";
    if (design.gamma_inf_minimum > 0.0) log << "the smallest reachable level is " << design.gamma_inf_minimum << " 1/m)";
    else log << "every level > 0 is reachable, the smallest reachable is 0)";
  }
  if (design.settings.performance_output == io::PerformanceOutput::kAllStates)
    log << "\ndesign: performance output all-states (E = I in the scaled coordinates): trace(N) and gamma_inf bound every"
        << " error state's channel, e_alpha's among them";
  if (design.certified.ok())
    log << "\ndesign: certified for these gains (own Lyapunov matrix each): ||T_nu||_2 <= " << design.certified.h2
        << " (" << design.certified.h2 / report.worst_h2_in_scope << " x the worst frozen), ||T_dw||_inf <= "
        << design.certified.hinf << " 1/m (" << design.certified.hinf / report.worst_hinf_in_scope << " x)";
  log << "\ndesign: verification: " << report.failures_in_scope << " failures where guaranteed, "
      << report.failures_out_of_scope << " outside; worst decay in scope " << -report.worst_abscissa_in_scope
      << " 1/s (beta = " << design.settings.decay_rate << ")\n"
      << "design: " << design.guarantee() << "\n";
}

}  // namespace

lpv::SynthesisSettings synthesisSettings(const io::DesignConfig& c) {
  lpv::SynthesisSettings s;
  s.scheduling = c.scheduling;
  s.objective = c.objective;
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
  s.performance_output = c.performance_output;
  return s;
}

DesignResult design(const DesignOptions& options, std::ostream& log) {
  const auto start = std::chrono::steady_clock::now();
  DesignResult result;
  result.vehicle_file = io::resolveVehicle(options.vehicle, "");
  result.vehicle = io::loadVehicle(result.vehicle_file);
  const io::DesignConfig config = options.config.empty() ? io::DesignConfig{} : io::loadDesignConfig(io::resolveDataFile("designs", options.config, "design configuration"));
  result.settings = synthesisSettings(config);
  result.design = synthesize(config, result, options, log);
  const lpv::ObserverDesign& design = result.design;
  for (const std::string& file : result.sdp_files) log << "design: wrote " << file << "\n";
  log << "design: " << design.summary.BriefReport() << " (" << design.solves << " solves)\n";
  if (!design.ok()) {
    log << "design: failed: " << design.failure << "\n";
    return result;
  }
  log << "design: verifying on " << config.verification_points << " frozen rho values (" << seconds(start) << " s)\n";
  result.report = lpv::verifyDesign(design, config.verification_points);
  lpv::GainsExportOptions export_options;
  export_options.sample_time = config.sample_time;
  export_options.vehicle_file = io::dataFileLabel(result.vehicle_file);  // a built-in vehicle by its name
  result.gains = lpv::toGainsFile(design, result.report, result.vehicle, export_options);
  logBounds(result, log);
  if (!result.report.guaranteeHolds()) {
    log << "design: the independent verification contradicts the LMI certificate at " << result.report.failures_in_scope
        << " points; the gains are not written (see lpvfe analyze on a paper-vertex design for the table)\n";
    return result;
  }
  if (options.output.empty()) return result;
  if (options.create_output_directory) std::filesystem::create_directories(std::filesystem::path(options.output).parent_path());
  io::writeGainsFile(result.gains, options.output);
  log << "design: wrote " << options.output << " (FOH table of " << result.gains.rho_grid.size()
      << " rho points, interpolation error " << result.gains.interpolation_error << ") in " << seconds(start) << " s\n";
  return result;
}

io::Json summaryJson(const DesignResult& result, const std::string& output) {
  const lpv::ObserverDesign& design = result.design;
  const lpv::VerificationReport& report = result.report;
  io::Json j;
  j["gains"] = output;
  j["vehicle"] = result.vehicle.name;
  j["scheduling"] = io::toName(design.settings.scheduling);
  j["objective"] = io::toName(design.settings.objective);
  j["performance_output"] = io::toName(design.settings.performance_output);
  j["rho_max"] = design.settings.rho_max;
  j["rho_eps"] = result.gains.rho_eps;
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
  j["sdp_files"] = result.sdp_files;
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
  return j;
}

}  // namespace lpvfe::workflow
