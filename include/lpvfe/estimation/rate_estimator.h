#pragma once
// The deflection rate z_def_dot (m/s) the online damper model needs, and the sensor stream aligned with it.
//
// Two methods:
//  - kCentred (default): the slope of a cubic least-squares fit to the `window` samples centred on sample
//    k - h, h = (window - 1) / 2 (a Savitzky-Golay differentiator; the centre slope of the cubic fit equals
//    the quartic's):
//        v[k - h] = sum_{j=1..h} c_j (z[k - h + j] - z[k - h - j]),
//        c_j = (S6 j - S4 j^3) / ((S2 S6 - S4^2) T),
//    S_p = sum_{j=-h..h} j^p (c_{-j} = -c_j). It is exact for any cubic in t, has zero phase, gives exactly 0
//    for a constant, and its output noise is sigma sqrt(sum_{j=-h..h} c_j^2). The price is a delay of h
//    samples: the whole estimator runs h samples behind the sensors (6 ms at the 1 kHz default), a delay no
//    fault diagnosis notices.
//  - kCausal: the Tustin filter of derivative_filter.h, no delay, but a phase lag that grows with frequency
//    (46 deg at the paper car's 37 Hz wheel hop with a 70 Hz cutoff).
// Why the centred one is the default: on a broadband road (ISO 8608 class C, the wheel-hop mode excited) the
// causal filter's lag gets the sign of the rate wrong in a quarter of the samples, which flips the Coulomb
// part +-beta1 d_c of rho, and alpha_hat ends up biased by -0.27; the centred 13-sample fit (12 ms span)
// gets it wrong in 0.1 % (docs/estimation.md, "The deflection rate").
// Why a 12 ms span at 1 kHz (13 samples, 6 ms delay): its gain is 0.991 of the exact derivative's at the
// 37 Hz wheel hop (0.972 at 50 Hz) and its noise std is 189 1/s x the z_def noise std (19 mm/s for the
// shipped scenarios' 0.1 mm; the causal 70 Hz filter: 150 1/s). An 8 ms span (338 1/s) makes the rate-sign
// hold (lpv_observer.h) freeze alpha half the time on the low-amplitude bench run and leaves a bias of
// +0.03 there; 16 ms (125 1/s) loses 2.6 % of the rate at wheel hop and raises the ISO class C bias.
//
// step() takes the raw sample k and returns sample k - delay() with z_def_dot filled in: the measured rate
// of that sample when it is finite (a log with a rate sensor), else the estimate. Before the window has
// filled, the stream starts as if the first sample had held forever (at rest: rate 0, no transient).
// No allocation (fixed-size state: the deflection window as a shift register, oldest first, and rings for
// the lagged inputs). The per-sample step is the run-time kernel's (src/kernel/lpvfe_kernel.c,
// lpvfe_rate_step), the one the generated C code runs; this class derives its constants and converts samples.
#include <array>

#include "lpvfe/estimation/derivative_filter.h"
#include "lpvfe/estimation/fault_estimator.h"

namespace lpvfe::estimation {

struct RateOptions {
  enum class Method { kCentred, kCausal };
  Method method = Method::kCentred;
  // s: the span of the centred fit; the window is the odd number of samples nearest to span / T + 1, at
  // least 5 (12 ms at 1 kHz: 13 samples, a delay of 6 samples).
  double centred_span = 0.012;
  DerivativeFilterOptions causal;  // kCausal; its sample_time is replaced by the estimator's
};

class RateEstimator {
 public:
  static constexpr int kMaxWindow = 31;

  // Throws std::invalid_argument for a non-positive sample time, a span needing more than kMaxWindow
  // samples, or invalid causal filter options.
  RateEstimator(const RateOptions& options, double sample_time);

  void reset();
  // Raw sample k in, aligned sample k - delay() out, with its rate (see the header comment).
  const SensorSample& step(const SensorSample& raw);

  int delay() const { return delay_; }      // samples
  int window() const { return window_; }    // samples (1 for kCausal)
  // The weight c_j of z[k - h + j], j = -h..h, in (m/s)/m; kCentred only.
  double coefficient(int j) const { return j < 0 ? -design_.coefficients[-j] : design_.coefficients[j]; }
  // Output variance per unit input variance of white noise, (1/s)^2: rate noise std = z noise std * sqrt().
  double whiteNoiseGain() const;
  // The rate estimate's response to z = e^{j 2 pi f t}, relative to the exact derivative at the aligned
  // time: 1 is perfect (the delay removed).
  std::complex<double> relativeResponse(double frequency_hz) const;
  const RateOptions& options() const { return options_; }
  // The kernel's constants: the method, window, delay, c_0..c_h and the causal filter.
  const lpvfe_rate_design& kernelDesign() const { return design_; }

 private:
  RateOptions options_;
  double sample_time_;
  int window_ = 1, delay_ = 0;
  DerivativeFilter causal_;  // kCausal: its coefficients and analysis (the kernel holds its state)
  lpvfe_rate_design design_{};
  lpvfe_rate_state state_{};
  SensorSample aligned_;
};
static_assert(RateEstimator::kMaxWindow == LPVFE_MAX_RATE_WINDOW, "the kernel's ring holds the longest window");

// A sensor sample as the kernel takes it (a finite z_def_dot is a measured rate) and back.
lpvfe_input toKernel(const SensorSample& sample);
SensorSample fromKernel(const lpvfe_input& sample);

}  // namespace lpvfe::estimation
