#pragma once
// Vehicle files (TOML, vehicles/*.toml): the physical parameters of a quarter-car or a full vehicle.
//
// Format (docs/interfaces.md; SI units; vehicles/soben-car.toml is the built-in default, Tables 1-2 of
// the paper):
//   [vehicle]  name (optional, default: the file name without .toml), m_s, m_us, k_s, k_t      (required)
//   [damper]   k_nom, c_nom, tau, beta1, beta2 (required); force_max (optional: a number in N, or "none";
//              absent or "none" is a damper without a force limit, +infinity), smooth_sign_velocity (optional)
//   [spring]   k_s3, bump_stop_gap, bump_stop_k                       (optional table, each key optional)
//   [tyre]     lift_off                                               (optional table)
//   [full_vehicle] wheelbase, cg_to_front, track_front, track_rear, inertia_pitch, inertia_roll
//              (optional table; when present every key is required: a half-given geometry silently
//              completed with the Soben-car's would be wrong for any other car)
//   [corners.<corner>]  per-corner overrides, <corner> one of front-left, front-right, rear-left,
//              rear-right. Keys of [vehicle] (except name) directly (m_s = 2.4) or in a `vehicle` sub-table,
//              and sub-tables damper / spring / tyre with their keys (`damper.c_nom = 55.0`, or the header
//              [corners.front-left.damper]). Unset values come from the base tables.
// Validation: m_s, m_us, k_s, k_t, tau, force_max, beta2 > 0; k_nom, c_nom, beta1 >= 0;
// smooth_sign_velocity, k_s3, bump_stop_gap, bump_stop_k >= 0; geometry lengths and inertias > 0 and
// 0 < cg_to_front < wheelbase. Unknown keys are rejected. Every violation throws lpvfe::InputError naming
// the file, the dotted key (e.g. corners.front-left.damper.c_nom) and the bad value.
#include <string>
#include <vector>

#include "lpvfe/io/data_directory.h"

#include "lpvfe/vehicle/full_vehicle_parameters.h"
#include "lpvfe/vehicle/parameters.h"

namespace lpvfe::io {

// The quarter-car view of a vehicle file: the base tables ([vehicle], [damper], [spring], [tyre]). The
// whole file is still validated, including [full_vehicle] and [corners] if present.
vehicle::VehicleParameters loadVehicle(const std::string& path);

// The full-vehicle view: each corner is the base values plus that corner's overrides; the geometry comes
// from [full_vehicle], or the FullVehicleParameters defaults (the 1/5-scale Soben-car) if it is absent.
vehicle::FullVehicleParameters loadFullVehicle(const std::string& path);

// Where built-in vehicles (and the other shipped data) are found: setDataDirectory, dataDirectories in
// data_directory.h (included here for the callers that set it).

// Resolves what a scenario's `vehicle = ...` (or --vehicle) names to an existing file path:
//   - a path (it contains '/' or ends in ".toml"): absolute as is; relative paths are taken relative to the
//     directory of the file `relative_to` that names it (empty `relative_to`: the working directory);
//   - a bare name such as "soben-car": the first <dir>/vehicles/<name>.toml over dataDirectories().
// Throws InputError if nothing is found, saying where it looked (and, for a name, which vehicles exist).
std::string resolveVehicle(const std::string& name_or_path, const std::string& relative_to);

}  // namespace lpvfe::io
