#pragma once
// The column options shared by the commands that read a user's log (estimate, calibrate): --map renames a
// column, --scale converts one into SI units, --shift realigns one in time. lpvfe::InputError naming the option and the column.
#include <string>
#include <utility>
#include <vector>

#include "lpvfe/io/shifted_rows.h"
#include "lpvfe/io/time_series.h"

namespace lpvfe::workflow {

// --map NAME=COLUMN: the log's COLUMN is renamed NAME (e.g. --map z_def=deflection_m); on the column names
// alone for a streamed log (`source` names it in messages).
void applyMaps(std::vector<std::string>& names, const std::string& source, const std::vector<std::string>& maps);
void applyMaps(io::TimeSeries& log, const std::vector<std::string>& maps);

// --scale COLUMN=FACTOR parsed, checked against the column names: (column, factor) pairs.
std::vector<std::pair<std::string, double>> parseScales(const std::vector<std::string>& names, const std::string& source,
                                                        const std::vector<std::string>& scales);

// --shift COLUMN=SECONDS parsed, checked against the column names, in samples of `sample_time` (s):
// SECONDS > 0 delays the column, < 0 brings it earlier (io/shifted_rows.h), e.g. --shift zs_ddot=-0.003 for
// an accelerometer 3 ms late. InputError naming --shift for a bad value or an unknown column.
std::vector<io::ColumnShift> parseShifts(const std::vector<std::string>& names, const std::string& source,
                                         const std::vector<std::string>& shifts, double sample_time);

// --scale COLUMN=FACTOR: the column is multiplied by FACTOR (finite, nonzero), e.g. zs_ddot=9.80665 for g.
void applyScales(io::TimeSeries& log, const std::vector<std::string>& scales);

// --shift COLUMN=SECONDS on a log in memory (calibrate): the columns realigned as io::ShiftedRows does for a
// streamed log, in samples of the log's mean sample time (t's span over its rows - 1). InputError naming the
// log and --shift for a bad value, an unknown column, or a log without a usable 't' column.
void applyShifts(io::TimeSeries& log, const std::vector<std::string>& shifts);

}  // namespace lpvfe::workflow
