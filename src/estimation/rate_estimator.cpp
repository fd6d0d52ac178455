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
    // c_j for j = 0..h (c_0 = 0; c_{-j} = -c_j, applied to differences by the kernel).
    for (int j = 0; j <= delay_; ++j) {
      const double jd = j;
      design_.coefficients[j] = (s6 * jd - s4 * jd * jd * jd) / determinant;
    }
  }
  design_.centred = options.method == RateOptions::Method::kCentred ? 1 : 0;
  design_.window = static_cast<unsigned>(window_);
  design_.delay = static_cast<unsigned>(delay_);
  design_.filter = causal_.kernelDesign();
  reset();
}

void RateEstimator::reset() { lpvfe_rate_reset(&state_); }

lpvfe_input toKernel(const SensorSample& sample) {
  lpvfe_input in{};
  in.z_def = sample.z_def;
  in.zs_ddot = sample.zs_ddot;
  in.d_c = sample.d_c;
  in.has_z_def_dot = std::isfinite(sample.z_def_dot) ? 1 : 0;
  in.z_def_dot = in.has_z_def_dot ? sample.z_def_dot : 0.0;
  return in;
}

SensorSample fromKernel(const lpvfe_input& sample) {
  SensorSample out;
  out.z_def = sample.z_def;
  out.zs_ddot = sample.zs_ddot;
  out.d_c = sample.d_c;
  out.z_def_dot = sample.z_def_dot;
  return out;
}

const SensorSample& RateEstimator::step(const SensorSample& raw) {
  const lpvfe_input in = toKernel(raw);
  aligned_ = fromKernel(*lpvfe_rate_step(&design_, &state_, &in));
  return aligned_;
}

double RateEstimator::whiteNoiseGain() const {
  if (options_.method == RateOptions::Method::kCausal) return causal_.whiteNoiseGain();
  double sum = 0.0;
  for (int j = -delay_; j <= delay_; ++j) sum += coefficient(j) * coefficient(j);  // in this order: rate_freeze's bits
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
