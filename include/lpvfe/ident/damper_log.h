#pragma once
// A logged damper experiment, checked and ready for identification (damper_identification.h) or the fault
// mimic (fault_mimic.h): time t (s), deflection z_def (m), its rate z_def_dot (m/s), duty cycle d_c (fraction
// in [0, 1]) and the damper force a force sensor measured, F_ER (N).
//
// Where z_def_dot comes from. A `z_def_dot` column is used as measured. Otherwise it is derived from z_def
// with the project's filter (estimation::DerivativeFilter, H(s) = s wc^2 / (s^2 + 2 zeta wc s + wc^2)) used
// with zero phase: the mean of a forward pass and of a pass over the time-reversed samples (negated and
// reversed back). The forward pass is jw L(jw), the reversed one jw conj(L(jw)), so their mean is
// jw Re L(jw): no phase lag at all. Re L = (1 - r^2) / ((1 - r^2)^2 + 4 zeta^2 r^2) ~ 1 - (4 zeta^2 - 1) r^2
// (r = f / cutoff), so zeta = 0.5 makes the averaged gain maximally flat, 1 - Re L ~ r^4 (0.06 % at 11 Hz with
// a 70 Hz cutoff, against 2.4 % with the online filter's zeta = 0.7): the zero-phase mode uses zeta = 0.5. A
// flat gain matters because the sign of z_def_dot must switch at the right instant, and a sum of motions at
// several frequencies, each scaled differently, has its zero crossings moved. Why not the forward filter alone: its lag,
// 2 zeta / wc = 3.2 ms at 70 Hz, would be fitted as part of tau (tau ~ 15-20 ms: a 15-20 % bias).
// Identification is offline, so the non-causal filter costs nothing. `causal_rate` = true gives the plain
// forward filter instead: what a bench controller running in real time would see (fault mimic).
// The identification itself uses this derived rate only for the sign of the Coulomb term and the
// saturation test: the viscous term needs no differentiator (see damper_identification.h).
//
// Validation (lpvfe::InputError naming the file, the column and the row): the columns must exist, every value
// used must be finite, t must increase strictly, d_c must lie in [0, 1] (a value up to 100 most likely means
// a percentage: the message says so), and without a z_def_dot column t must be uniformly sampled (within
// 1 %: the filter has one sample time). Rows are counted as in a CSV file, the header being row 1 (so data
// sample i, from 0, is row i + 2); for a MAT file the message gives the sample number (from 1).
#include <cstddef>
#include <string>
#include <vector>

#include "lpvfe/io/time_series.h"

namespace lpvfe::ident {

struct DamperLogOptions {
  bool require_force = true;           // identification needs F_ER; the mimic does not
  bool require_duty = true;            // identification needs d_c; the mimic takes d_c_bar instead
  std::string force_column = "F_ER";   // the force-sensor column, N
  std::string duty_column = "d_c";     // the duty-cycle column, fraction
  double derivative_cutoff_hz = 0.0;   // derivative filter cutoff, Hz; 0: min(50 Hz, 0.2 / sample time)
  double derivative_zeta = 0.0;        // derivative filter damping ratio; 0: 0.5 zero-phase, 0.7 causal
  bool causal_rate = false;            // derive z_def_dot with the forward (causal) filter only
  // The white-noise standard deviation of a z_def_dot column the log brings, m/s (0: unknown, as for a
  // rate sensor). Calibration sets it for the run-time estimator's rate it adds (damper_calibration.h), so
  // the identification knows where that rate's sign is uncertain.
  double rate_column_noise = 0.0;
};

struct DamperLog {
  std::string source;               // file name, for messages
  std::vector<double> t;            // s, strictly increasing
  std::vector<double> z_def;        // m
  std::vector<double> z_def_dot;    // m/s: measured, or derived from z_def (rate_measured says which)
  std::vector<double> d_c;          // fraction in [0, 1]; empty unless required or present
  std::vector<double> force;        // N; empty unless required or present
  bool rate_measured = false;       // true: z_def_dot came from the log's column
  std::string rate_source;          // a sentence saying how z_def_dot was obtained
  double sample_time = 0.0;         // mean sample interval, s
  double derivative_cutoff_hz = 0.0;  // cutoff used when z_def_dot was derived, Hz (0 if measured)
  // Noise of the derived z_def_dot, m/s: sigma_z (estimated from the second differences of z_def, whose
  // signal part h^2 z'' is negligible at bench rates) times the filter's white-noise gain. For a z_def_dot
  // column: DamperLogOptions::rate_column_noise (0: unknown).
  double z_def_noise = 0.0;           // m
  double rate_noise = 0.0;            // m/s

  std::size_t size() const { return t.size(); }
};

// Checks and converts a time series (readTimeSeries) into a DamperLog. Throws lpvfe::InputError.
DamperLog makeDamperLog(const io::TimeSeries& series, const DamperLogOptions& options = {});
DamperLog readDamperLog(const std::string& path, const DamperLogOptions& options = {});

// z_def_dot from uniformly sampled z_def (m -> m/s) with estimation::DerivativeFilter, zero-phase (forward
// and reversed passes averaged) or causal (forward only). Throws std::invalid_argument for bad filter
// settings (cutoff at or above Nyquist).
std::vector<double> zeroPhaseRate(const std::vector<double>& z_def, double sample_time, double cutoff_hz,
                                  double zeta = 0.5);
// Output noise std per unit white input noise std of zeroPhaseRate / causalRate, 1/s. The zero-phase impulse
// response is (h_k - h_-k) / 2, whose sum of squares is (sum h_k^2 - h_0^2) / 2.
double zeroPhaseNoiseGain(double sample_time, double cutoff_hz, double zeta = 0.5);
double causalNoiseGain(double sample_time, double cutoff_hz, double zeta = 0.7);
// sigma of white noise on uniformly sampled z from its second differences: sqrt(mean (z_k+1 - 2 z_k + z_k-1)^2 / 6).
double whiteNoiseFromSecondDifferences(const std::vector<double>& z);
std::vector<double> causalRate(const std::vector<double>& z_def, double sample_time, double cutoff_hz,
                               double zeta = 0.7);

}  // namespace lpvfe::ident
