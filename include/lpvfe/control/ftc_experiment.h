#pragma once
// One row of issue 13's experiment (what `reproduce` writes as ftc.json, docs/control.md): under one
// controller on one road, the closed loop healthy, with the fault uncompensated, and fault-tolerant, with the
// share of the fault's degradation won back; runFtcExperiment is the table of `reproduce` (ftc.json).
//
//   healthy   the base spec with no fault (fault kind none), fault_tolerant false
//   faulty    the base spec's fault, fault_tolerant false
//   tolerant  the base spec's fault, fault_tolerant true
//   recovered_wk, recovered_tyre  recoveredShare(healthy, faulty, tolerant) of wk_rms and tyre_load_ratio
//                                 (closed_loop_run.h; NaN, null in JSON, when the fault degrades the metric
//                                 by less than 2 %)
// Units: those of ride_metrics.h (SI); the shares are dimensionless (1: all of the degradation won back).
#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lpvfe/io/time_series.h"
#include "lpvfe/vehicle/signal_specs.h"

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

// The roads of issue 13's experiment (docs/control.md, "The experiment"), for the 1/5 Soben-car corner:
//   bench          the paper's bench road (scenarios/paper-bench.toml: 2 mm, 8 Hz sine) under one corner
//   iso-c-30kmh    ISO 8608 class C at 3.73 m/s, iso-c-60kmh at 7.45 m/s: a full car's 30 and 60 km/h
//                  Froude-scaled to the 1/5 car (v / sqrt 5); the road geometrically scaled too: PSD x 0.2
//                  (heights / 5 over spatial frequencies x 5, for an n^-2 road) and the band
//                  0.011..2.83 cycles/m x 5 (0.055..14.15), so the car meets the frequencies a full car
//                  meets at the full speed, times sqrt 5 (its own modes' ratio).
struct FtcRoad {
  std::string label;
  vehicle::RoadSpec road;
};
std::vector<FtcRoad> ftcRoads();

// The controllers compared: skyhook, groundhook, hybrid, sh_add (their default gains).
std::vector<ControlLaw> ftcLaws();

// Every law on every road: the vehicle file's corner (quarter-car, nonlinear), dt = the gains' sample time,
// the default sensors, one damper at 50 % from t = 0, `duration` s (> 2), metrics over the last 2 s (the
// estimate converges and the verdict reads degraded in about 2.5 s). Row order: road by road, law by law.
// With a `full_vehicle_file`, the bench road runs as the paper's bench does, on the full vehicle
// (full_vehicle_closed_loop.h: right track x 0.9 and 5 ms later, 14.9 m/s, the front-left damper at 50 %,
// the tolerant mode with the allocation), and its row's wk_rms, vdv and body_rms are the body's (heave at
// the centre of gravity) while the other metrics are the front-left corner's.
std::vector<FtcRow> runFtcExperiment(const std::string& vehicle_file, const io::GainsFile& gains, double duration,
                                     const std::string& full_vehicle_file = "");

// The quarter-car spec runFtcExperiment runs for one (ISO) road and law: its faulty base (the damper at 50 %
// from t = 0, not tolerant), as runFtcComparison takes it.
ClosedLoopSpec ftcQuarterCarSpec(const FtcRoad& road, ControlLaw law, const std::string& vehicle_file,
                                 const io::GainsFile& gains, double duration);

// One case's three runs with their per-sample traces (the report's figure of the experiment), and their
// columns side by side: t, then for h (healthy), f (faulty) and t (tolerant)
//   tyre_force_{h,f,t}   the corner's dynamic tyre force, N
//   zs_ddot_{h,f,t}      the body's acceleration (true, not the noisy sensor), m/s^2
//   alpha_hat_{f,t}, alpha_used_{f,t}  the controller's estimate and the alpha its duty mapping divided by
//   alpha                the true damper factor of the faulty runs
// every `stride`-th sample (stride >= 1; the last sample kept). The three runs share t (one spec, one dt).
struct FtcTraces {
  ClosedLoopResult healthy, faulty, tolerant;
};
FtcTraces runFtcTraces(const ClosedLoopSpec& base, const io::GainsFile& gains);
io::TimeSeries ftcTraceSeries(const FtcTraces& traces, const std::string& source, std::size_t stride = 1);

}  // namespace lpvfe::control
