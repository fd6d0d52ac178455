// ER damper identification with Ceres. See damper_identification.h for the model, the fit and the
// identifiability rules.
#include "lpvfe/ident/damper_identification.h"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <sstream>
#include <utility>

#include "ident/lag_model.h"
#include "lpvfe/error.h"
#include "lpvfe/vehicle/er_damper.h"

namespace lpvfe::ident {
namespace {

// Internally the force limit L = force_max is a sixth parameter, held (constant) except in the last stage of
// the force-limit identification.
constexpr std::size_t kLimit = kParameterCount;
constexpr std::size_t kAll = kParameterCount + 1;
using Theta = std::array<double, kAll>;
using Flags = std::array<bool, kAll>;
using Reasons = std::array<std::string, kAll>;
constexpr std::array<const char*, kParameterCount> kNames = {"k_nom", "c_nom", "beta1", "beta2", "tau"};
constexpr std::array<const char*, kParameterCount> kUnits = {"N/m", "N.s/m", "N", "-", "s"};
constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// "No limit" inside Ceres, which refuses non-finite parameter values even in constant blocks.
constexpr double kNoLimit = std::numeric_limits<double>::max();
// Bounds of the brief's physical ranges: all positive but k_nom (a damper may have no gas spring).
constexpr Theta kLower = {0.0, 1e-9, 1e-9, 0.2, 1e-4, 1e-6};
constexpr Theta kUpper = {kInfinity, kInfinity, kInfinity, 5.0, 1.0, kInfinity};
constexpr double kMinimumClippedFraction = 0.005;  // a limit must clip at least this share of the samples
constexpr double kZ95 = 1.959963984540054;  // two-sided 95 % quantile of N(0, 1)
constexpr double kMadToSigma = 1.482602218505602;  // 1 / Phi^-1(3/4): MAD of N(0, s^2) is s / 1.4826

std::string number(double value, int precision = 4) {
  std::ostringstream text;
  text.precision(precision);
  text << value;
  return text.str();
}

Theta toTheta(const vehicle::DamperParameters& d) {
  return {d.k_nom, d.c_nom, d.beta1, d.beta2, d.tau, std::isfinite(d.force_max) ? d.force_max : kNoLimit};
}

vehicle::DamperParameters withTheta(vehicle::DamperParameters d, const Theta& theta) {
  d.k_nom = theta[kKNom];
  d.c_nom = theta[kCNom];
  d.beta1 = theta[kBeta1];
  d.beta2 = theta[kBeta2];
  d.tau = theta[kTau];
  d.force_max = theta[kLimit] >= kNoLimit ? kInfinity : theta[kLimit];
  return d;
}

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

double medianAbsoluteDeviation(const std::vector<double>& values) {
  const double centre = median(values);
  std::vector<double> deviation(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) deviation[i] = std::abs(values[i] - centre);
  return median(std::move(deviation));
}

double standardDeviation(const std::vector<double>& values) {
  if (values.size() < 2) return 0.0;
  const double mean = std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
  double sum = 0.0;
  for (double v : values) sum += (v - mean) * (v - mean);
  return std::sqrt(sum / static_cast<double>(values.size() - 1));
}

// Per-sample robust residual: sign(r) sqrt(rho(r^2)), so that sum of squares = sum rho (see the header).
template <typename T>
T robustResidual(const T& r, RobustLoss loss, double delta) {
  using std::abs;
  using std::log1p;
  using std::sqrt;
  switch (loss) {
    case RobustLoss::kSquared:
      return r;
    case RobustLoss::kHuber: {
      // rho(s) = s for s <= delta^2, 2 delta sqrt(s) - delta^2 beyond: C1 at |r| = delta.
      if (abs(r) <= T(delta)) return r;
      const T magnitude = sqrt(T(2.0 * delta) * abs(r) - T(delta * delta));
      return r < T(0.0) ? -magnitude : magnitude;
    }
    case RobustLoss::kCauchy: {
      // rho(s) = delta^2 log(1 + s / delta^2); r sqrt(log1p(u)/u) avoids sqrt(0) at r = 0.
      const T u = r * r / T(delta * delta);
      if (u < T(1e-12)) return r;
      return r * sqrt(log1p(u) / u);
    }
  }
  return r;
}

struct ForceResidual {
  const detail::LagModelData* data;
  const std::vector<double>* measured;
  RobustLoss loss;
  double delta;

  template <typename T>
  bool operator()(const T* k_nom, const T* c_nom, const T* beta1, const T* beta2, const T* tau, const T* limit,
                  T* residual) const {
    detail::runLagModelWithLimit(*data, k_nom[0], c_nom[0], beta1[0], beta2[0], tau[0], limit[0],
                                 [&](std::size_t i, const T& force) {
                                   residual[i] = robustResidual(T(force - (*measured)[i]), loss, delta);
                                 });
    return true;
  }
};

// The chord slope (false: the sampled rate) for the viscous term? See ViscousRate in the header.
bool useChordSlope(const DamperLog& log, const vehicle::DamperParameters& prior, ViscousRate choice) {
  if (log.rate_measured) return false;
  switch (choice) {
    case ViscousRate::kChord: return true;
    case ViscousRate::kFiltered: return false;
    case ViscousRate::kAuto: break;
  }
  constexpr double kChordNoiseLimit = 1.0;  // N per sample in the static force
  return prior.c_nom * std::sqrt(2.0) * log.z_def_noise / log.sample_time <= kChordNoiseLimit;
}

detail::LagModelData modelData(const DamperLog& log, const vehicle::DamperParameters& damper,
                               const std::vector<double>& duty, bool chord_viscous) {
  const vehicle::ErDamper model(damper);
  detail::LagModelData data;
  data.t = &log.t;
  data.z = &log.z_def;
  data.v = &log.z_def_dot;
  data.duty = &duty;
  data.chord_viscous = chord_viscous && !log.rate_measured;
  data.force_max = damper.force_max;
  data.exact_sign = !(damper.smooth_sign_velocity > 0.0);
  data.sign.resize(log.size());
  for (std::size_t i = 0; i < log.size(); ++i) data.sign[i] = model.sign(log.z_def_dot[i]);
  return data;
}

// Marks the samples whose rate's sign is uncertain (|z_def_dot| < threshold x rate noise) as restarts from
// the measured force (damper_identification.h, "Uncertain sign"); returns the threshold in m/s (0: off).
double addUncertainSignRestarts(detail::LagModelData& data, const DamperLog& log, double threshold_in_noise) {
  if (!(threshold_in_noise > 0.0) || !(log.rate_noise > 0.0)) return 0.0;
  const double threshold = threshold_in_noise * log.rate_noise;
  const std::size_t n = log.size();
  data.restart.assign(n, kNaN);
  for (std::size_t i = 0; i < n; ++i) {
    if (std::abs(log.z_def_dot[i]) < threshold) data.restart[i] = log.force[i];
  }
  // The interval leaving an uncertain run takes the next certain sample's sign: the reversal, if any, is
  // inside the run, and the restart already holds the force it produced.
  for (std::size_t i = n - 1; i-- > 0;) {
    if (std::isfinite(data.restart[i])) data.sign[i] = data.sign[i + 1];
  }
  return threshold;
}

bool isRestart(const detail::LagModelData& data, std::size_t i) {
  return !data.restart.empty() && std::isfinite(data.restart[i]);
}

std::size_t restartCount(const detail::LagModelData& data) {
  std::size_t count = 0;
  for (std::size_t i = 0; i < data.restart.size(); ++i) count += isRestart(data, i) ? 1 : 0;
  return count;
}

// The residuals of the samples that carry one (restarts left out).
std::vector<double> informativeResiduals(const detail::LagModelData& data, const std::vector<double>& residual) {
  std::vector<double> kept;
  kept.reserve(residual.size());
  for (std::size_t i = 0; i < residual.size(); ++i) {
    if (!isRestart(data, i)) kept.push_back(residual[i]);
  }
  return kept;
}

std::vector<double> runModel(const detail::LagModelData& data, const Theta& theta) {
  std::vector<double> force(data.t->size());
  detail::runLagModelWithLimit(data, theta[0], theta[1], theta[2], theta[3], theta[4], theta[kLimit],
                               [&](std::size_t i, double f) { force[i] = f; });
  return force;
}

// Ratio of the long-run variance of the residuals to their variance, Bartlett window of `lags` lags:
// 1 + 2 sum_l (1 - l/(lags+1)) rho_l, at least 1. White residuals give 1; model error (a reversal placed a
// fraction of a sample off, unmodelled dynamics) is smooth and correlated over ~tau, and would make the
// plain covariance overconfident.
double longRunVarianceFactor(const std::vector<double>& residual, std::size_t lags) {
  const std::size_t n = residual.size();
  const double mean = std::accumulate(residual.begin(), residual.end(), 0.0) / static_cast<double>(n);
  double c0 = 0.0;
  for (double r : residual) c0 += (r - mean) * (r - mean);
  if (!(c0 > 0.0)) return 1.0;
  double factor = 1.0;
  for (std::size_t l = 1; l <= lags && l < n; ++l) {
    double c = 0.0;
    for (std::size_t i = 0; i + l < n; ++i) c += (residual[i] - mean) * (residual[i + l] - mean);
    factor += 2.0 * (1.0 - static_cast<double>(l) / static_cast<double>(lags + 1)) * c / c0;
  }
  return std::max(factor, 1.0);
}

// ---- identifiability from the data --------------------------------------------------------------------

struct DataDiagnosis {
  Reasons reasons;  // non-empty: not identifiable (the limit's entry stays empty)
  std::vector<double> levels;                        // duty levels present while moving
  bool single_level = false;
  double single_level_value = 0.0;
};

DataDiagnosis diagnose(const DamperLog& log, const vehicle::DamperParameters& prior) {
  DataDiagnosis diagnosis;
  const std::size_t n = log.size();
  // Noise of z_def from its second differences (the signal's own are ~h^2 z'', negligible at bench rates).
  const double z_noise = whiteNoiseFromSecondDifferences(log.z_def);
  const double z_std = standardDeviation(log.z_def);
  if (!(z_std > 10.0 * z_noise) || z_std == 0.0) {
    const std::string reason = "no motion: the std of z_def (" + number(z_std) +
                               " m) is not above 10 times its noise (" + number(z_noise) + " m)";
    for (std::size_t j = 0; j < kParameterCount; ++j) diagnosis.reasons[j] = reason;
    return diagnosis;
  }
  // A force that never changes (a disconnected sensor, a zero-filled column) has nothing to fit.
  const double force_std = standardDeviation(log.force);
  const double force_level = log.force.empty() ? 0.0 : std::abs(log.force.front());
  if (!(force_std > 1e-9 * std::max(1.0, force_level))) {
    const std::string reason = "the force is constant (" + number(log.force.empty() ? 0.0 : log.force.front()) +
                               " N throughout): there is no force to fit";
    for (std::size_t j = 0; j < kParameterCount; ++j) diagnosis.reasons[j] = reason;
    return diagnosis;
  }
  // Samples that clearly move: |z_def_dot| above 3 times the rate noise the derivative filter makes.
  const double rate_threshold = 3.0 * log.rate_noise;
  std::size_t positive = 0, negative = 0;
  std::vector<double> moving_duty;
  for (std::size_t i = 0; i < n; ++i) {
    const double v = log.z_def_dot[i];
    if (v > rate_threshold) ++positive;
    if (v < -rate_threshold) ++negative;
    if (std::abs(v) > rate_threshold) moving_duty.push_back(log.d_c[i]);
  }
  const double share = 0.02 * static_cast<double>(n);
  if (static_cast<double>(std::min(positive, negative)) < share) {
    const std::string reason = "z_def_dot never changes sign (" + std::to_string(positive) + " samples > 0, " +
                               std::to_string(negative) +
                               " < 0): the controlled force is then a constant offset, confounded with the "
                               "static part of k_nom z_def";
    diagnosis.reasons[kBeta1] = reason;
    diagnosis.reasons[kBeta2] = reason;
  }
  // Duty levels present while moving (rounded to 1e-4; levels under 0.5 % of the samples are not listed).
  std::map<long long, std::size_t> counts;
  std::vector<double> nonzero;
  for (double d : moving_duty) {
    ++counts[std::llround(d * 1e4)];
    if (d > 1e-9) nonzero.push_back(d);
  }
  for (const auto& [level, count] : counts) {
    if (static_cast<double>(count) >= 0.005 * static_cast<double>(moving_duty.size()) && diagnosis.levels.size() < 12) {
      diagnosis.levels.push_back(static_cast<double>(level) * 1e-4);
    }
  }
  if (!diagnosis.reasons[kBeta1].empty()) return diagnosis;
  if (static_cast<double>(nonzero.size()) < 0.01 * static_cast<double>(moving_duty.size()) || nonzero.empty()) {
    const std::string reason = "d_c = 0 throughout: the controlled force beta1 d_c^beta2 is zero";
    diagnosis.reasons[kBeta1] = reason;
    diagnosis.reasons[kBeta2] = reason;
    return diagnosis;
  }
  std::sort(nonzero.begin(), nonzero.end());
  const double low = nonzero[static_cast<std::size_t>(0.01 * static_cast<double>(nonzero.size() - 1))];
  const double high = nonzero[static_cast<std::size_t>(0.99 * static_cast<double>(nonzero.size() - 1))];
  if (high < 1.05 * low) {
    diagnosis.single_level = true;
    diagnosis.single_level_value = median(nonzero);
    diagnosis.reasons[kBeta2] = "only one nonzero duty level (d_c = " + number(diagnosis.single_level_value) +
                                "): beta1 d_c^beta2 is a single number, beta1 and beta2 are confounded";
  }
  (void)prior;
  return diagnosis;
}

// ---- initial values: linear least squares in (k_nom, c_nom, beta1) on a (tau, beta2) grid ---------------

struct InitialFit {
  Theta theta{};
  double sse = kInfinity;
};

InitialFit initialFit(const DamperLog& log, const vehicle::DamperParameters& prior,
                      const Flags& held, bool chord_viscous) {
  const Theta prior_theta = toTheta(prior);
  detail::LagModelData data = modelData(log, prior, log.d_c, chord_viscous);
  data.force_max = kInfinity;  // linear in (k, c, beta1) only without the clip: saturated rows are left out
  const std::size_t n = log.size();
  std::vector<char> use(n, 1);
  for (std::size_t i = 0; i < n; ++i) use[i] = std::abs(log.force[i]) < 0.97 * prior.force_max ? 1 : 0;

  std::vector<double> taus = {prior.tau};
  if (!held[kTau]) {
    for (double tau : {0.005, 0.01, 0.02, 0.04, 0.08}) taus.push_back(tau);
  }
  std::vector<double> betas = {prior.beta2};
  if (!held[kBeta2]) {
    for (double beta2 : {0.5, 0.75, 1.0, 1.5, 2.0, 3.0}) betas.push_back(beta2);
  }
  std::vector<std::size_t> linear_free;
  for (std::size_t j : {std::size_t{kKNom}, std::size_t{kCNom}, std::size_t{kBeta1}}) {
    if (!held[j]) linear_free.push_back(j);
  }
  InitialFit best;
  best.theta = prior_theta;
  for (double tau : taus) {
    const std::vector<double> lag_z = runModel(data, {1.0, 0.0, 0.0, 1.0, tau, kInfinity});
    const std::vector<double> lag_v = runModel(data, {0.0, 1.0, 0.0, 1.0, tau, kInfinity});
    for (double beta2 : betas) {
      const std::vector<double> lag_c = runModel(data, {0.0, 0.0, 1.0, beta2, tau, kInfinity});
      const std::array<const std::vector<double>*, 3> columns = {&lag_z, &lag_v, &lag_c};
      const std::size_t q = linear_free.size();
      Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(q), static_cast<Eigen::Index>(q));
      Eigen::VectorXd rhs = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(q));
      for (std::size_t i = 0; i < n; ++i) {
        if (!use[i]) continue;
        double y = log.force[i];
        for (std::size_t j = 0; j < 3; ++j) {
          if (held[j]) y -= prior_theta[j] * (*columns[j])[i];
        }
        for (std::size_t a = 0; a < q; ++a) {
          const double xa = (*columns[linear_free[a]])[i];
          rhs(static_cast<Eigen::Index>(a)) += xa * y;
          for (std::size_t b = 0; b < q; ++b) {
            normal(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) += xa * (*columns[linear_free[b]])[i];
          }
        }
      }
      Theta theta = prior_theta;
      theta[kTau] = tau;
      theta[kBeta2] = beta2;
      if (q > 0) {
        const Eigen::VectorXd solution = normal.completeOrthogonalDecomposition().solve(rhs);
        for (std::size_t a = 0; a < q; ++a) theta[linear_free[a]] = solution(static_cast<Eigen::Index>(a));
      }
      double sse = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        if (!use[i]) continue;
        const double model =
            theta[kKNom] * lag_z[i] + theta[kCNom] * lag_v[i] + theta[kBeta1] * lag_c[i];
        sse += (model - log.force[i]) * (model - log.force[i]);
      }
      if (sse < best.sse) {
        best.sse = sse;
        best.theta = theta;
      }
    }
  }
  // Into the feasible box (a wrong-signed linear estimate starts at a small positive value instead).
  best.theta[kLimit] = prior_theta[kLimit];
  for (std::size_t j = 0; j < kParameterCount; ++j) {
    if (!(best.theta[j] >= kLower[j])) best.theta[j] = std::max(kLower[j], 1e-3 * std::abs(prior_theta[j]));
    best.theta[j] = std::clamp(best.theta[j], kLower[j], kUpper[j]);
  }
  return best;
}

// J^T J of the (robust) residuals for the free parameters, columns scaled by max(|theta|, |prior|): from
// one evaluation with Jets.
Eigen::MatrixXd scaledNormalMatrix(const ForceResidual& functor, const Theta& theta, const Theta& scale,
                                   const std::vector<std::size_t>& free, std::size_t n) {
  using Jet = ceres::Jet<double, kAll>;
  std::array<Jet, kAll> p;
  for (std::size_t j = 0; j < kAll; ++j) p[j] = Jet(theta[j], static_cast<int>(j));
  std::vector<Jet> residual(n);
  functor(&p[0], &p[1], &p[2], &p[3], &p[4], &p[5], residual.data());
  const auto q = static_cast<Eigen::Index>(free.size());
  Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(q, q);
  Eigen::VectorXd row(q);
  for (const Jet& r : residual) {
    for (Eigen::Index a = 0; a < q; ++a) {
      row(a) = r.v(static_cast<Eigen::Index>(free[static_cast<std::size_t>(a)])) * scale[free[static_cast<std::size_t>(a)]];
    }
    normal.noalias() += row * row.transpose();
  }
  return normal;
}


// ---- one fit: Ceres, then identifiability from the Jacobian and the covariance ------------------------

struct FitState {
  Theta theta{};
  Flags held{};      // held[kLimit]: the limit is constant
  Reasons reasons;   // why a parameter is held
  std::array<double, kAll> standard_error{};
  double cost = kInfinity;         // sum rho over the samples, N^2
  double correlation_factor = 1.0;
  double residual_std = 0.0;
  int iterations = 0;
  bool converged = false;
  std::string brief_report = "no free parameter: nothing was fitted";
};

ceres::Solver::Summary solveOnce(const ForceResidual& functor, std::size_t n, FitState& state, int max_iterations) {
  ceres::Problem problem;
  auto* cost = new ceres::AutoDiffCostFunction<ForceResidual, ceres::DYNAMIC, 1, 1, 1, 1, 1, 1>(
      new ForceResidual(functor), static_cast<int>(n));
  Theta& theta = state.theta;
  problem.AddResidualBlock(cost, nullptr, &theta[0], &theta[1], &theta[2], &theta[3], &theta[4], &theta[5]);
  for (std::size_t j = 0; j < kAll; ++j) {
    if (state.held[j]) {
      problem.SetParameterBlockConstant(&theta[j]);
      continue;
    }
    problem.SetParameterLowerBound(&theta[j], 0, kLower[j]);
    if (std::isfinite(kUpper[j])) problem.SetParameterUpperBound(&theta[j], 0, kUpper[j]);
  }
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = max_iterations;
  solver.function_tolerance = 1e-12;
  solver.gradient_tolerance = 1e-12;
  solver.parameter_tolerance = 1e-10;
  solver.logging_type = ceres::SILENT;
  solver.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  state.iterations += static_cast<int>(summary.iterations.size()) - 1;
  state.converged = summary.termination_type == ceres::CONVERGENCE;
  state.brief_report = summary.BriefReport();
  if (!summary.IsSolutionUsable()) {
    throw std::runtime_error("Ceres failed to fit the damper model: " + summary.message);
  }
  state.cost = 2.0 * summary.final_cost;
  return summary;
}

// The robust cost sum rho of the model at `theta`, N^2.
double robustCost(const ForceResidual& functor, const Theta& theta, std::size_t n) {
  std::vector<double> residual(n);
  functor(&theta[0], &theta[1], &theta[2], &theta[3], &theta[4], &theta[5], residual.data());
  double sum = 0.0;
  for (double r : residual) sum += r * r;
  return sum;
}

// Fits the free parameters; with `checks`, holds the parameters the Jacobian or the covariance say the data
// do not determine (never the limit) and fits the rest again, and computes the standard errors.
FitState fitModel(const ForceResidual& functor, const DamperLog& log, const Theta& prior_theta, FitState state,
                  const IdentificationOptions& options, bool checks) {
  const std::size_t n = log.size();
  state.standard_error.fill(kNaN);
  Theta scale{};
  const auto scaleOf = [&](std::size_t j) {
    const double prior = j == kLimit ? 0.0 : std::abs(prior_theta[j]);
    return std::max({std::abs(state.theta[j]), prior, 1e-12});
  };
  for (std::size_t attempt = 0; attempt <= kAll; ++attempt) {
    std::vector<std::size_t> free;
    for (std::size_t j = 0; j < kAll; ++j) {
      if (!state.held[j]) free.push_back(j);
    }
    if (free.empty()) {
      state.cost = robustCost(functor, state.theta, n);
      break;
    }
    const ceres::Solver::Summary summary = solveOnce(functor, n, state, checks ? options.max_iterations : 50);
    if (!checks) break;
    Theta& theta = state.theta;

    for (std::size_t j : free) scale[j] = scaleOf(j);
    // Rank: the scaled Jacobian's reciprocal condition number. The parameter held is the damper parameter
    // with the largest share of the null direction (the limit is not held: its choice is made outside).
    const Eigen::MatrixXd normal = scaledNormalMatrix(functor, theta, scale, free, n);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(normal);
    const double largest = eigen.eigenvalues().maxCoeff();
    const double smallest = std::max(eigen.eigenvalues().minCoeff(), 0.0);
    const double rcond = largest > 0.0 ? std::sqrt(smallest / largest) : 0.0;
    const auto weakestDamperParameter = [&](const Eigen::VectorXd& direction) {
      Eigen::Index worst = -1;
      for (Eigen::Index a = 0; a < direction.size(); ++a) {
        if (free[static_cast<std::size_t>(a)] == kLimit) continue;
        if (worst < 0 || std::abs(direction(a)) > std::abs(direction(worst))) worst = a;
      }
      return worst;
    };
    if (rcond < 1e-7) {
      const Eigen::VectorXd direction = eigen.eigenvectors().col(0);
      const Eigen::Index worst = weakestDamperParameter(direction);
      if (worst < 0) break;  // only the limit is free: nothing to hold
      std::string partners;
      for (Eigen::Index a = 0; a < direction.size(); ++a) {
        if (a == worst || std::abs(direction(a)) < 0.3) continue;
        const std::size_t k = free[static_cast<std::size_t>(a)];
        partners += (partners.empty() ? "" : ", ") + std::string(k == kLimit ? "force_max" : kNames[k]);
      }
      const std::size_t j = free[static_cast<std::size_t>(worst)];
      state.reasons[j] = "the data do not determine it" +
                         (partners.empty() ? std::string() : std::string(" apart from ") + partners) +
                         " (rank-deficient Jacobian, reciprocal condition number " + number(rcond, 2) + ")";
      state.held[j] = true;
      theta[j] = prior_theta[j];
      continue;
    }
    // Covariance of the free parameters, scaled by the residual variance.
    ceres::Covariance::Options covariance_options;
    covariance_options.algorithm_type = ceres::DENSE_SVD;
    covariance_options.num_threads = 1;
    ceres::Covariance covariance(covariance_options);
    ceres::Problem problem;
    auto* cost = new ceres::AutoDiffCostFunction<ForceResidual, ceres::DYNAMIC, 1, 1, 1, 1, 1, 1>(
        new ForceResidual(functor), static_cast<int>(n));
    problem.AddResidualBlock(cost, nullptr, &theta[0], &theta[1], &theta[2], &theta[3], &theta[4], &theta[5]);
    for (std::size_t j = 0; j < kAll; ++j) {
      if (state.held[j]) problem.SetParameterBlockConstant(&theta[j]);
    }
    std::vector<const double*> blocks;
    for (std::size_t j : free) blocks.push_back(&theta[j]);
    const double dof =
        static_cast<double>(n - restartCount(*functor.data)) - static_cast<double>(free.size());
    // Residual variance, times the long-run factor over 10 tau (the lag's memory).
    std::vector<double> residual(n);
    {
      const Theta current = theta;
      functor(&current[0], &current[1], &current[2], &current[3], &current[4], &current[5], residual.data());
    }
    const auto lags = static_cast<std::size_t>(std::ceil(10.0 * theta[kTau] / log.sample_time));
    const std::vector<double> informative = informativeResiduals(*functor.data, residual);
    state.correlation_factor =
        longRunVarianceFactor(informative, std::min<std::size_t>(lags, informative.size() / 10));
    const double variance = 2.0 * summary.final_cost / std::max(dof, 1.0) * state.correlation_factor;
    state.residual_std = std::sqrt(2.0 * summary.final_cost / std::max(dof, 1.0));
    Eigen::MatrixXd matrix(static_cast<Eigen::Index>(free.size()), static_cast<Eigen::Index>(free.size()));
    if (!covariance.Compute(blocks, &problem) || !covariance.GetCovarianceMatrix(blocks, matrix.data())) {
      // The SVD judged it singular although the scaled check did not: hold the weakest direction's leader.
      const Eigen::Index worst = weakestDamperParameter(eigen.eigenvectors().col(0));
      if (worst < 0) break;
      const std::size_t j = free[static_cast<std::size_t>(worst)];
      state.reasons[j] = "the covariance is singular (Ceres' SVD found a rank-deficient Jacobian)";
      state.held[j] = true;
      theta[j] = prior_theta[j];
      continue;
    }
    double worst_ratio = 0.0;
    std::size_t worst = free.front();
    for (std::size_t a = 0; a < free.size(); ++a) {
      const std::size_t j = free[a];
      state.standard_error[j] =
          std::sqrt(std::max(matrix(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(a)), 0.0) * variance);
      if (j == kLimit) continue;
      const double ratio = state.standard_error[j] / std::max({std::abs(theta[j]), std::abs(prior_theta[j]), 1e-300});
      if (ratio > worst_ratio) {
        worst_ratio = ratio;
        worst = j;
      }
    }
    if (worst_ratio > options.max_relative_standard_error) {
      state.reasons[worst] = "relative standard error " + number(100.0 * worst_ratio, 3) + " % (above " +
                             number(100.0 * options.max_relative_standard_error, 3) +
                             " %): the data hardly constrain it";
      state.held[worst] = true;
      theta[worst] = prior_theta[worst];
      state.standard_error.fill(kNaN);
      continue;
    }
    break;
  }
  return state;
}

// Share of the samples whose model static force is clipped at `limit`, and the largest |static force|.
std::pair<double, double> staticForceReach(const DamperLog& log, const vehicle::DamperParameters& damper,
                                           double limit) {
  vehicle::DamperParameters unlimited = damper;
  unlimited.force_max = kInfinity;
  const vehicle::ErDamper model(unlimited);
  std::size_t clipped = 0;
  double largest = 0.0;
  for (std::size_t i = 0; i < log.size(); ++i) {
    const double u = std::abs(model.staticForce(log.z_def[i], log.z_def_dot[i], log.d_c[i]));
    largest = std::max(largest, u);
    if (u > limit) ++clipped;
  }
  return {static_cast<double>(clipped) / static_cast<double>(std::max<std::size_t>(log.size(), 1)), largest};
}

// Quantile q in [0, 1] of sorted values (nearest rank).
double quantileOfSorted(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0.0;
  const auto index = static_cast<std::size_t>(std::llround(q * static_cast<double>(sorted.size() - 1)));
  return sorted[std::min(index, sorted.size() - 1)];
}

}  // namespace

std::string toString(RobustLoss loss) {
  switch (loss) {
    case RobustLoss::kSquared: return "squared";
    case RobustLoss::kHuber: return "huber";
    case RobustLoss::kCauchy: return "cauchy";
  }
  return "huber";
}

RobustLoss parseRobustLoss(const std::string& name) {
  if (name == "squared") return RobustLoss::kSquared;
  if (name == "huber") return RobustLoss::kHuber;
  if (name == "cauchy") return RobustLoss::kCauchy;
  throw InputError("unknown robust loss '" + name + "'; expected huber, cauchy or squared");
}

std::vector<double> simulateDamperForce(const DamperLog& log, const vehicle::DamperParameters& damper,
                                        const std::vector<double>& duty, ViscousRate viscous) {
  const std::vector<double>& d = duty.empty() ? log.d_c : duty;
  if (d.size() != log.size()) {
    throw InputError((log.source.empty() ? std::string("log") : log.source) +
                     ": the duty cycle has " + std::to_string(d.size()) + " samples, the log " +
                     std::to_string(log.size()));
  }
  const detail::LagModelData data = modelData(log, damper, d, viscous != ViscousRate::kFiltered);
  return runModel(data, toTheta(damper));
}

std::string toString(ForceLimitMode mode) { return mode == ForceLimitMode::kPrior ? "prior" : "identify"; }

ForceLimitMode parseForceLimitMode(const std::string& name) {
  if (name == "identify") return ForceLimitMode::kIdentify;
  if (name == "prior") return ForceLimitMode::kPrior;
  throw InputError("unknown force-limit mode '" + name + "'; expected identify or prior");
}

IdentificationResult identifyDamper(const DamperLog& log, const vehicle::DamperParameters& prior,
                                    const IdentificationOptions& options) {
  const std::string source = log.source.empty() ? std::string("log") : log.source;
  const std::size_t n = log.size();
  if (log.force.size() != n || log.d_c.size() != n || log.z_def.size() != n || log.z_def_dot.size() != n) {
    throw InputError(source + ": identification needs the columns t, z_def, d_c and the measured force F_ER");
  }
  if (n < 20) throw InputError(source + ": " + std::to_string(n) + " samples; at least 20 are needed");
  const vehicle::ErDamper check(prior);  // validates the prior (std::invalid_argument)
  (void)check;

  IdentificationResult result;
  result.samples = n;
  result.rate_source = log.rate_source;
  result.loss = toString(options.loss);
  const Theta prior_theta = toTheta(prior);
  const bool identify_limit = options.force_limit == ForceLimitMode::kIdentify;

  // 1. What the data can identify.
  const DataDiagnosis diagnosis = diagnose(log, prior);
  result.duty_levels = diagnosis.levels;
  FitState start;
  start.reasons = diagnosis.reasons;
  for (std::size_t j = 0; j < kAll; ++j) start.held[j] = !start.reasons[j].empty();
  start.held[kLimit] = true;

  // 2. Initial values and the robust scale (the same scale for every fit below, so their costs compare).
  const bool chord = useChordSlope(log, prior, options.viscous_rate);
  result.viscous_rate = log.rate_measured ? "measured" : (chord ? "chord slope" : "filtered rate");
  const InitialFit initial = initialFit(log, prior, start.held, chord);
  start.theta = initial.theta;
  for (std::size_t j = 0; j < kParameterCount; ++j) {
    if (start.held[j]) start.theta[j] = prior_theta[j];
  }
  start.theta[kLimit] = identify_limit ? kNoLimit : prior_theta[kLimit];
  detail::LagModelData data = modelData(log, prior, log.d_c, chord);
  result.uncertain_sign_rate = addUncertainSignRestarts(data, log, options.uncertain_sign_threshold);
  result.uncertain_sign_samples = restartCount(data);
  {
    const std::vector<double> model = runModel(data, start.theta);
    std::vector<double> residual(n);
    for (std::size_t i = 0; i < n; ++i) residual[i] = model[i] - log.force[i];
    result.initial_sigma = kMadToSigma * medianAbsoluteDeviation(informativeResiduals(data, residual));
  }
  const double sigma = std::max(result.initial_sigma, 1e-12);
  double delta = 0.0;
  if (options.loss != RobustLoss::kSquared) {
    delta = options.loss_scale > 0.0 ? options.loss_scale
                                     : (options.loss == RobustLoss::kHuber ? 1.345 : 2.385) * sigma;
  }
  result.loss_scale = delta;
  const ForceResidual functor{&data, &log.force, options.loss, delta};

  // 3. Fit (with no limit, or the prior's), checking identifiability; then the force limit.
  FitState fit = fitModel(functor, log, prior_theta, start, options, true);
  ForceLimitEstimate& limit = result.force_limit;
  limit.prior = prior.force_max;
  limit.standard_error = limit.ci_low = limit.ci_high = kNaN;
  limit.excluded_below = limit.cost_limit = kNaN;
  if (!identify_limit) {
    limit.status = "prior";
    limit.value = prior.force_max;
    limit.cost_no_limit = kNaN;
    limit.note = std::isfinite(prior.force_max)
                     ? "force_max " + number(prior.force_max) + " N from the prior (" + options.prior_source +
                           "), not identified"
                     : "no force limit, from the prior (" + options.prior_source + "), not identified";
    limit.clipped_fraction = staticForceReach(log, withTheta(prior, fit.theta), prior.force_max).first;
  } else {
    const FitState unlimited = fit;
    limit.cost_no_limit = unlimited.cost;
    const double n_eff =
        static_cast<double>(n - result.uncertain_sign_samples) / std::max(unlimited.correlation_factor, 1.0);
    limit.penalty = std::log(n_eff);
    limit.largest_static_force = staticForceReach(log, withTheta(prior, unlimited.theta), kInfinity).second;
    std::vector<double> magnitude(n);
    for (std::size_t i = 0; i < n; ++i) magnitude[i] = std::abs(log.force[i]);
    std::sort(magnitude.begin(), magnitude.end());
    std::vector<double> candidates;
    for (double q : {0.80, 0.90, 0.95, 0.98, 0.99, 0.995, 0.998, 0.999, 1.0}) {
      candidates.push_back(quantileOfSorted(magnitude, q));
    }
    if (std::isfinite(prior.force_max)) candidates.push_back(prior.force_max);
    std::sort(candidates.begin(), candidates.end());
    for (double candidate : candidates) {
      if (!(candidate > 0.0) || !(candidate < limit.largest_static_force)) continue;
      if (!limit.candidates.empty() && candidate <= limit.candidates.back() * (1.0 + 1e-3)) continue;
      limit.candidates.push_back(candidate);
    }
    // Profile: theta refitted at each candidate.
    std::optional<FitState> best;
    double best_cost = kInfinity;
    for (double candidate : limit.candidates) {
      FitState trial = unlimited;
      trial.theta[kLimit] = candidate;
      trial.held[kLimit] = true;
      trial = fitModel(functor, log, prior_theta, trial, options, false);
      fit.iterations += trial.iterations - unlimited.iterations;
      limit.candidate_gain.push_back(n_eff * std::log(unlimited.cost / trial.cost));
      if (trial.cost < best_cost) {
        best_cost = trial.cost;
        best = std::move(trial);
      }
    }
    bool chosen = false;
    if (best && n_eff * std::log(unlimited.cost / best_cost) > limit.penalty) {
      // Theta and the limit together, from the best candidate.
      FitState joint = *best;
      joint.held[kLimit] = false;
      joint.iterations = 0;
      joint = fitModel(functor, log, prior_theta, joint, options, true);
      const int joint_iterations = joint.iterations;
      limit.cost_limit = joint.cost;
      limit.criterion = n_eff * std::log(unlimited.cost / joint.cost);
      limit.clipped_fraction =
          staticForceReach(log, withTheta(prior, joint.theta), joint.theta[kLimit]).first;
      if (limit.criterion > limit.penalty && limit.clipped_fraction >= kMinimumClippedFraction &&
          std::isfinite(joint.standard_error[kLimit])) {
        chosen = true;
        joint.iterations = fit.iterations + joint_iterations;
        fit = std::move(joint);
      }
    } else if (best) {
      limit.cost_limit = best_cost;
      limit.criterion = n_eff * std::log(unlimited.cost / best_cost);
      limit.clipped_fraction = staticForceReach(log, withTheta(prior, best->theta), best->theta[kLimit]).first;
    }
    if (chosen) {
      limit.status = "identified";
      limit.identifiable = true;
      limit.value = fit.theta[kLimit];
      limit.standard_error = fit.standard_error[kLimit];
      limit.ci_low = limit.value - kZ95 * limit.standard_error;
      limit.ci_high = limit.value + kZ95 * limit.standard_error;
      limit.note = "identified: a limit lowers the robust cost by D = " + number(limit.criterion, 4) +
                   " (BIC charge ln n_eff = " + number(limit.penalty, 3) + "); the static force is clipped on " +
                   number(100.0 * limit.clipped_fraction, 3) + " % of the samples";
    } else {
      limit.value = kInfinity;
      fit.theta[kLimit] = kNoLimit;
      for (std::size_t c = 0; c < limit.candidates.size(); ++c) {
        if (-limit.candidate_gain[c] > limit.penalty) limit.excluded_below = limit.candidates[c];
      }
      const bool prior_unreached = std::isfinite(prior.force_max) && prior.force_max >= limit.largest_static_force;
      const bool never = std::isnan(limit.excluded_below) || prior_unreached;
      limit.status = never ? "none (never reached)" : "none";
      std::string text = never ? "no limit can be identified: " : "no limit: ";
      if (!std::isnan(limit.excluded_below)) {
        text += "a limit at or below " + number(limit.excluded_below) +
                " N makes the fit worse beyond the criterion; ";
      } else {
        text += "no tested limit changes the fit beyond the criterion; ";
      }
      text += "the model's static force reaches " + number(limit.largest_static_force) + " N";
      if (prior_unreached) {
        text += ", below the prior's force_max " + number(prior.force_max) + " N, which the log never reaches";
      }
      if (std::isfinite(limit.cost_limit) && limit.criterion > limit.penalty) {
        text += "; the best limit " + number(best->theta[kLimit]) + " N would lower the cost (D = " +
                number(limit.criterion, 4) + ") but clips only " + number(100.0 * limit.clipped_fraction, 3) +
                " % of the samples";
      }
      limit.note = text;
    }
  }
  const Theta& theta = fit.theta;
  result.iterations = fit.iterations;
  result.converged = fit.converged;
  result.brief_report = fit.brief_report;
  result.correlation_factor = fit.correlation_factor;
  result.residual_std = fit.residual_std;

  // 4. Report.
  result.damper = withTheta(prior, theta);
  for (std::size_t j = 0; j < kParameterCount; ++j) {
    ParameterEstimate& p = result.parameters[j];
    p.name = kNames[j];
    p.unit = kUnits[j];
    p.prior = prior_theta[j];
    p.value = theta[j];
    p.identifiable = !fit.held[j];
    if (fit.held[j]) {
      p.standard_error = p.ci_low = p.ci_high = kNaN;
      p.reason = fit.reasons[j];
      p.note = "held at its prior value " + number(prior_theta[j], 6) + " (" + options.prior_source + ")";
      continue;
    }
    const double tolerance = 1e-6 * std::max(1.0, std::abs(theta[j]));
    const bool at_lower = std::abs(theta[j] - kLower[j]) <= tolerance;
    if (at_lower || std::abs(theta[j] - kUpper[j]) <= tolerance) {
      // A bound, not the data, set it: the unconstrained optimum lies beyond the model's range (a model
      // error, or nothing to identify), and an interval around a bound means nothing.
      p.identifiable = false;
      p.standard_error = p.ci_low = p.ci_high = kNaN;
      p.reason = std::string("ended at its ") + (at_lower ? "lower" : "upper") + " bound " +
                 number(at_lower ? kLower[j] : kUpper[j]) + " " + kUnits[j] + ": the data push it " +
                 (at_lower ? "below" : "above") + " the model's range, so the bound, not the data, sets it";
      p.note = "the bound's value is kept; check the log (units, sign of the force, excitation)";
      continue;
    }
    p.standard_error = fit.standard_error[j];
    p.ci_low = theta[j] - kZ95 * fit.standard_error[j];
    p.ci_high = theta[j] + kZ95 * fit.standard_error[j];
  }
  if (diagnosis.single_level && result.parameters[kBeta1].identifiable && !result.parameters[kBeta2].identifiable) {
    const double level = diagnosis.single_level_value;
    result.parameters[kBeta1].note = "fitted with beta2 held at " + number(prior.beta2) +
                                     ": only beta1 d_c^beta2 = " +
                                     number(theta[kBeta1] * std::pow(level, theta[kBeta2])) +
                                     " N at d_c = " + number(level) + " is determined by these data";
  }

  result.t = log.t;
  result.force_measured = log.force;
  result.force_model = runModel(data, theta);
  result.sign_uncertain.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) result.sign_uncertain[i] = isRestart(data, i) ? 1 : 0;
  // Over the samples that carry a residual (a restart fits its sample exactly by construction).
  const std::size_t kept = std::max<std::size_t>(n - result.uncertain_sign_samples, 1);
  double mean = 0.0;
  for (std::size_t i = 0; i < n; ++i) mean += isRestart(data, i) ? 0.0 : log.force[i];
  mean /= static_cast<double>(kept);
  double sse = 0.0, spread = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (isRestart(data, i)) continue;
    const double r = result.force_model[i] - log.force[i];
    sse += r * r;
    spread += (log.force[i] - mean) * (log.force[i] - mean);
  }
  result.rmse = std::sqrt(sse / static_cast<double>(kept));
  result.nrmse = spread > 0.0 ? std::sqrt(sse / spread) : kInfinity;
  result.fit_percent = 100.0 * (1.0 - result.nrmse);
  result.saturated_fraction = staticForceReach(log, result.damper, result.damper.force_max).first;
  if (result.residual_std == 0.0) result.residual_std = std::sqrt(sse / static_cast<double>(kept));
  if (!result.converged && result.iterations > 0) {
    result.warnings.push_back("Ceres stopped before convergence: " + result.brief_report);
  }
  if (result.saturated_fraction > 0.05) {
    result.warnings.push_back(number(100.0 * result.saturated_fraction, 3) +
                              " % of the samples drive the model into saturation (force_max = " +
                              number(result.damper.force_max) + " N, " +
                              (identify_limit ? "identified" : "from the prior") +
                              "): those carry little information on the other parameters");
  }
  return result;
}

IdentificationResult identifyDamper(const io::TimeSeries& series, const DamperLogOptions& log_options,
                                    const vehicle::DamperParameters& prior, const IdentificationOptions& options) {
  DamperLog log = makeDamperLog(series, log_options);
  if (log.rate_measured || log_options.derivative_cutoff_hz > 0.0) return identifyDamper(log, prior, options);
  const double nyquist = 0.5 / log.sample_time;
  std::optional<IdentificationResult> best;
  double best_score = kInfinity;
  std::ostringstream choice;
  choice << "derivative cutoff chosen by the median |residual| of the fit:";
  for (double cutoff : {50.0, 100.0, 150.0, 200.0}) {
    if (!(cutoff < 0.4 * nyquist) && cutoff != 50.0) continue;
    DamperLogOptions trial = log_options;
    trial.derivative_cutoff_hz = std::min(cutoff, 0.4 * nyquist);
    IdentificationResult result = identifyDamper(makeDamperLog(series, trial), prior, options);
    std::vector<double> residual;
    residual.reserve(result.t.size());
    for (std::size_t i = 0; i < result.t.size(); ++i) {
      if (result.sign_uncertain[i] == 0) residual.push_back(std::abs(result.force_model[i] - result.force_measured[i]));
    }
    const double score = median(std::move(residual));
    choice << " " << trial.derivative_cutoff_hz << " Hz: " << number(score, 4) << " N;";
    if (score < best_score) {
      best_score = score;
      best = std::move(result);
    }
    if (trial.derivative_cutoff_hz < cutoff) break;  // the Nyquist limit was reached
  }
  best->derivative_choice = choice.str();
  return std::move(*best);
}

}  // namespace lpvfe::ident
