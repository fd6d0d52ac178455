#pragma once
// A simulation scenario: what `lpvfe simulate SCENARIO` reads from a scenario file (docs/interfaces.md).
// Pure data; io/scenario_file.h parses it from TOML and validates it; sim/ runs it (sim/scenario.h names
// these types in sim as well). It lives in io, like the gains file, so that io needs nothing of sim.
// Units: SI, time in seconds, duty cycles as fractions in [0, 1].
#include <array>

#include "lpvfe/vehicle/hysteretic_damper.h"
#include "lpvfe/vehicle/signal_specs.h"

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace lpvfe::io {

enum class PlantModel { kQuarterCarLinear, kQuarterCarNonlinear, kFullVehicle };

// How the simulated plant's dampers differ from the vehicle file's damper, which the estimators keep
// (docs/vehicle-models.md, "Plants that differ from the model"). The defaults change nothing.
struct PlantDamperSpec {
  enum class Model { kEr, kBoucWen } model = Model::kEr;  // ErDamper, or HystereticDamper
  // Factors on the vehicle file's values (every corner's for a full vehicle), > 0.
  double k_nom_scale = 1.0;
  double c_nom_scale = 1.0;
  double tau_scale = 1.0;
  double beta1_scale = 1.0;
  double beta2_scale = 1.0;
  // Replaces the vehicle file's force_max (N; +infinity: no saturation); empty keeps it.
  std::optional<double> force_max;
  vehicle::HysteresisParameters hysteresis;  // Model::kBoucWen only
};

// The semi-active controller of a closed-loop run: a scenario's optional [control] table (docs/control.md),
// parsed by io/scenario_file.h, run by control/closed_loop_run.h (control/semi_active_controller.h defines
// the laws and the keys' meaning). Pure data.
enum class ControlLaw { kPassiveSoft, kPassiveHard, kSkyhook, kGroundhook, kHybrid, kSkyhookAdd };
struct ControlSpec {
  ControlLaw law = ControlLaw::kSkyhook;
  double soft_duty = 0.0;    // fraction: the duty range [soft_duty, hard_duty] within [0, 1]
  double hard_duty = 1.0;
  double c_sky = 150.0;      // N.s/m
  double c_ground = 50.0;    // N.s/m
  double hybrid_sigma = 0.5; // in [0, 1]: 1 skyhook, 0 groundhook
  double crossover_hz = 3.0; // sh_add: skyhook below, ADD above, Hz
  double velocity_leak_time = 1.0;  // the body velocity's leaky integrator, s
  double rate_cutoff_hz = 70.0;     // the controller's deflection-rate differentiator, Hz
  bool fault_tolerant = false;
  // The smallest alpha_hat the tolerant mapping divides by, in (0, 1]: the compensation at most multiplies
  // the healthy force by 1 / alpha_floor. 0.5: with a smaller floor and an alpha_hat too low (alpha 0.5
  // seen as 0.3), the over-compensation sustains a wheel-hop oscillation after a bump (docs/control.md).
  double alpha_floor = 0.5;
  double travel_limit = 0.02;  // m: the suspension travel the metrics compare |z_def| with (+-20 mm: a
                               // full-size car's +-100 mm at the Soben-car's 1/5 scale)
};

using vehicle::FaultSpec;
using vehicle::PwmSpec;
using vehicle::RoadSpec;
using vehicle::SensorSpec;

struct Scenario {
  std::string source;        // the file it came from, for messages
  double duration = 80.0;    // s
  double dt = 0.001;         // estimator / output sample time, s
  std::string vehicle = "soben-car";  // built-in vehicle name or a path
  PlantModel plant = PlantModel::kQuarterCarNonlinear;
  PlantDamperSpec plant_damper;  // the plant's dampers only; the estimators use the vehicle file's
  RoadSpec road;
  PwmSpec pwm;
  // One fault for a quarter-car; for a full vehicle `corner_faults` may give one per corner
  // (front-left, front-right, rear-left, rear-right); empty means every corner uses `fault`.
  FaultSpec fault;
  std::vector<FaultSpec> corner_faults;
  std::vector<PwmSpec> corner_pwm;  // same rule as corner_faults
  SensorSpec sensors;
  double road_frequency_error = 0.15;  // relative error of the observer's road model frequency
  std::vector<std::string> estimators = {"lpv"};
  std::array<double, 2> metrics_window = {5.0, 80.0};  // s
  std::optional<ControlSpec> control;  // [control]: absent for an open-loop run (the duty from [pwm])
};

}  // namespace lpvfe::io
