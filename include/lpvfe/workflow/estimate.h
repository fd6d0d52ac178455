#pragma once
// Estimate a log (`lpvfe estimate`): the LPV observer and any baselines named run on a user's logged data
// exactly as online, one sample at a time at the gains file's sample time. The log (CSV or MAT) needs t,
// z_def, zs_ddot, d_c in SI units, and may have z_def_dot (a measured rate) and alpha (the truth: then the
// metrics of sim/metrics.h are computed). The log is checked (sim/log_checks.h): bad time, wrong units and
// gaps are refused (InputError naming the file, column and row); NaN and implausible samples are held and
// reported. A CSV file is streamed (sim/streaming_estimate.h): read, checked, estimated and written row by
// row in constant memory. Output: the log's columns plus alpha_hat_<name>, alarm_<name>, rho_<name>,
// updating_<name> (with the corner suffix).
#include <ostream>
#include <string>
#include <vector>

#include "lpvfe/estimation/fault_alarm.h"
#include "lpvfe/estimation/fault_verdict.h"
#include "lpvfe/io/gains_file.h"
#include "lpvfe/io/json.h"
#include "lpvfe/io/row_sink.h"
#include "lpvfe/io/row_source.h"
#include "lpvfe/sim/log_limits.h"
#include "lpvfe/sim/streaming_estimate.h"

namespace lpvfe::workflow {

struct EstimateOptions {
  std::string data;    // the log, .csv or .mat
  std::string output;  // written whole (atomically); "" = out/<log stem>-estimate.csv, out/ created
  std::vector<std::string> estimators = {"lpv"};  // lpv, smo, ekf, lti (estimation/estimator_factory.h)
  std::vector<std::string> maps;    // NAME=COLUMN: the log's COLUMN read as NAME (log_columns.h)
  std::vector<std::string> scales;  // COLUMN=FACTOR: the column multiplied into SI units
  std::string corner;               // fl, fr, rl, rr: the _<corner> columns of a full-vehicle log, alone
  std::string full_vehicle;         // vehicle file with [full_vehicle]: all four corners, LPV observers coupled
  double alarm_threshold = estimation::AlarmOptions{}.threshold;    // loss 1 - alpha_hat, in (hysteresis, 1)
  double alarm_persistence = estimation::AlarmOptions{}.persistence;  // s, > 0
  std::vector<std::string> shifts;  // COLUMN=SECONDS: the column realigned in time (io/shifted_rows.h)
  std::size_t fill_gaps = 0;        // gaps of up to this many missing samples filled (io/gap_filled_rows.h)
};

struct EstimateResult {
  std::string output;           // the file written
  sim::StreamedEstimate run;    // rows, held samples, per-corner noise, per-estimator figures
  sim::LogLimits limits;        // the plausibility limits the log was checked against (the gains' vehicle)
  std::vector<std::string> warnings;  // the caller's (gains load warnings) first, then this run's
};

// Runs `options` on `gains` (`warnings`: those already found, e.g. by loadGains). Writes the output, and
// to `log` the replaced columns, the held samples, each estimator's summary entry and every warning.
EstimateResult estimate(const io::GainsFile& gains, const EstimateOptions& options, std::ostream& log,
                        std::vector<std::string> warnings = {});

// The alarm and verdict settings of a run: the defaults with options' alarm threshold and persistence.
// InputError (naming --alarm-threshold / --alarm-persistence) when they are out of range.
estimation::VerdictOptions verdictOptions(const EstimateOptions& options);

// The same run on rows already open (the Python bindings' numpy arrays): `source`'s rows are estimated and
// the output rows handed to `out` (nullptr: none). options.data and options.output are not used: the
// messages name source.source(), and the result's output is "".
EstimateResult estimateRows(const io::GainsFile& gains, io::RowSource& source, io::RowSink* out, const EstimateOptions& options,
                            std::ostream& log, std::vector<std::string> warnings = {});

// The JSON summary of `lpvfe estimate --json`: data, output, samples, held_samples, time_jitter, filled_gaps,
// plausibility_limits,
// estimators (alpha_hat_end, the verdict figures, and the metrics with an alpha column), sensor_noise,
// sensor_lag, warnings.
io::Json summaryJson(const EstimateResult& result, const std::string& data);

}  // namespace lpvfe::workflow
