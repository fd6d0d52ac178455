#pragma once
// Accuracy and detection metrics of one estimator against the true alpha (docs/interfaces.md):
//   rmse          sqrt(mean (alpha_hat - alpha)^2) over the metrics window
//   bias_end      mean(alpha_hat - alpha) over the last fifth of the window
//   settle_time   from the start of the last change of alpha (a step's time, a ramp's start) until
//                 |alpha_hat - alpha| <= 0.05 for good (to the end of the window); NaN if it never settles,
//                 and NaN for a fault-free run
//   detect_delay  fault onset to the first sample at or after it with the alarm up (0 if a false alarm is
//                 still up at the onset), s; NaN if none (or no fault)
//   false_alarms  alarms raised (rising edges) before the onset, or anywhere in a fault-free run
#include <cstddef>
#include <limits>
#include <vector>
#include <string>

#include "lpvfe/io/time_series.h"

namespace lpvfe::sim {

struct EstimatorMetrics {
  double rmse = 0.0;
  double bias_end = 0.0;
  double settle_time = std::numeric_limits<double>::quiet_NaN();
  double detect_delay = std::numeric_limits<double>::quiet_NaN();
  int false_alarms = 0;
};

// The onset (first time alpha < 1) and the start of the last change of a recorded alpha column; +inf if
// alpha stays 1. For logs whose fault is known only through the alpha column.
struct FaultTiming {
  double onset = std::numeric_limits<double>::infinity();
  double last_change = std::numeric_limits<double>::infinity();
};
// The metrics in one pass, one sample at a time (a streamed log: sim/streaming_estimate.h), giving exactly
// computeMetrics' numbers (the same sums in the same order). The window must be known before the first
// sample; the fault's onset may be learnt on the way (`onset_so_far`: +inf until alpha first drops below 1,
// which is all the false-alarm and delay counts need), the last change only at the end (settle_time keeps
// the last sample outside +-0.05, which is the last one at or after the last change, if any is).
class MetricsAccumulator {
 public:
  MetricsAccumulator(double window_start, double window_end);
  void add(double t, double alpha, double alpha_hat, bool alarm, double onset_so_far);
  EstimatorMetrics finish(double last_change) const;

 private:
  double window_start_, window_end_, tail_start_;
  EstimatorMetrics m_;
  double squares_ = 0.0, tail_sum_ = 0.0;
  std::size_t count_ = 0, tail_count_ = 0, samples_ = 0;
  double last_outside_ = -std::numeric_limits<double>::infinity();
  double t_first_ = 0.0, t_second_ = 0.0, t_last_ = 0.0;
  bool previous_alarm_ = false;
};

// faultTiming one sample at a time.
class FaultTimingAccumulator {
 public:
  void add(double t, double alpha);
  double onsetSoFar() const { return timing_.onset; }
  FaultTiming finish() const;

 private:
  FaultTiming timing_;
  std::size_t samples_ = 0;
  double t_previous_ = 0.0, alpha_previous_ = 0.0, alpha_before_ = 0.0;
};

// `onset` and `last_change` (s) describe the true fault (+inf for none); `suffix` selects a corner.
EstimatorMetrics computeMetrics(const io::TimeSeries& run, const std::string& estimator, double window_start,
                                double window_end, double onset, double last_change, const std::string& suffix = "");

FaultTiming faultTiming(const std::vector<double>& t, const std::vector<double>& alpha);

}  // namespace lpvfe::sim
