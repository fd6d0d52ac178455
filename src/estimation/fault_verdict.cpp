#include "lpvfe/estimation/fault_verdict.h"

namespace lpvfe::estimation {

const char* toString(Verdict verdict) {
  switch (verdict) {
    case Verdict::kNotExcited: return "not_excited";
    case Verdict::kHealthy: return "healthy";
    case Verdict::kDegraded: return "degraded";
    case Verdict::kModelMismatch: return "model_mismatch";
  }
  return "unknown";
}

AlarmOptions FaultVerdict::mirrored(const VerdictOptions& options) {
  AlarmOptions excess = options.alarm;
  excess.threshold = options.mismatch_threshold;
  return excess;
}

FaultVerdict::FaultVerdict(const VerdictOptions& options, double sample_time)
    : alarm_(options.alarm, sample_time), excess_(mirrored(options), sample_time) {}

void FaultVerdict::reset() {
  alarm_.reset();
  excess_.reset();
}

VerdictState FaultVerdict::step(double alpha_hat, bool alpha_updating) {
  VerdictState state;
  state.alarm = alarm_.step(alpha_hat, alpha_updating);
  // 1 - (2 - alpha_hat) = alpha_hat - 1: the excess over a healthy damper, judged like a loss.
  const bool excess = excess_.step(2.0 - alpha_hat, alpha_updating).active;
  if (state.alarm.active) {
    state.verdict = Verdict::kDegraded;
  } else if (excess) {
    state.verdict = Verdict::kModelMismatch;
  } else if (!state.alarm.verdict_available) {
    state.verdict = Verdict::kNotExcited;
  } else {
    state.verdict = Verdict::kHealthy;
  }
  return state;
}

}  // namespace lpvfe::estimation
