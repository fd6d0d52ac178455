#pragma once
// Comfort and road-holding metrics of one suspension corner (docs/control.md, "Metrics"):
//
//   wk_rms            sqrt(mean a_w^2), a_w the body (sprung-mass) acceleration weighted by ISO 2631-1 W_k
//                     (wk_filter.h), m/s^2 (ISO 2631-1 clause 6.1, the basic evaluation method)
//   vdv               (integral a_w^4 dt)^(1/4) over the window, m/s^1.75 (ISO 2631-1 clause 6.3.2, the
//                     vibration dose value: the fourth power weighs shocks more than the rms does)
//   body_rms          sqrt(mean z_s''^2), unweighted, m/s^2
//   tyre_load_ratio   rms(F_t) / F_static, F_t the dynamic tyre force (deviation from the static load, N) and
//                     F_static = (m_s + m_us) g the static tyre load: dimensionless (road holding; above
//                     about 1/3 the tyre is often near lift-off)
//   travel_used       max |z_def| / travel_limit over the window: the share of the suspension travel used,
//                     dimensionless (> 1: the travel limit was reached)
//   z_def_rms         sqrt(mean z_def^2), m
//   damper_energy     integral of u_f z_def_dot dt, J: the energy the damper took out of the suspension
//                     (u_f the delivered force, positive when z_def_dot > 0, docs/conventions.md)
//   damper_energy_returned  integral of min(0, u_f z_def_dot) dt, J (<= 0): what it gave back at instants
//                     (the ER damper's lag and its spring-like term k_nom z_def store energy)
// The W_k filter runs from the first sample (at rest); the sums take the samples with t in
// [window_start, window_end]. Integrals are rectangle sums (sample value times dt).
// Allocation-free after construction.
#include <cstddef>
#include <limits>
#include <vector>

#include "lpvfe/control/wk_filter.h"

namespace lpvfe::control {

struct RideMetrics {
  double wk_rms = 0.0;           // m/s^2
  double vdv = 0.0;              // m/s^1.75
  double body_rms = 0.0;         // m/s^2
  double tyre_load_ratio = 0.0;  // dimensionless
  double travel_used = 0.0;      // dimensionless
  double z_def_rms = 0.0;        // m
  double damper_energy = 0.0;    // J
  double damper_energy_returned = 0.0;  // J, <= 0
  double duration = 0.0;         // s: the samples counted times dt
};

// sqrt(mean x^2) (0 for no sample).
double rms(const std::vector<double>& x);
// (sum x^4 dt)^(1/4): the vibration dose value of an already weighted acceleration sampled at dt.
double vibrationDoseValue(const std::vector<double>& a_w, double dt);

struct RideMetricsOptions {
  double sample_time = 1e-3;  // s
  double static_tyre_load = 1.0;  // N, > 0
  double travel_limit = 1.0;      // m, > 0
  double window_start = 0.0;      // s
  double window_end = std::numeric_limits<double>::infinity();  // s
};

struct RideSample {
  double t = 0.0;           // s
  double zs_ddot = 0.0;     // true body acceleration, m/s^2
  double tyre_force = 0.0;  // dynamic tyre force, N
  double z_def = 0.0;       // true deflection, m
  double z_def_dot = 0.0;   // true deflection rate, m/s
  double u_f = 0.0;         // delivered damper force, N
};

class RideMetricsAccumulator {
 public:
  // Throws std::invalid_argument for a static load or travel limit that is not > 0, or a bad sample time
  // (wk_filter.h).
  explicit RideMetricsAccumulator(const RideMetricsOptions& options);
  void add(const RideSample& sample);
  RideMetrics finish() const;

 private:
  RideMetricsOptions options_;
  WkFilter wk_;
  std::size_t count_ = 0;
  double sum_aw2_ = 0.0, sum_aw4_ = 0.0, sum_a2_ = 0.0, sum_ft2_ = 0.0, sum_z2_ = 0.0;
  double max_z_ = 0.0, energy_ = 0.0, returned_ = 0.0;
};

}  // namespace lpvfe::control
