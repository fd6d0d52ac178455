#include "lpvfe/estimation/fault_verdict.h"

namespace lpvfe::estimation {

static_assert(static_cast<int>(Verdict::kNotExcited) == LPVFE_VERDICT_NOT_EXCITED && static_cast<int>(Verdict::kHealthy) == LPVFE_VERDICT_HEALTHY &&
                  static_cast<int>(Verdict::kDegraded) == LPVFE_VERDICT_DEGRADED &&
                  static_cast<int>(Verdict::kModelMismatch) == LPVFE_VERDICT_MODEL_MISMATCH,
              "the kernel's verdict codes are the library's");

const char* toString(Verdict verdict) {
  switch (verdict) {
    case Verdict::kNotExcited: return "not_excited";
    case Verdict::kHealthy: return "healthy";
    case Verdict::kDegraded: return "degraded";
    case Verdict::kModelMismatch: return "model_mismatch";
  }
  return "unknown";
}

FaultVerdict::FaultVerdict(const VerdictOptions& options, double sample_time) {
  // The alarm's checks, for its options and for the mirrored ones (the mismatch threshold in their place).
  const FaultAlarm alarm(options.alarm, sample_time);
  AlarmOptions excess = options.alarm;
  excess.threshold = options.mismatch_threshold;
  (void)FaultAlarm(excess, sample_time);
  design_.gate = alarm.gateDesign();
  design_.loss = alarm.countersDesign(options.alarm.threshold);
  design_.excess = alarm.countersDesign(options.mismatch_threshold);
  ring_.assign(lpvfe_gate_ring_bytes(&design_.gate), 0);
  reset();
}

void FaultVerdict::reset() { lpvfe_verdict_reset(&state_); }

VerdictState FaultVerdict::step(double alpha_hat, bool alpha_updating) {
  lpvfe_output out{};
  lpvfe_verdict_step(&design_, &state_, ring_.data(), alpha_hat, alpha_updating ? 1 : 0, &out);
  VerdictState state;
  state.verdict = static_cast<Verdict>(out.verdict);
  state.alarm.active = out.alarm_active != 0;
  state.alarm.verdict_available = out.verdict_available != 0;
  state.alarm.severity = out.severity;
  return state;
}

}  // namespace lpvfe::estimation
