#include "lpvfe/estimation/derivative_filter.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace lpvfe::estimation {

DerivativeFilter::DerivativeFilter(const DerivativeFilterOptions& options) : options_(options) {
  const double T = options.sample_time;
  if (!(T > 0.0) || !std::isfinite(T)) {
    throw std::invalid_argument("Derivative filter sample_time " + std::to_string(T) + " s must be > 0.");
  }
  if (!(options.cutoff_hz > 0.0) || !(options.cutoff_hz < 0.5 / T)) {
    throw std::invalid_argument("Derivative filter cutoff " + std::to_string(options.cutoff_hz) +
                                " Hz must be > 0 and below the Nyquist frequency " + std::to_string(0.5 / T) +
                                " Hz.");
  }
  if (!(options.zeta > 0.0) || !std::isfinite(options.zeta)) {
    throw std::invalid_argument("Derivative filter zeta " + std::to_string(options.zeta) + " must be > 0.");
  }
  const double wc = 2.0 * std::numbers::pi * options.cutoff_hz;
  const double K = 2.0 / T;  // Tustin, no prewarping (see the header)
  const double a0 = K * K + 2.0 * options.zeta * wc * K + wc * wc;
  design_.b0 = wc * wc * K / a0;
  design_.a1 = 2.0 * (wc * wc - K * K) / a0;
  design_.a2 = (K * K - 2.0 * options.zeta * wc * K + wc * wc) / a0;
  lpvfe_filter_reset(&state_);
}

void DerivativeFilter::reset(double z0) { lpvfe_filter_reset_at(&state_, z0); }

double DerivativeFilter::step(double z) { return lpvfe_filter_step(&design_, &state_, z); }

std::complex<double> DerivativeFilter::frequencyResponse(double frequency_hz) const {
  const double theta = 2.0 * std::numbers::pi * frequency_hz * options_.sample_time;
  const std::complex<double> zi = std::polar(1.0, -theta);  // z^-1
  return design_.b0 * (1.0 - zi * zi) / (1.0 + design_.a1 * zi + design_.a2 * zi * zi);
}

std::complex<double> DerivativeFilter::prototypeResponse(double frequency_hz) const {
  const double wc = 2.0 * std::numbers::pi * options_.cutoff_hz;
  const std::complex<double> s(0.0, 2.0 * std::numbers::pi * frequency_hz);
  return s * wc * wc / (s * s + 2.0 * options_.zeta * wc * s + wc * wc);
}

double DerivativeFilter::whiteNoiseGain() const {
  // Sum of the squared impulse response, run until the tail is negligible. The poles have radius sqrt(a2) < 1,
  // so the terms decay geometrically; the cap only guards against a pathological near-unit radius.
  double x1 = 0.0, x2 = 0.0, y1 = 0.0, y2 = 0.0, sum = 0.0;
  for (long k = 0; k < 100000000L; ++k) {
    const double x = k == 0 ? 1.0 : 0.0;
    const double y = design_.b0 * (x - x2) - design_.a1 * y1 - design_.a2 * y2;
    x2 = x1;
    x1 = x;
    y2 = y1;
    y1 = y;
    sum += y * y;
    if (k > 2 && y * y + y2 * y2 < 1e-18 * sum) break;
  }
  return sum;
}

}  // namespace lpvfe::estimation
