#pragma once
// PWM duty cycle d_c(t) of the ER damper's high-voltage driver, a fraction in [0, 1] (docs/paper-notes.md section 1).
//
//   constant  d_c(t) = c
//   steps     d_c(t) = d_i for t_i <= t < t_{i+1}; d_0 before t_0; the last value after the last step
//   file      CSV with a header row and columns t, d_c (any other columns are ignored, so a full log works):
//             held like steps (zero-order hold), not interpolated, because a duty cycle is a command that
//             changes at discrete instants, and a three-row file "0,0.1 / 20,0.25 / 40,0.1" must mean steps,
//             not ramps.
//   random    a random staircase for stress tests: from t = 0 the duty is held at a level L_i for a time
//             H_i, then jumps to L_{i+1}: L_i uniform in [random_min, random_max], H_i uniform in
//             [hold_min, hold_max]. Reproducible on every platform: the engine is std::mt19937(seed), whose
//             output the standard fixes, and each uniform u in [0, 1) is one 32-bit word w turned into
//             u = w / 2^32 by hand (std::uniform_real_distribution's algorithm differs between standard
//             libraries). Draw order: L_0, H_0, L_1, H_1, ... (one word each); L = min + (max - min) u,
//             H = hold_min + (hold_max - hold_min) u. The staircase is drawn until it covers `time_span`
//             (the constructor's argument; the last level is held after it); a longer span extends it
//             without changing the part already drawn.
// Every value is checked to lie in [0, 1]: lpvfe::InputError names the value, its time and (for a file) the
// file and line. Random: 0 <= random_min <= random_max <= 1 and 0 < hold_min <= hold_max, all finite.
#include <string>
#include <utility>
#include <vector>

#include "lpvfe/vehicle/signal_specs.h"

namespace lpvfe::vehicle {

class DutyCycleSignal {
 public:
  // `time_span` (s): how long the signal will be used; only the random kind needs it (> 0) and draws its
  // staircase to cover it. Throws lpvfe::InputError for an invalid spec.
  explicit DutyCycleSignal(const PwmSpec& spec, double time_span = 0.0);
  static DutyCycleSignal constant(double d_c);

  double at(double t) const;  // d_c, fraction in [0, 1]
  // Times at which d_c changes (step times, file sample times, the random staircase's jumps, starting at
  // 0); empty for a constant. An ODE integrator should stop at these instants rather than step across a
  // discontinuity.
  const std::vector<double>& switchTimes() const { return times_; }

 private:
  DutyCycleSignal() = default;
  std::vector<double> times_;   // strictly increasing
  std::vector<double> values_;  // same size; one value and no time for a constant
};

}  // namespace lpvfe::vehicle
