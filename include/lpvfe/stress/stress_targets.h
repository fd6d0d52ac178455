#pragma once
// The targets a stress campaign's results must meet (docs/estimation.md, "Stress campaign"), checked case
// by case for the LPV observer, and the comparison with the baselines over the campaign:
//   bias         |bias_end| <= 0.02 wherever alpha was updated at least 30 % of the time;
//   false alarm  none in a fault-free case;
//   detection    every loss of 0.2 or more alarmed within 2 s of its onset (of the time the true loss
//                reached 0.2: later than the start of a ramp);
//   excitation   a case whose alpha was updated less than the verdict gate's share never ends "healthy";
//   versus smo   LPV rmse below the sliding-mode estimator's in at least 90 % of the cases both ran;
//   versus ekf   LPV rmse within 10 % of the EKF's (or below) in at least 75 % of the cases both ran.
// A failed case (an error) is a miss of its own.
#include <string>
#include <vector>

#include "lpvfe/stress/stress_case.h"

namespace lpvfe::stress {

struct TargetSettings {
  double max_bias = 0.02;
  double min_excitation_for_bias = 0.3;
  double max_detect_delay = 2.0;  // s
  double min_excitation_for_verdict = 0.3;  // the verdict gate's min_excited_fraction
  double smo_share = 0.9;
  double ekf_rmse_ratio = 1.1;
  double ekf_share = 0.75;
};

struct TargetMiss {
  std::string case_name;  // empty for a campaign-wide target
  std::string target;     // "bias", "false_alarm", "detection", "excitation", "versus_smo", "versus_ekf", "error"
  std::string detail;
};

struct TargetReport {
  std::vector<TargetMiss> misses;
  int smo_compared = 0, smo_beaten = 0;  // cases with both rmse, LPV below SMO
  int ekf_compared = 0, ekf_matched = 0;  // cases with both rmse, LPV <= ekf_rmse_ratio x EKF
  bool met() const { return misses.empty(); }
};

TargetReport evaluateTargets(const std::vector<StressCaseResult>& results, const TargetSettings& settings = {});

}  // namespace lpvfe::stress
