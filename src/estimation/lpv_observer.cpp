#include "lpvfe/estimation/lpv_observer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "lpvfe/vehicle/corner_forces.h"

namespace lpvfe::estimation {
LpvObserver::LpvObserver(const io::GainsFile& gains, const LpvObserverOptions& options)
    : vehicle_(gains.vehicle),
      damper_(gains.vehicle.damper, options.rate, gains.sample_time),
      options_(options),
      sample_time_(gains.sample_time),
      rho_max_(gains.rho_max),
      rho_eps_(gains.rho_eps),
      rate_freeze_(options.rate_uncertainty_factor * gains.noise_z_def * damper_.rateNoiseGain()),
      output_decay_(options.output_time_constant > 0.0 ? std::exp(-gains.sample_time / options.output_time_constant) : 0.0),
      banded_(gains.scheduling == "banded"),
      alpha_index_(gains.alpha_index),
      grid_(gains.rho_grid) {
  const int n = gains.states();
  if (n > kMaxStates || gains.phi.size() != grid_.size() || gains.gamma.size() != grid_.size() ||
      gains.gamma_ramp.size() != grid_.size() || grid_.size() < 2) {
    throw std::invalid_argument("LPV observer: inconsistent gains table in " + gains.source);
  }
  for (std::size_t i = 0; i < grid_.size(); ++i) {
    phi_.emplace_back(gains.phi[i]);
    gamma_.emplace_back(gains.gamma[i]);
    gamma_ramp_.emplace_back(gains.gamma_ramp[i]);
  }
  // Segments: runs of strictly ascending grid points (a repeated or reset point starts a new one).
  Segment current;
  for (std::size_t i = 1; i <= grid_.size(); ++i) {
    if (i == grid_.size() || !(grid_[i] > grid_[i - 1])) {
      current.last = i - 1;
      const double middle = 0.5 * (grid_[current.first] + grid_[current.last]);
      current.frozen = banded_ && std::abs(middle) < rho_eps_;
      segments_.push_back(current);
      current.first = i;
    }
  }
  const bool has_frozen = std::any_of(segments_.begin(), segments_.end(), [](const Segment& s) { return s.frozen; });
  const bool has_active = std::any_of(segments_.begin(), segments_.end(), [](const Segment& s) { return !s.frozen; });
  if (!has_active || (banded_ && !has_frozen)) {
    throw std::invalid_argument("LPV observer: the rho table of " + gains.source + " lacks a segment of its schedule");
  }
  x_.resize(n);
  next_.resize(n);
  phi_now_.resize(n, n);
  gamma_now_.resize(n, 3);
  gamma_ramp_now_.resize(n, 3);
  reset();
}

void LpvObserver::reset() {
  damper_.reset();
  x_.setZero();
  x_(alpha_index_) = options_.alpha_initial;
  started_ = false;
  alpha_filtered_ = options_.alpha_initial;
  previous_input_.setZero();
  previous_rho_ = 0.0;
  rho_ = 0.0;
  spring_force_ = 0.0;
}

void LpvObserver::interpolate(double rho) {
  const bool frozen = banded_ && std::abs(rho) < rho_eps_;
  // The segment of the right kind that contains rho (or is nearest: the band edges are open on one side).
  const Segment* best = nullptr;
  double best_distance = 0.0;
  for (const Segment& s : segments_) {
    if (s.frozen != frozen) continue;
    const double lo = grid_[s.first], hi = grid_[s.last];
    const double distance = rho < lo ? lo - rho : (rho > hi ? rho - hi : 0.0);
    if (best == nullptr || distance < best_distance) {
      best = &s;
      best_distance = distance;
    }
  }
  const double r = std::clamp(rho, grid_[best->first], grid_[best->last]);
  const auto begin = grid_.begin() + static_cast<std::ptrdiff_t>(best->first);
  const auto end = grid_.begin() + static_cast<std::ptrdiff_t>(best->last) + 1;
  std::size_t i = static_cast<std::size_t>(std::upper_bound(begin, end, r) - grid_.begin());
  i = std::clamp(i, best->first + 1, best->last);
  const double w = (r - grid_[i - 1]) / (grid_[i] - grid_[i - 1]);
  phi_now_.noalias() = (1.0 - w) * phi_[i - 1] + w * phi_[i];
  gamma_now_.noalias() = (1.0 - w) * gamma_[i - 1] + w * gamma_[i];
  gamma_ramp_now_.noalias() = (1.0 - w) * gamma_ramp_[i - 1] + w * gamma_ramp_[i];
}

EstimatorOutput LpvObserver::step(const SensorSample& sample) { return finish(prepare(sample).zs_ddot); }

const SensorSample& LpvObserver::prepare(const SensorSample& raw) {
  rho_ = damper_.step(raw);
  spring_force_ = vehicle::springForce(vehicle_, damper_.aligned().z_def);
  return damper_.aligned();
}

double LpvObserver::estimatedBodyForce() const {
  return -spring_force_ - alpha_filtered_ * rho_;
}

EstimatorOutput LpvObserver::finish(double zs_ddot) {
  const SensorSample& sample = damper_.aligned();
  EstimatorOutput out;
  out.z_def_dot = sample.z_def_dot;
  const double rho = rho_;
  const double known_force =
      options_.compensate_spring ? spring_force_ - vehicle_.corner.k_s * sample.z_def : 0.0;
  const Eigen::Vector3d input(sample.z_def, zs_ddot, known_force);
  const double interval_rho = started_ ? 0.5 * (previous_rho_ + rho) : rho;
  const double schedule_rho = std::clamp(interval_rho, -rho_max_, rho_max_);
  out.outside_design_range = std::abs(interval_rho) > rho_max_;
  // s of the header: the edge observer runs on alpha scaled by s (exactly 1 inside the range, so the
  // in-range step is bit for bit the plain one).
  const double scale = out.outside_design_range ? interval_rho / schedule_rho : 1.0;
  out.alpha_updating = !(banded_ && std::abs(interval_rho) < rho_eps_) && !(banded_ && std::abs(out.z_def_dot) < rate_freeze_);
  if (started_) {
    interpolate(schedule_rho);
    const double alpha_before = x_(alpha_index_);
    x_(alpha_index_) = scale * alpha_before;
    next_.noalias() = phi_now_ * x_;
    next_.noalias() += gamma_now_ * previous_input_;
    next_.noalias() += gamma_ramp_now_ * (input - previous_input_);
    x_ = next_;
    // In the band the table's alpha row is the identity row in exact arithmetic; hold alpha bit for bit.
    x_(alpha_index_) = out.alpha_updating ? next_(alpha_index_) / scale : alpha_before;
  }
  started_ = true;
  previous_input_ = input;
  previous_rho_ = rho;
  out.rho = rho;
  alpha_filtered_ = output_decay_ * alpha_filtered_ + (1.0 - output_decay_) * x_(alpha_index_);
  out.alpha_hat = alpha_filtered_;
  return out;
}

}  // namespace lpvfe::estimation
