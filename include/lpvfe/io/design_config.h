#pragma once
// Design configuration files (TOML) for `lpvfe design --config F`: the road model, noise weights, synthesis
// settings, sample time and verification grid. Every key is optional; absent keys keep these defaults
// (designs/default.toml lists them all with their reasons). Pure data: lpv/ maps it to its settings.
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

namespace lpvfe::io {

struct DesignConfig {
  std::string source;  // file it came from ("" for the built-in defaults)
  std::string road_kind = "sine";
  // The paper-sim scenario's road is 6 Hz; the observer's model is 15 % off (Sec 5.1): 6.9 Hz.
  double road_frequency = 6.9;      // Hz (sine)
  double road_corner = 1.0;         // rad/s (first-order)
  double noise_z_def = 1e-4;        // m
  double noise_zs_ddot = 0.05;      // m/s^2
  double noise_road = 1e-4;
  double noise_force = 0.0;         // N: damper model error weight (lpv/augmented_model.h)
  std::string scheduling = "banded";
  std::string objective = "fixed-hinf";
  double gamma_inf = 0.0;
  double gamma_inf_factor = 2.0;
  double theta = 0.5;
  double rho_max = 0.0;
  double rho_eps = 0.0;
  double decay_rate = 2.0;
  double max_pole_magnitude = 1500.0;
  double margin = 1e-6;
  double sample_time = 0.001;
  int verification_points = 1001;
  double pole_disk_center = 0.0;   // 1/s: the pole disk |lambda + center| <= max_pole_magnitude
  double min_damping_ratio = 0.0;  // the damping sector (0: off)
};

// InputError naming the file and key for a bad value or an unknown key.
DesignConfig loadDesignConfig(const std::string& path);

}  // namespace lpvfe::io
