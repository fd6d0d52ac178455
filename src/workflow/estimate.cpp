#include "lpvfe/workflow/estimate.h"

#include <cctype>
#include <cmath>
#include <filesystem>
#include <memory>

#include "lpvfe/error.h"
#include "lpvfe/estimation/estimator_factory.h"
#include "lpvfe/io/csv_reader.h"
#include "lpvfe/io/mat_reader.h"
#include "lpvfe/io/row_source.h"
#include "lpvfe/io/time_series.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/number_text.h"
#include "lpvfe/sim/plant_simulation.h"
#include "lpvfe/workflow/log_columns.h"
#include "lpvfe/workflow/verdict_defaults.h"

namespace lpvfe::workflow {
namespace {

// The log as rows: a CSV file and a MAT file are read from disk in blocks (constant memory; a compressed
// MAT v7 file is read whole, io/mat_reader.h); a CSV that is not a regular file (a pipe: it cannot be read
// from its end first, sim/streaming_estimate.h) is loaded into memory first.
struct LogRows {
  explicit LogRows(const std::string& path) {
    std::error_code error;
    std::string extension = std::filesystem::path(path).extension().string();
    for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    const bool regular = std::filesystem::is_regular_file(path, error);
    if (extension == ".csv" && regular) {
      rows = std::make_unique<io::CsvReader>(path);
    } else if (extension == ".mat") {
      rows = std::make_unique<io::MatReader>(path);
    } else {
      loaded = io::readTimeSeries(path);
      rows = std::make_unique<io::TimeSeriesRows>(loaded);
    }
  }
  io::TimeSeries loaded;
  std::unique_ptr<io::RowSource> rows;
};

// The estimators of every corner; on a full vehicle the LPV observers run coupled through the body.
void addEstimators(sim::StreamingEstimateSetup& setup, const io::GainsFile& gains, const EstimateOptions& options) {
  const bool full = !options.full_vehicle.empty();
  setup.suffixes = full ? std::vector<std::string>(sim::kCornerSuffixes.begin(), sim::kCornerSuffixes.end())
                        : std::vector<std::string>{options.corner.empty() ? "" : "_" + options.corner};
  if (options.estimators.empty()) throw InputError("--estimators is empty; known: lpv, smo, ekf, lti");
  estimation::makeEstimators(options.estimators, gains);  // checks the names before any work
  std::vector<std::string> per_corner = options.estimators;
  if (full && std::erase(per_corner, std::string("lpv")) > 0) {
    setup.coupled_body = io::loadFullVehicle(io::resolveVehicle(options.full_vehicle, ""));
  }
  for (std::size_t c = 0; c < setup.suffixes.size(); ++c) setup.estimators.push_back(estimation::makeEstimators(per_corner, gains));
}

io::Json estimatorEntry(const sim::StreamedEstimate::Estimator& estimator) {
  io::Json entry = {{"alpha_hat_end", estimator.alpha_hat_end}};
  entry.update(sim::toJson(estimator.verdicts));
  if (estimator.metrics) {
    const sim::EstimatorMetrics& m = *estimator.metrics;
    entry.update({{"rmse", m.rmse}, {"bias_end", m.bias_end}, {"settle_time", m.settle_time},
                  {"detect_delay", m.detect_delay}, {"false_alarms", m.false_alarms}});
  }
  return entry;
}

// What the run found beyond refusals: held samples, corners whose units could not be checked, sensor noise
// unlike the design's, verdicts that say the estimate cannot be trusted.
void collectWarnings(EstimateResult& result, const io::GainsFile& gains, const std::string& data, std::ostream& log) {
  for (const auto& filled : result.run.report.filled) {
    std::string what = data + ": column '" + filled.column + "': " + std::to_string(filled.count) +
                       " samples held at their previous value (first at row " + std::to_string(filled.first_row) + "): " +
                       std::to_string(filled.non_finite) + " not a number (NaN or +-Inf), " + std::to_string(filled.outside) +
                       " beyond the plausibility limit +-" + numberText(filled.limit, 3) + " of the vehicle in " + gains.source;
    log << "estimate: " << what << "\n";
    result.warnings.push_back(what);
  }
  if (const sim::StreamedEstimate::FilledGaps& gaps = result.run.filled_gaps; gaps.gaps > 0) {
    std::string what = data + ": column 't': " + std::to_string(gaps.gaps) + " gaps filled with " + std::to_string(gaps.inserted) +
                       " samples held from the row before each (up to " + std::to_string(gaps.largest) +
                       " missing in one, the first before row " + std::to_string(gaps.first_row) + "; --fill-gaps)";
    log << "estimate: " << what << "\n";
    result.warnings.push_back(what);
  }
  if (const sim::LogReport::Jitter& jitter = result.run.report.jitter; jitter.count > 0) {
    std::string what = data + ": column 't': " + std::to_string(jitter.count) + " sample intervals differ from the sample time " +
                       numberText(gains.sample_time) + " s by more than 1 % (up to " + numberText(jitter.max_deviation, 3) +
                       " s, first at row " + std::to_string(jitter.first_row) +
                       "): taken as timestamp jitter, the samples as uniformly spaced; resample the log if they are not";
    log << "estimate: " << what << "\n";
    result.warnings.push_back(what);
  }
  for (const auto& corner : result.run.corners) {
    if (!corner.units_decided) {
      result.warnings.push_back(data + ": too few excited samples in the first " + numberText(sim::kUnitCheckSpan) +
                                " s to check the units of z_def" + corner.suffix + " and zs_ddot" + corner.suffix +
                                " against the vehicle");
    }
    for (const std::string& w : sim::noiseWarnings(corner.noise, gains, corner.suffix)) result.warnings.push_back(data + ": " + w);
    if (const std::string w = sim::sensorLagWarning(corner.sensor_lag, data, corner.suffix); !w.empty()) result.warnings.push_back(w);
  }
}

// The run's set-up from the options, checked before any work (and before the output's directory is made).
sim::StreamingEstimateSetup prepareSetup(const io::GainsFile& gains, io::RowSource& source, const EstimateOptions& options) {
  applyMaps(source.names(), source.source(), options.maps);
  sim::StreamingEstimateSetup setup;
  setup.scales = parseScales(source.names(), source.source(), options.scales);
  setup.shifts = parseShifts(source.names(), source.source(), options.shifts, gains.sample_time);
  setup.fill_gaps = options.fill_gaps;
  setup.verdict = verdictOptions(options);
  setup.gains = &gains;
  setup.limits = sim::plausibilityLimits(gains.vehicle);
  addEstimators(setup, gains, options);
  return setup;
}

// What the run found, to `log` and into the result's warnings (`data` names the log in the messages).
void reportRun(EstimateResult& result, const io::GainsFile& gains, const std::string& data, std::ostream& log) {
  for (const std::string& column : result.run.replaced) {
    log << "estimate: replacing the log's column '" << column << "' with this run's\n";
  }
  collectWarnings(result, gains, data, log);
  log << "estimate: " << result.run.report.rows << " samples at " << result.run.report.sample_time << " s";
  if (!result.output.empty()) log << "; wrote " << result.output;
  log << "\n";
  for (const auto& estimator : result.run.estimators) {
    for (const std::string& w : sim::verdictWarnings(estimator.verdicts, estimator.label, gains.rho_max)) result.warnings.push_back(w);
    log << "estimate: " << estimator.label << ": " << estimatorEntry(estimator).dump() << "\n";
  }
  for (const std::string& w : result.warnings) log << "estimate: warning: " << w << "\n";
}

}  // namespace

estimation::VerdictOptions verdictOptions(const EstimateOptions& options) {
  estimation::VerdictOptions verdict = defaultVerdict();
  verdict.alarm.threshold = options.alarm_threshold;
  verdict.alarm.persistence = options.alarm_persistence;
  if (!(verdict.alarm.threshold > verdict.alarm.hysteresis && verdict.alarm.threshold < 1.0)) {
    throw InputError("--alarm-threshold " + numberText(options.alarm_threshold) + " must lie in (" +
                     numberText(verdict.alarm.hysteresis) + ", 1): the loss 1 - alpha_hat that counts as a fault");
  }
  if (!(verdict.alarm.persistence > 0.0) || !std::isfinite(verdict.alarm.persistence)) {
    throw InputError("--alarm-persistence " + numberText(options.alarm_persistence) + " must be a positive time in s");
  }
  return verdict;
}

EstimateResult estimate(const io::GainsFile& gains, const EstimateOptions& options, std::ostream& log,
                        std::vector<std::string> warnings) {
  LogRows rows(options.data);
  io::RowSource& source = *rows.rows;
  sim::StreamingEstimateSetup setup = prepareSetup(gains, source, options);

  EstimateResult result;
  result.warnings = std::move(warnings);
  result.limits = setup.limits;
  result.output = options.output;
  if (result.output.empty()) {
    std::filesystem::create_directories("out");
    result.output = "out/" + std::filesystem::path(options.data).stem().string() + "-estimate.csv";
  }
  // Read, checked, estimated and written row by row into the output's temporary file: a refusal found late
  // in the log (sim/streaming_estimate.h) leaves no output.
  io::writeTimeSeriesStream(result.output, [&](io::RowSink& out) { result.run = sim::estimateStream(source, setup, &out); });
  reportRun(result, gains, options.data, log);
  return result;
}

EstimateResult estimateRows(const io::GainsFile& gains, io::RowSource& source, io::RowSink* out, const EstimateOptions& options,
                            std::ostream& log, std::vector<std::string> warnings) {
  sim::StreamingEstimateSetup setup = prepareSetup(gains, source, options);
  EstimateResult result;
  result.warnings = std::move(warnings);
  result.limits = setup.limits;
  result.run = sim::estimateStream(source, setup, out);
  reportRun(result, gains, source.source(), log);
  return result;
}

io::Json summaryJson(const EstimateResult& result, const std::string& data) {
  io::Json summary;
  summary["data"] = data;
  summary["output"] = result.output;
  summary["samples"] = result.run.report.rows;
  io::Json held = io::Json::object();
  for (const auto& filled : result.run.report.filled) {
    held[filled.column] = {{"count", filled.count}, {"first_row", filled.first_row}, {"non_finite", filled.non_finite},
                           {"outside_limit", filled.outside}};
  }
  summary["held_samples"] = held;
  const sim::LogReport::Jitter& jitter = result.run.report.jitter;
  summary["time_jitter"] = {{"intervals", jitter.count}, {"first_row", jitter.first_row}, {"max_deviation", jitter.max_deviation}};
  const sim::StreamedEstimate::FilledGaps& gaps = result.run.filled_gaps;
  summary["filled_gaps"] = {{"gaps", gaps.gaps}, {"samples", gaps.inserted}, {"largest", gaps.largest}, {"first_row", gaps.first_row}};
  summary["plausibility_limits"] = {
      {"z_def", result.limits.z_def}, {"zs_ddot", result.limits.zs_ddot}, {"z_def_dot", result.limits.z_def_dot}};
  io::Json metrics = io::Json::object();
  for (const auto& estimator : result.run.estimators) metrics[estimator.label] = estimatorEntry(estimator);
  summary["estimators"] = metrics;
  io::Json noise = io::Json::object(), lag = io::Json::object();
  for (const auto& corner : result.run.corners) {
    noise["z_def" + corner.suffix] = corner.noise.z_def;
    noise["zs_ddot" + corner.suffix] = corner.noise.zs_ddot;
    if (corner.sensor_lag.decided) {
      lag["zs_ddot" + corner.suffix] = io::Json{{"seconds", corner.sensor_lag.seconds},
                                                 {"residual_as_logged", corner.sensor_lag.residual_as_logged},
                                                 {"residual_aligned", corner.sensor_lag.residual_at_best},
                                                 {"significant", corner.sensor_lag.significant()}};
    }
  }
  summary["sensor_noise"] = noise;
  summary["sensor_lag"] = lag;  // zs_ddot against z_def, per corner (sim/log_sanity.h); absent where undecided
  summary["warnings"] = result.warnings;
  return summary;
}

}  // namespace lpvfe::workflow
