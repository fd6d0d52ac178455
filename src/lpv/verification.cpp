#include "lpvfe/lpv/verification.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <thread>

#include "lpvfe/lti/norms.h"
#include "lpvfe/lti/state_space.h"

namespace lpvfe::lpv {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// M without row and column `index`.
Eigen::MatrixXd withoutRowAndColumn(const Eigen::MatrixXd& M, int index) {
  std::vector<int> keep;
  for (int i = 0; i < M.rows(); ++i) {
    if (i != index) keep.push_back(i);
  }
  return M(keep, keep);
}

}  // namespace

bool inPoleRegion(const SynthesisSettings& settings, const Eigen::MatrixXd& A, double tolerance) {
  if (!(settings.max_pole_magnitude > 0.0) && !(settings.min_damping_ratio > 0.0)) return true;
  const Eigen::VectorXcd eigenvalues = Eigen::EigenSolver<Eigen::MatrixXd>(balanced(A), false).eigenvalues();
  for (const std::complex<double>& lambda : eigenvalues) {
    if (settings.max_pole_magnitude > 0.0 &&
        std::abs(lambda + settings.pole_disk_center) > settings.max_pole_magnitude * (1.0 + 1e-6) + tolerance)
      return false;
    // Damping zeta = -Re / |lambda|: -Re >= zeta |lambda|. The region LMIs are non-strict, so an eigenvalue
    // may sit on the boundary: 1e-6 relative slack for the solver's accuracy, as for the norms.
    if (settings.min_damping_ratio > 0.0 &&
        -lambda.real() < (settings.min_damping_ratio - 1e-6) * std::abs(lambda) - tolerance)
      return false;
  }
  return true;
}

Eigen::MatrixXd balanced(const Eigen::MatrixXd& A) {
  // Parlett-Reinsch: scale row i by 1/f and column i by f (a similarity, powers of two: exact) until each
  // row and column have comparable off-diagonal 1-norms.
  Eigen::MatrixXd B = A;
  for (int sweep = 0; sweep < 50; ++sweep) {
    bool changed = false;
    for (Eigen::Index i = 0; i < B.rows(); ++i) {
      const double column = B.col(i).cwiseAbs().sum() - std::abs(B(i, i));
      const double row = B.row(i).cwiseAbs().sum() - std::abs(B(i, i));
      if (column == 0.0 || row == 0.0) continue;
      const double f = std::ldexp(1.0, static_cast<int>(std::lround(0.5 * std::log2(row / column))));
      if (f == 1.0) continue;
      B.col(i) *= f;
      B.row(i) /= f;
      changed = true;
    }
    if (!changed) break;
  }
  return B;
}

double spectralAbscissa(const Eigen::MatrixXd& A) {
  return Eigen::EigenSolver<Eigen::MatrixXd>(balanced(A), false).eigenvalues().real().maxCoeff();
}

double eigenvalueTolerance(const Eigen::MatrixXd& A) {
  // Backward-stable eigenvalues of the balanced matrix B are exact for B + dB, ||dB|| ~ n eps ||B||; 1000 eps
  // leaves room for the eigenvalues' condition. The Frobenius norm of the unbalanced A (SI units: 4e5 for
  // the observer, whose eigenvalues are below 1500 rad/s) overstated this 100-fold and more.
  return 1e3 * std::numeric_limits<double>::epsilon() * std::max(1.0, balanced(A).norm());
}

FrozenErrorSystem frozenErrorSystem(const ObserverDesign& design, double rho) {
  const AugmentedModel& m = design.model;
  const Eigen::MatrixXd L = design.gain(rho);
  const double r = std::clamp(rho, -design.settings.rho_max, design.settings.rho_max);
  FrozenErrorSystem s;
  s.A = m.A(r) - L * m.C(r);
  s.B_nu = m.B_nu - L * m.D_nu;
  s.B_w = m.B_w - L * m.D_w;
  s.E = m.E;
  return s;
}

bool inGuaranteeScope(const ObserverDesign& design, double rho) {
  const SynthesisSettings& s = design.settings;
  if (s.scheduling == Scheduling::kBanded) return std::abs(rho) <= s.rho_max * (1.0 + 1e-12);
  return std::abs(std::abs(rho) - s.rho_max) <= 1e-12 * s.rho_max;
}

std::vector<double> verificationGrid(const ObserverDesign& design, int points) {
  if (points < 3) throw std::invalid_argument("verification grid: need at least 3 points, got " + std::to_string(points));
  const double rho_max = design.settings.rho_max;
  std::vector<double> grid;
  for (int i = 0; i < points; ++i) grid.push_back(-rho_max + 2.0 * rho_max * i / (points - 1));
  for (double special : {0.0, design.settings.rho_eps, -design.settings.rho_eps}) grid.push_back(special);
  std::sort(grid.begin(), grid.end());
  grid.erase(std::unique(grid.begin(), grid.end(), [](double a, double b) { return std::abs(a - b) < 1e-12; }), grid.end());
  return grid;
}

namespace {

// One frozen point's checks: independent of every other point (what lets the points run on threads).
FrozenRhoCheck checkPoint(const ObserverDesign& design, double rho) {
  const int alpha = design.model.alpha_index;
  const double beta = design.settings.decay_rate;
  FrozenRhoCheck check;
  check.rho = rho;
  check.in_scope = inGuaranteeScope(design, rho);
  check.alpha_frozen = design.alphaFrozen(rho);
  const FrozenErrorSystem s = frozenErrorSystem(design, rho);
  // Tolerance for "abscissa <= -beta": the eigenvalues' accuracy, on the scale of the eigenvalues.
  const double tolerance = eigenvalueTolerance(check.alpha_frozen ? withoutRowAndColumn(s.A, alpha) : s.A);
  if (check.alpha_frozen) {
    // alpha row of A_a - L C_a is zero: eigenvalues are {0 (held)} and those of the remaining block.
    check.spectral_abscissa = spectralAbscissa(withoutRowAndColumn(s.A, alpha));
    check.h2 = 0.0;    // e_alpha' = 0 and e_alpha(0) = 0: neither input reaches it
    check.hinf = 0.0;
  } else {
    check.alpha_unobservable = s.A.col(alpha).norm() == 0.0;
    check.spectral_abscissa = spectralAbscissa(s.A);
    check.h2 = kInfinity;
    check.hinf = kInfinity;
    // Norms only of clearly stable systems; an abscissa within rounding of 0 (rho next to 0 in the
    // paper's design) counts as not stable. A SLICOT failure leaves the norms infinite: the point fails
    // its check, it is never passed on a guess.
    if (check.spectral_abscissa < -tolerance) {
      try {
        check.h2 = lti::h2Norm(lti::StateSpace::strictlyProper(s.A, s.B_nu, s.E));
        check.hinf = lti::hinfNorm(lti::StateSpace::strictlyProper(s.A, s.B_w, s.E)).norm;
      } catch (const std::exception&) {
        check.h2 = kInfinity;
        check.hinf = kInfinity;
      }
    }
  }
  check.decay_ok = check.spectral_abscissa <= -beta + tolerance && !check.alpha_unobservable;
  check.region_ok = inPoleRegion(design.settings, check.alpha_frozen ? withoutRowAndColumn(s.A, alpha) : s.A, tolerance);
  // Norm bounds: 1e-6 relative slack for the norms' own computational accuracy.
  // Against the tightest certified bound (the delivered gains' own, else the synthesis's).
  check.h2_ok = check.h2 <= design.h2Bound() * (1.0 + 1e-6);
  check.hinf_ok = check.hinf <= design.hinfBound() * (1.0 + 1e-6);
  return check;
}

}  // namespace

VerificationReport verifyDesign(const ObserverDesign& design, int points, int threads) {
  if (design.vertex_gain.empty()) throw std::invalid_argument("verifyDesign: the design has no gains (its solve failed)");
  const std::vector<double> grid = verificationGrid(design, points);
  std::vector<FrozenRhoCheck> checks(grid.size());
  // Each thread takes the next unchecked point (the norms cost more where alpha is updated, a band of rho,
  // and a campaign's threads share the cores with other work: a fixed share per thread finished with the
  // slowest thread, measured on the quick campaign as 190 ms on 2 threads against 205 ms on 1). Every point
  // lands in its own slot, so the report is the same for any thread count and order.
  const std::size_t workers = std::clamp<std::size_t>(threads > 0 ? static_cast<std::size_t>(threads) : 1, 1, std::max<std::size_t>(1, grid.size()));
  std::atomic<std::size_t> next{0};
  const auto work = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < grid.size();) checks[i] = checkPoint(design, grid[i]);
  };
  std::vector<std::thread> helpers;
  for (std::size_t w = 1; w < workers; ++w) helpers.emplace_back(work);
  work();
  for (std::thread& h : helpers) h.join();

  VerificationReport report;
  report.worst_abscissa_in_scope = -kInfinity;
  for (const FrozenRhoCheck& check : checks) {
    if (check.in_scope) {
      if (!check.ok()) ++report.failures_in_scope;
      report.worst_abscissa_in_scope = std::max(report.worst_abscissa_in_scope, check.spectral_abscissa);
      report.worst_h2_in_scope = std::max(report.worst_h2_in_scope, check.h2);
      report.worst_hinf_in_scope = std::max(report.worst_hinf_in_scope, check.hinf);
    } else if (!check.ok()) {
      ++report.failures_out_of_scope;
    }
    report.points.push_back(check);
  }
  return report;
}

}  // namespace lpvfe::lpv
