// ISO 2631-1 W_k weighting: analytic response and its bilinear (prewarped) discretisation. See wk_filter.h.
#include "lpvfe/control/wk_filter.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace lpvfe::control {
namespace {

constexpr double kTwoPi = 6.283185307179586;

// An analog biquad (n2 s^2 + n1 s + n0) / (d2 s^2 + d1 s + d0).
struct AnalogBiquad {
  double n2, n1, n0, d2, d1, d0;
  double prewarp;  // rad/s
};

std::array<AnalogBiquad, 4> analogSections(const WkParameters& p) {
  const double w1 = kTwoPi * p.f1, w2 = kTwoPi * p.f2, w3 = kTwoPi * p.f3, w4 = kTwoPi * p.f4;
  const double w5 = kTwoPi * p.f5, w6 = kTwoPi * p.f6;
  return {{
      {1.0, 0.0, 0.0, 1.0, w1 / p.q1, w1 * w1, w1},                                      // H_h
      {0.0, 0.0, w2 * w2, 1.0, w2 / p.q1, w2 * w2, w2},                                  // H_l
      {0.0, 1.0 / w3, 1.0, 1.0 / (w4 * w4), 1.0 / (p.q4 * w4), 1.0, w4},                 // H_t
      {1.0, w5 / p.q5, w5 * w5, 1.0, w6 / p.q6, w6 * w6, std::sqrt(w5 * w6)},            // H_s
  }};
}

std::complex<double> evaluate(const AnalogBiquad& b, std::complex<double> s) {
  return (b.n2 * s * s + b.n1 * s + b.n0) / (b.d2 * s * s + b.d1 * s + b.d0);
}

}  // namespace

std::complex<double> wkAnalyticResponse(double f_hz, const WkParameters& parameters) {
  const std::complex<double> s(0.0, kTwoPi * f_hz);
  std::complex<double> h(1.0, 0.0);
  for (const AnalogBiquad& b : analogSections(parameters)) h *= evaluate(b, s);
  return h;
}

WkFilter::WkFilter(double sample_time, const WkParameters& parameters) : sample_time_(sample_time) {
  if (!(sample_time > 0.0) || !(sample_time < 0.5 / parameters.f2)) {
    std::ostringstream message;
    message << "WkFilter: sample time " << sample_time << " s must be > 0 and put f2 = " << parameters.f2
            << " Hz below the Nyquist frequency (< " << 0.5 / parameters.f2 << " s)";
    throw std::invalid_argument(message.str());
  }
  const std::array<AnalogBiquad, 4> analog = analogSections(parameters);
  for (std::size_t i = 0; i < analog.size(); ++i) {
    const AnalogBiquad& b = analog[i];
    const double k = b.prewarp / std::tan(b.prewarp * sample_time / 2.0);
    const double k2 = k * k;
    const double a0 = b.d2 * k2 + b.d1 * k + b.d0;
    Section& s = sections_[i];
    s.b0 = (b.n2 * k2 + b.n1 * k + b.n0) / a0;
    s.b1 = (2.0 * b.n0 - 2.0 * b.n2 * k2) / a0;
    s.b2 = (b.n2 * k2 - b.n1 * k + b.n0) / a0;
    s.a1 = (2.0 * b.d0 - 2.0 * b.d2 * k2) / a0;
    s.a2 = (b.d2 * k2 - b.d1 * k + b.d0) / a0;
  }
}

void WkFilter::reset() {
  for (Section& s : sections_) s.z1 = s.z2 = 0.0;
}

std::complex<double> WkFilter::response(double f_hz) const {
  const std::complex<double> z_inv = std::exp(std::complex<double>(0.0, -kTwoPi * f_hz * sample_time_));
  std::complex<double> h(1.0, 0.0);
  for (const Section& s : sections_) {
    h *= (s.b0 + s.b1 * z_inv + s.b2 * z_inv * z_inv) / (1.0 + s.a1 * z_inv + s.a2 * z_inv * z_inv);
  }
  return h;
}

}  // namespace lpvfe::control
