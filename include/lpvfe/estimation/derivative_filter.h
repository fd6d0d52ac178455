#pragma once
// Filtered differentiator: the deflection rate z_def_dot (m/s) from noisy samples of z_def (m), as the damper
// model F_ER(z_def_dot, d_c) in the online observer needs it (the car measures z_def, not its rate).
//
// Continuous prototype: a differentiator behind a second-order low-pass,
//
//   H(s) = s wc^2 / (s^2 + 2 zeta wc s + wc^2),      wc = 2 pi cutoff_hz,
//
// so H(jw) ~ jw (exact derivative, unit slope gain) for w << wc, and |H| falls as wc^2/w above wc, which bounds
// the white-noise gain: for noise of std sigma sampled at T the output std is about sigma sqrt(T wc^3/(4 zeta))
// when wc T << 1; Tustin's warping lowers it (variance 0.73 of that at 70 Hz, 1 kHz; 0.91 at 4 kHz):
// whiteNoiseGain() gives the exact value.
//
// Discretisation: Tustin (bilinear, s = (2/T)(z - 1)/(z + 1)), no prewarping:
//
//   H(z) = b0 (1 - z^-2) / (1 + a1 z^-1 + a2 z^-2),   K = 2/T,  a0 = K^2 + 2 zeta wc K + wc^2,
//   b0 = wc^2 K / a0,   a1 = 2 (wc^2 - K^2) / a0,   a2 = (K^2 - 2 zeta wc K + wc^2) / a0.
//
// Why Tustin and not forward Euler: Tustin maps the open left half plane into the unit disc for every T, so the
// filter is stable at any sample rate, and it keeps the zero at s = 0 exactly at z = 1 (a constant gives exactly
// zero rate). Forward Euler maps a pole p to 1 + pT, which leaves the unit disc once T > 2 zeta / wc (about
// 3.2 ms at 70 Hz, zeta 0.7: a plausible logging rate) and distorts the response well before. Why no
// prewarping: prewarping at wc would scale the low-frequency gain by (wc T/2)/tan(wc T/2) (0.984 at 70 Hz,
// 1 kHz), i.e. a biased derivative everywhere; without it the slope gain is exactly 1 (a ramp of slope v gives
// exactly v in steady state) and only the cutoff moves, to (2/T) atan(wc T/2) (-1.6 % at 70 Hz, 1 kHz).
// Why not an exact (ZOH) discretisation: ZOH assumes a staircase input, which for a differentiator turns each
// sample step into a pulse; Tustin (trapezoidal) treats the samples as a continuous signal, which they are.
//
// Default cutoff 70 Hz, zeta 0.7: the rate must be right through the wheel-hop mode (~37 Hz on the paper's
// car), where the damper force matters most; at 37 Hz (r = 0.53) the gain error of H(jw)/(jw) is -3 % while
// the road band (~5 Hz) sees a 0.1 rad lag and no gain error. A higher cutoff buys little phase at wheel hop
// (46 deg at 70 Hz) but noise std grows as cutoff^1.5; a lower one (say 40 Hz) would attenuate wheel hop by
// ~23 %. zeta 0.7 gives the flattest gain (Butterworth-like) without overshoot peaking.
// Implementation: direct form I on the input difference x_k - x_{k-2}, so a large static deflection offset
// cancels exactly instead of being carried in the filter states. No allocation. The per-sample step is the
// run-time kernel's (src/kernel/lpvfe_kernel.c, lpvfe_filter_step), the one the generated C code runs.
#include <complex>

#include "lpvfe_kernel.h"

namespace lpvfe::estimation {

struct DerivativeFilterOptions {
  double sample_time = 1e-3;  // s; the rate step() is called at
  double cutoff_hz = 70.0;    // Hz; must be below the Nyquist frequency 1 / (2 sample_time)
  double zeta = 0.7;          // damping ratio of the low-pass, > 0
};

class DerivativeFilter {
 public:
  // Throws std::invalid_argument unless sample_time > 0, 0 < cutoff_hz < 1/(2 sample_time) and zeta > 0.
  explicit DerivativeFilter(const DerivativeFilterOptions& options = {});

  // At rest on z0: as if z had been z0 forever, so step(z0) returns 0 with no start-up transient.
  void reset(double z0);
  // Feeds one sample of z (m) and returns the filtered rate (m/s). Without a prior reset(), the first sample
  // initialises the filter at rest on itself (output 0).
  double step(double z);

  // The discrete filter's frequency response H(exp(j 2 pi f T)) at f (Hz); (m/s)/m.
  std::complex<double> frequencyResponse(double frequency_hz) const;
  // The continuous prototype's H(j 2 pi f).
  std::complex<double> prototypeResponse(double frequency_hz) const;
  // sum_k h_k^2 of the impulse response, (1/s)^2: the output variance per unit input variance of white noise.
  // Output noise std = input noise std * sqrt(whiteNoiseGain()).
  double whiteNoiseGain() const;

  const DerivativeFilterOptions& options() const { return options_; }
  // The coefficients b0 (1/s), a1, a2 as the kernel takes them.
  const lpvfe_filter_design& kernelDesign() const { return design_; }

 private:
  DerivativeFilterOptions options_;
  lpvfe_filter_design design_{};
  lpvfe_filter_state state_{};  // z and the output at k-1, k-2
};

}  // namespace lpvfe::estimation
