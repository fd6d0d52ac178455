#pragma once
// One row of issue 13's experiment (what `reproduce` writes as ftc.json, docs/control.md): under one
// controller on one road, the closed loop healthy, with the fault uncompensated, and fault-tolerant, with the
// share of the fault's degradation won back. Library only: `reproduce` is not wired to it yet.
//
//   healthy   the base spec with no fault (fault kind none), fault_tolerant false
//   faulty    the base spec's fault, fault_tolerant false
//   tolerant  the base spec's fault, fault_tolerant true
//   recovered_wk, recovered_tyre  recoveredShare(healthy, faulty, tolerant) of wk_rms and tyre_load_ratio
//                                 (closed_loop_run.h; NaN, null in JSON, when the fault degrades the metric
//                                 by less than 2 %)
// Units: those of ride_metrics.h (SI); the shares are dimensionless (1: all of the degradation won back).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lpvfe/control/closed_loop_run.h"

namespace lpvfe::control {

struct FtcRow {
  std::string road;        // the caller's label of the road
  std::string controller;  // the law's name (semi_active_controller.h)
  ClosedLoopResult healthy, faulty, tolerant;  // without traces
  double recovered_wk = 0.0, recovered_tyre = 0.0;
};

// Throws what runClosedLoop throws; std::invalid_argument if `base` has no fault (nothing to compare).
FtcRow runFtcComparison(const std::string& road, const ClosedLoopSpec& base, const io::GainsFile& gains);

// [{road, controller, healthy: {metrics}, faulty: {...}, tolerant: {...}, recovered_wk, recovered_tyre}],
// the metrics by their ride_metrics.h names, NaN as null.
nlohmann::json ftcJson(const std::vector<FtcRow>& rows);

}  // namespace lpvfe::control
