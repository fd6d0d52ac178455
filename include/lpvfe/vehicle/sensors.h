#pragma once
// The two sensors a car already has (docs/architecture.md): suspension deflection z_def (m) and chassis
// acceleration z_s_ddot (m/s^2), each as the true value plus zero-mean Gaussian white noise of the standard
// deviation SensorSpec gives, then optionally quantised like an ADC:
//
//   y = q * round((y_true + sigma * e) / q),  e ~ N(0, 1) i.i.d. per sample   (q = 0: no quantisation)
//
// Quantisation is mid-tread (0 maps to 0) and applied after the noise, as in a real converter. The caller
// calls measure() once per sample instant; the sample time is the caller's (the noise is white at that rate:
// its PSD is sigma^2 * dt, so a fixed sigma at a faster rate is more broadband noise power, as a real sensor's
// rms noise specified at its output rate is).
//
// Random streams: one std::mt19937_64 per channel, seeded from (spec.seed, seed_offset, channel) through
// splitmix64, so channels and corners (seed_offset = corner index) are independent and a run is reproducible.
// Normals come from Box-Muller on 53-bit uniforms taken directly from the engine bits, not from
// std::normal_distribution, whose algorithm differs between standard libraries: the same seed gives the same
// noise on every platform.
#include <cstdint>
#include <random>

#include "lpvfe/vehicle/signal_specs.h"

namespace lpvfe::vehicle {

struct Measurement {
  double z_def = 0.0;    // m
  double zs_ddot = 0.0;  // m/s^2
};

// A reproducible stream of standard normal numbers (exposed for tests and for other noise sources).
class GaussianStream {
 public:
  explicit GaussianStream(std::uint64_t seed) : engine_(seed) {}
  double next();  // N(0, 1)

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

class SensorModel {
 public:
  // Throws lpvfe::InputError for a negative or non-finite noise level or quantum.
  explicit SensorModel(const SensorSpec& spec, std::uint64_t seed_offset = 0);

  Measurement measure(double z_def_true, double zs_ddot_true);
  // Restarts both noise streams from their seeds: the next samples repeat the first ones.
  void reset();
  const SensorSpec& spec() const { return spec_; }

 private:
  static std::uint64_t channelSeed(std::uint64_t seed, std::uint64_t offset, std::uint64_t channel);

  SensorSpec spec_;
  std::uint64_t seed_offset_;
  GaussianStream z_def_noise_;
  GaussianStream zs_ddot_noise_;
};

}  // namespace lpvfe::vehicle
