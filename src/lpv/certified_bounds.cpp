#include "lpvfe/lpv/certified_bounds.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "lpvfe/lmi/problem.h"
#include "lpvfe/lti/norms.h"
#include "lpvfe/lti/state_space.h"
#include "lpvfe/vehicle/er_damper.h"

namespace lpvfe::lpv {
namespace {

using lmi::AffineMatrix;

// "<what> at rho = <rho>" (an ostringstream: GCC 12 warns falsely on inlined literal + std::string chains).
std::string atRho(const char* what, double rho) {
  std::ostringstream text;
  text << what << " at rho = " << rho;
  return text.str();
}

// One design point's error system in the synthesis's scaled coordinates: x~ = S x, dw~ = dw / dw_scale.
struct ScaledErrorSystem {
  Eigen::MatrixXd A, B_nu, B_w;
  Eigen::RowVectorXd E;
};

ScaledErrorSystem scaledErrorSystem(const ObserverDesign& design, const SynthesisScaling& scaling, double rho) {
  const AugmentedModel& m = design.model;
  const Eigen::MatrixXd L = design.gain(rho);
  const Eigen::MatrixXd S = scaling.s.asDiagonal(), S_inv = scaling.s.cwiseInverse().asDiagonal();
  ScaledErrorSystem out;
  out.A = S * (m.A(rho) - L * m.C(rho)) * S_inv;
  out.B_nu = S * (m.B_nu - L * m.D_nu);
  out.B_w = S * (m.B_w - L * m.D_w) * scaling.dw_scale;
  out.E = m.E * S_inv;
  return out;
}

// The Lyapunov variable: banded: block-diagonal in (non-alpha, alpha), so that T P T = P (what lets one P
// cover both signs of rho); otherwise full.
AffineMatrix lyapunovVariable(lmi::Problem& problem, const ObserverDesign& design, const std::string& name) {
  const int n = design.model.states();
  if (design.settings.scheduling != Scheduling::kBanded) return problem.symmetric(n, name);
  const int alpha = design.model.alpha_index;
  Eigen::MatrixXd select_rest = Eigen::MatrixXd::Zero(n - 1, n), select_alpha = Eigen::MatrixXd::Zero(1, n);
  for (int i = 0, row = 0; i < n; ++i) {
    if (i != alpha) select_rest(row++, i) = 1.0;
  }
  select_alpha(0, alpha) = 1.0;
  const auto rest = problem.symmetric(n - 1, name + "_rest");
  const auto a = problem.symmetric(1, name + "_alpha");
  return AffineMatrix(select_rest.transpose()) * rest * AffineMatrix(select_rest) +
         AffineMatrix(select_alpha.transpose()) * a * AffineMatrix(select_alpha);
}

// The largest eigenvalue of a symmetric matrix (its symmetric part).
double maxEigenvalue(const Eigen::MatrixXd& M) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (M + M.transpose()), Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
}

// The H2 bound (squared, normalised input) that Lyapunov matrices P_k certify in double precision, or +inf:
// max_k trace(B_k^T P_k B_k) if He(P_k A_k) + E^T E <= 0 (largest eigenvalue <= 0) at every k.
double h2Certified(const std::vector<Eigen::MatrixXd>& P, const std::vector<ScaledErrorSystem>& systems, double nu_scale) {
  double bound = 0.0;
  for (std::size_t k = 0; k < systems.size(); ++k) {
    const ScaledErrorSystem& s = systems[k];
    if (maxEigenvalue(P[k] * s.A + s.A.transpose() * P[k] + s.E.transpose() * s.E) > 0.0)
      return std::numeric_limits<double>::infinity();
    bound = std::max(bound, (s.B_nu.transpose() * P[k] * s.B_nu).trace() / (nu_scale * nu_scale));
  }
  return bound;
}

// The H-inf bound (squared, normalised: input B / sqrt(w_scale), output E / sqrt(w_scale)) that the P_k certify
// in double precision, or +inf: the smallest h with R_k = -(He(P_k A_k) + E^T E / w_scale) > 0 (Cholesky) and
// h >= lambda_max(B^T P_k R_k^-1 P_k B / w_scale) at every k, the Schur complement of the bounded-real LMI
// [[He(P A) + E^T E / w_scale, P B / sqrt(w_scale)], [*, -h I]] <= 0.
double hinfCertified(const std::vector<Eigen::MatrixXd>& P, const std::vector<ScaledErrorSystem>& systems, double w_scale) {
  double h = 0.0;
  for (std::size_t k = 0; k < systems.size(); ++k) {
    const ScaledErrorSystem& s = systems[k];
    const Eigen::MatrixXd R = -(P[k] * s.A + s.A.transpose() * P[k] + s.E.transpose() * s.E / w_scale);
    const Eigen::LLT<Eigen::MatrixXd> cholesky(0.5 * (R + R.transpose()));
    if (cholesky.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
    const Eigen::MatrixXd PB = P[k] * s.B_w / std::sqrt(w_scale);
    h = std::max(h, maxEigenvalue(PB.transpose() * cholesky.solve(PB)));
  }
  return h;
}

// The smallest bound `certified` gives over the repairs c P_k + d P_syn of the solver's matrices: CSDP meets
// the LMIs only to its tolerance, c >= 1 scales a slightly violated inequality into a satisfied one where
// He(P A) < 0, and d P_syn adds the synthesis's strict Lyapunov matrix (He(P_syn A_k) <= -2 beta P_syn -
// margin I at every design point), which makes it negative everywhere. Each candidate is checked in full.
template <typename Certify>
double bestRepair(const std::vector<Eigen::MatrixXd>& P, const Eigen::MatrixXd& P_syn, Certify certified) {
  constexpr double kScalings[] = {1.0, 1.0 + 1e-6, 1.0 + 1e-4, 1.01, 1.1, 2.0};
  constexpr double kShares[] = {0.0, 1e-10, 1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 1e-1};
  double largest = 0.0;
  for (const Eigen::MatrixXd& p : P) largest = std::max(largest, p.norm());
  const double unit = largest / P_syn.norm();  // d in units of the solver's P
  double best = std::numeric_limits<double>::infinity();
  for (double d : kShares) {
    for (double c : kScalings) {
      std::vector<Eigen::MatrixXd> candidate;
      for (const Eigen::MatrixXd& p : P) candidate.push_back(c * p + (d * unit) * P_syn);
      best = std::min(best, certified(candidate));
    }
    if (std::isfinite(best)) break;  // the smallest share that repairs the point: larger ones only add
  }
  return best;
}

// P_k >= 0 in double precision (the smallest eigenvalue of each, symmetrised, is >= 0).
bool positiveSemidefinite(const std::vector<Eigen::MatrixXd>& P) {
  for (const Eigen::MatrixXd& p : P) {
    if (-maxEigenvalue(-p) < 0.0) return false;
  }
  return true;
}

// One Lyapunov variable per design point, each constrained P_k >= 0: banded, the same (shared) one at both.
std::vector<AffineMatrix> lyapunovVariables(lmi::Problem& problem, const ObserverDesign& design,
                                            const std::vector<double>& points) {
  std::vector<AffineMatrix> P;
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (design.settings.scheduling == Scheduling::kBanded && k > 0) {
      P.push_back(P.front());
      continue;
    }
    P.push_back(lyapunovVariable(problem, design, k == 0 ? "P0" : "P1"));
    problem.addPositiveDefinite(P.back(), atRho("P >= 0", points[k]), 0.0);
  }
  return P;
}

// Minimises `objective` (after handing the problem to the hook as `name`) and returns the squared bound the
// solver's P certifies in double precision (bestRepair), or +inf if the solve failed or P is not positive
// semidefinite. `summary` receives the solve's.
template <typename Certify>
double solveAndCheck(lmi::Problem& problem, const AffineMatrix& objective, const char* name, const SolveHook& hook,
                     const lmi::SolverOptions& options, const std::vector<AffineMatrix>& P, const Eigen::MatrixXd& P_syn,
                     lmi::SolveSummary& summary, Certify certified) {
  problem.minimize(objective);
  if (hook) hook(name, problem, options);
  summary = problem.solve(options);
  if (!summary.ok()) return std::numeric_limits<double>::infinity();
  std::vector<Eigen::MatrixXd> values;
  for (const AffineMatrix& p : P) values.push_back(problem.value(p, summary));
  if (!positiveSemidefinite(values)) return std::numeric_limits<double>::infinity();
  return bestRepair(values, P_syn, certified);
}

// The scaled error systems at `count` values of theta = (rho - rho_eps) / (rho_max - rho_eps) in [0, 1]
// (the gain outside the band, which is constant there), with the thetas.
std::vector<ScaledErrorSystem> rateBoundedPoints(const ObserverDesign& design, const SynthesisScaling& scaling, int count,
                                                 std::vector<double>& thetas) {
  const double lo = design.settings.rho_eps, hi = design.settings.rho_max;
  std::vector<ScaledErrorSystem> systems;
  for (int k = 0; k < count; ++k) {
    thetas.push_back(k / (count - 1.0));
    systems.push_back(scaledErrorSystem(design, scaling, lo + (hi - lo) * thetas.back()));
  }
  return systems;
}

// The squared, normalised H-inf bound that P(theta) = P0 + theta P1 certifies in double precision at every
// point and both rate signs (certifyRateBoundedHinf's header), or +inf: P(theta) >= 0 (eigenvalues),
// R = -(He(P A) + s nu P1 + E^T E / w) > 0 (Cholesky), h >= lambda_max(B^T P R^-1 P B / w).
double rateBoundedCertified(const Eigen::MatrixXd& P0, const Eigen::MatrixXd& P1, const std::vector<ScaledErrorSystem>& systems,
                            const std::vector<double>& thetas, double nu, double w_scale) {
  double h = 0.0;
  for (std::size_t k = 0; k < systems.size(); ++k) {
    const ScaledErrorSystem& s = systems[k];
    const Eigen::MatrixXd P = P0 + thetas[k] * P1;
    if (-maxEigenvalue(-P) < 0.0) return std::numeric_limits<double>::infinity();
    const Eigen::MatrixXd PB = P * s.B_w / std::sqrt(w_scale);
    for (const double sign : {-1.0, 1.0}) {
      const Eigen::MatrixXd R = -(P * s.A + s.A.transpose() * P + (sign * nu) * P1 + s.E.transpose() * s.E / w_scale);
      const Eigen::LLT<Eigen::MatrixXd> cholesky(0.5 * (R + R.transpose()));
      if (cholesky.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
      h = std::max(h, maxEigenvalue(PB.transpose() * cholesky.solve(PB)));
    }
  }
  return h;
}

}  // namespace

CertifiedBounds certifyBounds(const ObserverDesign& design, const SolveHook& hook) {
  if (design.vertex_gain.empty() || design.vertex_rho.size() != 2)
    throw std::invalid_argument("certifyBounds: the design has no gains (its solve failed)");
  const SynthesisScaling scaling = synthesisScaling(design.model, design.settings.force_reference);
  // Design points: banded: the ends of [rho_eps, rho_max], where A_cl is affine in rho; paper vertex: +-rho_max.
  const std::vector<double> points = design.settings.scheduling == Scheduling::kBanded
                                         ? std::vector<double>{design.settings.rho_eps, design.settings.rho_max}
                                         : design.vertex_rho;
  std::vector<ScaledErrorSystem> systems;
  double h2_frozen = 0.0, hinf_frozen = 0.0;  // the largest frozen norms at the points, scaled units
  for (double rho : points) {
    systems.push_back(scaledErrorSystem(design, scaling, rho));
    const ScaledErrorSystem& s = systems.back();
    try {
      h2_frozen = std::max(h2_frozen, lti::h2Norm(lti::StateSpace::strictlyProper(s.A, s.B_nu, s.E)));
      hinf_frozen = std::max(hinf_frozen, lti::hinfNorm(lti::StateSpace::strictlyProper(s.A, s.B_w, s.E)).norm);
    } catch (const std::exception&) {
      // Not stable (the synthesis's certificate says otherwise, so this is no design): nothing to certify.
      return CertifiedBounds{};
    }
  }
  // Normalisation (header): the certified level comes out O(1). H2: the input divided by the frozen norm.
  // H-inf: input and output each divided by the square root of it (e_alpha's response to dw is ~1e-7 of the
  // other states' here; dividing the input alone made their response 1e7 and CSDP's point violated the LMI by
  // 2e-5, the output alone made E^T E 1e13). A point with norm 0 keeps scale 1.
  const double nu_scale = h2_frozen > 0.0 ? h2_frozen : 1.0, w_scale = hinf_frozen > 0.0 ? hinf_frozen : 1.0;
  // The synthesis's Lyapunov matrix in the scaled coordinates (design.P = S P~ S), for bestRepair.
  const Eigen::MatrixXd S_inv = scaling.s.cwiseInverse().asDiagonal();
  const Eigen::MatrixXd P_syn = S_inv * design.P * S_inv;
  CertifiedBounds bounds;

  {  // H2: minimise t >= trace(B^T P_k B) at every point.
    lmi::Problem problem;
    const auto t = problem.scalar("t");
    const std::vector<AffineMatrix> P = lyapunovVariables(problem, design, points);
    for (std::size_t k = 0; k < points.size(); ++k) {
      const ScaledErrorSystem& s = systems[k];
      problem.addNegativeDefinite(lmi::He(P[k] * AffineMatrix(s.A)) + AffineMatrix(s.E.transpose() * s.E),
                                  atRho("H2 Lyapunov", points[k]), 0.0);
      const Eigen::MatrixXd B = s.B_nu / nu_scale;
      problem.addPositiveDefinite(t - lmi::trace(AffineMatrix(B.transpose()) * P[k] * AffineMatrix(B)),
                                  atRho("H2 trace", points[k]), 0.0);
    }
    const double squared = solveAndCheck(problem, t, "certify-h2", hook, design.settings.solver, P, P_syn, bounds.h2_summary,
                                         [&](const std::vector<Eigen::MatrixXd>& candidate) {
                                           return h2Certified(candidate, systems, nu_scale);
                                         });
    bounds.h2 = std::sqrt(squared) * nu_scale;
  }
  {  // H-inf: minimise h = (g / w_scale)^2 subject to the bounded-real LMI of the normalised system (header).
    lmi::Problem problem;
    const auto h = problem.scalar("h");
    const std::vector<AffineMatrix> P = lyapunovVariables(problem, design, points);
    for (std::size_t k = 0; k < points.size(); ++k) {
      const ScaledErrorSystem& s = systems[k];
      const AffineMatrix PB = P[k] * AffineMatrix(s.B_w / std::sqrt(w_scale));
      problem.addNegativeDefinite(
          lmi::block({{lmi::He(P[k] * AffineMatrix(s.A)) + AffineMatrix(s.E.transpose() * s.E / w_scale), PB},
                      {transpose(PB), -1.0 * h}}),
          atRho("bounded real", points[k]), 0.0);
    }
    const double squared = solveAndCheck(problem, h, "certify-hinf", hook, design.settings.solver, P, P_syn,
                                         bounds.hinf_summary, [&](const std::vector<Eigen::MatrixXd>& candidate) {
                                           return hinfCertified(candidate, systems, w_scale);
                                         });
    bounds.hinf = std::sqrt(squared) * w_scale / scaling.dw_scale;  // 1/m
  }
  return bounds;
}

double damperForceRateBound(const vehicle::DamperParameters& damper) {
  return 2.0 * vehicle::forceRange(damper) / damper.tau;
}

RateBoundedHinf certifyRateBoundedHinf(const ObserverDesign& design, double rate_bound, const SolveHook& hook, int grid,
                                       int check_points) {
  if (design.settings.scheduling != Scheduling::kBanded || design.vertex_gain.empty())
    throw std::invalid_argument("certifyRateBoundedHinf: needs a banded design with gains");
  if (!(std::isfinite(rate_bound) && rate_bound >= 0.0))
    throw std::invalid_argument("certifyRateBoundedHinf: the rate bound must be finite and >= 0 N/s");
  if (grid < 2 || check_points < grid) throw std::invalid_argument("certifyRateBoundedHinf: grid >= 2 and check_points >= grid");
  // A design rebuilt from a gains file has no force reference (0): the synthesis's default, rho_max. The
  // scaling only conditions the problem; the bound is checked in double precision either way.
  const double force_reference = design.settings.force_reference > 0.0 ? design.settings.force_reference : design.settings.rho_max;
  const SynthesisScaling scaling = synthesisScaling(design.model, force_reference);
  const double nu = rate_bound / (design.settings.rho_max - design.settings.rho_eps);  // 1/s, the bound on |theta'|
  std::vector<double> grid_theta, check_theta;
  const std::vector<ScaledErrorSystem> systems = rateBoundedPoints(design, scaling, grid, grid_theta);
  const std::vector<ScaledErrorSystem> checks = rateBoundedPoints(design, scaling, check_points, check_theta);
  RateBoundedHinf result;
  result.rate_bound = rate_bound;
  result.grid = grid;
  result.check_points = check_points;
  double worst = 0.0;  // scaled units
  for (const ScaledErrorSystem& s : checks) {
    try {
      worst = std::max(worst, lti::hinfNorm(lti::StateSpace::strictlyProper(s.A, s.B_w, s.E)).norm);
    } catch (const std::exception&) {
      return result;  // not stable at a frozen point: nothing to certify (the verification says so too)
    }
  }
  result.worst_frozen_hinf = worst / scaling.dw_scale;
  const double w_scale = worst > 0.0 ? worst : 1.0;

  // P0 and P1 are full: one side of the band needs no symmetry (a P commuting with T, as the common-P bound
  // needs for sign changes, keeps this bound at the common P's, measured).
  lmi::Problem problem;
  const auto h = problem.scalar("h");
  const int n = design.model.states();
  const AffineMatrix P0 = problem.symmetric(n, "P0"), P1 = problem.symmetric(n, "P1");
  for (int k = 0; k < grid; ++k) {
    const ScaledErrorSystem& s = systems[k];
    const double rho = design.settings.rho_eps + (design.settings.rho_max - design.settings.rho_eps) * grid_theta[k];
    const AffineMatrix P = P0 + grid_theta[k] * P1;
    problem.addPositiveDefinite(P, atRho("P(rho) >= 0", rho), 0.0);
    const AffineMatrix PB = P * AffineMatrix(s.B_w / std::sqrt(w_scale));
    for (const double sign : {-1.0, 1.0}) {
      problem.addNegativeDefinite(
          lmi::block({{lmi::He(P * AffineMatrix(s.A)) + (sign * nu) * P1 + AffineMatrix(s.E.transpose() * s.E / w_scale), PB},
                      {transpose(PB), -1.0 * h}}),
          atRho(sign > 0.0 ? "rate-bounded real (rho' > 0)" : "rate-bounded real (rho' < 0)", rho), 0.0);
    }
  }
  problem.minimize(h);
  if (hook) hook("certify-hinf-rate-bounded", problem, design.settings.solver);
  result.summary = problem.solve(design.settings.solver);
  if (!result.summary.ok()) return result;
  const Eigen::MatrixXd P0v = problem.value(P0, result.summary), P1v = problem.value(P1, result.summary);
  double squared = std::numeric_limits<double>::infinity();
  for (const double c : {1.0, 1.0 + 1e-6, 1.0 + 1e-4, 1.01, 1.1, 2.0}) {
    squared = std::min(squared, rateBoundedCertified(c * P0v, c * P1v, checks, check_theta, nu, w_scale));
  }
  result.hinf = std::sqrt(squared) * w_scale / scaling.dw_scale;  // 1/m (infinite if nothing certified)
  return result;
}

}  // namespace lpvfe::lpv
