// The rate estimator: the centred cubic fit is exact for cubics, has zero phase, the stated gain and noise,
// delays the stream by exactly (window - 1) / 2 samples and passes a measured rate through; the causal
// method is the Tustin filter itself, undelayed.
#include "lpvfe/estimation/rate_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

namespace lpvfe::estimation {
namespace {

constexpr double kT = 1e-3;

SensorSample at(double z, double zs_ddot = 0.0) {
  SensorSample s;
  s.z_def = z;
  s.zs_ddot = zs_ddot;
  return s;
}

TEST(RateEstimator, DefaultIsAThirteenSampleCentredFitDelayedBySix) {
  const RateEstimator rate({}, kT);
  EXPECT_EQ(rate.window(), 13);
  EXPECT_EQ(rate.delay(), 6);
  double sum = 0.0, moment = 0.0;
  for (int j = -6; j <= 6; ++j) {
    EXPECT_DOUBLE_EQ(rate.coefficient(j), -rate.coefficient(-j));  // antisymmetric: zero phase, no DC
    sum += rate.coefficient(j);
    moment += rate.coefficient(j) * j * kT;
  }
  EXPECT_NEAR(sum, 0.0, 1e-9);
  EXPECT_NEAR(moment, 1.0, 1e-12);  // unit slope gain
}

TEST(RateEstimator, IsExactForACubicAndAlignsTheSampleItBelongsTo) {
  RateEstimator rate({}, kT);
  auto z = [](double t) { return 0.01 + 0.2 * t - 3.0 * t * t + 40.0 * t * t * t; };
  auto v = [](double t) { return 0.2 - 6.0 * t + 120.0 * t * t; };
  rate.step(at(z(0.0), 0.0));
  for (int k = 1; k < 200; ++k) {
    const double t = k * kT;
    const SensorSample& out = rate.step(at(z(t), static_cast<double>(k)));
    if (k < 12) continue;  // the window is still partly the at-rest start
    const double aligned_t = (k - 6) * kT;
    ASSERT_EQ(out.zs_ddot, static_cast<double>(k - 6)) << k;  // every field comes from sample k - 6
    ASSERT_DOUBLE_EQ(out.z_def, z(aligned_t)) << k;
    ASSERT_NEAR(out.z_def_dot, v(aligned_t), 1e-9) << k;
  }
}

TEST(RateEstimator, StartsAtRestAndPassesAMeasuredRateThrough) {
  RateEstimator rate({}, kT);
  for (int k = 0; k < 20; ++k) ASSERT_EQ(rate.step(at(0.02)).z_def_dot, 0.0);  // a constant: rate 0 from the start
  rate.reset();
  for (int k = 0; k < 30; ++k) {
    SensorSample s = at(0.001 * k);
    s.z_def_dot = 100.0 + k;  // measured (deliberately inconsistent with z_def)
    ASSERT_EQ(rate.step(s).z_def_dot, k < 6 ? 100.0 : 100.0 + (k - 6)) << k;
  }
}

TEST(RateEstimator, ResponseIsRealAndMatchesTheStatedGainsAtWheelHop) {
  const RateEstimator rate({}, kT);
  for (double f : {1.0, 8.0, 37.0, 50.0}) EXPECT_NEAR(rate.relativeResponse(f).imag(), 0.0, 1e-12) << f;
  EXPECT_NEAR(rate.relativeResponse(8.0).real(), 1.0, 1e-4);
  EXPECT_NEAR(rate.relativeResponse(37.0).real(), 0.9912, 1e-3);  // rate_estimator.h
  EXPECT_NEAR(rate.relativeResponse(50.0).real(), 0.9721, 1e-3);
  // The causal 70 Hz filter lags by 46 degrees at 37 Hz (derivative_filter.h).
  RateOptions causal;
  causal.method = RateOptions::Method::kCausal;
  EXPECT_NEAR(std::arg(RateEstimator(causal, kT).relativeResponse(37.0)) * 180 / std::numbers::pi, -46.0, 3.0);
}

TEST(RateEstimator, NoiseGainMatchesAMonteCarloRun) {
  RateEstimator rate({}, kT);
  EXPECT_NEAR(std::sqrt(rate.whiteNoiseGain()), 189.33, 0.01);  // 1/s, rate_estimator.h
  std::mt19937 generator(5);
  std::normal_distribution<double> noise(0.0, 1e-4);
  double sum = 0.0;
  const int n = 200000;
  for (int k = 0; k < n; ++k) {
    const double v = rate.step(at(noise(generator))).z_def_dot;
    if (k >= 20) sum += v * v;
  }
  EXPECT_NEAR(std::sqrt(sum / (n - 20)) / (1e-4 * std::sqrt(rate.whiteNoiseGain())), 1.0, 0.01);
}

TEST(RateEstimator, CausalMethodIsTheTustinFilterUndelayed) {
  RateOptions options;
  options.method = RateOptions::Method::kCausal;
  RateEstimator rate(options, kT);
  DerivativeFilter filter(DerivativeFilterOptions{});
  EXPECT_EQ(rate.delay(), 0);
  for (int k = 0; k < 100; ++k) {
    const double z = 0.01 * std::sin(2 * std::numbers::pi * 6.0 * k * kT);
    ASSERT_EQ(rate.step(at(z)).z_def_dot, filter.step(z)) << k;
  }
  EXPECT_EQ(rate.whiteNoiseGain(), filter.whiteNoiseGain());
}

TEST(RateEstimator, WindowFollowsTheSampleTimeAndBadOptionsAreRefused) {
  EXPECT_EQ(RateEstimator({}, 5e-3).window(), 5);   // 12 ms at 200 Hz: at least 5 samples
  EXPECT_EQ(RateEstimator({}, 1e-2).window(), 5);   // 100 Hz: the causal filter's 70 Hz cutoff is not in the way
  EXPECT_EQ(RateEstimator({}, 5e-4).window(), 25);  // 12 ms at 2 kHz
  EXPECT_THROW(RateEstimator({}, 2.5e-4), std::invalid_argument);  // 48 samples > kMaxWindow
  EXPECT_THROW(RateEstimator({}, 0.0), std::invalid_argument);
  RateOptions bad;
  bad.centred_span = -1.0;
  try {
    RateEstimator rate(bad, kT);
    FAIL() << "a negative span was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("centred_span"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lpvfe::estimation
