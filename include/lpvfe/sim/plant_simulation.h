#pragma once
// Runs a scenario's plant (quarter-car or full vehicle), road, PWM, fault and sensors, and returns the time
// series that `lpvfe simulate` writes (docs/interfaces.md).
//
// Sampling: one row every scenario.dt from t = 0 to t = duration. The duty cycle and alpha are held over
// each sample interval (the controller's zero-order hold); the road is evaluated continuously inside the
// integrator. The plant starts at rest at static equilibrium (and a Bouc-Wen damper at z = 0).
// The plant's dampers are the vehicle file's with the scenario's plant_damper applied (plantDamper(), every
// corner of a full vehicle), with the ER or the hysteretic force law (vehicle/hysteretic_plant.h).
// Columns (quarter-car):
//   t                  s
//   z_def, zs_ddot     measured (noisy, quantised) deflection m and chassis acceleration m/s^2
//   d_c                duty cycle applied in the interval that starts at t
//   F_ER               delivered damper force alpha F_ER, N, plus the force sensor noise (sensors.force_noise):
//                      what a force sensor on the bench measures
//   F_ER_healthy       the force a healthy damper would deliver (the model's F_ER state), N
//   alpha              the true fault factor
//   z_def_true, z_def_dot_true, zs_ddot_true, z_r      noise-free truth, m, m/s, m/s^2, m
// Full vehicle: every column but t gets a corner suffix _fl, _fr, _rl, _rr.
#include <functional>

#include "lpvfe/io/time_series.h"
#include "lpvfe/sim/scenario.h"
#include "lpvfe/vehicle/parameters.h"
#include "lpvfe/vehicle/time_integration.h"

namespace lpvfe::sim {

inline constexpr std::array<const char*, 4> kCornerSuffixes = {"_fl", "_fr", "_rl", "_rr"};

struct SimulationOptions {
  vehicle::IntegrationSettings integration;
  // Called now and then with the simulated time (s); for progress reports.
  std::function<void(double)> progress;
};

io::TimeSeries simulatePlant(const Scenario& scenario, const SimulationOptions& options = {});

// The damper parameters the plant uses: `model` (the vehicle file's) with spec's scales and force_max
// applied. Throws lpvfe::InputError for a scale that is not finite and > 0 or a force_max that is not > 0.
vehicle::DamperParameters plantDamper(const vehicle::DamperParameters& model, const PlantDamperSpec& spec);

}  // namespace lpvfe::sim
