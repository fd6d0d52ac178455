#pragma once
// Checks a user's log before the estimators see it (docs/interfaces.md: t, z_def, zs_ddot, d_c, optional
// z_def_dot and alpha), so that nothing is answered silently from bad data:
//   - required columns present (after the caller's renaming); InputError naming the missing one;
//   - t finite and strictly increasing, and regularly sampled at the expected sample time dt: an estimator
//     runs at a fixed rate, so a gap or a different rate is refused, naming the row. An interval within
//     1 % of dt is regular. One within +-50 % is timestamp jitter (a logger that stamps its samples in
//     software) and is accepted, counted and reported (LogReport::jitter), as long as the rate holds: the
//     intervals' running mean (weight 1/100 per row) must stay within 1 % of dt, so a log at another rate
//     within 50 % is still refused, a few rows in. The estimators then take the samples as uniformly
//     spaced at dt: right for jittered stamps, an approximation for truly irregular samples;
//   - d_c outside [0, 1] (percent?) refused with the row and value; a truth column alpha that is not a
//     number in [0, 1] refused naming the column and row (metrics against a wrong truth are wrong numbers);
//   - sensor samples (z_def, zs_ddot, z_def_dot) that are NaN or infinite, or beyond the plausibility limits
//     of sim/log_limits.h: the last good value is held (a dropped sample) and the counts (non-finite,
//     outside the limit) and the first row per column are reported. A column whose first sample is bad is
//     refused (nothing to hold), and so is one with more than kMaxOutsideFraction of its samples (and more
//     than kMaxOutsideSamples) outside the limit: that is a unit (millimetres, mm/s^2), not a spike.
#include <cstddef>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "lpvfe/io/time_series.h"
#include "lpvfe/sim/log_limits.h"

namespace lpvfe::sim {

inline constexpr double kRegularInterval = 0.01;    // |interval - dt| / dt of a regular sample
inline constexpr double kJitteredInterval = 0.5;    // the most a jittered stamp's interval differs, / dt
inline constexpr double kRateTolerance = 0.01;      // the intervals' running mean, |mean - dt| / dt
inline constexpr double kRateMeanWeight = 0.01;     // the running mean's weight per row
inline constexpr double kMaxOutsideFraction = 0.01;
inline constexpr std::size_t kMaxOutsideSamples = 10;

struct LogReport {
  std::size_t rows = 0;
  double sample_time = 0.0;  // s, measured
  struct Filled {
    std::string column;
    std::size_t count = 0;       // samples held: non_finite + outside
    std::size_t first_row = 0;   // 1-based data row (the header is row 1 of a CSV: this is the CSV line)
    std::size_t non_finite = 0;  // NaN, +-Inf
    std::size_t outside = 0;     // finite but beyond `limit`
    double limit = std::numeric_limits<double>::infinity();  // the column's plausibility bound (SI)
  };
  std::vector<Filled> filled;  // columns where values were held
  // Sample intervals more than 1 % but at most 50 % away from dt (timestamp jitter, accepted).
  struct Jitter {
    std::size_t count = 0;
    std::size_t first_row = 0;   // 1-based data row as in Filled (0: none)
    double max_deviation = 0.0;  // s, the largest |interval - dt|
  } jitter;
};

// The same checks one row at a time, for a log streamed in constant memory (sim/streaming_estimate.h):
// every check but two is per row; the refusal of a column with too many samples outside its limit and
// of a log of fewer than 2 rows come at finish(), after the last row.
class LogChecker {
 public:
  // `names`: the log's columns. InputError naming a missing required column.
  LogChecker(std::string source, const std::vector<std::string>& names, double expected_sample_time,
             const std::string& suffix = "", const LogLimits& limits = LogLimits{});
  // One row (names.size() values), checked; held sensor values are written into it.
  void row(double* values);
  LogReport finish() const;
  std::size_t rows() const { return rows_; }
  // The 1-based data row of the file that checked row k (0-based) is, when a source inserted rows
  // (io/gap_filled_rows.h): messages and reports name the file's rows. Default: k + 1.
  void setFileRows(std::function<std::size_t(std::size_t)> file_row) { file_rows_ = std::move(file_row); }

 private:
  struct Sensor {
    std::size_t index;
    LogReport::Filled filled;
    const char* unit;
    const char* wrong_unit;  // what a column beyond its limit throughout usually is
    std::size_t first_outside = 0;
    double previous = 0.0;
  };
  [[noreturn]] void fail(const std::string& column, std::size_t k, const std::string& what) const;
  void checkInterval(std::size_t k, double interval);
  std::size_t line(std::size_t k) const;  // the CSV line of checked row k (the header is line 1)
  std::function<std::size_t(std::size_t)> file_rows_;
  std::string source_;
  double expected_sample_time_;
  std::size_t t_, d_c_;
  std::ptrdiff_t alpha_ = -1;
  std::string d_c_name_, alpha_name_;
  std::vector<Sensor> sensors_;
  std::size_t rows_ = 0;
  double t_first_ = 0.0, t_previous_ = 0.0;
  double mean_interval_ = 0.0;  // running mean of the intervals (kRateMeanWeight), starts at dt
  LogReport::Jitter jitter_;
};

// `suffix` selects a corner's columns ("" or "_fl", ...). Modifies `log` in place (held values).
LogReport checkLog(io::TimeSeries& log, double expected_sample_time, const std::string& suffix = "",
                   const LogLimits& limits = LogLimits{});

}  // namespace lpvfe::sim
