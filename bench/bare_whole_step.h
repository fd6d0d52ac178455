#pragma once
// The practical limit of one estimator step: the whole per-sample arithmetic of the library's LPV observer
// and verdict (the centred rate fit, the damper model with its first-order-hold lag, the schedule lookup on
// the compact schedule (lpvfe_kernel.h: a constant or a quadratic in rho per entry, the negative segment by
// mirror), the update, the output low-pass, the alarm and the mismatch test behind the excitation gate),
// written as a fixed-size loop for the default design only: the state count, the rate window and the
// number of columns are compile-time constants, every branch the default design does not take is absent, and the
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

template <unsigned kStates, unsigned kWindow, unsigned kColumns>
class BareWholeStep {
 public:
  static constexpr unsigned kDelay = (kWindow - 1) / 2;

  BareWholeStep(const lpvfe_lpv_design& lpv, const lpvfe_verdict_design& verdict) : v_(verdict) {
    if (lpv.states != kStates || lpv.damper.rate.window != kWindow || !lpv.smooth || lpv.columns != kColumns ||
        !lpv.damper.rate.centred || lpv.spring.compensate || lpv.damper.sign_velocity > 0.0 || lpv.damper.beta2 != 1.0 ||
        !lpv.banded || lpv.segment_count != 3) {
      throw std::invalid_argument("BareWholeStep: not the default design's shape");
    }
    d_ = lpv.damper;
    a_ = lpv.alpha_index;
    constants_ = lpv.constant_columns;
    for (unsigned c = 0; c < kColumns; ++c) position_[c] = lpv.column_position[c];
    for (unsigned row = 0; row < kStates; ++row) row_varying_[row] = lpv.row_varying[row];
    for (unsigned k = 0; k < 3; ++k) {
      const lpvfe_segment& segment = lpv.segments[k];
      const lpvfe_smooth_segment& smooth = lpv.smooth_segments[k];
      Segment& mine = segments_[k];
      mine.lo = lpv.grid[segment.first];
      mine.hi = lpv.grid[segment.last];
      mine.frozen = segment.frozen != 0;
      mine.mirror = smooth.mirror != 0;
      mine.centre = smooth.centre;
      mine.scale = smooth.scale;
      const lpvfe_smooth_block& block = lpv.smooth_blocks[smooth.block];
      mine.degree = block.degree;
      // every coefficient of this segment's block, in the kernel's order, into fixed-size arrays
      unsigned constant_count = 0, varying_count = 0;
      for (unsigned row = 0; row < kStates; ++row) {
        const unsigned first_varying = row_varying_[row] ? 0 : constants_;
        constant_count += first_varying;
        varying_count += (kColumns - first_varying) * (block.degree + 1);
      }
      for (unsigned i = 0; i < constant_count; ++i) mine.constant[i] = block.constant[i];
      for (unsigned i = 0; i < varying_count; ++i) mine.varying[i] = block.varying[i];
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
    // the segment of the right kind nearest rho, rho clamped into it (as the kernel's segment search)
    const bool frozen = abs(rho) < rho_eps_;
    unsigned best = 3;
    double best_distance = 0.0;
    for (unsigned k = 0; k < 3; ++k) {
      if (segments_[k].frozen != frozen) continue;
      const double distance = rho < segments_[k].lo ? segments_[k].lo - rho : (rho > segments_[k].hi ? rho - segments_[k].hi : 0.0);
      if (best == 3 || distance < best_distance) {
        best = k;
        best_distance = distance;
      }
    }
    const Segment& segment = segments_[best];
    const double r = clamp(rho, segment.lo, segment.hi);
    const double alpha_before = x_[a_];
    x_[a_] = scale * alpha_before;
    double change[2];
    for (unsigned c = 0; c < 2; ++c) change[c] = input[c] - previous_input_[c];
    // x[k] = M(r) z, z = [x; v[k-1]; v[k] - v[k-1]] in the reordered columns, each entry a constant or a
    // quadratic in t; a mirrored segment negates the alpha entry of z and of the result
    const double t = ((segment.mirror ? -r : r) - segment.centre) * segment.scale;
    double z[kColumns];
    for (unsigned c = 0; c < kStates; ++c) z[position_[c]] = x_[c];
    if (segment.mirror) z[position_[a_]] = -x_[a_];
    for (unsigned c = 0; c < 2; ++c) {
      z[position_[kStates + c]] = previous_input_[c];
      z[position_[kStates + 2 + c]] = change[c];
    }
    const double* constant = segment.constant.data();
    const double* p = segment.varying.data();
    // per row the sums of products per power of t, then Horner on the sums (as the kernel)
    for (unsigned row = 0; row < kStates; ++row) {
      double y0 = 0.0, y1 = 0.0, y2 = 0.0;
      unsigned c = 0;
      if (!row_varying_[row]) {
        for (; c < constants_; ++c) y0 = constant[c] * z[c] + y0;
        constant += constants_;
      }
      if (segment.degree == 2) {
        for (; c < kColumns; ++c, p += 3) {
          y0 = p[0] * z[c] + y0;
          y1 = p[1] * z[c] + y1;
          y2 = p[2] * z[c] + y2;
        }
        x_[row] = t * (t * y2 + y1) + y0;
      } else {
        for (; c < kColumns; ++c, p += 2) {
          y0 = p[0] * z[c] + y0;
          y1 = p[1] * z[c] + y1;
        }
        x_[row] = t * y1 + y0;
      }
    }
    if (segment.mirror) x_[a_] = -x_[a_];
    x_[a_] = updating ? x_[a_] / scale : alpha_before;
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
  struct Segment {
    double lo = 0, hi = 0, centre = 0, scale = 0;
    bool frozen = false, mirror = false;
    unsigned degree = 2;
    std::array<double, kStates * kColumns> constant{};
    std::array<double, kStates * kColumns * 3> varying{};
  };
  std::array<Segment, 3> segments_{};
  std::array<unsigned char, kColumns> position_{};
  std::array<unsigned char, kStates> row_varying_{};
  unsigned constants_ = 0;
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
