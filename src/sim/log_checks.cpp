#include "lpvfe/sim/log_checks.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "lpvfe/error.h"

namespace lpvfe::sim {
namespace {

// CSV line of data row k (0-based): the header is line 1.
std::size_t line(std::size_t k) { return k + 2; }

[[noreturn]] void fail(const io::TimeSeries& log, const std::string& column, std::size_t k, const std::string& what) {
  std::ostringstream message;
  message << log.source << ": column '" << column << "', row " << line(k) << ": " << what;
  throw InputError(message.str());
}

}  // namespace

LogReport checkLog(io::TimeSeries& log, double expected_sample_time, const std::string& suffix) {
  const std::vector<std::string> required = {"t", "z_def" + suffix, "zs_ddot" + suffix, "d_c" + suffix};
  for (const auto& name : required) (void)log.column(name);  // InputError naming the missing column
  LogReport report;
  report.rows = log.rows();
  if (report.rows < 2) throw InputError(log.source + ": the log has " + std::to_string(report.rows) + " rows; need at least 2");

  const auto& t = log.column("t");
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (!std::isfinite(t[k])) fail(log, "t", k, "time is not a finite number");
    if (k > 0 && !(t[k] > t[k - 1])) {
      std::ostringstream what;
      what << "time is not increasing (" << t[k - 1] << " s, then " << t[k] << " s)";
      fail(log, "t", k, what.str());
    }
  }
  report.sample_time = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  for (std::size_t k = 1; k < t.size(); ++k) {
    const double dt = t[k] - t[k - 1];
    if (std::abs(dt - expected_sample_time) > 0.01 * expected_sample_time) {
      std::ostringstream what;
      what << "sample interval " << dt << " s differs from the estimator's sample time " << expected_sample_time
           << " s (a gap, or a log at another rate: resample it, or design for its rate with [discrete] sample_time)";
      fail(log, "t", k, what.str());
    }
  }

  std::vector<std::string> sensors = {"z_def" + suffix, "zs_ddot" + suffix, "d_c" + suffix};
  if (log.has("z_def_dot" + suffix)) sensors.push_back("z_def_dot" + suffix);
  for (const auto& name : sensors) {
    auto& column = log.columns[static_cast<std::size_t>(std::find(log.names.begin(), log.names.end(), name) - log.names.begin())];
    LogReport::Filled filled{name, 0, 0};
    for (std::size_t k = 0; k < column.size(); ++k) {
      if (!std::isfinite(column[k])) {
        if (k == 0) fail(log, name, k, "the first sample is not a number; there is no earlier value to hold");
        if (filled.count++ == 0) filled.first_row = line(k);
        column[k] = column[k - 1];
        continue;
      }
      if (name == "z_def" + suffix && std::abs(column[k]) > 0.5) {
        std::ostringstream what;
        what << "deflection " << column[k] << " is over 0.5 m: the log must be in metres (millimetres?)";
        fail(log, name, k, what.str());
      }
      if (name == "d_c" + suffix && !(column[k] >= 0.0 && column[k] <= 1.0)) {
        std::ostringstream what;
        what << "duty cycle " << column[k] << " is outside [0, 1]: it is a fraction, not a percentage";
        fail(log, name, k, what.str());
      }
    }
    if (filled.count > 0) report.filled.push_back(filled);
  }
  return report;
}

}  // namespace lpvfe::sim
