#include "lpvfe/sim/metrics.h"

#include <algorithm>
#include <cmath>

namespace lpvfe::sim {

MetricsAccumulator::MetricsAccumulator(double window_start, double window_end)
    : window_start_(window_start), window_end_(window_end), tail_start_(window_end - 0.2 * (window_end - window_start)) {}

void MetricsAccumulator::add(double t, double alpha, double alpha_hat, bool alarm, double onset) {
  const double error = alpha_hat - alpha;
  if (t >= window_start_ && t <= window_end_) {
    squares_ += error * error;
    ++count_;
    if (t >= tail_start_) {
      tail_sum_ += error;
      ++tail_count_;
    }
  }
  if (t <= window_end_ && std::abs(error) > 0.05) last_outside_ = t;
  const bool rising = alarm && (samples_ == 0 || !previous_alarm_);
  if (rising && t < onset) ++m_.false_alarms;
  // Detected at the first sample at or after the onset where the alarm is up, rising or not: an alarm
  // raised falsely before the onset and still up at it reports the fault (delay ~0) rather than hiding
  // it, so a lower threshold never detects less (the campaign's ROC is monotone).
  if (alarm && t >= onset && std::isnan(m_.detect_delay)) m_.detect_delay = t - onset;
  previous_alarm_ = alarm;
  if (samples_ == 0) t_first_ = t;
  if (samples_ == 1) t_second_ = t;
  t_last_ = t;
  ++samples_;
}

EstimatorMetrics MetricsAccumulator::finish(double last_change) const {
  EstimatorMetrics m = m_;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  m.rmse = count_ > 0 ? std::sqrt(squares_ / static_cast<double>(count_)) : nan;
  m.bias_end = tail_count_ > 0 ? tail_sum_ / static_cast<double>(tail_count_) : nan;
  if (std::isfinite(last_change)) {
    // Settled for good when the last sample outside +-0.05 (at or after the last change) is followed by
    // samples inside until the end.
    const double last_outside = last_outside_ >= last_change ? last_outside_ : -std::numeric_limits<double>::infinity();
    const double dt = samples_ > 1 ? t_second_ - t_first_ : 0.0;
    const double last_sample = std::min(window_end_, t_last_);
    if (last_outside == -std::numeric_limits<double>::infinity()) m.settle_time = 0.0;
    else if (last_outside + 0.5 * dt >= last_sample) m.settle_time = nan;  // still outside at the end
    else m.settle_time = last_outside + dt - last_change;
  }
  return m;
}

EstimatorMetrics computeMetrics(const io::TimeSeries& run, const std::string& estimator, double window_start,
                                double window_end, double onset, double last_change, const std::string& suffix) {
  const auto& t = run.column("t");
  const auto& alpha = run.column("alpha" + suffix);
  const auto& alpha_hat = run.column("alpha_hat_" + estimator + suffix);
  const auto& alarm = run.column("alarm_" + estimator + suffix);
  MetricsAccumulator metrics(window_start, window_end);
  for (std::size_t k = 0; k < t.size(); ++k) metrics.add(t[k], alpha[k], alpha_hat[k], alarm[k] > 0.5, onset);
  return metrics.finish(last_change);
}

void FaultTimingAccumulator::add(double t, double alpha) {
  if (alpha < 1.0 && !std::isfinite(timing_.onset)) timing_.onset = t;
  if (samples_ > 0 && alpha != alpha_previous_ && (samples_ < 2 || alpha_previous_ == alpha_before_)) timing_.last_change = t_previous_;
  alpha_before_ = alpha_previous_;
  alpha_previous_ = alpha;
  t_previous_ = t;
  ++samples_;
}

FaultTiming FaultTimingAccumulator::finish() const {
  FaultTiming timing = timing_;
  if (std::isfinite(timing.onset) && !std::isfinite(timing.last_change)) timing.last_change = timing.onset;
  return timing;
}

FaultTiming faultTiming(const std::vector<double>& t, const std::vector<double>& alpha) {
  FaultTimingAccumulator timing;
  for (std::size_t k = 0; k < t.size(); ++k) timing.add(t[k], alpha[k]);
  return timing.finish();
}

}  // namespace lpvfe::sim
