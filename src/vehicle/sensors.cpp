#include "lpvfe/vehicle/sensors.h"

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include "lpvfe/error.h"
#include "lpvfe/number_text.h"

namespace lpvfe::vehicle {
namespace {

void checkNonNegative(double value, const std::string& field, const std::string& unit) {
  if (!(value >= 0.0) || !std::isfinite(value)) {
    throw InputError("Sensor " + field + " = " + numberText(value) + " " + unit + " must be a finite number >= 0.");
  }
}

// splitmix64 finaliser (Steele, Lea, Flood 2014): decorrelates nearby seeds before they reach the Mersenne
// Twister, whose streams from seeds 1, 2, 3 ... are otherwise only weakly mixed at the start.
std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

double quantise(double value, double quantum) {
  return quantum > 0.0 ? quantum * std::round(value / quantum) : value;
}

}  // namespace

double GaussianStream::next() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // Box-Muller. u1 in (0, 1] so log(u1) is finite; u2 in [0, 1).
  const double u1 = (static_cast<double>(engine_() >> 11) + 1.0) * 0x1.0p-53;
  const double u2 = static_cast<double>(engine_() >> 11) * 0x1.0p-53;
  const double radius = std::sqrt(-2.0 * std::log(u1));
  const double angle = 2.0 * std::numbers::pi * u2;
  spare_ = radius * std::sin(angle);
  has_spare_ = true;
  return radius * std::cos(angle);
}

std::uint64_t SensorModel::channelSeed(std::uint64_t seed, std::uint64_t offset, std::uint64_t channel) {
  return splitmix64(splitmix64(splitmix64(seed) ^ offset) ^ channel);
}

SensorModel::SensorModel(const SensorSpec& spec, std::uint64_t seed_offset)
    : spec_(spec),
      seed_offset_(seed_offset),
      z_def_noise_(channelSeed(spec.seed, seed_offset, 0)),
      zs_ddot_noise_(channelSeed(spec.seed, seed_offset, 1)) {
  checkNonNegative(spec.z_def_noise, "z_def_noise", "m");
  checkNonNegative(spec.zs_ddot_noise, "zs_ddot_noise", "m/s^2");
  checkNonNegative(spec.z_def_quantum, "z_def_quantum", "m");
  checkNonNegative(spec.zs_ddot_quantum, "zs_ddot_quantum", "m/s^2");
}

void SensorModel::reset() {
  z_def_noise_ = GaussianStream(channelSeed(spec_.seed, seed_offset_, 0));
  zs_ddot_noise_ = GaussianStream(channelSeed(spec_.seed, seed_offset_, 1));
}

Measurement SensorModel::measure(double z_def_true, double zs_ddot_true) {
  const double e_def = z_def_noise_.next();
  const double e_acc = zs_ddot_noise_.next();
  // A zero offset is skipped rather than added: -0.0 + 0.0 is +0.0, and the measurements stay bit-identical.
  const double z_def = spec_.z_def_offset != 0.0 ? z_def_true + spec_.z_def_offset : z_def_true;
  const double zs_ddot = spec_.zs_ddot_offset != 0.0 ? zs_ddot_true + spec_.zs_ddot_offset : zs_ddot_true;
  Measurement m;
  m.z_def = quantise(z_def + spec_.z_def_noise * e_def, spec_.z_def_quantum);
  m.zs_ddot = quantise(zs_ddot + spec_.zs_ddot_noise * e_acc, spec_.zs_ddot_quantum);
  return m;
}

}  // namespace lpvfe::vehicle
