#pragma once
// Whether a simulation's output fits before it starts: `simulate` holds the whole run in memory and then
// writes it, so a duration of 1e6 s (1e9 rows) would grow until the machine swaps, and 1e308 s failed
// with "vector::reserve". The run's size is estimated from its rows (duration / dt + 1) and columns
// (kColumnsPerCorner plant and sensor columns, plus 5 per estimator, per corner): 8 bytes a value in
// memory, 8 in a MAT file, up to 24 in a CSV (the shortest round-trip text of a double and its comma).
// A run needing more than half the machine's physical memory, or more than the free space of the
// output's file system, is refused (InputError, exit 2) with the figures.
#include <string>

#include "lpvfe/sim/scenario.h"

namespace lpvfe::workflow {

inline constexpr double kColumnsPerCorner = 12.0;

void refuseRunsThatDoNotFit(const sim::Scenario& scenario, const std::string& source, const std::string& output);

}  // namespace lpvfe::workflow
