// lpvfe estimate --gains G --data LOG [-o OUT.csv] [--estimators lpv,...] [--map NAME=COLUMN]...
//                [--corner C | --full-vehicle VEHICLE] [--json]
// Runs the LPV observer (and any baselines named) on a user's logged data, exactly as online: one sample at
// a time at the gains file's sample time. The log (CSV or MAT) needs t, z_def, zs_ddot, d_c in SI units, and
// may have z_def_dot (a measured rate) and alpha (the truth, for metrics). --map renames columns
// (e.g. --map z_def=deflection_m); --corner fl selects the _fl columns of a full-vehicle run, alone;
// --full-vehicle runs all four corners (_fl, _fr, _rl, _rr), the LPV observers coupled through the body of
// the vehicle file's [full_vehicle] table (estimation/coupled_corner_observers.h). The log is
// checked (sim/log_checks.h): bad time, wrong units and gaps are refused; NaN samples are held and
// reported. Output: the log's columns plus alpha_hat_<name>, alarm_<name>, rho_<name>, updating_<name>.
// A CSV log is streamed (sim/streaming_estimate.h): read, checked, estimated and written row by row in
// constant memory, the JSON summary's figures accumulated on the way.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "commands.h"
#include "estimator_setup.h"
#include "gains_loading.h"
#include "log_columns.h"
#include "lpvfe/error.h"
#include "lpvfe/io/csv_reader.h"
#include "lpvfe/io/gains_file.h"
#include "lpvfe/io/json.h"
#include "lpvfe/io/output_guard.h"
#include "lpvfe/io/time_series.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/io/row_source.h"
#include "lpvfe/number_text.h"
#include "lpvfe/sim/log_limits.h"
#include "lpvfe/sim/plant_simulation.h"
#include "lpvfe/sim/streaming_estimate.h"

namespace lpvfe::cli {
namespace {

struct EstimateOptions {
  std::string gains;
  std::string data;
  std::string output;
  std::string estimators = "lpv";
  std::vector<std::string> maps;
  std::vector<std::string> scales;
  std::string corner;
  std::string full_vehicle;
  double alarm_threshold = estimation::AlarmOptions{}.threshold;
  double alarm_persistence = estimation::AlarmOptions{}.persistence;
  bool allow_edited_gains = false;
  bool overwrite_input = false;
  bool json = false;
};

// The log as rows: a CSV file is streamed from disk in blocks (constant memory); a MAT file (matio reads
// variables whole) and a CSV that is not a regular file (a pipe: it cannot be read from its end first,
// sim/streaming_estimate.h) are loaded into memory first.
struct LogRows {
  explicit LogRows(const std::string& path) {
    std::error_code error;
    const bool csv = std::filesystem::path(path).extension() == ".csv" || std::filesystem::path(path).extension() == ".CSV";
    if (csv && std::filesystem::is_regular_file(path, error)) {
      rows = std::make_unique<io::CsvReader>(path);
    } else {
      loaded = io::readTimeSeries(path);
      rows = std::make_unique<io::TimeSeriesRows>(loaded);
    }
  }
  io::TimeSeries loaded;
  std::unique_ptr<io::RowSource> rows;
};

int runEstimate(const EstimateOptions& options) {
  std::vector<std::string> warnings;
  const io::GainsFile gains = loadGains(options.gains, options.allow_edited_gains, "estimate", &warnings);
  // Before any work: `-o LOG` would replace the user's log with the run.
  io::refuseOverwritingInputs(options.output, "-o", {{"--data", options.data}, {"--gains", options.gains}},
                              options.overwrite_input);
  LogRows log(options.data);
  io::RowSource& source = *log.rows;
  applyMaps(source.names(), source.source(), options.maps);
  sim::StreamingEstimateSetup setup;
  setup.scales = parseScales(source.names(), source.source(), options.scales);
  setup.verdict = defaultVerdict();
  setup.verdict.alarm.threshold = options.alarm_threshold;
  setup.verdict.alarm.persistence = options.alarm_persistence;
  if (!(setup.verdict.alarm.threshold > setup.verdict.alarm.hysteresis && setup.verdict.alarm.threshold < 1.0)) {
    throw InputError("--alarm-threshold " + numberText(options.alarm_threshold) + " must lie in (" +
                     numberText(setup.verdict.alarm.hysteresis) + ", 1): the loss 1 - alpha_hat that counts as a fault");
  }
  if (!(setup.verdict.alarm.persistence > 0.0) || !std::isfinite(setup.verdict.alarm.persistence)) {
    throw InputError("--alarm-persistence " + numberText(options.alarm_persistence) + " must be a positive time in s");
  }
  const bool full = !options.full_vehicle.empty();
  setup.gains = &gains;
  setup.suffixes = full ? std::vector<std::string>(sim::kCornerSuffixes.begin(), sim::kCornerSuffixes.end())
                        : std::vector<std::string>{options.corner.empty() ? "" : "_" + options.corner};
  setup.limits = sim::plausibilityLimits(gains.vehicle);
  const std::vector<std::string> names = commaSeparated(options.estimators);
  if (names.empty()) throw InputError("--estimators is empty; known: lpv, smo, ekf, lti");
  makeEstimators(names, gains);  // checks the names before any work
  std::vector<std::string> per_corner = names;
  if (full && std::erase(per_corner, std::string("lpv")) > 0) {
    setup.coupled_body = io::loadFullVehicle(io::resolveVehicle(options.full_vehicle, ""));
  }
  for (std::size_t c = 0; c < setup.suffixes.size(); ++c) setup.estimators.push_back(makeEstimators(per_corner, gains));

  std::string output = options.output;
  if (output.empty()) {
    std::filesystem::create_directories("out");
    output = "out/" + std::filesystem::path(options.data).stem().string() + "-estimate.csv";
  }
  // Read, checked, estimated and written row by row into the output's temporary file: a refusal found late
  // in the log (sim/streaming_estimate.h) leaves no output.
  sim::StreamedEstimate run;
  io::writeTimeSeriesStream(output, [&](io::RowSink& out) { run = sim::estimateStream(source, setup, &out); });
  for (const std::string& column : run.replaced) {
    std::cerr << "estimate: replacing the log's column '" << column << "' with this run's\n";
  }
  for (const auto& filled : run.report.filled) {
    std::string what = options.data + ": column '" + filled.column + "': " + std::to_string(filled.count) +
                       " samples held at their previous value (first at row " + std::to_string(filled.first_row) + "): " +
                       std::to_string(filled.non_finite) + " not a number (NaN or +-Inf), " + std::to_string(filled.outside) +
                       " beyond the plausibility limit +-" + numberText(filled.limit, 3) + " of the vehicle in " + gains.source;
    std::cerr << "estimate: " << what << "\n";
    warnings.push_back(what);
  }
  // Units by the sensors' consistency with the vehicle (refused in the run if wrong), noise against the design's.
  io::Json noise = io::Json::object(), lag = io::Json::object();
  for (const auto& corner : run.corners) {
    if (!corner.units_decided) {
      warnings.push_back(options.data + ": too few excited samples in the first " + numberText(sim::kUnitCheckSpan) +
                         " s to check the units of z_def" + corner.suffix + " and zs_ddot" + corner.suffix + " against the vehicle");
    }
    noise["z_def" + corner.suffix] = corner.noise.z_def;
    noise["zs_ddot" + corner.suffix] = corner.noise.zs_ddot;
    for (const std::string& w : sim::noiseWarnings(corner.noise, gains, corner.suffix)) warnings.push_back(options.data + ": " + w);
    if (const std::string w = sim::sensorLagWarning(corner.sensor_lag, options.data, corner.suffix); !w.empty()) warnings.push_back(w);
    if (corner.sensor_lag.decided) {
      lag["zs_ddot" + corner.suffix] = io::Json{{"seconds", corner.sensor_lag.seconds},
                                                 {"residual_as_logged", corner.sensor_lag.residual_as_logged},
                                                 {"residual_aligned", corner.sensor_lag.residual_at_best},
                                                 {"significant", corner.sensor_lag.significant()}};
    }
  }
  std::cerr << "estimate: " << run.report.rows << " samples at " << run.report.sample_time << " s; wrote " << output << "\n";

  io::Json summary;
  summary["data"] = options.data;
  summary["output"] = output;
  summary["samples"] = run.report.rows;
  io::Json held = io::Json::object();
  for (const auto& filled : run.report.filled) {
    held[filled.column] = {{"count", filled.count}, {"first_row", filled.first_row}, {"non_finite", filled.non_finite},
                           {"outside_limit", filled.outside}};
  }
  summary["held_samples"] = held;
  summary["plausibility_limits"] = {
      {"z_def", setup.limits.z_def}, {"zs_ddot", setup.limits.zs_ddot}, {"z_def_dot", setup.limits.z_def_dot}};
  io::Json metrics = io::Json::object();
  for (const auto& estimator : run.estimators) {
    io::Json entry = {{"alpha_hat_end", estimator.alpha_hat_end}};
    entry.update(sim::toJson(estimator.verdicts));
    for (const std::string& w : sim::verdictWarnings(estimator.verdicts, estimator.label, gains.rho_max)) warnings.push_back(w);
    if (estimator.metrics) {
      const sim::EstimatorMetrics& m = *estimator.metrics;
      entry.update({{"rmse", m.rmse}, {"bias_end", m.bias_end}, {"settle_time", m.settle_time},
                    {"detect_delay", m.detect_delay}, {"false_alarms", m.false_alarms}});
    }
    std::cerr << "estimate: " << estimator.label << ": " << entry.dump() << "\n";
    metrics[estimator.label] = entry;
  }
  summary["estimators"] = metrics;
  summary["sensor_noise"] = noise;
  summary["sensor_lag"] = lag;  // zs_ddot against z_def, per corner (sim/log_sanity.h); absent where undecided
  for (const std::string& w : warnings) std::cerr << "estimate: warning: " << w << "\n";
  summary["warnings"] = warnings;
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
  sub->add_option("--scale", options.scales,
                  "multiply a log column into SI units: COLUMN=FACTOR (repeatable), e.g. zs_ddot=9.80665 for g");
  sub->add_option("--alarm-threshold", options.alarm_threshold, "loss 1 - alpha_hat that raises the fault alarm")
      ->capture_default_str();
  sub->add_option("--alarm-persistence", options.alarm_persistence, "s the loss must persist before the alarm")
      ->capture_default_str();
  sub->add_option("--corner", options.corner, "corner of a full-vehicle run: fl, fr, rl or rr")
      ->check(CLI::IsMember({"fl", "fr", "rl", "rr"}));
  sub->add_option("--full-vehicle", options.full_vehicle,
                  "vehicle file (or built-in name) with a [full_vehicle] table: run all four corners of a\n"
                  "full-vehicle log, the LPV observers corrected for the body's pitch/roll coupling")
      ->excludes("--corner");
  addAllowEditedGainsFlag(sub, options.allow_edited_gains);
  sub->add_flag("--overwrite-input", options.overwrite_input,
                "allow -o to name the log (or the gains file) itself: it is replaced by the run");
  sub->add_flag("--json", options.json, "print a one-line JSON summary on stdout");
  addCommand(sub, [] { return guarded("estimate", &options.json, [] { return runEstimate(options); }); });
}

}  // namespace lpvfe::cli
