#pragma once
// PWM duty cycle d_c(t) of the ER damper's high-voltage driver, a fraction in [0, 1] (NOTES.md section 1).
//
//   constant  d_c(t) = c
//   steps     d_c(t) = d_i for t_i <= t < t_{i+1}; d_0 before t_0; the last value after the last step
//   file      CSV with a header row and columns t, d_c (any other columns are ignored, so a full log works):
//             held like steps (zero-order hold), not interpolated, because a duty cycle is a command that
//             changes at discrete instants, and a three-row file "0,0.1 / 20,0.25 / 40,0.1" must mean steps,
//             not ramps.
// Every value is checked to lie in [0, 1]: lpvfe::InputError names the value, its time and (for a file) the
// file and line.
#include <string>
#include <utility>
#include <vector>

#include "lpvfe/vehicle/signal_specs.h"

namespace lpvfe::vehicle {

class DutyCycleSignal {
 public:
  explicit DutyCycleSignal(const PwmSpec& spec);
  static DutyCycleSignal constant(double d_c);

  double at(double t) const;  // d_c, fraction in [0, 1]
  // Times at which d_c changes (step times, file sample times); empty for a constant. An ODE integrator
  // should stop at these instants rather than step across a discontinuity.
  const std::vector<double>& switchTimes() const { return times_; }

 private:
  DutyCycleSignal() = default;
  std::vector<double> times_;   // strictly increasing
  std::vector<double> values_;  // same size; one value and no time for a constant
};

}  // namespace lpvfe::vehicle
