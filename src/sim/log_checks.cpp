#include "lpvfe/sim/log_checks.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "lpvfe/error.h"
#include "lpvfe/number_text.h"

namespace lpvfe::sim {
LogChecker::LogChecker(std::string source, const std::vector<std::string>& names, double expected_sample_time,
                       const std::string& suffix, const LogLimits& limits)
    : source_(std::move(source)), expected_sample_time_(expected_sample_time) {
  const auto find = [&](const std::string& name) -> std::ptrdiff_t {
    const auto it = std::find(names.begin(), names.end(), name);
    return it == names.end() ? -1 : it - names.begin();
  };
  const auto require = [&](const std::string& name) {
    const std::ptrdiff_t index = find(name);
    if (index < 0) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      throw InputError(source_ + ": no column '" + name + "' (columns: " + (list.empty() ? "none" : list) + ")");
    }
    return static_cast<std::size_t>(index);
  };
  t_ = require("t");
  const std::size_t z_def = require("z_def" + suffix), zs_ddot = require("zs_ddot" + suffix);
  d_c_name_ = "d_c" + suffix;
  d_c_ = require(d_c_name_);
  alpha_name_ = "alpha" + suffix;
  alpha_ = find(alpha_name_);
  const auto sensor = [&](std::size_t index, const std::string& name, double limit, const char* unit, const char* wrong) {
    Sensor s{index, {}, unit, wrong};
    s.filled.column = name;
    s.filled.limit = limit;
    sensors_.push_back(s);
  };
  sensor(z_def, "z_def" + suffix, limits.z_def, "m", "the log must be in metres (millimetres?)");
  sensor(zs_ddot, "zs_ddot" + suffix, limits.zs_ddot, "m/s^2", "the log must be in m/s^2 (mm/s^2, or a wrong scale?)");
  if (const std::ptrdiff_t rate = find("z_def_dot" + suffix); rate >= 0) {
    sensor(static_cast<std::size_t>(rate), "z_def_dot" + suffix, limits.z_def_dot, "m/s", "the log must be in m/s (mm/s?)");
  }
}

std::size_t LogChecker::line(std::size_t k) const { return (file_rows_ ? file_rows_(k) : k + 1) + 1; }

void LogChecker::fail(const std::string& column, std::size_t k, const std::string& what) const {
  std::ostringstream message;
  message << source_ << ": column '" << column << "', row " << line(k) << ": " << what;
  throw InputError(message.str());
}

void LogChecker::row(double* values) {
  const std::size_t k = rows_++;
  const double t = values[t_];
  if (!std::isfinite(t)) fail("t", k, "time is not a finite number");
  if (k > 0 && !(t > t_previous_)) {
    std::ostringstream what;
    what << "time is not increasing (" << t_previous_ << " s, then " << t << " s)";
    fail("t", k, what.str());
  }
  if (k > 0) checkInterval(k, t - t_previous_);
  if (k == 0) t_first_ = t;
  t_previous_ = t;
  const double d_c = values[d_c_];
  if (!(d_c >= 0.0 && d_c <= 1.0)) {
    std::ostringstream what;
    what << "duty cycle " << d_c << " is outside [0, 1]: it is a fraction, not a percentage";
    fail(d_c_name_, k, what.str());
  }
  if (alpha_ >= 0) {
    const double alpha = values[alpha_];
    if (!(alpha >= 0.0 && alpha <= 1.0)) {
      std::ostringstream what;
      what << "the truth alpha is " << alpha << "; a loss-of-effectiveness factor lies in [0, 1]";
      fail(alpha_name_, k, what.str());
    }
  }
  for (Sensor& sensor : sensors_) {
    double& value = values[sensor.index];
    const bool finite = std::isfinite(value);
    if (!(finite && std::abs(value) <= sensor.filled.limit)) {
      if (k == 0) {
        std::ostringstream what;
        what << "the first sample (" << value << ") is " << (finite ? "beyond the plausibility limit " : "not a number")
             << (finite ? numberText(sensor.filled.limit, 3) + " " + sensor.unit : "") << "; there is no earlier value to hold";
        fail(sensor.filled.column, k, what.str());
      }
      if (sensor.filled.count++ == 0) sensor.filled.first_row = line(k);
      if (finite) {
        if (sensor.filled.outside++ == 0) sensor.first_outside = k;
      } else {
        ++sensor.filled.non_finite;
      }
      value = sensor.previous;
    }
    sensor.previous = value;
  }
}

void LogChecker::checkInterval(std::size_t k, double interval) {
  const double dt = expected_sample_time_;
  const double deviation = std::abs(interval - dt);
  const char* advice =
      " (a gap of missing samples, which `lpvfe estimate --fill-gaps N` fills, or a log at another rate: resample it, or design for "
      "its rate with [discrete] sample_time)";
  if (deviation > kJitteredInterval * dt) {
    std::ostringstream what;
    what << "sample interval " << interval << " s differs from the estimator's sample time " << dt << " s" << advice;
    fail("t", k, what.str());
  }
  if (k == 1) mean_interval_ = dt;
  mean_interval_ += kRateMeanWeight * (interval - mean_interval_);
  if (std::abs(mean_interval_ - dt) > kRateTolerance * dt) {
    std::ostringstream what;
    what << "the sample intervals average " << numberText(mean_interval_, 4) << " s over the last rows, not the estimator's sample time "
         << dt << " s" << advice;
    fail("t", k, what.str());
  }
  if (deviation > kRegularInterval * dt) {
    if (jitter_.count++ == 0) jitter_.first_row = line(k);
    jitter_.max_deviation = std::max(jitter_.max_deviation, deviation);
  }
}

LogReport LogChecker::finish() const {
  LogReport report;
  report.rows = rows_;
  report.jitter = jitter_;
  if (rows_ < 2) throw InputError(source_ + ": the log has " + std::to_string(rows_) + " rows; need at least 2");
  report.sample_time = (t_previous_ - t_first_) / static_cast<double>(rows_ - 1);
  for (const Sensor& sensor : sensors_) {
    const LogReport::Filled& filled = sensor.filled;
    if (filled.outside > kMaxOutsideSamples && static_cast<double>(filled.outside) > kMaxOutsideFraction * static_cast<double>(rows_)) {
      std::ostringstream what;
      what << filled.outside << " of " << rows_ << " samples are beyond the plausibility limit +-"
           << numberText(filled.limit, 3) << " " << sensor.unit << " of the vehicle (sim/log_limits.h), the first here: "
           << sensor.wrong_unit;
      fail(filled.column, sensor.first_outside, what.str());
    }
    if (filled.count > 0) report.filled.push_back(filled);
  }
  return report;
}

LogReport checkLog(io::TimeSeries& log, double expected_sample_time, const std::string& suffix, const LogLimits& limits) {
  LogChecker checker(log.source, log.names, expected_sample_time, suffix, limits);
  if (log.rows() < 2) throw InputError(log.source + ": the log has " + std::to_string(log.rows()) + " rows; need at least 2");
  std::vector<double> row(log.columns.size());
  for (std::size_t k = 0; k < log.rows(); ++k) {
    for (std::size_t c = 0; c < row.size(); ++c) row[c] = log.columns[c][k];
    checker.row(row.data());
    for (std::size_t c = 0; c < row.size(); ++c) log.columns[c][k] = row[c];
  }
  return checker.finish();
}

}  // namespace lpvfe::sim
