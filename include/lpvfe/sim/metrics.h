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
#include <limits>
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

// `onset` and `last_change` (s) describe the true fault (+inf for none); `suffix` selects a corner.
EstimatorMetrics computeMetrics(const io::TimeSeries& run, const std::string& estimator, double window_start,
                                double window_end, double onset, double last_change, const std::string& suffix = "");

// The onset (first time alpha < 1) and the start of the last change of a recorded alpha column; +inf if
// alpha stays 1. For logs whose fault is known only through the alpha column.
struct FaultTiming {
  double onset = std::numeric_limits<double>::infinity();
  double last_change = std::numeric_limits<double>::infinity();
};
FaultTiming faultTiming(const std::vector<double>& t, const std::vector<double>& alpha);

}  // namespace lpvfe::sim
