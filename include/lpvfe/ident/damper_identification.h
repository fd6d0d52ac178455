#pragma once
// Identification of the ER damper model (eqs 12-16, paper section 2.6) from a logged experiment: t, z_def,
// d_c and the force F_ER a force sensor measured (damper_log.h), by robust nonlinear least squares (Ceres).
//
// Model. tau dF/dt + F = u(t),  u = sat( k_nom z_def + c_nom z_def_dot + beta1 d_c^beta2 S(z_def_dot) ),
// |u| <= force_max (identified: "Force limit" below; or from the prior), S = sign (or tanh(v / v0) if the
// prior damper has a smooth_sign_velocity v0). Parameters theta = (k_nom, c_nom, beta1, beta2, tau) and the
// force limit L = force_max (+infinity: no limit).
//
// Discretisation of the lag (simulated over the whole log, F_0 = u_0): over [t_k, t_k+1], h = t_k+1 - t_k,
// the input u is taken linear between its values at the interval's ends (first-order hold) and the ODE is
// solved exactly for that input:
//   F_k+1 = a F_k + w0 u_k^start + w1 u_k^end,   a = e^(-h/tau),  w1 = 1 - tau (1 - a) / h,  w0 = 1 - a - w1.
// Why FOH and not the zero-order hold F_k+1 = a F_k + (1 - a) u_k: z_def moves continuously between samples;
// holding u delays it by h/2 on average, which the fit would absorb into tau (h/2 = 0.5 ms at 1 kHz, 3 % of
// tau = 15 ms). d_c, on the other hand, is a command the controller holds over [t_k, t_k+1) (as
// `lpvfe simulate` writes it), so both ends of interval k use d_c[k]: a duty step is not smeared.
// The viscous term needs no differentiator: through the lag, c s/(tau s + 1) z = (c/tau)(z - lag z), which is
// exact for z linear over each interval, where z_def_dot is the chord slope (z_k+1 - z_k)/h. So the FOH
// recursion uses the chord slope for c_nom z_def_dot (noise enters as c sigma_z / tau, small, and with no
// filter gain or phase error), and the zero-phase filtered z_def_dot (damper_log.h) only for S(z_def_dot) and
// the saturation test. A measured z_def_dot column is used as it is, for both. Where the sign flips inside an
// interval, the Coulomb step is placed at the zero of z_def_dot interpolated linearly and its lag integrated
// exactly on both sides (src/ident/lag_model.h): smearing it over the interval costs ~0.05-0.1 N rms.
//
// Uncertain sign (off unless uncertain_sign_threshold > 0; calibration turns it on). Where |z_def_dot| is
// below uncertain_sign_threshold times the rate's noise,
// the sign S of a derived (or noisy) rate is a coin toss, and so is the Coulomb term of the model; on a real
// damper those are also the samples where it sticks (the force is whatever holds the stroke still, not
// +-beta1 d_c^beta2). A model run through them with the noisy sign is wrong there and, through the lag, for
// ~3 tau after; that error is not zero-mean (the sign errors fall where the force reverses) and biased
// c_nom, beta1 and beta2 by 2-22 % on drives that stick (measured on the Soben-car calibration drives at
// 3.5 and 4 mm, 0.1 mm deflection noise; docs/identification.md). So at those samples the model state is
// restarted from the measured force (F_k := F_measured,k), the sample carries no residual, and the sign of
// the interval that leaves the run is that of the next certain sample (the reversal happened inside the
// run). The parameters are then identified from the strokes between, each starting from the measured
// force: the restart costs the derived force's noise (white, so no bias) and the information of the
// uncertain samples. Every residual statistic (MAD scale, s^2 with N - p, the long-run factor, rmse and
// fit_percent, the limit's n_eff) counts only the other samples. Why it is off for `identify`: a bench log
// (10 um deflection sensor) has few uncertain samples and a force sensor; there the restarts gain nothing
// and the restart from a noisy force value moved tau by 0.14 % on the synthetic bench log, outside its own
// 95 % interval (a standard error of 0.07 %).
//
// Fit. Residuals r_k = F_model,k - F_measured,k over every sample; automatic differentiation (ceres::Jet)
// through the recursion. Robust loss rho per sample: Ceres' LossFunction acts on a whole residual block's
// squared norm, and the recursion couples all samples into one block, so each residual is mapped to
// sign(r) sqrt(rho(r^2)), whose sum of squares is sum rho(r_k^2): the same objective, minimised by Ceres'
// Levenberg-Marquardt. Huber (default; scale 1.345 sigma) or Cauchy (2.385 sigma), with
// sigma = 1.4826 MAD of the residuals of the initial fit unless a scale is given; or plain squares.
// Bounds: k_nom >= 0, c_nom and beta1 > 0 (>= 1e-9), beta2 in [0.2, 5], tau in [1e-4, 1] s.
// Initial values: linear least squares in (k_nom, c_nom, beta1), which enter linearly through the lag
// (saturated samples left out), on a grid of (tau, beta2); the best grid point starts Ceres.
//
// Uncertainty: covariance of the free parameters from ceres::Covariance (DENSE_SVD) at the optimum, scaled
// by the residual variance s^2 = sum rho / (N - p) and by the residuals' long-run variance factor
// 1 + 2 sum_l (1 - l/(L+1)) rho_l (Bartlett window, L = 10 tau / h lags, at least 1): white residuals give 1,
// while model error (a reversal of z_def_dot placed a fraction of a sample off, unmodelled dynamics) is
// correlated over ~tau and would otherwise make the intervals overconfident. Standard errors are the
// diagonal's square roots, 95 % confidence intervals theta +- 1.96 se (asymptotic, Gaussian). Fit quality on the final model:
// nrmse = ||y - y_hat|| / ||y - mean y|| and fit_percent = 100 (1 - nrmse) (MATLAB's `compare` fit), y the
// measured force.
//
// Identifiability. A parameter the data cannot determine is not answered with a number: it is held at its
// prior value (from the prior damper / vehicle file, or the built-in Soben-car, Table 2) and reported
// identifiable = false with the reason. Rules, from the data first:
//   - no motion (std of z_def not above 10x its noise): nothing is identifiable;
//   - z_def_dot never changes sign (either sign on < 2 % of the samples): beta1, beta2 (the controlled force
//     is then a constant offset, confounded with the static deflection's k_nom z_def);
//   - d_c = 0 (on > 99 % of the moving samples): beta1, beta2 (the controlled force is zero);
//   - one duty level only (the nonzero d_c spread less than 5 %): beta2 (beta1 d_c^beta2 is one number; beta1
//     is fitted with beta2 held, and its note says so);
// then from the fit: a rank-deficient Jacobian (columns scaled by the parameter magnitudes, reciprocal
// condition number below 1e-7) holds the parameter with the largest share of the null direction; a
// relative standard error se / max(|theta|, |prior|) above max_relative_standard_error holds the worst such
// parameter; after each hold the remaining ones are fitted again.
//
// Force limit (ForceLimitMode::kIdentify, the default). The static force is clipped at +-L before the lag,
// so the delivered force approaches L smoothly and stays there while |u| > L; whether the damper has a
// limit at all is a model choice, made by an information criterion:
//   1. fit theta with no limit (L = +infinity): robust cost C0 = sum rho, residual long-run factor cf;
//   2. profile L over candidates at the top of the observed |F| distribution (its 80, 90, 95, 98, 99, 99.5,
//      99.8, 99.9 % quantiles and its maximum, plus the prior's finite force_max), keeping those below the
//      largest static force U of fit 1 (a limit above U clips nothing); theta is refitted at each
//      candidate, giving C(L);
//   3. from the best candidate, fit theta and L together (L free: its standard error and 95 % interval come
//      from the covariance like the others'): cost C1;
//   4. with n_eff = N / cf samples' worth of independent residuals, D = n_eff ln(C0 / C1) is the Gaussian
//      log-likelihood gain (times 2) of the limit; BIC charges ln(n_eff) for the one extra parameter. The
//      limit is chosen when D > ln(n_eff) and the model clips the static force on at least 0.5 % of the
//      samples (a limit "found" on a few peaks would fit noise or one stroke's model error).
// Otherwise the result is "no limit" (force_max = +infinity) and the report says up to what force the data
// exclude one: the largest candidate L whose refitted cost is worse than no limit by more than the same
// criterion (n_eff ln(C(L) / C0) > ln(n_eff)). "none (never reached)": the prior's finite limit lies at or
// above U, or no candidate changes the fit beyond the criterion either way: the log never drives the static
// force far enough for a limit to show, so the data cannot say whether the damper has one.
// ForceLimitMode::kPrior keeps the prior's force_max, as fixed and not identified.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "lpvfe/ident/damper_log.h"
#include "lpvfe/io/time_series.h"
#include "lpvfe/vehicle/parameters.h"

namespace lpvfe::ident {

enum class RobustLoss { kSquared, kHuber, kCauchy };

// "squared", "huber", "cauchy"; parseRobustLoss throws lpvfe::InputError for anything else.
std::string toString(RobustLoss loss);
RobustLoss parseRobustLoss(const std::string& name);

// kIdentify: decide between "no limit" and a limit value from the data (see the header comment);
// kPrior: force_max from the prior, held.
enum class ForceLimitMode { kIdentify, kPrior };
// "identify", "prior"; parseForceLimitMode throws lpvfe::InputError for anything else.
std::string toString(ForceLimitMode mode);
ForceLimitMode parseForceLimitMode(const std::string& name);

// Which z_def_dot the viscous term c_nom z_def_dot uses when the rate is derived (not measured):
// kChord: the chord slope (z_k+1 - z_k)/h, exact through the lag and without filter error, but it puts the
// deflection sensor's noise into the static force before the clip at c_nom sqrt(2) sigma_z / h per sample
// (0.85 N at 10 um, 8.5 N at 0.1 mm and 1 kHz): where the model clips, that noise is clipped asymmetrically
// and biases the fit; kFiltered: the zero-phase filtered rate (damper_log.h, gain flat to r^4, no phase);
// kAuto: the chord slope when that per-sample noise is below 1 N (bench sensors), else the filtered rate.
enum class ViscousRate { kAuto, kChord, kFiltered };

struct IdentificationOptions {
  RobustLoss loss = RobustLoss::kHuber;
  ViscousRate viscous_rate = ViscousRate::kAuto;
  ForceLimitMode force_limit = ForceLimitMode::kIdentify;
  double loss_scale = 0.0;  // N; 0: 1.345 (Huber) or 2.385 (Cauchy) times 1.4826 MAD of the initial fit
  double max_relative_standard_error = 0.5;  // above it a parameter is "not identifiable"
  int max_iterations = 200;                  // Ceres iterations per solve
  // Samples whose |z_def_dot| is below this many times the rate's noise (DamperLog::rate_noise) have an
  // uncertain sign: there the model is restarted from the measured force and the sample carries no
  // residual (see "Uncertain sign" above). 0 (the default for `identify`) turns it off; with an unknown
  // rate noise it is off. Calibration uses 2 (damper_calibration.h).
  double uncertain_sign_threshold = 0.0;
  // Where the prior values come from, for the reports ("vehicles/soben-car.toml", "built-in soben-car").
  std::string prior_source = "built-in soben-car (Table 2)";
};

// Index of each parameter in IdentificationResult::parameters.
enum ParameterIndex : std::size_t { kKNom = 0, kCNom = 1, kBeta1 = 2, kBeta2 = 3, kTau = 4 };
inline constexpr std::size_t kParameterCount = 5;

struct ParameterEstimate {
  std::string name;             // k_nom, c_nom, beta1, beta2, tau
  std::string unit;             // N/m, N.s/m, N, -, s
  double value = 0.0;           // the estimate, or the prior value when not identifiable
  double prior = 0.0;           // the prior value
  bool identifiable = false;
  double standard_error = 0.0;  // NaN when not identifiable
  double ci_low = 0.0;          // 95 % confidence interval; NaN when not identifiable
  double ci_high = 0.0;
  std::string reason;           // why not identifiable (empty otherwise)
  std::string note;             // e.g. "at its lower bound", "fitted with beta2 held at 1"
};

// The force limit force_max: identified, none, or from the prior.
struct ForceLimitEstimate {
  // "identified": a limit value, with its standard error and interval;
  // "none": no limit (the data prefer none; `excluded_below` says up to where a limit is ruled out);
  // "none (never reached)": no limit can be identified: the static force never goes far enough;
  // "prior": held at the prior's value (ForceLimitMode::kPrior).
  std::string status;
  double value = 0.0;                 // N; +infinity for no limit (status none...)
  bool identifiable = false;          // true only for "identified"
  double standard_error = 0.0;        // N; NaN unless identified
  double ci_low = 0.0, ci_high = 0.0; // 95 % interval, N; NaN unless identified
  double prior = 0.0;                 // the prior's force_max, N (+infinity: none)
  double largest_static_force = 0.0;  // max |u| of the model without a limit, N
  double excluded_below = 0.0;        // N: every tested limit at or below it fits significantly worse; NaN if none
  double cost_no_limit = 0.0;         // C0 = sum rho without a limit, N^2
  double cost_limit = 0.0;            // C1 with the best limit, N^2 (NaN if no candidate)
  double criterion = 0.0;             // D = n_eff ln(C0 / C1)
  double penalty = 0.0;               // ln(n_eff), the BIC charge of one parameter
  double clipped_fraction = 0.0;      // share of samples the best limit clips
  std::vector<double> candidates;     // tested limits, N
  std::vector<double> candidate_gain; // n_eff ln(C0 / C(L)) per candidate (> 0: the limit fits better)
  std::string note;                   // one sentence saying what the data show
};

struct IdentificationResult {
  std::array<ParameterEstimate, kParameterCount> parameters;
  ForceLimitEstimate force_limit;
  vehicle::DamperParameters damper;  // the prior with the estimates in place (held ones keep the prior),
                                     // force_max = force_limit.value
  std::string loss;                  // "huber", ...
  double loss_scale = 0.0;           // N (0 for squared)
  double initial_sigma = 0.0;        // 1.4826 MAD of the initial fit's residuals, N
  double residual_std = 0.0;         // s = sqrt(sum rho / (N - p)), N
  double correlation_factor = 1.0;   // long-run / plain variance of the residuals (>= 1), scales the covariance
  double rmse = 0.0;                 // sqrt(mean r^2), N
  double nrmse = 0.0;                // ||y - y_hat|| / ||y - mean y||
  double fit_percent = 0.0;          // 100 (1 - nrmse)
  int iterations = 0;                // Ceres iterations, all solves
  bool converged = false;            // Ceres reported convergence (of the last solve)
  std::string brief_report;          // Ceres' Summary::BriefReport() of the last solve
  std::vector<double> duty_levels;   // distinct d_c values present while moving (up to 12, rounded 1e-4)
  double saturated_fraction = 0.0;   // share of samples where the model's static force is clipped
  std::string rate_source;           // how z_def_dot was obtained
  std::string viscous_rate;          // what the viscous term used: "measured", "chord slope", "filtered rate"
  std::string derivative_choice;     // how the derivative cutoff was chosen (series overload), or empty
  std::size_t samples = 0;
  // Samples where the rate's sign was uncertain (|z_def_dot| < uncertain_sign_threshold x rate noise): the
  // model restarts there from the measured force, and they are left out of every residual statistic.
  std::size_t uncertain_sign_samples = 0;
  double uncertain_sign_rate = 0.0;  // the threshold used, m/s (0: off)
  std::vector<std::string> warnings;
  // Model versus measurement (the paper's Fig 3). force_model equals force_measured where the sign was
  // uncertain (the restarts); sign_uncertain marks those samples (1).
  std::vector<double> t, force_measured, force_model;
  std::vector<unsigned char> sign_uncertain;

  const ParameterEstimate& parameter(ParameterIndex index) const { return parameters[index]; }
};

// Throws lpvfe::InputError if the log has no force or duty column, or fewer than 20 samples.
IdentificationResult identifyDamper(const DamperLog& log, const vehicle::DamperParameters& prior,
                                    const IdentificationOptions& options = {});

// From a time series: the log is checked and z_def_dot derived as `log_options` says (damper_log.h). When
// z_def_dot is derived and no cutoff is given, the cutoff is chosen from the data: the fit is run with
// 50, 100, 150 and 200 Hz (those below 0.4 Nyquist) and the one whose residuals have the smallest median
// absolute value wins. Why: the sign of z_def_dot must switch at the right instants, and how fast the
// deflection reverses depends on the rig (wheel hop at ~37 Hz on the Soben-car shows in z_def after each
// Coulomb-force jump): too low a cutoff misplaces those reversals, too high a one lets the sensor noise
// flip the sign near slow reversals. The choice and the scores are in `derivative_choice`.
IdentificationResult identifyDamper(const io::TimeSeries& series, const DamperLogOptions& log_options,
                                    const vehicle::DamperParameters& prior,
                                    const IdentificationOptions& options = {});

// The model's force F_ER over the log for given parameters (the same recursion as the fit), N. Uses
// log.d_c, or `duty` if it is not empty (same length as the log).
// `viscous` as in the identification (IdentificationResult::viscous_rate: kFiltered for "filtered rate";
// kAuto is taken as kChord here).
std::vector<double> simulateDamperForce(const DamperLog& log, const vehicle::DamperParameters& damper,
                                        const std::vector<double>& duty = {},
                                        ViscousRate viscous = ViscousRate::kChord);

}  // namespace lpvfe::ident
