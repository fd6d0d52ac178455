#include "lpvfe/estimation/rate_estimator.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace lpvfe::estimation {
namespace {

DerivativeFilterOptions causalAt(DerivativeFilterOptions filter, double sample_time) {
  filter.sample_time = sample_time;
  return filter;
}

int centredWindow(double span, double sample_time) {
  if (!(span > 0.0) || !std::isfinite(span)) {
    throw std::invalid_argument("Rate estimator centred_span " + std::to_string(span) + " s must be > 0.");
  }
  const double samples = span / sample_time;
  if (samples > RateEstimator::kMaxWindow) {
    throw std::invalid_argument("Rate estimator centred_span " + std::to_string(span) + " s needs more than " +
                                std::to_string(RateEstimator::kMaxWindow) + " samples at T = " +
                                std::to_string(sample_time) + " s.");
  }
  const int half = std::max(2, static_cast<int>(std::lround(samples / 2.0)));  // window 2 half + 1 >= 5
  return 2 * half + 1;
}

}  // namespace

RateEstimator::RateEstimator(const RateOptions& options, double sample_time)
    : options_(options),
      sample_time_(sample_time),
      // Only the causal method uses (and validates) the filter: its 70 Hz default cutoff would refuse a log
      // sampled below 140 Hz that the centred fit handles.
      causal_(options.method == RateOptions::Method::kCausal ? causalAt(options.causal, sample_time)
                                                              : DerivativeFilterOptions{}) {
  if (!(sample_time > 0.0) || !std::isfinite(sample_time)) {
    throw std::invalid_argument("Rate estimator sample_time " + std::to_string(sample_time) + " s must be > 0.");
  }
  if (options.method == RateOptions::Method::kCentred) {
    window_ = centredWindow(options.centred_span, sample_time);
    delay_ = (window_ - 1) / 2;
    double s2 = 0.0, s4 = 0.0, s6 = 0.0;
    for (int j = -delay_; j <= delay_; ++j) {
      const double j2 = static_cast<double>(j) * j;
      s2 += j2;
      s4 += j2 * j2;
      s6 += j2 * j2 * j2;
    }
    const double determinant = (s2 * s6 - s4 * s4) * sample_time;
    for (int j = -delay_; j <= delay_; ++j) {
      const double jd = j;
      coefficients_[static_cast<std::size_t>(j + delay_)] = (s6 * jd - s4 * jd * jd * jd) / determinant;
    }
  }
  reset();
}

void RateEstimator::reset() {
  causal_ = DerivativeFilter(causal_.options());
  started_ = false;
  newest_ = 0;
}

const SensorSample& RateEstimator::step(const SensorSample& raw) {
  if (options_.method == RateOptions::Method::kCausal) {
    const double filtered = causal_.step(raw.z_def);
    aligned_ = raw;
    if (!std::isfinite(raw.z_def_dot)) aligned_.z_def_dot = filtered;
    return aligned_;
  }
  if (!started_) {
    ring_.fill(raw);  // at rest on the first sample
    started_ = true;
  }
  newest_ = (newest_ + 1) % window_;
  ring_[static_cast<std::size_t>(newest_)] = raw;
  // v = sum_{j=1..h} c_j (z[c + j] - z[c - j]) around the centre c = k - h: the antisymmetric weights
  // applied to differences, so a constant (or a large static offset) cancels exactly.
  const int centre = (newest_ + window_ - delay_) % window_;
  double rate = 0.0;
  for (int j = 1; j <= delay_; ++j) {
    const double ahead = ring_[static_cast<std::size_t>((centre + j) % window_)].z_def;
    const double behind = ring_[static_cast<std::size_t>((centre - j + window_) % window_)].z_def;
    rate += coefficient(j) * (ahead - behind);
  }
  aligned_ = ring_[static_cast<std::size_t>(centre)];
  if (!std::isfinite(aligned_.z_def_dot)) aligned_.z_def_dot = rate;
  return aligned_;
}

double RateEstimator::whiteNoiseGain() const {
  if (options_.method == RateOptions::Method::kCausal) return causal_.whiteNoiseGain();
  double sum = 0.0;
  for (int i = 0; i < window_; ++i) sum += coefficients_[static_cast<std::size_t>(i)] * coefficients_[static_cast<std::size_t>(i)];
  return sum;
}

std::complex<double> RateEstimator::relativeResponse(double frequency_hz) const {
  const double w = 2.0 * std::numbers::pi * frequency_hz;
  const std::complex<double> exact(0.0, w);
  if (options_.method == RateOptions::Method::kCausal) return causal_.frequencyResponse(frequency_hz) / exact;
  // z[k - h + j] = e^{j w (t + j T)} relative to the aligned time t.
  std::complex<double> response = 0.0;
  for (int j = -delay_; j <= delay_; ++j) response += coefficient(j) * std::polar(1.0, w * j * sample_time_);
  return response / exact;
}

}  // namespace lpvfe::estimation
