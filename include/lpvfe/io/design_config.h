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
//                  pole_disk_center (1/s), min_damping_ratio
//   [discrete]     sample_time (s)
//   [verification] points
#include <string>

#include "lpvfe/io/design_choices.h"

namespace lpvfe::io {

// Every member starts at its built-in default, io::kDesignDefaults (io/design_choices.h).
struct DesignConfig {
  std::string source;  // file it came from ("" for the built-in defaults)
  RoadKind road_kind = kDesignDefaults.road_kind;
  double road_frequency = kDesignDefaults.road_frequency;  // Hz (sine)
  double road_corner = kDesignDefaults.road_corner;        // rad/s (first-order)
  double noise_z_def = kDesignDefaults.noise_z_def;        // m
  double noise_zs_ddot = kDesignDefaults.noise_zs_ddot;    // m/s^2
  double noise_road = kDesignDefaults.noise_road;
  double noise_force = kDesignDefaults.noise_force;        // N: damper model error weight (lpv/augmented_model.h)
  Scheduling scheduling = kDesignDefaults.scheduling;
  Objective objective = kDesignDefaults.objective;
  double gamma_inf = kDesignDefaults.gamma_inf;
  double gamma_inf_factor = kDesignDefaults.gamma_inf_factor;
  double theta = kDesignDefaults.theta;
  double rho_max = kDesignDefaults.rho_max;
  double rho_eps = kDesignDefaults.rho_eps;
  double decay_rate = kDesignDefaults.decay_rate;
  double max_pole_magnitude = kDesignDefaults.max_pole_magnitude;
  double margin = kDesignDefaults.margin;
  double sample_time = kDesignDefaults.sample_time;
  int verification_points = kDesignDefaults.verification_points;
  double pole_disk_center = kDesignDefaults.pole_disk_center;    // 1/s: the pole disk |lambda + center| <= max_pole_magnitude
  double min_damping_ratio = kDesignDefaults.min_damping_ratio;  // the damping sector (0: off)
};

// InputError naming the file and key for a bad value or an unknown key.
DesignConfig loadDesignConfig(const std::string& path);

}  // namespace lpvfe::io
