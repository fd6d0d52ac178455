#include "lpvfe/sim/log_checks.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "lpvfe/error.h"
#include "lpvfe/number_text.h"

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

LogReport checkLog(io::TimeSeries& log, double expected_sample_time, const std::string& suffix, const LogLimits& limits) {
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

  const auto column = [&](const std::string& name) -> std::vector<double>& {
    return log.columns[static_cast<std::size_t>(std::find(log.names.begin(), log.names.end(), name) - log.names.begin())];
  };
  const std::vector<double>& d_c = column("d_c" + suffix);
  for (std::size_t k = 0; k < d_c.size(); ++k) {
    if (d_c[k] >= 0.0 && d_c[k] <= 1.0) continue;
    std::ostringstream what;
    what << "duty cycle " << d_c[k] << " is outside [0, 1]: it is a fraction, not a percentage";
    fail(log, "d_c" + suffix, k, what.str());
  }
  if (log.has("alpha" + suffix)) {
    const std::vector<double>& alpha = column("alpha" + suffix);
    for (std::size_t k = 0; k < alpha.size(); ++k) {
      if (alpha[k] >= 0.0 && alpha[k] <= 1.0) continue;
      std::ostringstream what;
      what << "the truth alpha is " << alpha[k] << "; a loss-of-effectiveness factor lies in [0, 1]";
      fail(log, "alpha" + suffix, k, what.str());
    }
  }

  struct Sensor {
    std::string name;
    double limit;
    const char* unit;
    const char* wrong_unit;  // what a column beyond its limit throughout usually is
  };
  std::vector<Sensor> sensors = {{"z_def" + suffix, limits.z_def, "m", "the log must be in metres (millimetres?)"},
                                 {"zs_ddot" + suffix, limits.zs_ddot, "m/s^2", "the log must be in m/s^2 (mm/s^2, or a wrong scale?)"}};
  if (log.has("z_def_dot" + suffix)) {
    sensors.push_back({"z_def_dot" + suffix, limits.z_def_dot, "m/s", "the log must be in m/s (mm/s?)"});
  }
  for (const Sensor& sensor : sensors) {
    std::vector<double>& values = column(sensor.name);
    LogReport::Filled filled;
    filled.column = sensor.name;
    filled.limit = sensor.limit;
    std::size_t first_outside = 0;
    for (std::size_t k = 0; k < values.size(); ++k) {
      const bool finite = std::isfinite(values[k]);
      if (finite && std::abs(values[k]) <= sensor.limit) continue;
      if (k == 0) {
        std::ostringstream what;
        what << "the first sample (" << values[k] << ") is " << (finite ? "beyond the plausibility limit " : "not a number")
             << (finite ? numberText(sensor.limit, 3) + " " + sensor.unit : "") << "; there is no earlier value to hold";
        fail(log, sensor.name, k, what.str());
      }
      if (filled.count++ == 0) filled.first_row = line(k);
      if (finite) {
        if (filled.outside++ == 0) first_outside = k;
      } else {
        ++filled.non_finite;
      }
      values[k] = values[k - 1];
    }
    if (filled.outside > kMaxOutsideSamples && static_cast<double>(filled.outside) > kMaxOutsideFraction * static_cast<double>(values.size())) {
      std::ostringstream what;
      what << filled.outside << " of " << values.size() << " samples are beyond the plausibility limit +-"
           << numberText(sensor.limit, 3) << " " << sensor.unit << " of the vehicle (sim/log_limits.h), the first here: "
           << sensor.wrong_unit;
      fail(log, sensor.name, first_outside, what.str());
    }
    if (filled.count > 0) report.filled.push_back(filled);
  }
  return report;
}

}  // namespace lpvfe::sim
