#pragma once
// Checks of a log against the gains file it is to be estimated with, after log_checks.h has made it
// structurally sound (columns, time base, held NaN samples):
//
// Sensor noise. The white-noise std of z_def and zs_ddot is estimated from the log itself, robustly, from
// the fourth differences d_k = z[k-2] - 4 z[k-1] + 6 z[k] - 4 z[k+1] + z[k+2]: for white noise of std sigma
// their std is sqrt(70) sigma, while a signal's part is (w T)^4 times its amplitude (3e-3 at the Soben-car's
// 37 Hz wheel hop at 1 kHz): sigma_hat = 1.4826 median|d| / sqrt(70), the median so that the odd spike or
// force jump does not count. The design assumed the gains file's [noise] z_def and zs_ddot; a log noisier
// than that by more than kNoiseWarningFactor gets a warning with the command that redesigns for it (the
// observer's H2 bound is for the design's noise; more noise is more variance and, through the rate estimate
// and the sign of the Coulomb term, bias).
//
// Units, by the consistency of the two sensors with the vehicle. With the damper delivering alpha F,
//   -(m_s zs_ddot + F_s(z_def)) = alpha F_ER(z_def, z_def_dot, d_c)          (docs/conventions.md)
// must hold for one alpha in [0, 1] up to noise and model error. For each reading of the columns (zs_ddot in
// m/s^2 or in g, z_def in m or in mm, and each of these with zs_ddot's sign flipped against z_def's: a sensor
// mounted or logged the other way round) the online damper model (estimation/online_damper_model.h) is run
// over the first kUnitCheckSpan seconds and alpha fitted by least squares over the samples where
// |rho| >= rho_eps; the relative residual ||lhs - alpha F|| / ||lhs|| says how well that reading fits. A
// log whose as-read residual is more than twice that of another reading, which itself fits (relative
// residual below 0.5, alpha in [0.2, 1.5]), is in the wrong unit: InputError naming the column, the unit
// it is in and the fix (`--scale COLUMN=FACTOR`). A magnitude test alone cannot tell 2 m/s^2 from 2 g, nor
// any test on one sensor a reversed sign; the vehicle can. (Which of the two sensors is reversed it cannot
// tell: flipping z_def fits exactly as flipping zs_ddot does, the forces being odd; the message gives both
// fixes. Both reversed is the same car seen upside down and is estimated correctly.) Too few excited samples: no verdict (the check is skipped, and says so).
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "lpvfe/io/gains_file.h"
#include "lpvfe/io/time_series.h"
#include "lpvfe/vehicle/parameters.h"

namespace lpvfe::sim {

inline constexpr double kNoiseWarningFactor = 2.0;
inline constexpr double kUnitCheckSpan = 60.0;  // s

struct SensorNoise {
  double z_def = 0.0;    // m
  double zs_ddot = 0.0;  // m/s^2
};

// White-noise std of the z_def and zs_ddot columns (with `suffix`). Columns must be finite (checkLog).
SensorNoise estimateSensorNoise(const io::TimeSeries& log, const std::string& suffix = "");
// Fourth-difference estimate of one uniformly sampled signal's white-noise std; 0 for fewer than 5 samples.
double whiteNoiseFromFourthDifferences(const std::vector<double>& signal);

// Warnings (empty if none) for a log noisier than the design by more than kNoiseWarningFactor; each names
// the column, both figures and the redesign command.
std::vector<std::string> noiseWarnings(const SensorNoise& noise, const io::GainsFile& gains, const std::string& suffix = "");

// How well one reading of the units fits the vehicle (see the header comment).
struct UnitFit {
  double zs_ddot_scale = 1.0;  // factor to m/s^2
  double z_def_scale = 1.0;    // factor to m
  double relative_residual = 0.0;
  double alpha = 0.0;          // the least-squares alpha of that reading
};
struct UnitCheck {
  bool decided = false;        // false: too few excited samples to tell
  std::vector<UnitFit> fits;   // as read first, then the alternatives
};

// The model the check holds the log against: a vehicle (its damper, m_s and spring), the log's sample time
// (s) and the force below which a sample is not used (N: the design's rho_eps, where the rate's sign and the
// force are least certain). `source` names the vehicle in messages; `command`, if not empty, is the command
// whose --scale the message offers as the fix.
struct UnitCheckModel {
  vehicle::VehicleParameters vehicle;
  double sample_time = 0.001;
  double rho_eps = 0.0;
  std::string source;
  std::string command;
};

// Throws lpvfe::InputError if a column is in the wrong unit or one sensor reversed; otherwise returns the fits.
UnitCheck checkUnits(const io::TimeSeries& log, const UnitCheckModel& model, const std::string& suffix = "");
// The same against a gains file's vehicle, sample time and rho_eps; the fix offered is `lpvfe estimate --scale`.
UnitCheck checkUnits(const io::TimeSeries& log, const io::GainsFile& gains, const std::string& suffix = "");

// The delay between the two sensors, by the same force balance: -(m_s zs_ddot[k + s] + F_s(z_def[k])) =
// alpha F_ER[k] fitted for each shift s of zs_ddot against z_def, |s| <= kMaxSensorLagSamples, with z_def,
// the rate and the model force as logged. (A 10 % scale error of zs_ddot or m_s also moves the best shift, by
// 0.9 ms; the warning says so.) A delay d > 0 (zs_ddot logged d samples late: another ECU, a bus,
// a low-pass filter on the accelerometer, whose group delay acts alike at the body's frequencies) fits best
// at s = d. It matters: the observer takes the two as simultaneous, and measured on a healthy Appendix-A
// drive alpha_hat reads -0.025 per ms of delay (5 ms: 0.86 and a false alarm; a 20 Hz low-pass on the
// accelerometer: 0.72). Sub-sample resolution from a parabola through the best shift's neighbours.
inline constexpr int kMaxSensorLagSamples = 20;
// A lag is reported when it is at least this many samples and the best shift's relative residual is below
// kSensorLagResidualRatio times the as-logged one.
inline constexpr double kMinReportedSensorLag = 0.5;
inline constexpr double kSensorLagResidualRatio = 0.8;

struct SensorLag {
  bool decided = false;      // enough excited samples (as for the units)
  double samples = 0.0;      // the best shift, sub-sample (> 0: zs_ddot late)
  double seconds = 0.0;      // samples x the sample time
  double residual_as_logged = 0.0, residual_at_best = 0.0;  // relative residuals of the two fits
  double alpha_as_logged = 0.0, alpha_at_best = 0.0;
  bool significant() const {
    return decided && std::abs(samples) >= kMinReportedSensorLag && residual_at_best < kSensorLagResidualRatio * residual_as_logged;
  }
};
SensorLag estimateSensorLag(const io::TimeSeries& log, const UnitCheckModel& model, const std::string& suffix = "");
SensorLag estimateSensorLag(const io::TimeSeries& log, const io::GainsFile& gains, const std::string& suffix = "");
// The warning for a significant lag (empty if none): the delay, both fits, what it does to alpha_hat, the fix.
std::string sensorLagWarning(const SensorLag& lag, const std::string& source, const std::string& suffix = "");

}  // namespace lpvfe::sim
