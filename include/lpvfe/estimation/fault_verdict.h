#pragma once
// The verdict on one damper, per sample: what a user may conclude from alpha_hat at this instant.
//
//   not_excited     the excitation gate of the fault alarm (fault_alarm.h) is closed: over the last
//                   excitation_window seconds alpha was updated less than min_excited_fraction of the time
//                   (a sticking damper, a car at rest, |rho| < rho_eps). alpha_hat is then only held, so
//                   "healthy" would be a claim without evidence: it is never reported for such a damper.
//   healthy         excited, no alarm, no sign of a model error;
//   degraded        the fault alarm is raised (a loss 1 - alpha_hat above its threshold, persistently);
//   model_mismatch  alpha_hat persistently above 1 by more than mismatch_threshold while excited: a damper
//                   cannot deliver more than its healthy force, so the model the observer was designed with
//                   is not this damper's (parameters off, a force limit that is not there, a sensor in the
//                   wrong unit). The fix is a calibration (`lpvfe calibrate`), not a repair.
// Precedence: degraded > model_mismatch > not_excited > healthy. A raised alarm stays "degraded" while the
// gate is closed (the alarm holds its state: the last evidence was a fault).
// The mismatch test is the fault alarm mirrored about alpha = 1 (the same persistence, hysteresis and
// excitation gate), so both sides of 1 are judged by the same rules, behind the one gate. Allocation-free after
// construction. The per-sample logic is the run-time kernel's (src/kernel/lpvfe_kernel.c, lpvfe_verdict_step).
#include <vector>

#include "lpvfe/estimation/fault_alarm.h"

namespace lpvfe::estimation {

// The codes of the verdict_<estimator> columns of a run (sim/estimation_run.h).
enum class Verdict : int { kNotExcited = 0, kHealthy = 1, kDegraded = 2, kModelMismatch = 3 };
inline constexpr int kVerdictCount = 4;

// "not_excited", "healthy", "degraded", "model_mismatch".
const char* toString(Verdict verdict);

struct VerdictOptions {
  AlarmOptions alarm;               // the fault alarm (threshold, persistence, excitation gate)
  double mismatch_threshold = 0.1;  // alpha_hat above 1 + this (persistently, while excited): model_mismatch
};

struct VerdictState {
  Verdict verdict = Verdict::kNotExcited;
  AlarmState alarm;  // the fault alarm's state
};

class FaultVerdict {
 public:
  // Throws std::invalid_argument for bad options (fault_alarm.h's rules; mismatch_threshold in (0, 1) and
  // above the alarm's hysteresis).
  FaultVerdict(const VerdictOptions& options, double sample_time);
  void reset();
  VerdictState step(double alpha_hat, bool alpha_updating);
  // The kernel's constants: the gate, the alarm's counters and the mismatch test's (on 2 - alpha_hat).
  const lpvfe_verdict_design& kernelDesign() const { return design_; }

 private:
  lpvfe_verdict_design design_{};
  lpvfe_verdict_state state_{};
  std::vector<unsigned char> ring_;  // the excitation window, one bit per sample
};

}  // namespace lpvfe::estimation
