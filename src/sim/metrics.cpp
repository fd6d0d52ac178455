#include "lpvfe/sim/metrics.h"

#include <cmath>

namespace lpvfe::sim {

EstimatorMetrics computeMetrics(const io::TimeSeries& run, const std::string& estimator, double window_start,
                                double window_end, double onset, double last_change, const std::string& suffix) {
  const auto& t = run.column("t");
  const auto& alpha = run.column("alpha" + suffix);
  const auto& alpha_hat = run.column("alpha_hat_" + estimator + suffix);
  const auto& alarm = run.column("alarm_" + estimator + suffix);
  EstimatorMetrics m;
  double squares = 0.0, tail_sum = 0.0;
  std::size_t count = 0, tail_count = 0;
  const double tail_start = window_end - 0.2 * (window_end - window_start);
  double last_outside = -std::numeric_limits<double>::infinity();
  bool any_in_window = false;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double error = alpha_hat[k] - alpha[k];
    if (t[k] >= window_start && t[k] <= window_end) {
      squares += error * error;
      ++count;
      any_in_window = true;
      if (t[k] >= tail_start) {
        tail_sum += error;
        ++tail_count;
      }
    }
    if (t[k] >= last_change && t[k] <= window_end && std::abs(error) > 0.05) last_outside = t[k];
    const bool active = alarm[k] > 0.5;
    const bool rising = active && (k == 0 || alarm[k - 1] <= 0.5);
    if (rising && t[k] < onset) ++m.false_alarms;
    // Detected at the first sample at or after the onset where the alarm is up, rising or not: an alarm
    // raised falsely before the onset and still up at it reports the fault (delay ~0) rather than hiding
    // it, so a lower threshold never detects less (the campaign's ROC is monotone).
    if (active && t[k] >= onset && std::isnan(m.detect_delay)) m.detect_delay = t[k] - onset;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  m.rmse = any_in_window ? std::sqrt(squares / static_cast<double>(count)) : nan;
  m.bias_end = tail_count > 0 ? tail_sum / static_cast<double>(tail_count) : nan;
  if (std::isfinite(last_change)) {
    // Settled for good when the last sample outside +-0.05 is followed by samples inside until the end.
    const double dt = t.size() > 1 ? t[1] - t[0] : 0.0;
    const double last_sample = std::min(window_end, t.back());
    if (last_outside == -std::numeric_limits<double>::infinity()) m.settle_time = 0.0;
    else if (last_outside + 0.5 * dt >= last_sample) m.settle_time = nan;  // still outside at the end
    else m.settle_time = last_outside + dt - last_change;
  }
  return m;
}

FaultTiming faultTiming(const std::vector<double>& t, const std::vector<double>& alpha) {
  FaultTiming timing;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (alpha[k] < 1.0 && !std::isfinite(timing.onset)) timing.onset = t[k];
    if (k > 0 && alpha[k] != alpha[k - 1] && (k < 2 || alpha[k - 1] == alpha[k - 2])) timing.last_change = t[k - 1];
  }
  if (std::isfinite(timing.onset) && !std::isfinite(timing.last_change)) timing.last_change = timing.onset;
  return timing;
}

}  // namespace lpvfe::sim
