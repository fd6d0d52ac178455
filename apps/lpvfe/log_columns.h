#pragma once
// The column options shared by the commands that read a user's log (estimate, calibrate): --map renames a
// column, --scale converts one into SI units. lpvfe::InputError naming the option and the column.
#include <string>
#include <vector>

#include "lpvfe/io/time_series.h"

namespace lpvfe::cli {

// --map NAME=COLUMN: the log's COLUMN is renamed NAME (e.g. --map z_def=deflection_m).
void applyMaps(io::TimeSeries& log, const std::vector<std::string>& maps);

// --scale COLUMN=FACTOR: the column is multiplied by FACTOR (finite, nonzero), e.g. zs_ddot=9.80665 for g.
void applyScales(io::TimeSeries& log, const std::vector<std::string>& scales);

}  // namespace lpvfe::cli
