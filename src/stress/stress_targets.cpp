#include "lpvfe/stress/stress_targets.h"

#include <cmath>

#include "lpvfe/number_text.h"

namespace lpvfe::stress {

TargetReport evaluateTargets(const std::vector<StressCaseResult>& results, const TargetSettings& settings) {
  TargetReport report;
  const auto miss = [&](const std::string& name, const std::string& target, const std::string& detail) {
    report.misses.push_back({name, target, detail});
  };
  for (const StressCaseResult& r : results) {
    if (!r.error.empty()) {
      miss(r.name, "error", r.error);
      continue;
    }
    const EstimatorOutcome* lpv = r.outcome("lpv");
    if (lpv == nullptr) {
      miss(r.name, "error", "the case did not run the LPV observer");
      continue;
    }
    const sim::EstimatorMetrics& m = lpv->metrics;
    const double excitation = lpv->verdicts.excitation;
    if (excitation >= settings.min_excitation_for_bias && !(std::abs(m.bias_end) <= settings.max_bias)) {
      miss(r.name, "bias", "bias_end " + numberText(m.bias_end, 3) + " at excitation " + numberText(excitation, 3));
    }
    if (!r.faulty && m.false_alarms > 0) miss(r.name, "false_alarm", std::to_string(m.false_alarms) + " false alarms");
    // Counted from when the loss reached the detectable size (a ramp crosses it after its start).
    const double delay = r.onset + m.detect_delay - r.detectable_onset;
    if (std::isfinite(r.detectable_onset) && !(delay <= settings.max_detect_delay)) {
      miss(r.name, "detection", "loss " + numberText(1.0 - r.smallest_alpha, 3) + " detected " +
                                    (std::isnan(delay) ? std::string("never") : numberText(delay, 3) + " s after it reached " +
                                                                                      numberText(kDetectableLoss, 2)));
    }
    if (excitation < settings.min_excitation_for_verdict && lpv->verdicts.final_verdict == estimation::Verdict::kHealthy) {
      miss(r.name, "excitation", "ends healthy with alpha updated " + numberText(100.0 * excitation, 3) + " % of the time");
    }
    // rmse of another estimator of this case, or NaN.
    const auto rmseOf = [&](const char* name) {
      const EstimatorOutcome* other = r.outcome(name);
      return other != nullptr ? other->metrics.rmse : std::nan("");
    };
    if (const double smo = rmseOf("smo"); std::isfinite(smo) && std::isfinite(m.rmse)) {
      ++report.smo_compared;
      if (m.rmse < smo) ++report.smo_beaten;
    }
    if (const double ekf = rmseOf("ekf"); std::isfinite(ekf) && std::isfinite(m.rmse)) {
      ++report.ekf_compared;
      if (m.rmse <= settings.ekf_rmse_ratio * ekf) ++report.ekf_matched;
    }
  }
  const auto share = [](int won, int compared) { return compared > 0 ? static_cast<double>(won) / compared : 1.0; };
  if (share(report.smo_beaten, report.smo_compared) < settings.smo_share) {
    miss("", "versus_smo", "LPV rmse below the sliding-mode's in " + std::to_string(report.smo_beaten) + " of " +
                               std::to_string(report.smo_compared) + " cases");
  }
  if (share(report.ekf_matched, report.ekf_compared) < settings.ekf_share) {
    miss("", "versus_ekf", "LPV rmse within 10 % of the EKF's in " + std::to_string(report.ekf_matched) + " of " +
                               std::to_string(report.ekf_compared) + " cases");
  }
  return report;
}

}  // namespace lpvfe::stress
