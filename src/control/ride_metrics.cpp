// Comfort and road-holding metrics. See ride_metrics.h.
#include "lpvfe/control/ride_metrics.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace lpvfe::control {

double rms(const std::vector<double>& x) {
  if (x.empty()) return 0.0;
  double sum = 0.0;
  for (double v : x) sum += v * v;
  return std::sqrt(sum / static_cast<double>(x.size()));
}

double vibrationDoseValue(const std::vector<double>& a_w, double dt) {
  double sum = 0.0;
  for (double v : a_w) sum += v * v * v * v;
  return std::pow(sum * dt, 0.25);
}

RideMetricsAccumulator::RideMetricsAccumulator(const RideMetricsOptions& options)
    : options_(options), wk_(options.sample_time) {
  if (!(options.static_tyre_load > 0.0) || !(options.travel_limit > 0.0)) {
    std::ostringstream message;
    message << "RideMetricsAccumulator: static_tyre_load = " << options.static_tyre_load
            << " N and travel_limit = " << options.travel_limit << " m must be > 0";
    throw std::invalid_argument(message.str());
  }
}

void RideMetricsAccumulator::add(const RideSample& s) {
  const double a_w = wk_.step(s.zs_ddot);
  if (!(s.t >= options_.window_start && s.t <= options_.window_end)) return;
  ++count_;
  sum_aw2_ += a_w * a_w;
  sum_aw4_ += a_w * a_w * a_w * a_w;
  sum_a2_ += s.zs_ddot * s.zs_ddot;
  sum_ft2_ += s.tyre_force * s.tyre_force;
  sum_z2_ += s.z_def * s.z_def;
  max_z_ = std::max(max_z_, std::abs(s.z_def));
  const double power = s.u_f * s.z_def_dot;
  energy_ += power * options_.sample_time;
  returned_ += std::min(power, 0.0) * options_.sample_time;
}

RideMetrics RideMetricsAccumulator::finish() const {
  RideMetrics m;
  if (count_ == 0) return m;
  const double n = static_cast<double>(count_);
  m.wk_rms = std::sqrt(sum_aw2_ / n);
  m.vdv = std::pow(sum_aw4_ * options_.sample_time, 0.25);
  m.body_rms = std::sqrt(sum_a2_ / n);
  m.tyre_load_ratio = std::sqrt(sum_ft2_ / n) / options_.static_tyre_load;
  m.travel_used = max_z_ / options_.travel_limit;
  m.z_def_rms = std::sqrt(sum_z2_ / n);
  m.damper_energy = energy_;
  m.damper_energy_returned = returned_;
  m.duration = n * options_.sample_time;
  return m;
}

}  // namespace lpvfe::control
