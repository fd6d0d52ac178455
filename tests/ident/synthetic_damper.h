#pragma once
// Synthetic bench logs for the identification tests: a known z_def(t) (a sum of three sines, analytic rate),
// duty steps held over each sample interval, and the ER damper's force from its own ODE (ErDamper::forceRate)
// integrated by RK4 with 20 sub-steps per sample: independent of the FOH recursion the identification uses.
// Sensor noise: white Gaussian on z_def (m) and on the force (N), from vehicle::GaussianStream (portable).
#include <array>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "lpvfe/io/time_series.h"
#include "lpvfe/vehicle/er_damper.h"
#include "lpvfe/vehicle/sensors.h"

namespace lpvfe::testing {

struct SyntheticLogOptions {
  vehicle::DamperParameters truth;
  double duration = 20.0;     // s
  double dt = 1e-3;           // s
  double z_noise = 1e-5;      // m (a bench LVDT)
  double force_noise = 0.3;   // N
  double rate_noise = -1.0;   // m/s; >= 0 adds a measured z_def_dot column with this noise
  std::vector<double> duty_levels = {0.1, 0.25, 0.4, 0.15, 0.3, 0.2};  // cycled every duty_period
  double duty_period = 2.5;   // s
  double motion_scale = 1.0;  // scales z_def (0: no motion)
  std::uint64_t seed = 7;
};

inline vehicle::DamperParameters testTruth() {
  vehicle::DamperParameters truth;  // force_max 21 N as the default prior
  truth.k_nom = 40.0;
  truth.c_nom = 65.0;
  truth.beta1 = 30.0;
  truth.beta2 = 1.3;
  truth.tau = 0.015;
  return truth;
}

// z_def (m) and z_def_dot (m/s) at t.
inline std::pair<double, double> deflection(double t, double scale) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  constexpr std::array<double, 3> amplitude = {0.010, 0.003, 0.0006};
  constexpr std::array<double, 3> frequency = {0.7, 4.3, 11.0};
  constexpr std::array<double, 3> phase = {0.0, 0.5, 1.0};
  double z = 0.0, v = 0.0;
  for (std::size_t i = 0; i < 3; ++i) {
    const double w = two_pi * frequency[i];
    z += amplitude[i] * std::sin(w * t + phase[i]);
    v += amplitude[i] * w * std::cos(w * t + phase[i]);
  }
  return {scale * z, scale * v};
}

inline io::TimeSeries syntheticLog(const SyntheticLogOptions& options) {
  const vehicle::ErDamper damper(options.truth);
  const auto n = static_cast<std::size_t>(std::llround(options.duration / options.dt)) + 1;
  std::vector<double> t(n), z(n), v(n), d(n), f(n);
  vehicle::GaussianStream z_noise(options.seed * 3 + 1), f_noise(options.seed * 3 + 2), v_noise(options.seed * 3 + 3);
  const auto dutyAt = [&](double time) {
    const auto index = static_cast<std::size_t>(std::floor(time / options.duty_period + 1e-9));
    return options.duty_levels[index % options.duty_levels.size()];
  };
  const auto rate = [&](double time, double force, double duty) {
    const auto [zz, vv] = deflection(time, options.motion_scale);
    return damper.forceRate(force, zz, vv, duty);
  };
  const auto [z0, v0] = deflection(0.0, options.motion_scale);
  double force = damper.saturatedStaticForce(z0, v0, dutyAt(0.0));
  constexpr int substeps = 20;
  for (std::size_t k = 0; k < n; ++k) {
    const double time = static_cast<double>(k) * options.dt;
    const auto [zz, vv] = deflection(time, options.motion_scale);
    const double duty = dutyAt(time);
    t[k] = time;
    z[k] = zz + options.z_noise * z_noise.next();
    v[k] = vv + (options.rate_noise > 0.0 ? options.rate_noise * v_noise.next() : 0.0);
    d[k] = duty;
    f[k] = force + options.force_noise * f_noise.next();
    const double h = options.dt / substeps;
    for (int s = 0; s < substeps; ++s) {  // RK4 with the duty held over the sample interval
      const double ts = time + s * h;
      const double k1 = rate(ts, force, duty);
      const double k2 = rate(ts + 0.5 * h, force + 0.5 * h * k1, duty);
      const double k3 = rate(ts + 0.5 * h, force + 0.5 * h * k2, duty);
      const double k4 = rate(ts + h, force + h * k3, duty);
      force += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
  }
  io::TimeSeries series;
  series.source = "synthetic.csv";
  series.add("t", std::move(t));
  series.add("z_def", std::move(z));
  if (options.rate_noise >= 0.0) series.add("z_def_dot", std::move(v));
  series.add("d_c", std::move(d));
  series.add("F_ER", std::move(f));
  return series;
}

}  // namespace lpvfe::testing
