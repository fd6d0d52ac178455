#pragma once
// Loss-of-effectiveness fault alpha(t) in [0, 1] of one damper (1 healthy, 0 no damper force at all): the
// plant applies u_f = alpha * F_ER (docs/paper-notes.md section 1). With t0 = t_start, t1 = t_end, a = alpha_end:
//
//   none         alpha = 1
//   step         alpha = 1 for t < t0, a for t >= t0
//   ramp         alpha = 1 for t <= t0, 1 + (a - 1)(t - t0)/(t1 - t0) on [t0, t1], a for t >= t1
//                (t1 == t0 is a step)
//   first-order  alpha = 1 for t <= t0, a + (1 - a) exp(-(t - t0)/tc) for t >= t0 (tc = time_constant > 0)
//   file         CSV with a header row and columns t, alpha: linear interpolation (a fault develops
//                continuously; a ramp is two rows), held at the end values outside the file's span
//   intermittent alpha = a on [t0 + k P, t0 + k P + on) for k = 0, 1, 2, ..., 1 otherwise, with
//                P = on + off (on_time, off_time > 0): a damper that fails and recovers (a loose connector,
//                an overheating driver). Endless; FaultSpec::horizon only tells lastChangeStart() where
//                the run ends.
//
// All parameters and file values are validated (alpha in [0, 1], finite times, t_end >= t_start, tc > 0,
// on_time and off_time finite and > 0): lpvfe::InputError names the bad value (and for a file, the file
// and line).
#include <limits>
#include <memory>
#include <string>

#include "lpvfe/vehicle/signal_specs.h"

namespace lpvfe::vehicle {

class FaultProfile {
 public:
  explicit FaultProfile(const FaultSpec& spec);
  ~FaultProfile();
  FaultProfile(const FaultProfile&);
  FaultProfile& operator=(const FaultProfile&);
  FaultProfile(FaultProfile&&) noexcept;
  FaultProfile& operator=(FaultProfile&&) noexcept;

  double alpha(double t) const;
  // The time alpha starts to leave 1 (s); +infinity when alpha stays 1 (no fault, or alpha_end == 1). For a
  // file: the start of the first segment on which alpha drops below 1 (t_front if the file starts faulty).
  // Metrics use it: detect_delay counts from it, false alarms are those raised before it.
  double onset() const;
  // The time the last change of alpha starts (s), +infinity when alpha never changes: where settle_time
  // counts from (docs/interfaces.md). Equal to onset() except for files with several separate changes
  // and for the intermittent kind. Intermittent: the last transition (on or off) at or before
  // spec().horizon, so settle_time measures how fast the estimate follows the last jump of the run (t_start
  // if the horizon comes before t_start); +infinity when the horizon is infinite (no last change exists).
  double lastChangeStart() const;
  bool faulty() const { return onset() < std::numeric_limits<double>::infinity(); }
  const FaultSpec& spec() const { return spec_; }

 private:
  struct Table;
  FaultSpec spec_;
  std::unique_ptr<Table> table_;  // file kind only
  double onset_ = std::numeric_limits<double>::infinity();
  double last_change_ = std::numeric_limits<double>::infinity();
};

}  // namespace lpvfe::vehicle
