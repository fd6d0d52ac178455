#pragma once
// Design configuration files (TOML) for `lpvfe design --config F`: the road model, noise weights, synthesis
// settings, sample time and verification grid. Every key is optional; absent keys keep the built-in
// defaults, io::kDesignDefaults (io/design_choices.h; designs/default.toml lists them with their reasons).
// Pure data: lpv/ maps it to its settings.
//
//   [road_model]   kind = "sine" (frequency, Hz)  |  "first-order" (corner, rad/s)
//   [noise]        z_def (m), zs_ddot (m/s^2), road (process noise weight on each road-model state),
//                  damper_force (N, the online damper model's error)
//   [synthesis]    scheduling = "banded" | "paper-vertex", objective = "fixed-hinf" | "weighted-sum",
//                  gamma_inf (1/m, 0 = automatic), gamma_inf_factor, theta, rho_max (N, 0 = force_max),
//                  rho_eps (N, 0 = rho_max / 10), decay_rate (1/s), max_pole_magnitude (rad/s), margin,
//                  pole_disk_center (1/s), min_damping_ratio, performance_output = "alpha" | "all-states"
//   [discrete]     sample_time (s)
//   [verification] points
#include <string>

#include "lpvfe/io/design_choices.h"

namespace lpvfe::io {

// The design choices, each starting at its built-in default (io::kDesignDefaults, io/design_choices.h, where
// every field is documented), and the file they came from.
struct DesignConfig : DesignDefaults {
  std::string source;  // file it came from ("" for the built-in defaults)
};

// InputError naming the file and key for a bad value or an unknown key.
DesignConfig loadDesignConfig(const std::string& path);

}  // namespace lpvfe::io
