#pragma once
// Calibration of the ER damper model without a force sensor (`lpvfe calibrate`): the damper parameters from
// a drive in which the damper is known to be healthy, measured with only the car's own sensors (t, z_def,
// zs_ddot, d_c and, if logged, z_def_dot).
//
// Equations (docs/conventions.md). The sprung mass obeys m_s z_s'' = -F_spring(z_def) - u_f, where
// u_f = alpha F_ER is the delivered damper force and F_spring = k_s z_def (+ k_s3 z_def^3 + bump stop,
// vehicle::springForce). With the damper healthy, alpha = 1, the two sensors give the damper force
// algebraically, sample by sample:
//     F_damper = -(m_s zs_ddot + F_spring(z_def)),          m_s and the spring from the vehicle file.
// That derived force is then the "measured" force of the identification (damper_identification.h, the
// same code: identifyDamper on a DamperLog whose force column is F_damper), which fits
//     tau dF/dt + F = sat(k_nom z_def + c_nom z_def_dot + beta1 d_c^beta2 sign(z_def_dot)),  |.| <= force_max
// including the choice between no force limit and a limit value.
//
// Noise. The derived force carries the sensors' noise: m_s n_a + k_s n_z (n_a on zs_ddot, n_z on z_def,
// the spring's local stiffness in place of k_s for a nonlinear spring), at most m_s sigma(zs_ddot) +
// k_s sigma(z_def) and sqrt((m_s sigma_a)^2 + (k_s sigma_z)^2) for independent white noises (0.11 + 0.14
// N, rss 0.18 N for the Soben-car with the default 0.05 m/s^2 and 0.1 mm). The z_def part is correlated with
// the model's own input z_def (errors in variables). The larger effect of a 0.1 mm deflection sensor is on
// the z_def_dot derived from it (the reversals, and the viscous term: ViscousRate in damper_identification.h).
//
// What errors in m_s and k_s do (the file's values m_s' = m_s (1 + e_m), k_s' = k_s (1 + e_k)):
//   F' = F_damper - e_m m_s zs_ddot - e_k k_s z_def   (linear spring)
//   - a common scale error, e_m = e_k = e (the whole force balance scaled): F' = (1 + e) F_damper. The
//     model is linear in (k_nom, c_nom, beta1, force_max) and the robust loss's scale follows the data,
//     so the calibration returns those (1 + e) times the truth and beta2, tau unchanged. An estimator
//     designed from the calibrated file computes the same scaled force balance, so alpha = F_true /
//     F_model is unchanged: the scale error is absorbed (the observer's dynamics use the wrong m_s, which
//     only matters through the road and unsprung-mass model, not through the force ratio).
//   - a k_s error alone: -e_k k_s z_def is a spring-like force, but unlagged, while the model's k_nom z_def
//     goes through the lag tau: it is not absorbed by k_nom alone and spreads over k_nom, c_nom, beta1,
//     tau with an equally good fit (measured, 2 % low k_s: k_nom -2.7 N/m, c_nom +1.8 %, tau +2.4 %). Under a
//     fault the misattributed part is moreover not scaled by alpha.
//   - an m_s error alone: -e_m m_s zs_ddot is an inertial force the damper model has no term for; it is
//     spread over all parameters (mostly c_nom, beta1 and tau, as zs_ddot is dominated by the damper and
//     spring forces themselves), and not absorbed.
// Units: SI (m, m/s, m/s^2, N, N/m, kg, s); d_c a fraction in [0, 1].
//
// Errors: lpvfe::InputError naming the file and the column (and the row): a missing t, z_def, zs_ddot or
// d_c column, a non-finite value, everything makeDamperLog checks (damper_log.h).
#include <string>
#include <vector>

#include "lpvfe/ident/damper_identification.h"
#include "lpvfe/ident/damper_log.h"
#include "lpvfe/io/time_series.h"
#include "lpvfe/vehicle/parameters.h"

namespace lpvfe::ident {

// The identification settings a calibration starts from, per rate (CalibrationOptions::estimator_rate):
// - the estimator's rate (true, the default): identify's own defaults. That calibration exists to fit the
//   model as the observer will run it, through the uncertain samples with their noisy sign, and k_nom free
//   absorbs part of the model error the noisy rate leaves (held at 10 %, beta1 went from within 5 % to
//   +7 % on the calibrate CLI test's drive).
// - the filter's rate (false: the physical parameters):
//   - uncertain_sign_threshold = 2: the model restarts from the derived force where |z_def_dot| is below
//     2x its noise (damper_identification.h, "Uncertain sign"). With a 0.1 mm deflection sensor the rate's
//     sign is a coin toss near every reversal and wherever the damper sticks; without the restarts c_nom,
//     beta1 and beta2 came out 2-5 % high on a 4 mm drive and 4-9 % on a 3.5 mm one (where it sticks
//     more); with them all four are within 2 % on drives of 3 to 5 mm (docs/identification.md). Not on
//     the estimator's rate: measured on the stress campaign, restarts there took the hysteretic
//     (Bouc-Wen) damper's fault-free LPV bias from -0.010 to +0.036 (they fit beta1 to the strokes
//     between reversals, 28 N against 36 N, and the observer then runs that weaker model through the
//     reversals as well);
//   - max_relative_standard_error = 0.1: a parameter the drive determines only to worse than 10 % is held
//     at the vehicle file's value, and said so, rather than written as if measured (k_nom from a 0.1 mm
//     sensor: its term is 0.2-0.4 N, standard errors of 10-25 %, errors of up to 2 of them).
IdentificationOptions calibrationIdentificationDefaults(bool estimator_rate);

struct CalibrationOptions {
  // prior_source: the vehicle file. Set estimator_rate first, then calibrationIdentificationDefaults(it).
  IdentificationOptions identification = calibrationIdentificationDefaults(true);
  DamperLogOptions log;                  // derivative cutoff; the force column is the derived force
  std::string acceleration_column = "zs_ddot";  // m/s^2
  // Without a logged z_def_dot: true (default) takes the rate the run-time estimator itself computes, the
  // centred 12 ms cubic fit of estimation/rate_estimator.h, aligned to its sample; false lets the
  // identification derive its own (zero-phase filter, damper_log.h). Why the estimator's: the observer
  // will evaluate the damper model on exactly that rate, so a calibration on it is consistent with the
  // observer (its small gain and sign errors at reversals are absorbed, not turned into alpha errors),
  // and the fit is far less noisy than with the chord slope of a 0.1 mm sensor (measured on the stress
  // campaign's calibration drive: docs/identification.md).
  bool estimator_rate = true;
  // Before the fit: the log held against the vehicle's force balance (sim/log_sanity.h), which refuses a
  // column in g or mm or one sensor reversed, naming it. After the fit: a fit below min_fit_percent (the share
  // of the derived force the model explains, 100 (1 - nrmse)) is refused rather than written as a calibration.
  bool check_units = true;
  double min_fit_percent = 50.0;
  // The command whose --scale the unit check's message offers as the fix ("lpvfe calibrate"); "" names the
  // factor instead ("zs_ddot x 9.80665"), for a caller without that option.
  std::string fix_command;
};

struct CalibrationResult {
  IdentificationResult identification;  // force_measured is the derived force
  double m_s = 0.0;                     // kg, from the vehicle file
  double k_s = 0.0;                     // N/m, from the vehicle file
  bool nonlinear_spring = false;        // the file's spring has k_s3 or bump stops (used as given)
  // Sensor noise estimated from the log's second differences (damper_log.h): sigma(z_def) is reliable;
  // sigma(zs_ddot) = 1.4826 MAD of the second differences / sqrt(6) still contains the signal's curvature
  // (wheel hop), so it is an upper estimate.
  double z_def_noise = 0.0;             // m
  double zs_ddot_noise = 0.0;           // m/s^2
  double force_noise_bound = 0.0;       // m_s sigma_a + k_s sigma_z, N
  double force_noise_rss = 0.0;         // sqrt((m_s sigma_a)^2 + (k_s sigma_z)^2), N
};

// F_damper = -(m_s zs_ddot + F_spring(z_def)) sample by sample, N.
std::vector<double> derivedDamperForce(const std::vector<double>& z_def, const std::vector<double>& zs_ddot,
                                       const vehicle::VehicleParameters& vehicle);

// The calibration: the derived force, then identifyDamper (series overload: the derivative cutoff is chosen
// from the data unless options.log gives one) with the vehicle file's damper as the prior.
CalibrationResult calibrateDamper(const io::TimeSeries& series, const vehicle::VehicleParameters& vehicle,
                                  const CalibrationOptions& options = {});

// `vehicle_text` (a vehicle file's whole text) with its [damper] table replaced by `damper_table` (which
// starts with its own "[damper]" header line): every other table and comment is kept as it is, including
// a comment block that directly precedes the next table's header. InputError naming `source` if the text
// has no [damper] header line (an inline table or dotted damper keys cannot be replaced in place).
std::string replaceDamperTable(const std::string& vehicle_text, const std::string& damper_table,
                               const std::string& source);

}  // namespace lpvfe::ident
