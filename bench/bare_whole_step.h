#pragma once
// The practical limit of one estimator step: the whole per-sample arithmetic of the library's LPV observer
// and verdict (the centred rate fit, the damper model with its first-order-hold lag, the schedule lookup, the
// update, the output low-pass, the alarm and the mismatch test behind the excitation gate), written as a
// fixed-size loop for the default design only: the state count, the rate window and the schedule's
// segments are compile-time constants, every branch the default design does not take is absent, and the
// constants are copied out of the library's kernel design into local arrays. bench/estimator_bench.cpp
// times it beside the library's step and checks that both give the same alpha_hat (the same operations in
// the same order: equal bit for bit), so the ratio is the cost of the library's generality, not of other
// arithmetic.
#include <array>
#include <cstddef>
#include <stdexcept>
#include <vector>

#include "lpvfe/estimation/fault_verdict.h"
#include "lpvfe/estimation/lpv_observer.h"

namespace lpvfe::bench {

template <unsigned kStates, unsigned kWindow, unsigned kGrid>
class BareWholeStep {
 public:
  static constexpr unsigned kDelay = (kWindow - 1) / 2;

  BareWholeStep(const lpvfe_lpv_design& lpv, const lpvfe_verdict_design& verdict) : v_(verdict) {
    if (lpv.states != kStates || lpv.damper.rate.window != kWindow || lpv.grid_points != kGrid || !lpv.damper.rate.centred ||
        lpv.spring.compensate || lpv.damper.sign_velocity > 0.0 || lpv.damper.beta2 != 1.0 || !lpv.banded ||
        lpv.segment_count != 3) {
      throw std::invalid_argument("BareWholeStep: not the default design's shape");
    }
    d_ = lpv.damper;
    a_ = lpv.alpha_index;
    for (unsigned i = 0; i < kGrid; ++i) grid_[i] = lpv.grid[i];
    for (unsigned k = 0; k < 3; ++k) segments_[k] = lpv.segments[k];
    for (unsigned i = 0; i < kGrid * kStates * kStates; ++i) phi_[i] = lpv.phi[i];
    for (unsigned i = 0; i < kGrid * kStates * 3; ++i) {
      gamma_[i] = lpv.gamma[i];
      ramp_[i] = lpv.gamma_ramp[i];
    }
    rho_max_ = lpv.rho_max;
    rho_eps_ = lpv.rho_eps;
    rate_freeze_ = lpv.rate_freeze;
    output_decay_ = lpv.output_decay;
    output_gain_ = lpv.output_gain;
    alpha_min_ = lpv.alpha_min;
    alpha_max_ = lpv.alpha_max;
    for (unsigned j = 0; j < kStates; ++j) x_[j] = j == a_ ? lpv.alpha_initial : 0.0;
    alpha_filtered_ = lpv.alpha_initial;
    gate_.assign((verdict.gate.window + 7) / 8, 0);
  }

  // One raw sample in; alpha_hat of the aligned sample out.
  double step(double z_def, double zs_ddot, double d_c) {
    // rate fit on the ring
    if (!started_) {
      for (unsigned i = 0; i < kWindow; ++i) ring_[i] = {z_def, zs_ddot, d_c};
      started_ = true;
    }
    newest_ = (newest_ + 1) % kWindow;
    ring_[newest_] = {z_def, zs_ddot, d_c};
    const unsigned centre = (newest_ + kWindow - kDelay) % kWindow;
    double rate = 0.0;
    for (unsigned j = 1; j <= kDelay; ++j) {
      rate += d_.rate.coefficients[j] * (ring_[(centre + j) % kWindow].z - ring_[(centre + kWindow - j) % kWindow].z);
    }
    const Sample& s = ring_[centre];
    // damper model
    if (damper_started_) {
      const double controlled = d_.beta1 * clamp(previous_duty_, 0.0, 1.0);
      const double start = staticForce(previous_z_, previous_rate_, controlled);
      const double end = staticForce(s.z, rate, controlled);
      force_ = d_.decay * force_ + d_.one_minus_decay * start + (end - start) * d_.ramp_gain;
    }
    damper_started_ = true;
    previous_z_ = s.z;
    previous_rate_ = rate;
    previous_duty_ = s.d_c;
    const double rho = force_;
    // schedule and update
    const double input[3] = {s.z, s.zs_ddot, 0.0};
    const double interval_rho = observer_started_ ? 0.5 * (previous_rho_ + rho) : rho;
    const double schedule_rho = clamp(interval_rho, -rho_max_, rho_max_);
    const bool outside = abs(interval_rho) > rho_max_;
    const double scale = outside ? interval_rho / schedule_rho : 1.0;
    const bool updating = !(abs(interval_rho) < rho_eps_) && !(abs(rate) < rate_freeze_);
    if (observer_started_) update(schedule_rho, scale, updating, input);
    observer_started_ = true;
    for (unsigned c = 0; c < 3; ++c) previous_input_[c] = input[c];
    previous_rho_ = rho;
    alpha_filtered_ = output_decay_ * alpha_filtered_ + output_gain_ * x_[a_];
    verdictStep(alpha_filtered_, updating);
    return alpha_filtered_;
  }
  int verdict() const { return verdict_; }

 private:
  struct Sample {
    double z, zs_ddot, d_c;
  };
  static double abs(double v) { return v < 0.0 ? -v : v; }
  static double clamp(double v, double lo, double hi) { return v < lo ? lo : (hi < v ? hi : v); }
  double staticForce(double z, double v, double controlled) const {
    const double sign = static_cast<double>((v > 0.0) - (v < 0.0));
    const double force = d_.k_nom * z + d_.c_nom * v + controlled * sign;
    return d_.limited ? clamp(force, -d_.force_max, d_.force_max) : force;
  }

  void update(double rho, double scale, bool updating, const double* input) {
    // the segment of the right kind nearest rho, then the grid interval (as the kernel's interval search)
    const unsigned char frozen = abs(rho) < rho_eps_;
    unsigned best = 3;
    double best_distance = 0.0;
    for (unsigned k = 0; k < 3; ++k) {
      if (segments_[k].frozen != frozen) continue;
      const double lo = grid_[segments_[k].first], hi = grid_[segments_[k].last];
      const double distance = rho < lo ? lo - rho : (rho > hi ? rho - hi : 0.0);
      if (best == 3 || distance < best_distance) {
        best = k;
        best_distance = distance;
      }
    }
    const unsigned first = segments_[best].first, last = segments_[best].last;
    const double r = clamp(rho, grid_[first], grid_[last]);
    unsigned lo = first, count = last - first + 1;
    while (count > 0) {
      const unsigned half = count / 2;
      if (!(r < grid_[lo + half])) {
        lo += half + 1;
        count -= half + 1;
      } else {
        count = half;
      }
    }
    const unsigned i = lo < first + 1 ? first + 1 : (lo > last ? last : lo);
    const double w = (r - grid_[i - 1]) / (grid_[i] - grid_[i - 1]);
    const double alpha_before = x_[a_];
    x_[a_] = scale * alpha_before;
    double change[3];
    for (unsigned c = 0; c < 3; ++c) change[c] = input[c] - previous_input_[c];
    const double* phi0 = &phi_[(i - 1) * kStates * kStates];
    const double* phi1 = &phi_[i * kStates * kStates];
    const double* g0 = &gamma_[(i - 1) * kStates * 3];
    const double* g1 = &gamma_[i * kStates * 3];
    const double* r0 = &ramp_[(i - 1) * kStates * 3];
    const double* r1 = &ramp_[i * kStates * 3];
    double next[kStates];
    for (unsigned row = 0; row < kStates; ++row) {
      double y0 = 0.0, y1 = 0.0;
      for (unsigned c = 0; c < 2; ++c) {
        y0 += g0[row * 3 + c] * previous_input_[c] + r0[row * 3 + c] * change[c];
        y1 += g1[row * 3 + c] * previous_input_[c] + r1[row * 3 + c] * change[c];
      }
      for (unsigned c = 0; c < kStates; ++c) {
        y0 += phi0[row * kStates + c] * x_[c];
        y1 += phi1[row * kStates + c] * x_[c];
      }
      next[row] = y0 + w * (y1 - y0);
    }
    for (unsigned row = 0; row < kStates; ++row) x_[row] = row != a_ ? next[row] : (updating ? next[a_] / scale : alpha_before);
    x_[a_] = clamp(x_[a_], alpha_min_, alpha_max_);
  }

  struct Counters {
    unsigned long above = 0, below = 0;
    double loss_sum = 0.0;
    bool active = false;
  };
  static void counterStep(const lpvfe_counters_design& d, Counters& s, double loss) {
    if (loss > d.threshold) {
      s.loss_sum = s.above == 0 ? loss : s.loss_sum + loss;
      ++s.above;
    } else {
      s.above = 0;
    }
    s.below = loss < d.clear ? s.below + 1 : 0;
    if (!s.active && s.above >= d.persistence) {
      s.active = true;
    } else if (s.active && s.below >= d.persistence) {
      s.active = false;
    }
  }
  void verdictStep(double alpha_hat, bool updating) {
    const unsigned long byte = next_ / 8;
    const unsigned char bit = static_cast<unsigned char>(1u << (next_ % 8));
    if (filled_ == v_.gate.window) {
      if (gate_[byte] & bit) --excited_;
    } else {
      ++filled_;
    }
    if (updating) {
      gate_[byte] = static_cast<unsigned char>(gate_[byte] | bit);
      ++excited_;
    } else {
      gate_[byte] = static_cast<unsigned char>(gate_[byte] & ~bit);
    }
    next_ = (next_ + 1) % v_.gate.window;
    const bool open = filled_ == v_.gate.window && excited_ >= v_.gate.min_excited;
    if (open) {
      counterStep(v_.loss, loss_, 1.0 - alpha_hat);
      counterStep(v_.excess, excess_, 1.0 - (2.0 - alpha_hat));
    }
    verdict_ = loss_.active ? 2 : (excess_.active ? 3 : (open ? 1 : 0));
  }

  lpvfe_damper_design d_{};
  lpvfe_verdict_design v_{};
  unsigned a_ = 0;
  std::array<double, kGrid> grid_{};
  std::array<lpvfe_segment, 3> segments_{};
  std::array<double, kGrid * kStates * kStates> phi_{};
  std::array<double, kGrid * kStates * 3> gamma_{}, ramp_{};
  double rho_max_ = 0, rho_eps_ = 0, rate_freeze_ = 0, output_decay_ = 0, output_gain_ = 0, alpha_min_ = 0, alpha_max_ = 0;
  std::array<Sample, kWindow> ring_{};
  unsigned newest_ = 0;
  bool started_ = false, damper_started_ = false, observer_started_ = false;
  double force_ = 0, previous_z_ = 0, previous_rate_ = 0, previous_duty_ = 0, previous_rho_ = 0;
  double previous_input_[3] = {0, 0, 0};
  std::array<double, kStates> x_{};
  double alpha_filtered_ = 1.0;
  std::vector<unsigned char> gate_;
  unsigned long next_ = 0, filled_ = 0, excited_ = 0;
  Counters loss_, excess_;
  int verdict_ = 0;
};

}  // namespace lpvfe::bench
