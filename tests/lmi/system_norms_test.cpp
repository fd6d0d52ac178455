// System norms as LMI optima, compared with independent references: closed forms, a dense frequency sweep
// and SLICOT (lti::hinfNorm = AB13DD, lti::h2Norm = AB13BD).
//
//   H-infinity (bounded real lemma): min g s.t. P > 0 and
//       [[A'P + PA, PB, C'], [B'P, -g I, D'], [C, D, -g I]] < 0        => g* = ||G||_inf
//   H2 (controllability form): min trace(N) s.t. [[AW + WA', B], [B', -I]] < 0, [[N, CW], [WC', W]] > 0
//       => trace(N)* = trace(C Wc C') = ||G||_2^2  (D = 0)
#include <gtest/gtest.h>

#include <complex>

#include "lpvfe/lmi/problem.h"
#include "lpvfe/lti/norms.h"
#include <random>

namespace lpvfe::lmi {
namespace {

// Test systems (kept here rather than borrowed from the lti tests so that this file stands alone).
// 1 / (s + a).
lti::StateSpace firstOrder(double a) {
  return lti::StateSpace::strictlyProper(Eigen::MatrixXd::Constant(1, 1, -a), Eigen::MatrixXd::Ones(1, 1),
                                         Eigen::MatrixXd::Ones(1, 1));
}

// wn^2 / (s^2 + 2 zeta wn s + wn^2).
lti::StateSpace secondOrder(double wn, double zeta) {
  Eigen::MatrixXd A(2, 2);
  A << 0.0, 1.0, -wn * wn, -2.0 * zeta * wn;
  Eigen::MatrixXd B(2, 1);
  B << 0.0, wn * wn;
  Eigen::MatrixXd C(1, 2);
  C << 1.0, 0.0;
  return lti::StateSpace::strictlyProper(A, B, C);
}

// Random n-state system with every pole at real part <= -margin (fixed seed: failures replay exactly).
lti::StateSpace randomStableSystem(int n, int m, int p, unsigned seed, bool with_feedthrough, double margin) {
  std::mt19937 generator(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const auto random = [&](int rows, int cols) {
    Eigen::MatrixXd matrix(rows, cols);
    for (int j = 0; j < cols; ++j)
      for (int i = 0; i < rows; ++i) matrix(i, j) = normal(generator);
    return matrix;
  };
  Eigen::MatrixXd A = random(n, n);
  const Eigen::MatrixXd B = random(n, m);
  const Eigen::MatrixXd C = random(p, n);
  const Eigen::MatrixXd D = with_feedthrough ? Eigen::MatrixXd(0.5 * random(p, m)) : Eigen::MatrixXd::Zero(p, m);
  const double abscissa = Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues().real().maxCoeff();
  A -= (abscissa + margin) * Eigen::MatrixXd::Identity(n, n);
  return lti::StateSpace(A, B, C, D);
}

struct NormResult {
  SolveSummary summary;
  double value = 0.0;
};

// Tight options: the optimum moves by O(margin), and the comparisons below are to 1e-6 relative.
SolverOptions tightOptions() {
  SolverOptions options;
  options.margin = 1e-9;
  options.tolerance = 1e-9;
  return options;
}

NormResult hinfByLmi(const lti::StateSpace& system, const SolverOptions& options = tightOptions()) {
  const auto n = static_cast<int>(system.states());
  const Eigen::Index m = system.inputs();
  const Eigen::Index p = system.outputs();
  Problem problem;
  const MatrixVariable P = problem.symmetric(n, "P");
  const ScalarVariable g = problem.scalar("g");
  const Eigen::MatrixXd& A = system.A;
  const Eigen::MatrixXd& B = system.B;
  const Eigen::MatrixXd& C = system.C;
  const Eigen::MatrixXd& D = system.D;
  problem.addPositiveDefinite(P, "P > 0");
  problem.addNegativeDefinite(block({{A.transpose() * P + P * A, P * B, C.transpose()},
                                     {transpose(P * B), -g * Eigen::MatrixXd::Identity(m, m), D.transpose()},
                                     {C, D, -g * Eigen::MatrixXd::Identity(p, p)}}),
                              "bounded real lemma");
  problem.minimize(g);
  NormResult result{problem.solve(options), 0.0};
  if (result.summary.ok()) result.value = problem.scalarValue(g, result.summary);
  return result;
}

NormResult h2SquaredByLmi(const lti::StateSpace& system) {
  const auto n = static_cast<int>(system.states());
  const Eigen::Index m = system.inputs();
  const auto p = static_cast<int>(system.outputs());
  Problem problem;
  const MatrixVariable W = problem.symmetric(n, "W");
  const MatrixVariable N = problem.symmetric(p, "N");
  problem.addNegativeDefinite(block({{system.A * W + W * system.A.transpose(), system.B},
                                     {system.B.transpose(), -Eigen::MatrixXd::Identity(m, m)}}),
                              "Gramian inequality");
  problem.addPositiveDefinite(block({{N, system.C * W}, {transpose(system.C * W), W}}), "N > C W C'");
  problem.minimize(trace(N));
  NormResult result{problem.solve(tightOptions()), 0.0};
  if (result.summary.ok()) result.value = result.summary.primal_objective;
  return result;
}

// max over a dense logarithmic grid of sigma_max(G(jw)): a lower bound on ||G||_inf, close to it when the
// grid resolves the peak.
double sweepHinf(const lti::StateSpace& system) {
  const Eigen::Index n = system.states();
  double best = Eigen::JacobiSVD<Eigen::MatrixXd>(system.D).singularValues()(0);
  for (int k = 0; k <= 20000; ++k) {
    const double w = std::pow(10.0, -3.0 + 7.0 * k / 20000.0);
    const Eigen::MatrixXcd resolvent = (std::complex<double>(0.0, w) * Eigen::MatrixXcd::Identity(n, n) -
                                        system.A.cast<std::complex<double>>())
                                           .inverse();
    const Eigen::MatrixXcd G = system.C.cast<std::complex<double>>() * resolvent * system.B.cast<std::complex<double>>() +
                               system.D.cast<std::complex<double>>();
    best = std::max(best, Eigen::JacobiSVD<Eigen::MatrixXcd>(G).singularValues()(0));
  }
  return best;
}

TEST(BoundedRealLemma, FirstOrderMatchesClosedForm) {
  for (const double a : {0.5, 2.0, 40.0}) {
    const NormResult lmi = hinfByLmi(firstOrder(a));
    ASSERT_TRUE(lmi.summary.ok()) << lmi.summary.FullReport();
    EXPECT_NEAR(lmi.value, 1.0 / a, 1e-6 / a) << "a = " << a;
  }
}

TEST(BoundedRealLemma, SecondOrderMatchesResonancePeak) {
  for (const double zeta : {0.05, 0.2, 0.5}) {
    const double wn = 7.0;
    const double peak = 1.0 / (2.0 * zeta * std::sqrt(1.0 - zeta * zeta));  // zeta < 1/sqrt(2)
    const lti::StateSpace system = secondOrder(wn, zeta);
    const NormResult lmi = hinfByLmi(system);
    ASSERT_TRUE(lmi.summary.ok()) << lmi.summary.FullReport();
    EXPECT_NEAR(lmi.value, peak, 1e-6 * peak) << "zeta = " << zeta;
    EXPECT_NEAR(lti::hinfNorm(system, 1e-10).norm, peak, 1e-8 * peak);
  }
}

TEST(BoundedRealLemma, RandomMimoSystemsMatchSlicotAb13dd) {
  for (const unsigned seed : {1U, 7U, 23U}) {
    for (const bool feedthrough : {false, true}) {
      const lti::StateSpace system = randomStableSystem(4, 2, 3, seed, feedthrough, 0.3);
      const double reference = lti::hinfNorm(system, 1e-10).norm;
      const NormResult lmi = hinfByLmi(system);
      ASSERT_TRUE(lmi.summary.ok()) << "seed " << seed << ": " << lmi.summary.FullReport();
      EXPECT_NEAR(lmi.value, reference, 1e-6 * reference) << "seed " << seed << " feedthrough " << feedthrough;
      // The sweep is a lower bound; the LMI's g is an upper bound (a certificate).
      const double sweep = sweepHinf(system);
      EXPECT_LE(sweep, lmi.value * (1.0 + 1e-9));
      EXPECT_NEAR(sweep, reference, 1e-3 * reference);
    }
  }
}

TEST(BoundedRealLemma, BadlyScaledQuarterCarMatchesAb13dd) {
  // Road height z_r -> suspension deflection z_def of a damped quarter car in SI units.
  const double m_s = 2.27, m_us = 0.25, k_s = 1396.8, k_t = 12269.81, c = 5.0;
  Eigen::MatrixXd A(4, 4);
  A << 0, 1, 0, 0,                                          //
      -k_s / m_s, -c / m_s, k_s / m_s, c / m_s,              //
      0, 0, 0, 1,                                            //
      k_s / m_us, c / m_us, -(k_s + k_t) / m_us, -c / m_us;  //
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(4, 1);
  B(3, 0) = k_t / m_us;
  Eigen::MatrixXd C(1, 4);
  C << 1, 0, -1, 0;
  const lti::StateSpace system = lti::StateSpace::strictlyProper(A, B, C);
  const double reference = lti::hinfNorm(system, 1e-10).norm;
  // In SI units the worst-case state is ~1e4 times the input (B has k_t/m_us = 5e4), so an absolute margin
  // eps on A'P + PA raises the optimal g by ~eps |x|^2 / |w|^2 ~ 5e7 eps: margin 1e-6 gives g = 60.8
  // instead of 12.04 (which is why the synthesis scales its states). 1e-11 moves g by < 1e-6 relative.
  SolverOptions options = tightOptions();
  options.margin = 1e-11;
  for (const bool equilibrate : {true, false}) {
    options.equilibrate = equilibrate;  // the scaling must not change the optimum, only the numerics
    const NormResult lmi = hinfByLmi(system, options);
    ASSERT_TRUE(lmi.summary.ok()) << lmi.summary.FullReport();
    EXPECT_NEAR(lmi.value, reference, 1e-6 * reference) << lmi.summary.BriefReport();
  }
}

TEST(BoundedRealLemma, EquilibrationDoesNotChangeTheOptimum) {
  const lti::StateSpace system = randomStableSystem(5, 2, 2, 5U, true, 0.2);
  SolverOptions options = tightOptions();
  options.margin = 1e-6;  // a visible margin: both solves must honour the same (absolute) one
  options.equilibrate = true;
  const NormResult scaled = hinfByLmi(system, options);
  options.equilibrate = false;
  const NormResult unscaled = hinfByLmi(system, options);
  ASSERT_TRUE(scaled.summary.ok()) << scaled.summary.FullReport();
  ASSERT_TRUE(unscaled.summary.ok()) << unscaled.summary.FullReport();
  EXPECT_NEAR(scaled.value, unscaled.value, 1e-7 * unscaled.value);
  EXPECT_GT(scaled.value, lti::hinfNorm(system, 1e-10).norm);  // a margin only ever raises g
}

TEST(H2ByLmi, FirstAndSecondOrderMatchClosedForms) {
  for (const double a : {0.5, 3.0}) {
    const NormResult lmi = h2SquaredByLmi(firstOrder(a));
    ASSERT_TRUE(lmi.summary.ok()) << lmi.summary.FullReport();
    EXPECT_NEAR(lmi.value, 1.0 / (2.0 * a), 1e-5 / (2.0 * a)) << "a = " << a;
  }
  for (const double zeta : {0.1, 0.7}) {
    const double wn = 3.0;
    const double h2_squared = wn / (4.0 * zeta);  // wn^2 / (s^2 + 2 zeta wn s + wn^2)
    const NormResult lmi = h2SquaredByLmi(secondOrder(wn, zeta));
    ASSERT_TRUE(lmi.summary.ok()) << lmi.summary.FullReport();
    EXPECT_NEAR(lmi.value, h2_squared, 1e-5 * h2_squared) << "zeta = " << zeta;
  }
}

TEST(H2ByLmi, RandomMimoMatchesSlicotAb13bd) {
  const lti::StateSpace system = randomStableSystem(5, 2, 2, 11U, false, 0.3);
  const double reference = std::pow(lti::h2Norm(system), 2);
  const NormResult lmi = h2SquaredByLmi(system);
  ASSERT_TRUE(lmi.summary.ok()) << lmi.summary.FullReport();
  EXPECT_NEAR(lmi.value, reference, 1e-5 * reference);
}

}  // namespace
}  // namespace lpvfe::lmi
