#pragma once
// Plausibility limits of a log's sensor columns, derived from the vehicle the gains file was designed for,
// so that one wild sample (a bit flip, a logger's overflow, 1e308) is held like a dropped one
// (sim/log_checks.h) instead of driving the observer: a single zs_ddot of 1e308 otherwise sends alpha_hat to
// -4e286 for the rest of the log, a single z_def_dot of 1e308 freezes it.
//   - zs_ddot: |zs_ddot| <= kMaxBodyAcceleration (20 g, stated): the body of a vehicle on its wheels does not
//     reach it; a crash or a sensor spike does.
//   - z_def, the travel bound: the deflection at which the suspension spring alone (vehicle::springForce, with
//     its progression and bump stops) would push the sprung mass harder than that acceleration allows,
//     m_s * 20 g, plus the largest damper force (force_max, or beta1 without a limit), which can oppose it:
//     from m_s zs_ddot = -(F_s + F_d), |F_s| <= m_s |zs_ddot| + |F_d|. At most kMaxDeflection (0.5 m, the
//     limit of a log in metres: beyond it the column is in millimetres). Soben-car: 0.33 m.
//   - z_def_dot: travel x wheel-hop angular frequency x 2: the rate of a deflection swinging over the whole
//     travel at twice the fastest mode of the corner, which no damper lets through. Soben-car: 156 m/s.
// Generous by design: they catch garbage, not a hard but real drive.
#include "lpvfe/vehicle/parameters.h"

namespace lpvfe::sim {

inline constexpr double kMaxBodyAcceleration = 20.0 * 9.80665;  // m/s^2
inline constexpr double kMaxDeflection = 0.5;                   // m

struct LogLimits {
  double z_def = kMaxDeflection;  // m, |z_def| bound
  double zs_ddot = kMaxBodyAcceleration;  // m/s^2
  double z_def_dot = 1e3;  // m/s
};

LogLimits plausibilityLimits(const vehicle::VehicleParameters& vehicle);

}  // namespace lpvfe::sim
