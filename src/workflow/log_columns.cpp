#include "lpvfe/workflow/log_columns.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "lpvfe/error.h"

namespace lpvfe::workflow {

void applyMaps(io::TimeSeries& log, const std::vector<std::string>& maps) { applyMaps(log.names, log.source, maps); }

void applyMaps(std::vector<std::string>& names, const std::string& source, const std::vector<std::string>& maps) {
  for (const std::string& map : maps) {
    const auto equals = map.find('=');
    if (equals == std::string::npos || equals == 0 || equals + 1 == map.size()) {
      throw InputError("--map '" + map + "' must read NAME=COLUMN, e.g. --map z_def=deflection");
    }
    const std::string name = map.substr(0, equals), column = map.substr(equals + 1);
    const auto it = std::find(names.begin(), names.end(), column);
    if (it == names.end()) throw InputError(source + ": --map " + map + ": no column '" + column + "'");
    if (std::find(names.begin(), names.end(), name) != names.end()) {
      throw InputError(source + ": --map " + map + ": the log already has a column '" + name + "'");
    }
    *it = name;
  }
}

std::vector<std::pair<std::string, double>> parseScales(const std::vector<std::string>& names, const std::string& source,
                                                        const std::vector<std::string>& scales) {
  std::vector<std::pair<std::string, double>> parsed_scales;
  for (const std::string& scale : scales) {
    const auto equals = scale.find('=');
    double factor = 0.0;
    const std::string column = equals == std::string::npos ? scale : scale.substr(0, equals);
    const std::string value = equals == std::string::npos ? std::string() : scale.substr(equals + 1);
    const auto parsed = std::from_chars(value.data(), value.data() + value.size(), factor);
    if (column.empty() || parsed.ec != std::errc() || parsed.ptr != value.data() + value.size() || !std::isfinite(factor) ||
        factor == 0.0) {
      throw InputError("--scale '" + scale + "' must read COLUMN=FACTOR with a finite, nonzero factor, e.g. --scale zs_ddot=9.80665");
    }
    if (std::find(names.begin(), names.end(), column) == names.end()) {
      throw InputError(source + ": --scale " + scale + ": no column '" + column + "'");
    }
    parsed_scales.emplace_back(column, factor);
  }
  return parsed_scales;
}

std::vector<io::ColumnShift> parseShifts(const std::vector<std::string>& names, const std::string& source,
                                         const std::vector<std::string>& shifts, double sample_time) {
  std::vector<io::ColumnShift> parsed_shifts;
  for (const std::string& shift : shifts) {
    const auto equals = shift.find('=');
    double seconds = 0.0;
    const std::string column = equals == std::string::npos ? shift : shift.substr(0, equals);
    const std::string value = equals == std::string::npos ? std::string() : shift.substr(equals + 1);
    const char* end = value.data() + value.size();
    const char* begin = value.data() + (!value.empty() && value[0] == '+' ? 1 : 0);
    const auto parsed = std::from_chars(begin, end, seconds);
    if (column.empty() || parsed.ec != std::errc() || parsed.ptr != end || !std::isfinite(seconds)) {
      throw InputError(source + ": --shift '" + shift + "' must read COLUMN=SECONDS with a finite time in s (> 0 delays the column, "
                       "< 0 brings it earlier), e.g. --shift zs_ddot=-0.003 for an accelerometer 3 ms late");
    }
    if (std::find(names.begin(), names.end(), column) == names.end()) {
      throw InputError(source + ": --shift " + shift + ": no column '" + column + "'");
    }
    parsed_shifts.push_back({column, seconds / sample_time});
  }
  return parsed_shifts;
}

void applyScales(io::TimeSeries& log, const std::vector<std::string>& scales) {
  for (const auto& [column, factor] : parseScales(log.names, log.source, scales)) {
    auto& values = log.columns[static_cast<std::size_t>(std::find(log.names.begin(), log.names.end(), column) - log.names.begin())];
    for (double& v : values) v *= factor;
  }
}

void applyShifts(io::TimeSeries& log, const std::vector<std::string>& shifts) {
  if (shifts.empty()) return;
  const auto t = std::find(log.names.begin(), log.names.end(), "t");
  if (t == log.names.end()) throw InputError(log.source + ": --shift needs the time column 't'");
  const std::vector<double>& time = log.columns[static_cast<std::size_t>(t - log.names.begin())];
  const double span = time.size() < 2 ? 0.0 : time.back() - time.front();
  if (!(span > 0.0) || !std::isfinite(span)) {
    throw InputError(log.source + ": --shift needs at least two samples with increasing, finite times in 't'");
  }
  const double sample_time = span / static_cast<double>(time.size() - 1);
  const io::TimeSeries logged = log;  // the shifted rows are read from an unchanged copy
  io::TimeSeriesRows rows(logged);
  io::ShiftedRows shifted(rows, parseShifts(logged.names, logged.source, shifts, sample_time));
  std::vector<double> values(logged.names.size());
  for (std::size_t r = 0; shifted.next(values.data()); ++r) {
    for (std::size_t c = 0; c < values.size(); ++c) log.columns[c][r] = values[c];
  }
}

}  // namespace lpvfe::workflow
