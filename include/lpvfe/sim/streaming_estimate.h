#pragma once
// `lpvfe estimate` over a log of any length in constant memory: rows are read from an io::RowSource,
// checked, estimated and written one at a time, and every figure of the JSON summary is accumulated on the
// way, so peak memory does not grow with the log (docs/benchmarks.md: a 24-hour 1 kHz log). The outputs
// are those of the whole-log functions (sim/log_checks.h, log_sanity.h, estimation_run.h, metrics.h,
// verdict_summary.h) for the same log, number for number:
//   - log checks per row (LogChecker); the refusals that need the whole log (too many samples outside a
//     limit, fewer than 2 rows) after the last row; the output is atomic, so nothing is left by a late one;
//   - the unit check (checkUnits) on the first kUnitCheckSpan seconds, which is all it ever looked at;
//   - the sensor-noise estimate on a bounded prefix, the first kNoiseWindowSamples samples (it is a median
//     of fourth differences, which has no exact running form; a log shorter than the window gets the
//     whole-log figure);
//   - metrics and verdict summaries by running sums in row order (MetricsAccumulator, VerdictAccumulator);
//     their window (from 1/16 of the log to its end) needs the last time stamp before the first row:
//     io::RowSource::lastValue (a CSV file is read from its end first; the last row read must agree).
// Output columns: the log's (after --map/--scale, held samples held), less any earlier run's outputs of the
// same estimators, then the coupled full-vehicle LPV's (lpv_fl ... lpv_rr) and each corner's estimators'
// alpha_hat_, alarm_, rho_, updating_, verdict_ (sim/estimation_run.h).
#include <cstddef>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "lpvfe/estimation/fault_estimator.h"
#include "lpvfe/estimation/fault_verdict.h"
#include "lpvfe/io/gains_file.h"
#include "lpvfe/io/row_sink.h"
#include "lpvfe/io/row_source.h"
#include "lpvfe/io/shifted_rows.h"
#include "lpvfe/sim/log_checks.h"
#include "lpvfe/sim/log_limits.h"
#include "lpvfe/sim/log_sanity.h"
#include "lpvfe/sim/metrics.h"
#include "lpvfe/sim/verdict_summary.h"
#include "lpvfe/vehicle/full_vehicle_parameters.h"

namespace lpvfe::sim {

inline constexpr std::size_t kNoiseWindowSamples = 600000;  // 10 minutes at 1 kHz

struct StreamingEstimateSetup {
  const io::GainsFile* gains = nullptr;
  std::vector<std::string> suffixes;  // "" (one corner), "_fl" (--corner), or the four corners
  // Per suffix, the estimators run on that corner alone (their name() labels the columns).
  std::vector<std::vector<std::unique_ptr<estimation::FaultEstimator>>> estimators;
  // With a body: the four corners' LPV observers coupled through it (suffixes must be the four corners).
  std::optional<vehicle::FullVehicleParameters> coupled_body;
  estimation::VerdictOptions verdict;
  LogLimits limits;
  std::vector<std::pair<std::string, double>> scales;  // --scale COLUMN=FACTOR, applied as rows are read
  std::vector<io::ColumnShift> shifts;                 // --shift COLUMN=SECONDS in samples (io/shifted_rows.h)
  std::size_t fill_gaps = 0;  // --fill-gaps N: gaps of up to N missing samples filled (io/gap_filled_rows.h); 0 none
};

struct StreamedEstimate {
  LogReport report;  // rows, sample time, the held samples of every corner
  struct Corner {
    std::string suffix;
    SensorNoise noise;
    bool units_decided = false;
    SensorLag sensor_lag;  // zs_ddot against z_def over the first kUnitCheckSpan seconds (log_sanity.h)
  };
  std::vector<Corner> corners;
  struct Estimator {
    std::string label;  // name + suffix ("lpv_fl")
    std::string name, suffix;
    double alpha_hat_end = 1.0;
    VerdictSummary verdicts;
    std::optional<EstimatorMetrics> metrics;  // with an alpha column
  };
  std::vector<Estimator> estimators;
  std::vector<std::string> replaced;  // the log's columns replaced by this run's
  struct FilledGaps {  // with --fill-gaps
    std::size_t gaps = 0, inserted = 0, largest = 0;  // gaps filled, rows inserted, the most in one gap
    std::size_t first_row = 0;                         // the CSV line after the first gap filled, 0 if none
  } filled_gaps;
};

// Runs the estimators over `source` and hands the output rows to `out` (nullptr: none, for the benchmark).
// InputError for bad data, as the checks say.
StreamedEstimate estimateStream(io::RowSource& source, StreamingEstimateSetup& setup, io::RowSink* out);

}  // namespace lpvfe::sim
