#pragma once
// Fault detection on top of alpha_hat: threshold, persistence and an excitation gate.
//
//   loss = 1 - alpha_hat.  The alarm is raised when loss > threshold has held for `persistence` seconds
//   while the damper was excited, and cleared when loss < threshold - hysteresis has held as long.
//   Excitation gate: no verdict (neither raised nor cleared) unless, over the last `excitation_window`
//   seconds, alpha was being updated (|rho| >= rho_eps) at least `min_excited_fraction` of the time: with a
//   stuck or unexcited damper alpha_hat is only held, and a held value is no new evidence.
//   Severity: the loss averaged over the persistence window, when raised.
// Allocation-free after construction (a ring buffer of the window).
#include <vector>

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

 private:
  AlarmOptions options_;
  std::vector<unsigned char> excited_;  // ring buffer over the excitation window
  std::size_t next_ = 0, filled_ = 0, excited_count_ = 0;
  int persistence_samples_;
  int above_ = 0, below_ = 0;
  double loss_sum_ = 0.0;
  AlarmState state_;
};

}  // namespace lpvfe::estimation
