// Damper calibration from the force balance (no force sensor). See damper_calibration.h.
#include "lpvfe/ident/damper_calibration.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "lpvfe/error.h"
#include "lpvfe/estimation/rate_estimator.h"
#include <sstream>
#include "lpvfe/sim/log_sanity.h"
#include "lpvfe/number_text.h"
#include "lpvfe/vehicle/corner_forces.h"

namespace lpvfe::ident {
namespace {

constexpr double kMadToSigma = 1.482602218505602;

std::string sourceName(const io::TimeSeries& series) {
  return series.source.empty() ? std::string("log") : series.source;
}

// The column, every value finite; InputError naming the file, the column and the row (header = row 1).
const std::vector<double>& finiteColumn(const io::TimeSeries& series, const std::string& name) {
  const std::vector<double>& values = series.column(name);
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      throw InputError(sourceName(series) + ": column '" + name + "', row " + std::to_string(i + 2) + ": the value " +
                       numberText(values[i]) + " is not a finite number (a dropped sample? fill or cut it before calibrating)");
    }
  }
  return values;
}

// sigma of white noise from 1.4826 MAD of the second differences / sqrt(6) (robust to the Coulomb jumps).
double robustNoiseFromSecondDifferences(const std::vector<double>& x) {
  if (x.size() < 3) return 0.0;
  std::vector<double> dd(x.size() - 2);
  for (std::size_t i = 1; i + 1 < x.size(); ++i) dd[i - 1] = x[i + 1] - 2.0 * x[i] + x[i - 1];
  const auto middle = dd.begin() + static_cast<std::ptrdiff_t>(dd.size() / 2);
  std::nth_element(dd.begin(), middle, dd.end());
  const double centre = *middle;
  for (double& v : dd) v = std::abs(v - centre);
  std::nth_element(dd.begin(), middle, dd.end());
  return kMadToSigma * *middle / std::sqrt(6.0);
}

std::string trimmed(const std::string& line) {
  const std::size_t first = line.find_first_not_of(" \t\r");
  if (first == std::string::npos) return {};
  const std::size_t last = line.find_last_not_of(" \t\r");
  return line.substr(first, last - first + 1);
}

// "[damper]" with optional spaces inside the brackets and an optional trailing comment.
bool isDamperHeader(const std::string& line) {
  const std::string text = trimmed(line);
  if (text.empty() || text[0] != '[' || (text.size() > 1 && text[1] == '[')) return false;
  const std::size_t close = text.find(']');
  if (close == std::string::npos) return false;
  if (trimmed(text.substr(1, close - 1)) != "damper") return false;
  const std::string rest = trimmed(text.substr(close + 1));
  return rest.empty() || rest[0] == '#';
}

bool isHeader(const std::string& line) {
  const std::string text = trimmed(line);
  return !text.empty() && text[0] == '[';
}

// The run-time estimator's rate (estimation/rate_estimator.h) for every sample, aligned: its output for raw
// sample k + delay is the rate of sample k; the last `delay` samples are flushed by holding the last one.
// `noise_gain` receives the rate's white-noise gain, 1/s (rate noise std = z_def noise std x noise_gain).
std::vector<double> estimatorRate(const std::vector<double>& t, const std::vector<double>& z_def,
                                  double& noise_gain) {
  const std::size_t n = z_def.size();
  if (n < 2) throw InputError("calibration: the log has fewer than 2 samples");
  const double sample_time = (t.back() - t.front()) / static_cast<double>(n - 1);
  estimation::RateEstimator rate(estimation::RateOptions{}, sample_time);
  noise_gain = std::sqrt(rate.whiteNoiseGain());
  const auto delay = static_cast<std::size_t>(rate.delay());
  std::vector<double> rates;
  rates.reserve(n);
  for (std::size_t k = 0; k < n + delay; ++k) {
    estimation::SensorSample raw;
    raw.z_def = z_def[std::min(k, n - 1)];
    const estimation::SensorSample& aligned = rate.step(raw);
    if (k >= delay) rates.push_back(aligned.z_def_dot);
  }
  return rates;
}

// The consistency check `lpvfe estimate` runs (sim/log_sanity.h), held against the prior vehicle: a column
// in g or mm, or one sensor reversed, is refused naming the column before any fit. The prior's damper only
// has to be roughly right for it (the check fits alpha, so a damper 20 % off reads alpha 0.8). Samples with
// |F_ER| below a tenth of the Coulomb force beta1 are left out, as the design's band leaves out small forces.
void checkUnitsAgainstThePrior(const io::TimeSeries& series, const vehicle::VehicleParameters& vehicle,
                               const CalibrationOptions& options) {
  const auto& t = series.column("t");
  if (t.size() < 2 || !(t.back() > t.front())) return;
  io::TimeSeries view;
  view.source = sourceName(series);
  view.add("t", t);
  view.add("z_def", series.column("z_def"));
  view.add("zs_ddot", series.column(options.acceleration_column));
  view.add("d_c", series.column(options.log.duty_column));
  if (series.has("z_def_dot")) view.add("z_def_dot", series.column("z_def_dot"));
  const double sample_time = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  sim::checkUnits(view, sim::UnitCheckModel{vehicle, sample_time, 0.1 * vehicle.damper.beta1, options.identification.prior_source, options.fix_command});
}

}  // namespace

IdentificationOptions calibrationIdentificationDefaults(bool estimator_rate) {
  IdentificationOptions options;
  if (!estimator_rate) {
    options.uncertain_sign_threshold = 2.0;
    options.max_relative_standard_error = 0.1;
  }
  return options;
}

std::vector<double> derivedDamperForce(const std::vector<double>& z_def, const std::vector<double>& zs_ddot,
                                       const vehicle::VehicleParameters& vehicle) {
  if (z_def.size() != zs_ddot.size()) {
    throw InputError("z_def has " + std::to_string(z_def.size()) + " samples, zs_ddot " + std::to_string(zs_ddot.size()));
  }
  std::vector<double> force(z_def.size());
  for (std::size_t i = 0; i < z_def.size(); ++i) {
    force[i] = -(vehicle.corner.m_s * zs_ddot[i] + vehicle::springForce(vehicle, z_def[i]));
  }
  return force;
}

CalibrationResult calibrateDamper(const io::TimeSeries& series, const vehicle::VehicleParameters& vehicle,
                                  const CalibrationOptions& options) {
  // Every required column first, so a missing one is named before any other complaint.
  for (const std::string& name : {std::string("t"), std::string("z_def"), options.acceleration_column,
                                  options.log.duty_column}) {
    series.column(name);
  }
  const std::vector<double>& z_def = finiteColumn(series, "z_def");
  const std::vector<double>& zs_ddot = finiteColumn(series, options.acceleration_column);
  if (options.check_units) checkUnitsAgainstThePrior(series, vehicle, options);

  CalibrationResult result;
  result.m_s = vehicle.corner.m_s;
  result.k_s = vehicle.corner.k_s;
  result.nonlinear_spring = !vehicle.spring.is_linear();
  result.z_def_noise = whiteNoiseFromSecondDifferences(z_def);
  result.zs_ddot_noise = robustNoiseFromSecondDifferences(zs_ddot);
  result.force_noise_bound = result.m_s * result.zs_ddot_noise + result.k_s * result.z_def_noise;
  result.force_noise_rss = std::hypot(result.m_s * result.zs_ddot_noise, result.k_s * result.z_def_noise);

  io::TimeSeries log;
  log.source = series.source;
  log.add("t", series.column("t"));
  log.add("z_def", z_def);
  DamperLogOptions log_options = options.log;
  if (series.has("z_def_dot")) {
    log.add("z_def_dot", series.column("z_def_dot"));
  } else if (options.estimator_rate) {
    double noise_gain = 0.0;
    log.add("z_def_dot", estimatorRate(series.column("t"), z_def, noise_gain));
    // Its noise, for the identification's data rules (which samples clearly move). With the default
    // settings for this rate there are no restarts (calibrationIdentificationDefaults).
    log_options.rate_column_noise = result.z_def_noise * noise_gain;
  }
  log.add(options.log.duty_column, series.column(options.log.duty_column));
  const std::string force_column = "F_damper (derived: -(m_s zs_ddot + F_spring(z_def)))";
  log.add(force_column, derivedDamperForce(z_def, zs_ddot, vehicle));
  log_options.require_force = true;
  log_options.require_duty = true;
  log_options.force_column = force_column;
  result.identification = identifyDamper(log, log_options, vehicle.damper, options.identification);
  // A model that explains next to nothing of the derived force is not a calibration of this car: the log does
  // not fit the vehicle (a unit, a sign or m_s wrong, the wrong car). Healthy drives fit 90-97 % (the stress
  // campaign's calibrations, docs/identification.md); a log in the wrong unit fitted 1 %.
  if (!(result.identification.fit_percent >= options.min_fit_percent)) {
    std::ostringstream message;
    message << sourceName(series) << ": the calibrated damper model explains only " << numberText(result.identification.fit_percent, 3)
            << " % of the damper force derived from the log (at least " << numberText(options.min_fit_percent, 3)
            << " % expected of a healthy drive): the log does not fit the vehicle in " << options.identification.prior_source
            << ". Check the units (z_def in m, zs_ddot in m/s^2), the sensors' signs (docs/conventions.md), m_s and k_s, and that the "
               "drive is healthy; no file written";
    throw InputError(message.str());
  }
  return result;
}

std::string replaceDamperTable(const std::string& vehicle_text, const std::string& damper_table,
                               const std::string& source) {
  std::vector<std::string> lines;
  {
    std::size_t start = 0;
    while (start <= vehicle_text.size()) {
      const std::size_t end = vehicle_text.find('\n', start);
      if (end == std::string::npos) {
        if (start < vehicle_text.size()) lines.push_back(vehicle_text.substr(start));
        break;
      }
      lines.push_back(vehicle_text.substr(start, end - start));
      start = end + 1;
    }
  }
  std::size_t header = lines.size();
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (isDamperHeader(lines[i])) {
      header = i;
      break;
    }
  }
  if (header == lines.size()) {
    throw InputError(source + ": no [damper] table header; the calibrated damper replaces the [damper] table, "
                              "so write it as a [damper] header with its keys below (not an inline table or "
                              "dotted damper.* keys)");
  }
  std::size_t next = lines.size();
  for (std::size_t i = header + 1; i < lines.size(); ++i) {
    if (isHeader(lines[i])) {
      next = i;
      break;
    }
  }
  // Keep the comment block that directly precedes the next header (it describes that table): walk back
  // over comment lines, stopping at a blank line or a key.
  std::size_t keep_from = next;
  while (keep_from > header + 1 && next < lines.size()) {
    const std::string text = trimmed(lines[keep_from - 1]);
    if (text.empty() || text[0] != '#') break;
    --keep_from;
  }
  std::string out;
  for (std::size_t i = 0; i < header; ++i) out += lines[i] + "\n";
  out += damper_table;
  if (!damper_table.empty() && damper_table.back() != '\n') out += "\n";
  if (keep_from < lines.size()) out += "\n";
  for (std::size_t i = keep_from; i < lines.size(); ++i) out += lines[i] + "\n";
  return out;
}

}  // namespace lpvfe::ident
