#pragma once
// Checks a user's log before the estimators see it (docs/interfaces.md: t, z_def, zs_ddot, d_c, optional
// z_def_dot), so that nothing is answered silently from bad data:
//   - required columns present (after the caller's renaming); InputError naming the missing one;
//   - t finite and strictly increasing, and regularly sampled at the expected sample time (within 1 %):
//     an estimator runs at a fixed rate, so a gap or a different rate is refused, naming the row;
//   - values in the wrong unit: |z_def| > 0.5 m (millimetres?), d_c outside [0, 1] (percent?), refused
//     with the row and value;
//   - NaN or infinite sensor values: the last finite value is held (a dropped sample) and the count and
//     first row per column are reported. A column that starts with NaN is refused.
#include <string>
#include <vector>

#include "lpvfe/io/time_series.h"

namespace lpvfe::sim {

struct LogReport {
  std::size_t rows = 0;
  double sample_time = 0.0;  // s, measured
  struct Filled {
    std::string column;
    std::size_t count = 0;
    std::size_t first_row = 0;  // 1-based data row (the header is row 1 of a CSV: this is the CSV line)
  };
  std::vector<Filled> filled;  // columns where non-finite values were held
};

// `suffix` selects a corner's columns ("" or "_fl", ...). Modifies `log` in place (held values).
LogReport checkLog(io::TimeSeries& log, double expected_sample_time, const std::string& suffix = "");

}  // namespace lpvfe::sim
