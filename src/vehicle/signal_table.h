#pragma once
// Internal helper of the vehicle module (not a public header): a sampled scalar signal v(t) read from a
// two-column slice of a CSV file, shared by the file variants of the road, PWM and fault signals.
//
// File format (docs/interfaces.md, "Time series"): a header row naming the columns, then one row per sample,
// comma separated, SI units. The columns are found by name, so any log that has `t` and the wanted column
// (e.g. a full `t, z_def, zs_ddot, d_c` log used as a PWM file) works. Blank lines and lines starting with '#'
// are skipped. Every value must be a finite number and t must increase strictly. Any violation throws
// lpvfe::InputError naming the file, the line (1-based) and the bad text.
//
// Evaluation outside [t_front, t_back] holds the end values (a log describes only the time it covers).
#include <cstddef>
#include <string>
#include <vector>

namespace lpvfe::vehicle::detail {

struct SignalTable {
  std::string source;            // file path, for messages
  std::string column;            // name of the value column
  std::vector<double> t;         // s, strictly increasing, at least one sample
  std::vector<double> value;     // same length as t
  std::vector<std::size_t> line; // file line of each sample, for validation messages by the callers

  // Linear interpolation, held at the end values outside the covered time.
  double linear(double time) const;
  // Slope of the linear interpolant (0 outside; at a breakpoint, the slope of the segment that starts there).
  double slope(double time) const;
  // Zero-order hold: the value of the last sample at or before `time` (the first one before t_front).
  double held(double time) const;

 private:
  // Index i of the segment [t[i], t[i+1]) that contains `time`; requires t.size() >= 2 and t_front <= time < t_back.
  std::size_t segment(double time) const;
};

// Reads `path`. `what` names the signal for messages, e.g. "road file". Throws lpvfe::InputError.
SignalTable readSignalTable(const std::string& path, const std::string& value_column, const std::string& what);

}  // namespace lpvfe::vehicle::detail
