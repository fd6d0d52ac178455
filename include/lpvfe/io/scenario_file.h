#pragma once
// Scenario files (TOML, scenarios/*.toml): what `lpvfe simulate SCENARIO` runs. Schema (docs/interfaces.md
// section 4; SI units, times in s, duty cycles and alpha as fractions in [0, 1]):
//
//   duration = 80.0  dt = 0.001  vehicle = "soben-car"     duration, dt required; vehicle: a built-in name
//                                                           or a path relative to the scenario file
//   [plant]   model = "quarter-car-linear" | "quarter-car-nonlinear" | "full-vehicle"        (required)
//             damper_model = "er" (default: the paper's ER damper) | "bouc-wen" (vehicle/hysteretic_damper.h)
//   [plant.damper]  the plant's dampers only (every corner of a full vehicle); the estimators keep the
//             vehicle file's damper: k_nom_scale, c_nom_scale, tau_scale, beta1_scale, beta2_scale (> 0,
//             factors on the vehicle file's values; default 1), force_max (N, > 0, or "none": no
//             saturation; absent: the vehicle file's)
//   [plant.hysteresis]  damper_model = "bouc-wen" only: x0 (yield deflection, m, > 0; default 5e-4),
//             n (>= 1; default 2), beta (> 0; default 0.5), gamma (-beta < gamma <= beta; default 0.5)
//   [road]    kind = "sine" | "iso8608" | "bump" | "file"                                    (required)
//             sine: amplitude, frequency, phase; iso8608: class (A..H), seed, n_min, n_max (spatial band,
//             cycles/m: RoadSpec::iso_n_min / iso_n_max), geometric_scale (in (0, 1]: the class's road
//             for a car built at that scale, PSD x scale); bump: height, length, time (bump_height, ...);
//             file: file (CSV with t, z_r; relative to the scenario file). Any kind: speed (also sets the
//             rear-wheel delay), right_track_scale, right_track_delay.
//   [pwm]     exactly one of: constant = 0.3 | steps = [[t, d_c], ...] | file = "..." (CSV with t, d_c),
//             optionally with kind = "constant" | "steps" | "file" naming it; or kind = "random" with
//             min, max (0 <= min <= max <= 1), hold_min, hold_max (s, 0 < hold_min <= hold_max), all
//             required, and seed (default 1): a random staircase (vehicle/pwm.h)
//   [fault]   kind = "none" | "step" | "ramp" | "first-order" | "file" | "intermittent"
//             step: t_start, alpha_end; ramp: t_start, t_end, alpha_end; first-order: t_start, alpha_end,
//             time_constant; file: file (CSV with t, alpha); intermittent: t_start, alpha_end, on_time,
//             off_time (s, > 0: alpha_end for on_time, 1 for off_time, repeated from t_start). The keys of
//             the chosen kind are required (a "ramp" without its end would otherwise silently be no fault
//             at all).
//   [corners.<corner>.fault], [corners.<corner>.pwm]  full-vehicle only, <corner> in front-left,
//             front-right, rear-left, rear-right: a complete [fault] / [pwm] table for that corner.
//   [sensors] z_def_noise, zs_ddot_noise, z_def_quantum, zs_ddot_quantum, force_noise (>= 0), seed
//   [observer] road_frequency_error (> -1: the observer's road frequency is f (1 + error))
//   [estimators] run = ["lpv", "smo", "ekf", "lti"]  (a subset, no repeats)
//   [metrics] window = [t0, t1] with 0 <= t0 < t1 <= duration. Default when absent:
//             [min(5, duration / 4), duration] (the Scenario default [5, 80] for an 80 s run).
//
// Anything absent keeps the io::Scenario default. Keys that do not belong to the chosen kind (a `class` in a
// sine road) and unknown keys are rejected. Every violation throws lpvfe::InputError naming the file, the
// dotted key and the bad value.
//
// After loading: Scenario::source is `path`; Scenario::vehicle is the resolved vehicle file path
// (resolveVehicle); road/pwm/fault file paths are resolved relative to the scenario file and checked to
// exist; for a full vehicle with per-corner overrides, corner_faults / corner_pwm hold 4 entries (corner
// order of full_vehicle_parameters.h), the corners without an override getting the global one; every
// FaultSpec's horizon is the duration (an intermittent fault's last change is the run's last transition).
#include <string>

#include "lpvfe/io/scenario.h"

namespace lpvfe::io {

io::Scenario loadScenario(const std::string& path);

}  // namespace lpvfe::io
