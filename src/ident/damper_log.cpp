// Reading and checking a damper log; deriving z_def_dot. See damper_log.h.
#include "lpvfe/ident/damper_log.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "lpvfe/error.h"
#include "lpvfe/number_text.h"
#include "lpvfe/estimation/derivative_filter.h"

namespace lpvfe::ident {
namespace {

bool isMat(const std::string& source) {
  std::string extension = std::filesystem::path(source).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension == ".mat";
}

// "row 17" for a CSV (header = row 1), "sample 16" for a MAT file.
std::string rowName(const std::string& source, std::size_t index) {
  std::string text = isMat(source) ? "sample " : "row ";
  text += std::to_string(isMat(source) ? index + 1 : index + 2);
  return text;
}

std::string where(const std::string& source, const std::string& column, std::size_t index) {
  std::string text = source.empty() ? std::string("log") : source;
  text += ": column '";
  text += column;
  text += "', ";
  text += rowName(source, index);
  return text;
}

std::vector<double> finiteColumn(const io::TimeSeries& series, const std::string& name) {
  const std::vector<double>& values = series.column(name);
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      throw InputError(where(series.source, name, i) + ": the value " + numberText(values[i]) +
                       " is not a finite number (a dropped sample? fill or cut it before identifying)");
    }
  }
  return values;
}

std::vector<double> runForward(const std::vector<double>& z, const estimation::DerivativeFilterOptions& options) {
  estimation::DerivativeFilter filter(options);
  std::vector<double> rate(z.size());
  if (z.empty()) return rate;
  filter.reset(z.front());
  for (std::size_t i = 0; i < z.size(); ++i) rate[i] = filter.step(z[i]);
  return rate;
}

estimation::DerivativeFilterOptions filterOptions(double sample_time, double cutoff_hz, double zeta) {
  estimation::DerivativeFilterOptions options;
  options.sample_time = sample_time;
  options.cutoff_hz = cutoff_hz;
  options.zeta = zeta;
  return options;
}

}  // namespace

double whiteNoiseFromSecondDifferences(const std::vector<double>& z) {
  if (z.size() < 3) return 0.0;
  double sum = 0.0;
  for (std::size_t i = 1; i + 1 < z.size(); ++i) {
    const double dd = z[i + 1] - 2.0 * z[i] + z[i - 1];
    sum += dd * dd;
  }
  return std::sqrt(sum / static_cast<double>(z.size() - 2) / 6.0);
}

double causalNoiseGain(double sample_time, double cutoff_hz, double zeta) {
  return std::sqrt(estimation::DerivativeFilter(filterOptions(sample_time, cutoff_hz, zeta)).whiteNoiseGain());
}

double zeroPhaseNoiseGain(double sample_time, double cutoff_hz, double zeta) {
  estimation::DerivativeFilter filter(filterOptions(sample_time, cutoff_hz, zeta));
  filter.reset(0.0);
  const double h0 = filter.step(1.0);  // first sample of the impulse response
  return std::sqrt(std::max(filter.whiteNoiseGain() - h0 * h0, 0.0) / 2.0);
}

std::vector<double> causalRate(const std::vector<double>& z_def, double sample_time, double cutoff_hz, double zeta) {
  return runForward(z_def, filterOptions(sample_time, cutoff_hz, zeta));
}

std::vector<double> zeroPhaseRate(const std::vector<double>& z_def, double sample_time, double cutoff_hz,
                                  double zeta) {
  const auto options = filterOptions(sample_time, cutoff_hz, zeta);
  std::vector<double> forward = runForward(z_def, options);
  // The filter run over the time-reversed samples estimates d z(-t)/dt = -z_def_dot, with its lag turned
  // into a lead once reversed back: negate, reverse, and average with the forward pass.
  std::vector<double> reversed(z_def.rbegin(), z_def.rend());
  std::vector<double> backward = runForward(reversed, options);
  const std::size_t n = z_def.size();
  for (std::size_t i = 0; i < n; ++i) forward[i] = 0.5 * (forward[i] - backward[n - 1 - i]);
  return forward;
}

DamperLog makeDamperLog(const io::TimeSeries& series, const DamperLogOptions& options) {
  // Every required column first, so a missing one is named before any other complaint.
  for (const std::string& name : {std::string("t"), std::string("z_def")}) series.column(name);
  if (options.require_duty) series.column(options.duty_column);
  if (options.require_force) series.column(options.force_column);
  DamperLog log;
  log.source = series.source;
  log.t = finiteColumn(series, "t");
  log.z_def = finiteColumn(series, "z_def");
  const std::size_t n = log.t.size();
  if (n < 20) {
    throw InputError((series.source.empty() ? std::string("log") : series.source) + ": " + std::to_string(n) +
                     " samples; at least 20 are needed");
  }
  for (std::size_t i = 1; i < n; ++i) {
    if (!(log.t[i] > log.t[i - 1])) {
      throw InputError(where(series.source, "t", i) + ": t = " + numberText(log.t[i]) +
                       " s is not greater than the previous t = " + numberText(log.t[i - 1]) +
                       " s (time must increase strictly)");
    }
  }
  if (options.require_duty || series.has(options.duty_column)) {
    log.d_c = finiteColumn(series, options.duty_column);
    for (std::size_t i = 0; i < n; ++i) {
      const double d = log.d_c[i];
      if (d >= 0.0 && d <= 1.0) continue;
      std::string message = where(series.source, options.duty_column, i) + ": d_c = " + numberText(d) +
                            " is outside [0, 1]; the duty cycle is a fraction";
      if (d > 1.0 && d <= 100.0) message += " (this looks like a percentage: divide the column by 100)";
      throw InputError(message);
    }
  }
  if (options.require_force || series.has(options.force_column)) log.force = finiteColumn(series, options.force_column);
  log.sample_time = (log.t.back() - log.t.front()) / static_cast<double>(n - 1);

  if (series.has("z_def_dot")) {
    log.z_def_dot = finiteColumn(series, "z_def_dot");
    log.rate_measured = true;
    log.rate_noise = options.rate_column_noise;
    log.rate_source = "measured (the log's z_def_dot column)";
    return log;
  }
  // One filter sample time: the log must be uniformly sampled.
  for (std::size_t i = 1; i < n; ++i) {
    const double h = log.t[i] - log.t[i - 1];
    if (std::abs(h - log.sample_time) > 0.01 * log.sample_time) {
      throw InputError(where(series.source, "t", i) + ": the sample interval " + numberText(h) + " s differs from the mean " +
                       numberText(log.sample_time) +
                       " s by more than 1 %; z_def_dot is derived with a fixed-rate filter, so resample the log "
                       "uniformly or add a measured z_def_dot column");
    }
  }
  const double nyquist = 0.5 / log.sample_time;
  const double cutoff =
      options.derivative_cutoff_hz > 0.0 ? options.derivative_cutoff_hz : std::min(50.0, 0.4 * nyquist);
  if (!(cutoff < nyquist)) {
    throw InputError("derivative cutoff " + numberText(cutoff) + " Hz must be below the log's Nyquist frequency " +
                     numberText(nyquist) + " Hz");
  }
  log.derivative_cutoff_hz = cutoff;
  const double zeta = options.derivative_zeta > 0.0 ? options.derivative_zeta : (options.causal_rate ? 0.7 : 0.5);
  log.z_def_noise = whiteNoiseFromSecondDifferences(log.z_def);
  std::ostringstream text;
  if (options.causal_rate) {
    log.z_def_dot = causalRate(log.z_def, log.sample_time, cutoff, zeta);
    log.rate_noise = log.z_def_noise * causalNoiseGain(log.sample_time, cutoff, zeta);
    text << "derived from z_def with the derivative filter (" << cutoff << " Hz, zeta " << zeta
         << "), causal: lags by about " << 1e3 * 2.0 * zeta / (2.0 * 3.141592653589793 * cutoff) << " ms";
  } else {
    log.z_def_dot = zeroPhaseRate(log.z_def, log.sample_time, cutoff, zeta);
    log.rate_noise = log.z_def_noise * zeroPhaseNoiseGain(log.sample_time, cutoff, zeta);
    text << "derived from z_def with the derivative filter (" << cutoff << " Hz, zeta " << zeta
         << "), zero-phase (forward and reversed passes averaged); noise about " << log.rate_noise << " m/s";
  }
  log.rate_source = text.str();
  return log;
}

DamperLog readDamperLog(const std::string& path, const DamperLogOptions& options) {
  return makeDamperLog(io::readTimeSeries(path), options);
}

}  // namespace lpvfe::ident
