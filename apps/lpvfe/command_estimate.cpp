// lpvfe estimate --gains G --data LOG [-o OUT.csv] [--estimators lpv,...] [--map NAME=COLUMN]...
//                [--corner C | --full-vehicle VEHICLE] [--json]
// Runs the LPV observer (and any baselines named) on a user's logged data, exactly as online: one sample at
// a time at the gains file's sample time. The log (CSV or MAT) needs t, z_def, zs_ddot, d_c in SI units, and
// may have z_def_dot (a measured rate) and alpha (the truth, for metrics). --map renames columns
// (e.g. --map z_def=deflection_m); --corner fl selects the _fl columns of a full-vehicle run, alone;
// --full-vehicle runs all four corners (_fl, _fr, _rl, _rr), the LPV observers coupled through the body of
// the vehicle file's [full_vehicle] table (estimation/coupled_corner_observers.h). The log is
// checked first (sim/log_checks.h): bad time, wrong units and gaps are refused; NaN samples are held and
// reported. Output: the log's columns plus alpha_hat_<name>, alarm_<name>, rho_<name>, updating_<name>.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "commands.h"
#include "estimator_setup.h"
#include "lpvfe/error.h"
#include "lpvfe/io/gains_file.h"
#include "lpvfe/io/json.h"
#include "lpvfe/io/time_series.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/sim/estimation_run.h"
#include "lpvfe/sim/log_checks.h"
#include "lpvfe/sim/metrics.h"
#include "lpvfe/sim/plant_simulation.h"

namespace lpvfe::cli {
namespace {

struct EstimateOptions {
  std::string gains;
  std::string data;
  std::string output;
  std::string estimators = "lpv";
  std::vector<std::string> maps;
  std::string corner;
  std::string full_vehicle;
  bool json = false;
};

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream stream(text);
  for (std::string item; std::getline(stream, item, ',');) {
    if (!item.empty()) items.push_back(item);
  }
  return items;
}

void applyMaps(io::TimeSeries& log, const std::vector<std::string>& maps) {
  for (const std::string& map : maps) {
    const auto equals = map.find('=');
    if (equals == std::string::npos || equals == 0 || equals + 1 == map.size()) {
      throw InputError("--map '" + map + "' must read NAME=COLUMN, e.g. --map z_def=deflection");
    }
    const std::string name = map.substr(0, equals), column = map.substr(equals + 1);
    const auto it = std::find(log.names.begin(), log.names.end(), column);
    if (it == log.names.end()) throw InputError(log.source + ": --map " + map + ": no column '" + column + "'");
    if (log.has(name)) throw InputError(log.source + ": --map " + map + ": the log already has a column '" + name + "'");
    *it = name;
  }
}

int runEstimate(const EstimateOptions& options) {
  const io::GainsFile gains = io::readGainsFile(options.gains);
  io::TimeSeries log = io::readTimeSeries(options.data);
  applyMaps(log, options.maps);
  const bool full = !options.full_vehicle.empty();
  const std::vector<std::string> suffixes =
      full ? std::vector<std::string>(sim::kCornerSuffixes.begin(), sim::kCornerSuffixes.end())
           : std::vector<std::string>{options.corner.empty() ? "" : "_" + options.corner};
  sim::LogReport report;
  for (const std::string& suffix : suffixes) {
    const sim::LogReport corner = sim::checkLog(log, gains.sample_time, suffix);
    report.rows = corner.rows;
    report.sample_time = corner.sample_time;
    report.filled.insert(report.filled.end(), corner.filled.begin(), corner.filled.end());
  }
  for (const auto& filled : report.filled) {
    std::cerr << "estimate: " << options.data << ": column '" << filled.column << "': " << filled.count
              << " non-finite samples held at their previous value (first at row " << filled.first_row << ")\n";
  }
  const std::vector<std::string> names = splitList(options.estimators);
  if (names.empty()) throw InputError("--estimators is empty; known: lpv, smo, ekf, lti");
  makeEstimators(names, gains);  // checks the names before any work
  // A run written by simulate (or an earlier estimate) already holds these outputs: replace them.
  for (const std::string& suffix : suffixes) {
    for (const std::string& name : names) {
      for (const char* prefix : {"alpha_hat_", "alarm_", "rho_", "updating_"}) {
        const std::string column = prefix + name + suffix;
        const auto it = std::find(log.names.begin(), log.names.end(), column);
        if (it == log.names.end()) continue;
        std::cerr << "estimate: replacing the log's column '" << column << "' with this run's\n";
        log.columns.erase(log.columns.begin() + (it - log.names.begin()));
        log.names.erase(it);
      }
    }
  }
  std::vector<std::string> per_corner = names;
  if (full && std::erase(per_corner, std::string("lpv")) > 0) {
    sim::runCoupledLpv(log, gains, io::loadFullVehicle(io::resolveVehicle(options.full_vehicle, "")), defaultAlarm(),
                       gains.sample_time);
  }
  for (const std::string& suffix : suffixes) {
    auto estimators = makeEstimators(per_corner, gains);
    sim::runEstimators(log, estimators, defaultAlarm(), gains.sample_time, suffix);
  }

  std::string output = options.output;
  if (output.empty()) {
    std::filesystem::create_directories("out");
    output = "out/" + std::filesystem::path(options.data).stem().string() + "-estimate.csv";
  }
  io::writeTimeSeries(log, output);
  std::cerr << "estimate: " << report.rows << " samples at " << report.sample_time << " s; wrote " << output << "\n";

  io::Json summary;
  summary["data"] = options.data;
  summary["output"] = output;
  summary["samples"] = report.rows;
  io::Json held = io::Json::object();
  for (const auto& filled : report.filled) held[filled.column] = {{"count", filled.count}, {"first_row", filled.first_row}};
  summary["held_samples"] = held;
  io::Json metrics = io::Json::object();
  const auto& t = log.column("t");
  for (const std::string& suffix : suffixes) {
    const bool truth = log.has("alpha" + suffix);
    const sim::FaultTiming timing = truth ? sim::faultTiming(t, log.column("alpha" + suffix)) : sim::FaultTiming{};
    for (const std::string& name : names) {
      const auto& alpha_hat = log.column("alpha_hat_" + name + suffix);
      io::Json entry = {{"alpha_hat_end", alpha_hat.back()}};
      if (truth) {
        const sim::EstimatorMetrics m = sim::computeMetrics(log, name, t.front() + 0.0625 * (t.back() - t.front()),
                                                            t.back(), timing.onset, timing.last_change, suffix);
        entry.update({{"rmse", m.rmse}, {"bias_end", m.bias_end}, {"settle_time", m.settle_time},
                      {"detect_delay", m.detect_delay}, {"false_alarms", m.false_alarms}});
      }
      std::cerr << "estimate: " << name << suffix << ": " << entry.dump() << "\n";
      metrics[name + suffix] = entry;
    }
  }
  summary["estimators"] = metrics;
  if (options.json) std::cout << summary.dump() << "\n";
  return 0;
}

}  // namespace

void registerEstimate(CLI::App& app) {
  static EstimateOptions options;
  auto* sub = app.add_subcommand("estimate", "Run the fault estimator on logged data (CSV or MAT)");
  sub->add_option("--gains", options.gains, "gains file written by lpvfe design")->required();
  sub->add_option("--data", options.data, "log with t, z_def, zs_ddot, d_c [, z_def_dot, alpha] in SI units")->required();
  sub->add_option("-o,--output", options.output, "output time series (default out/<log>-estimate.csv)");
  sub->add_option("--estimators", options.estimators, "comma-separated: lpv, smo, ekf, lti")->capture_default_str();
  sub->add_option("--map", options.maps, "rename a log column: NAME=COLUMN (repeatable)");
  sub->add_option("--corner", options.corner, "corner of a full-vehicle run: fl, fr, rl or rr")
      ->check(CLI::IsMember({"fl", "fr", "rl", "rr"}));
  sub->add_option("--full-vehicle", options.full_vehicle,
                  "vehicle file (or built-in name) with a [full_vehicle] table: run all four corners of a\n"
                  "full-vehicle log, the LPV observers corrected for the body's pitch/roll coupling")
      ->excludes("--corner");
  sub->add_flag("--json", options.json, "print a one-line JSON summary on stdout");
  addCommand(sub, [] { return guarded("estimate", [] { return runEstimate(options); }); });
}

}  // namespace lpvfe::cli
