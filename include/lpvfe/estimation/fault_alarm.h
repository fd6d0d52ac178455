#pragma once
// Fault detection on top of alpha_hat: threshold, persistence and an excitation gate.
//
//   loss = 1 - alpha_hat.  The alarm is raised when loss > threshold has held for `persistence` seconds
//   while the damper was excited, and cleared when loss < threshold - hysteresis has held as long.
//   Excitation gate: no verdict (neither raised nor cleared) unless, over the last `excitation_window`
//   seconds, alpha was being updated (|rho| >= rho_eps) at least `min_excited_fraction` of the time: with a
//   stuck or unexcited damper alpha_hat is only held, and a held value is no new evidence.
//   Severity: the loss averaged over the persistence window, when raised.
// Allocation-free after construction (a ring of bits over the window). The per-sample logic is the run-time
// kernel's (src/kernel/lpvfe_kernel.c: lpvfe_gate_step, lpvfe_counters_step), the one the generated C runs.
#include <vector>

#include "lpvfe_kernel.h"

namespace lpvfe::estimation {

struct AlarmOptions {
  double threshold = 0.1;          // loss of effectiveness that counts as a fault (alpha_hat < 0.9)
  double hysteresis = 0.03;
  double persistence = 1.0;        // s
  double excitation_window = 2.0;  // s
  double min_excited_fraction = 0.3;
};

struct AlarmState {
  bool active = false;
  bool verdict_available = false;  // the excitation gate is open
  double severity = 0.0;           // mean loss over the persistence window while active
};

class FaultAlarm {
 public:
  // Throws std::invalid_argument for a non-positive sample time or inconsistent options.
  FaultAlarm(const AlarmOptions& options, double sample_time);
  void reset();
  AlarmState step(double alpha_hat, bool alpha_updating);

  // The kernel's constants: the gate (window and the least excited count, samples) and the persistence
  // counters for `threshold` (the alarm's own, or the verdict's mismatch threshold).
  const lpvfe_gate_design& gateDesign() const { return gate_design_; }
  lpvfe_counters_design countersDesign(double threshold) const;

 private:
  AlarmOptions options_;
  double sample_time_;
  lpvfe_gate_design gate_design_{};
  lpvfe_counters_design counters_design_{};
  lpvfe_gate_state gate_{};
  lpvfe_counters_state counters_{};
  std::vector<unsigned char> ring_;  // the excitation window, one bit per sample
};

}  // namespace lpvfe::estimation
