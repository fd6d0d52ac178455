#include "log_columns.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "lpvfe/error.h"

namespace lpvfe::cli {

void applyMaps(io::TimeSeries& log, const std::vector<std::string>& maps) {
  for (const std::string& map : maps) {
    const auto equals = map.find('=');
    if (equals == std::string::npos || equals == 0 || equals + 1 == map.size()) {
      throw InputError("--map '" + map + "' must read NAME=COLUMN, e.g. --map z_def=deflection");
    }
    const std::string name = map.substr(0, equals), column = map.substr(equals + 1);
    const auto it = std::find(log.names.begin(), log.names.end(), column);
    if (it == log.names.end()) throw InputError(log.source + ": --map " + map + ": no column '" + column + "'");
    if (log.has(name)) throw InputError(log.source + ": --map " + map + ": the log already has a column '" + name + "'");
    *it = name;
  }
}

void applyScales(io::TimeSeries& log, const std::vector<std::string>& scales) {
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
    if (!log.has(column)) throw InputError(log.source + ": --scale " + scale + ": no column '" + column + "'");
    auto& values = log.columns[static_cast<std::size_t>(std::find(log.names.begin(), log.names.end(), column) - log.names.begin())];
    for (double& v : values) v *= factor;
  }
}

}  // namespace lpvfe::cli
