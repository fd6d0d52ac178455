#pragma once
// Pure-data descriptions of the signals that drive a simulation: road, PWM duty cycle, fault, sensors.
// Parsed from scenario files by io/scenario_file.h; turned into time functions by road.h, pwm.h,
// fault_profile.h and sensors.h. Units: SI, time in s, duty cycles and alpha as fractions in [0, 1].
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace lpvfe::vehicle {

// Road profile z_r(t) (m). For the full vehicle the front wheels see it at time t and the rear wheels at
// t - wheelbase / speed; `right_track_*` lets the right track differ from the left one.
struct RoadSpec {
  enum class Kind { kSine, kIso8608, kBump, kFile } kind = Kind::kSine;
  // sine: z_r = amplitude * sin(2 pi frequency t + phase)
  double amplitude = 0.005;  // m
  double frequency = 5.0;    // Hz
  double phase = 0.0;        // rad
  // iso8608: random road of class A..H driven at `speed` (m/s), reproducible from `seed`
  char iso_class = 'C';
  double speed = 10.0;       // m/s; also the vehicle speed used for the rear-wheel delay
  unsigned seed = 1;
  // iso8608: spatial band generated (cycles/m). ISO 8608 states its classes over 0.011..2.83 cycles/m; at
  // `speed` the band reaches speed * iso_n_max Hz in time (28 Hz at 10 m/s). Raise iso_n_max to excite
  // a wheel-hop mode above that (the same n^-2 law is used; it is the usual extrapolation).
  double iso_n_min = 0.011;
  double iso_n_max = 2.83;
  // iso8608: the class's road for a vehicle built at this geometric scale (0.2: a 1/5 car), PSD x scale
  // (vehicle/road.h, Iso8608Road::Options::geometric_scale); 1: the class as stated.
  double iso_geometric_scale = 1.0;
  // bump: a single (1 - cos) bump of `bump_height` (m) and `bump_length` (m) met at `bump_time` (s)
  double bump_height = 0.01;
  double bump_length = 0.5;
  double bump_time = 1.0;
  // file: a CSV with columns t, z_r (linear interpolation; held at the end values outside)
  std::string file;
  // Right track relative to the left one (full vehicle only): scale and extra time delay.
  double right_track_scale = 1.0;
  double right_track_delay = 0.0;  // s
};

// PWM duty cycle d_c(t), a fraction in [0, 1]: a constant, a series of steps [time, duty], a file, or a
// random staircase (levels uniform in [random_min, random_max], each held for a time uniform in
// [hold_min, hold_max], reproducible from `seed`; vehicle/pwm.h gives the draw order).
struct PwmSpec {
  enum class Kind { kConstant, kSteps, kFile, kRandom } kind = Kind::kConstant;
  double constant = 0.3;
  std::vector<std::pair<double, double>> steps;  // (t, d_c), held from t until the next step
  std::string file;                              // CSV with columns t, d_c
  // random
  double random_min = 0.05;  // lowest level, fraction
  double random_max = 0.45;  // highest level, fraction
  double hold_min = 0.1;     // shortest hold, s
  double hold_max = 0.5;     // longest hold, s
  unsigned seed = 1;
};

// Loss-of-effectiveness fault alpha(t) in [0, 1]; 1 is healthy.
struct FaultSpec {
  enum class Kind { kNone, kStep, kRamp, kFirstOrder, kFile, kIntermittent } kind = Kind::kNone;
  double t_start = 0.0;    // s: onset
  double t_end = 0.0;      // s: end of the ramp
  double alpha_end = 1.0;  // final alpha (intermittent: alpha while the fault is on)
  double time_constant = 1.0;  // s: first-order response time constant
  std::string file;        // CSV with columns t, alpha
  // intermittent: alpha = alpha_end for on_time s, then 1 for off_time s, repeated from t_start
  double on_time = 1.0;    // s
  double off_time = 1.0;   // s
  // intermittent: the end of the run (s), from which FaultProfile::lastChangeStart() looks back for the
  // last transition; the scenario loader sets it to the scenario's duration. +infinity: no end known.
  double horizon = std::numeric_limits<double>::infinity();
};

struct SensorSpec {
  double z_def_noise = 1e-4;    // standard deviation of white noise on z_def, m
  double zs_ddot_noise = 0.05;  // standard deviation of white noise on z_s_ddot, m/s^2
  double z_def_quantum = 0.0;   // quantisation step of z_def, m (0: none)
  double zs_ddot_quantum = 0.0; // quantisation step of z_s_ddot, m/s^2 (0: none)
  // Standard deviation of white noise on the F_ER column (the bench's force sensor, the signal
  // `lpvfe identify` fits), N. Drawn from its own stream, so turning it on leaves the z_def and z_s_ddot
  // noise sequences unchanged.
  double force_noise = 0.0;
  unsigned seed = 1;
  // Constant offsets added to the true z_def (m) and z_s'' (m/s^2) before the noise: a mounted sensor's
  // bias (campaign factors sensors.z_def_offset / zs_ddot_offset). Zero adds nothing (bit for bit).
  double z_def_offset = 0.0;
  double zs_ddot_offset = 0.0;
};

}  // namespace lpvfe::vehicle
