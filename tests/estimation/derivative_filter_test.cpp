// Filtered differentiator: steady-state sine response against the analytic H(jw), exact slope on a ramp, no
// start-up transient, white-noise gain, stability at a slow rate, argument checks.
#include "lpvfe/estimation/derivative_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <stdexcept>

namespace lpvfe::estimation {
namespace {

constexpr double kPi = std::numbers::pi;

// Least-squares fit of y_k = c sin(w t_k) + d cos(w t_k) over an integer number of periods: returns the complex
// gain c + j d relative to an input sin(w t) (y = |G| sin(w t + arg G)).
std::complex<double> fitGain(const std::vector<double>& y, double w, double T, std::size_t first) {
  double ss = 0, cc = 0, sc = 0, ys = 0, yc = 0;
  for (std::size_t k = first; k < y.size(); ++k) {
    const double t = static_cast<double>(k) * T, s = std::sin(w * t), c = std::cos(w * t);
    ss += s * s;
    cc += c * c;
    sc += s * c;
    ys += y[k] * s;
    yc += y[k] * c;
  }
  const double det = ss * cc - sc * sc;
  return {(ys * cc - yc * sc) / det, (yc * ss - ys * sc) / det};
}

TEST(DerivativeFilter, SineAmplitudeAndPhaseMatchTheAnalyticResponse) {
  const DerivativeFilterOptions options;  // 1 kHz, 70 Hz, zeta 0.7
  DerivativeFilter filter(options);
  const double f = 5.0, w = 2 * kPi * f, A = 0.003, T = options.sample_time, offset = 0.04;
  filter.reset(offset);
  std::vector<double> y;
  for (int k = 0; k < 3000; ++k) y.push_back(filter.step(offset + A * std::sin(w * k * T)));
  // After 1 s (the poles decay as exp(-zeta wc t), tau = 3 ms) fit the last 2 s = 10 periods.
  const std::complex<double> measured = fitGain(y, w, T, 1000) / A;
  const std::complex<double> discrete = filter.frequencyResponse(f);
  const std::complex<double> analytic = filter.prototypeResponse(f);
  EXPECT_NEAR(std::abs(measured), std::abs(discrete), 1e-9 * std::abs(discrete));
  EXPECT_NEAR(std::arg(measured), std::arg(discrete), 1e-9);
  // Against the continuous prototype H(jw) = jw wc^2 / (wc^2 - w^2 + 2 j zeta wc w), computed here independently.
  const double wc = 2 * kPi * 70.0;
  const std::complex<double> jw(0.0, w);
  const std::complex<double> H = jw * wc * wc / (wc * wc - w * w + 2.0 * 0.7 * wc * jw);
  EXPECT_NEAR(std::abs(analytic), std::abs(H), 1e-12 * std::abs(H));
  EXPECT_NEAR(std::abs(measured) / std::abs(H), 1.0, 1e-3);  // Tustin warping at 5 Hz, 1 kHz: ~1e-4
  EXPECT_NEAR(std::arg(measured), std::arg(H), 1e-3);
  // Sanity of the physics: ~unit derivative gain, 0.1 rad lag behind the true derivative (pi/2).
  EXPECT_NEAR(std::abs(measured) / w, 1.0, 0.01);
  EXPECT_NEAR(kPi / 2 - std::arg(measured), 2 * 0.7 * f / 70.0, 0.01);
}

TEST(DerivativeFilter, TustinIdentityOverTheWholeBand) {
  // H_d(exp(jwT)) = H(j (2/T) tan(wT/2)) exactly for the bilinear transform: checks the coefficients.
  DerivativeFilterOptions options;
  options.sample_time = 2.5e-4;
  options.cutoff_hz = 80.0;
  options.zeta = 0.5;
  const DerivativeFilter filter(options);
  for (double f : {0.1, 1.0, 5.0, 37.0, 80.0, 300.0, 1000.0, 1900.0}) {
    const double warped = std::tan(kPi * f * options.sample_time) / (kPi * options.sample_time);
    const std::complex<double> d = filter.frequencyResponse(f), c = filter.prototypeResponse(warped);
    EXPECT_NEAR(std::abs(d - c), 0.0, 1e-9 * std::abs(c)) << f << " Hz";
  }
}

TEST(DerivativeFilter, RampConvergesToTheSlopeExactly) {
  DerivativeFilter filter;
  const double slope = 0.137, T = filter.options().sample_time, z0 = -0.02;
  filter.reset(z0);
  double y = 0.0;
  for (int k = 0; k < 1000; ++k) y = filter.step(z0 + slope * k * T);
  EXPECT_NEAR(y, slope, 1e-9);  // no prewarping: unit slope gain
}

TEST(DerivativeFilter, ResetStartsAtRestWithoutTransient) {
  DerivativeFilter filter;
  filter.reset(0.0537);
  for (int k = 0; k < 100; ++k) EXPECT_EQ(filter.step(0.0537), 0.0);
  DerivativeFilter unreset;  // the first sample initialises it at rest
  EXPECT_EQ(unreset.step(-0.01), 0.0);
  EXPECT_EQ(unreset.step(-0.01), 0.0);
}

// Analytic white-noise gain of the Tustin discretisation, from the prototype alone: with w = (2/T) tan(theta/2),
// sum_k h_k^2 = (1/pi) int_0^pi |H(j w(theta))|^2 d theta (Parseval on the warped frequency axis).
double tustinNoiseGain(const DerivativeFilterOptions& o) {
  const double wc = 2 * kPi * o.cutoff_hz;
  const int n = 200000;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double theta = (i + 0.5) * kPi / n;
    const double w = 2.0 / o.sample_time * std::tan(theta / 2);
    const std::complex<double> jw(0.0, w);
    sum += std::norm(jw * wc * wc / (wc * wc - w * w + 2.0 * o.zeta * wc * jw));
  }
  return sum / n;
}

TEST(DerivativeFilter, WhiteNoiseGainMatchesAnalytic) {
  for (double T : {1e-3, 2.5e-4}) {
    DerivativeFilterOptions options;
    options.sample_time = T;
    DerivativeFilter filter(options);
    const double sigma = 1e-4, wc = 2 * kPi * options.cutoff_hz;
    std::mt19937_64 engine(7);
    std::normal_distribution<double> noise(0.0, sigma);
    filter.reset(0.0);
    double sum2 = 0.0;
    const int n = 200000;
    for (int k = 0; k < n; ++k) {
      const double y = filter.step(noise(engine));
      if (k >= 1000) sum2 += y * y;
    }
    const double variance = sum2 / (n - 1000);
    const double analytic = tustinNoiseGain(options);
    EXPECT_NEAR(filter.whiteNoiseGain() / analytic, 1.0, 1e-4) << T;
    // Sampling error of a variance over 2e5 (correlated) samples: ~1 %.
    EXPECT_NEAR(variance / (sigma * sigma * analytic), 1.0, 0.03) << T;
    // Continuous prototype, ||H||_2^2 = wc^3 / (4 zeta) for noise of PSD sigma^2 T: Tustin's warping compresses
    // the band above wc, so the discrete gain is lower (0.73 at 1 kHz) and approaches it as wc T -> 0.
    const double continuous = sigma * sigma * T * wc * wc * wc / (4 * options.zeta);
    RecordProperty("variance_over_continuous_T" + std::to_string(T), std::to_string(variance / continuous));
    EXPECT_LT(variance, continuous);
    EXPECT_GT(variance, (T < 5e-4 ? 0.85 : 0.65) * continuous);
  }
}

TEST(DerivativeFilter, StableAtASlowSampleRateWhereEulerWouldDiverge) {
  // T = 5 ms > 2 zeta / wc = 3.2 ms: forward Euler's poles would lie outside the unit circle.
  DerivativeFilterOptions options;
  options.sample_time = 5e-3;
  DerivativeFilter filter(options);
  filter.reset(0.0);
  double y = 0.0, peak = 0.0;
  for (int k = 0; k < 2000; ++k) {
    y = filter.step(k < 10 ? 0.0 : 0.01);  // a step in z: a pulse of rate that must die out
    peak = std::max(peak, std::abs(y));
  }
  EXPECT_LT(std::abs(y), 1e-12);
  EXPECT_LT(peak, 0.01 / options.sample_time * 2);
}

TEST(DerivativeFilter, RejectsInvalidParameters) {
  DerivativeFilterOptions bad;
  bad.sample_time = 0.0;
  EXPECT_THROW(DerivativeFilter{bad}, std::invalid_argument);
  bad = {};
  bad.cutoff_hz = 500.0;  // = Nyquist at 1 kHz
  EXPECT_THROW(DerivativeFilter{bad}, std::invalid_argument);
  bad = {};
  bad.zeta = -0.1;
  EXPECT_THROW(DerivativeFilter{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace lpvfe::estimation
