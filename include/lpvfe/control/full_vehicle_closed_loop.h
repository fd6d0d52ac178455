#pragma once
// The closed loop on the nonlinear full vehicle (vehicle/full_vehicle.h; docs/control.md "Full vehicle"):
// per corner the sensors (z_def, z_s'' of the body point above it, independent noise per corner), the
// quarter-car LPV estimators coupled through the body (estimation/coupled_corner_observers.h) with a verdict
// per corner, and the corner's semi-active law (its own body-point
// velocity: the per-corner skyhook is the body's heave, pitch and roll velocities seen at that corner).
// Fault-tolerant mode with `redistribute`: each sample, the forces the healthy car would deliver under the
// laws make a body wrench (heave force, pitch and roll moments); it is allocated over the four dampers within
// what each can deliver now, alpha_used times its range at the softest..hardest duty (wrench_allocation.h),
// and each corner's allocated force is mapped to its duty with its alpha_used. Without a corner seen as
// weak (every alpha_used = 1) the laws' duties are applied unchanged. Without `redistribute` the tolerant
// mode is the quarter car's, corner by corner.
// Order within a sample as closed_loop_run.h. Units SI.
#include <array>

#include "lpvfe/control/ride_metrics.h"
#include "lpvfe/control/semi_active_controller.h"
#include "lpvfe/control/series_ride_metrics.h"
#include "lpvfe/estimation/fault_verdict.h"
#include "lpvfe/estimation/lpv_observer.h"
#include "lpvfe/io/gains_file.h"
#include "lpvfe/io/time_series.h"
#include "lpvfe/sim/scenario.h"
#include "lpvfe/vehicle/time_integration.h"

namespace lpvfe::control {

struct FullVehicleClosedLoopSpec {
  sim::Scenario scenario;  // plant = full vehicle; fault / corner_faults per corner
  ControllerSpec controller;
  bool redistribute = true;            // the allocation of the fault-tolerant mode (see above)
  std::array<double, 4> alpha_offset{};  // added to each corner's alpha_hat before its controller sees it
  estimation::LpvObserverOptions observer;
  estimation::VerdictOptions verdict;
  vehicle::IntegrationSettings integration;
  bool record = false;  // keep the run's time series (FullVehicleClosedLoopResult::series)
};

struct FullVehicleClosedLoopResult {
  std::array<RideMetrics, 4> corners;  // over the metrics window, corner order fl, fr, rl, rr
  BodyRideMetrics body;                // heave (W_k), pitch, roll at the centre of gravity
  std::array<double, 4> alpha_hat_end{1.0, 1.0, 1.0, 1.0};  // mean over the window's last fifth
  double allocated_share = 0.0;  // share of the window's samples that went through the allocation
  double max_abs_state = 0.0;    // max |z|, |z_us,i| over the run, m
  bool finite = true;
  // When spec.record: the plant series' columns with the corner suffixes _fl .. _rr (sim/plant_simulation.h;
  // F_ER without force-sensor noise), then per corner u_request, alpha_hat_control, alpha_used (as
  // closed_loop_series.h), d_c being the applied (allocated) duty.
  io::TimeSeries series;
};

// Throws lpvfe::InputError for a plant that is not the full vehicle, a gains file whose sample time is not
// the scenario's dt, or a bad controller spec.
FullVehicleClosedLoopResult runFullVehicleClosedLoop(const FullVehicleClosedLoopSpec& spec, const io::GainsFile& gains);

}  // namespace lpvfe::control
