#include "lpvfe/lti/norms.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "lpvfe/lti/frequency_response.h"
#include "lti/random_systems.h"

namespace lpvfe::lti {
namespace {

using test_support::firstOrder;
using test_support::randomStableSystem;
using test_support::secondOrder;

constexpr double kInfinity = std::numeric_limits<double>::infinity();

struct SweepPeak {
  double gain;
  double frequency;
};

// An independent H-infinity estimate: sigma_max on a fine log grid (with the imaginary parts of the poles
// added, where lightly damped peaks sit), then repeated local refinement around the best point, then a
// comparison with the value at infinite frequency, sigma_max(D). Always a lower bound of the true norm.
SweepPeak sweepPeak(const StateSpace& system) {
  std::vector<double> grid = logspace(1e-4, 1e4, 2001);
  grid.push_back(0.0);
  const Eigen::VectorXcd poles = system.poles();
  for (Eigen::Index i = 0; i < poles.size(); ++i) {
    grid.push_back(std::abs(poles(i).imag()));
  }
  std::sort(grid.begin(), grid.end());
  grid.erase(std::unique(grid.begin(), grid.end()), grid.end());

  std::size_t best = 0;
  double best_gain = -1.0;
  for (std::size_t k = 0; k < grid.size(); ++k) {
    const double gain = maxSingularValue(system, grid[k]);
    if (gain > best_gain) {
      best_gain = gain;
      best = k;
    }
  }
  double low = grid[best == 0 ? 0 : best - 1];
  double high = grid[std::min(best + 1, grid.size() - 1)];
  double best_frequency = grid[best];
  for (int stage = 0; stage < 8; ++stage) {
    const int points = 101;
    double stage_best = best_frequency;
    for (int k = 0; k < points; ++k) {
      const double omega = low + (high - low) * k / (points - 1);
      const double gain = maxSingularValue(system, omega);
      if (gain > best_gain) {
        best_gain = gain;
        stage_best = omega;
      }
    }
    const double step = (high - low) / (points - 1);
    best_frequency = stage_best;
    low = std::max(0.0, best_frequency - step);
    high = best_frequency + step;
  }
  const double at_infinity =
      system.D.size() == 0 ? 0.0 : Eigen::JacobiSVD<Eigen::MatrixXd>(system.D).singularValues()(0);
  if (at_infinity > best_gain) {
    return {at_infinity, kInfinity};
  }
  return {best_gain, best_frequency};
}

TEST(HinfNorm, FirstOrderSystemIsOneOverAAtZeroFrequency) {
  for (const double a : {0.01, 1.0, 50.0}) {
    const HinfResult result = hinfNorm(firstOrder(a));
    EXPECT_NEAR(result.norm, 1.0 / a, 1e-9 / a) << "a = " << a;
    EXPECT_NEAR(result.peak_frequency, 0.0, 1e-6) << "a = " << a;
  }
}

TEST(HinfNorm, SecondOrderSystemMatchesTheResonancePeakFormula) {
  const double wn = 3.0;
  for (const double zeta : {0.005, 0.05, 0.2, 0.5, 0.7}) {
    const HinfResult result = hinfNorm(secondOrder(wn, zeta));
    const double expected = 1.0 / (2.0 * zeta * std::sqrt(1.0 - zeta * zeta));
    EXPECT_NEAR(result.norm, expected, 1e-8 * expected) << "zeta = " << zeta;
    EXPECT_NEAR(result.peak_frequency, wn * std::sqrt(1.0 - 2.0 * zeta * zeta), 1e-4 * wn) << "zeta = " << zeta;
  }
  // At and above zeta = 1/sqrt(2) there is no resonance: the peak is the DC gain, 1.
  for (const double zeta : {0.75, 1.0, 3.0}) {
    const HinfResult result = hinfNorm(secondOrder(wn, zeta));
    EXPECT_NEAR(result.norm, 1.0, 1e-9) << "zeta = " << zeta;
  }
}

TEST(HinfNorm, RandomMimoSystemsMatchAFineFrequencySweepAndNeverFallBelowIt) {
  struct Case {
    int n, m, p;
    bool with_feedthrough;
  };
  const Case cases[] = {{2, 1, 1, false}, {3, 2, 2, false}, {5, 1, 3, true}, {7, 2, 2, false},
                        {7, 3, 2, true},  {10, 2, 4, false}, {12, 3, 3, true}, {4, 4, 1, true}};
  unsigned seed = 100;
  for (const Case& c : cases) {
    for (int repeat = 0; repeat < 2; ++repeat, ++seed) {
      const StateSpace system = randomStableSystem(c.n, c.m, c.p, seed, c.with_feedthrough);
      const HinfResult result = hinfNorm(system);
      const SweepPeak sweep = sweepPeak(system);
      EXPECT_LE(sweep.gain, result.norm * (1.0 + 1e-9)) << "seed " << seed << ": the sweep exceeds the norm";
      EXPECT_NEAR(result.norm, sweep.gain, 1e-6 * sweep.gain) << "seed " << seed;
      // The reported frequency really attains the norm.
      if (std::isfinite(result.peak_frequency)) {
        EXPECT_NEAR(maxSingularValue(system, result.peak_frequency), result.norm, 1e-8 * result.norm)
            << "seed " << seed;
      }
    }
  }
}

TEST(HinfNorm, BadlyScaledQuarterCarMatchesTheSweep) {
  // Passive quarter car (Table 1 values with the damper's c_nom), road z_r -> suspension deflection.
  const double m_s = 2.27, m_us = 0.25, k_s = 1396.80, k_t = 12269.81, c = 59.97;
  Eigen::MatrixXd A(4, 4);
  A << 0, 1, 0, 0,                                   //
      -k_s / m_s, -c / m_s, k_s / m_s, c / m_s,      //
      0, 0, 0, 1,                                    //
      k_s / m_us, c / m_us, -(k_s + k_t) / m_us, -c / m_us;
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(4, 1);
  B(3, 0) = k_t / m_us;
  Eigen::MatrixXd C(1, 4);
  C << 1, 0, -1, 0;
  const StateSpace quarter_car = StateSpace::strictlyProper(A, B, C);
  const HinfResult result = hinfNorm(quarter_car);
  const SweepPeak sweep = sweepPeak(quarter_car);
  EXPECT_NEAR(result.norm, sweep.gain, 1e-6 * sweep.gain);
  EXPECT_LE(sweep.gain, result.norm * (1.0 + 1e-9));
}

TEST(HinfNorm, StaticGainIsTheLargestSingularValueOfD) {
  Eigen::MatrixXd D(2, 2);
  D << 3.0, 0.0, 0.0, -4.0;
  const StateSpace gain(Eigen::MatrixXd(0, 0), Eigen::MatrixXd(0, 2), Eigen::MatrixXd(2, 0), D);
  EXPECT_NEAR(hinfNorm(gain).norm, 4.0, 1e-14);
}

TEST(HinfNorm, PeakAtInfiniteFrequencyIsReportedAsInfinity) {
  // G(s) = 1 - 1/(s + 1) = s/(s + 1): gain rises to 1 as w -> inf.
  const StateSpace high_pass(Eigen::MatrixXd::Constant(1, 1, -1.0), Eigen::MatrixXd::Ones(1, 1),
                             Eigen::MatrixXd::Constant(1, 1, -1.0), Eigen::MatrixXd::Ones(1, 1));
  const HinfResult result = hinfNorm(high_pass);
  EXPECT_NEAR(result.norm, 1.0, 1e-9);
  EXPECT_TRUE(std::isinf(result.peak_frequency)) << result.peak_frequency;
}

TEST(HinfNorm, NoInputsOrNoOutputsGivesZero) {
  const StateSpace no_inputs(-Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd(2, 0), Eigen::MatrixXd::Ones(1, 2),
                             Eigen::MatrixXd(1, 0));
  EXPECT_EQ(hinfNorm(no_inputs).norm, 0.0);
}

TEST(HinfNorm, UnstableOrMarginalSystemsThrow) {
  EXPECT_THROW(hinfNorm(firstOrder(-1.0)), std::invalid_argument);  // 1/(s - 1)
  const StateSpace integrator = StateSpace::strictlyProper(Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Ones(1, 1),
                                                           Eigen::MatrixXd::Ones(1, 1));
  EXPECT_THROW(hinfNorm(integrator), std::invalid_argument);
  EXPECT_THROW(hinfNorm(secondOrder(1.0, 0.0)), std::invalid_argument);  // undamped
}

TEST(HinfNorm, BadToleranceThrows) {
  EXPECT_THROW(hinfNorm(firstOrder(1.0), -1e-3), std::invalid_argument);
  EXPECT_THROW(hinfNorm(firstOrder(1.0), 1.0), std::invalid_argument);
  EXPECT_THROW(hinfNorm(firstOrder(1.0), std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
}

TEST(H2Norm, FirstOrderSystemIsOneOverSqrtTwoA) {
  for (const double a : {0.02, 1.0, 40.0}) {
    const double expected = 1.0 / std::sqrt(2.0 * a);
    EXPECT_NEAR(h2Norm(firstOrder(a)), expected, 1e-12 * expected) << "a = " << a;
    EXPECT_NEAR(h2NormFromGramian(firstOrder(a)), expected, 1e-12 * expected) << "a = " << a;
  }
}

TEST(H2Norm, SecondOrderSystemSquaredIsWnOverFourZeta) {
  for (const double wn : {0.5, 3.0, 80.0}) {
    for (const double zeta : {0.01, 0.3, 1.0, 4.0}) {
      const double expected = std::sqrt(wn / (4.0 * zeta));
      EXPECT_NEAR(h2Norm(secondOrder(wn, zeta)), expected, 1e-10 * expected) << "wn " << wn << " zeta " << zeta;
    }
  }
}

TEST(H2Norm, Ab13bdAgreesWithTheGramianTraceOnRandomMimoSystems) {
  for (unsigned seed = 200; seed < 220; ++seed) {
    const int n = 2 + static_cast<int>(seed % 11);
    const int m = 1 + static_cast<int>(seed % 3);
    const int p = 1 + static_cast<int>((seed / 3) % 4);
    const StateSpace system = randomStableSystem(n, m, p, seed);
    const double slicot = h2Norm(system);
    const double gramian = h2NormFromGramian(system);
    EXPECT_NEAR(slicot, gramian, 1e-9 * gramian) << "seed " << seed;
    // And the dual form trace(B^T Wo B).
    const double dual = std::sqrt((system.B.transpose() * observabilityGramian(system) * system.B).trace());
    EXPECT_NEAR(slicot, dual, 1e-9 * dual) << "seed " << seed;
  }
}

TEST(H2Norm, AgreesWithTheIntegralOfTheSquaredFrobeniusGain) {
  // ||G||_2^2 = (1/pi) int_0^inf ||G(jw)||_F^2 dw; substitute w = tan(theta) to integrate over [0, pi/2)
  // with the composite Simpson rule (the integrand decays like 1/w^4 for a strictly proper G).
  const StateSpace system = randomStableSystem(4, 2, 2, 31);
  const int intervals = 20000;
  const double h = (std::numbers::pi / 2.0) / intervals;
  double sum = 0.0;
  for (int k = 0; k <= intervals; ++k) {
    const double theta = std::min(k * h, std::numbers::pi / 2.0 - 1e-12);
    const double omega = std::tan(theta);
    const double jacobian = 1.0 + omega * omega;
    const double weight = (k == 0 || k == intervals) ? 1.0 : (k % 2 == 1 ? 4.0 : 2.0);
    sum += weight * frequencyResponse(system, omega).squaredNorm() * jacobian;
  }
  const double integral = sum * h / 3.0 / std::numbers::pi;
  EXPECT_NEAR(h2Norm(system), std::sqrt(integral), 1e-7 * std::sqrt(integral));
}

TEST(H2Norm, NonzeroFeedthroughGivesInfinity) {
  const StateSpace system = randomStableSystem(3, 1, 1, 5, /*with_feedthrough=*/true);
  EXPECT_EQ(h2Norm(system), kInfinity);
  EXPECT_EQ(h2NormFromGramian(system), kInfinity);
}

TEST(H2Norm, UnstableSystemsThrow) {
  EXPECT_THROW(h2Norm(firstOrder(-0.5)), std::invalid_argument);
  EXPECT_THROW(h2NormFromGramian(firstOrder(-0.5)), std::invalid_argument);
  // Unstable with D != 0 still throws: stability is checked first.
  const StateSpace unstable(Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Ones(1, 1),
                            Eigen::MatrixXd::Ones(1, 1));
  EXPECT_THROW(h2Norm(unstable), std::invalid_argument);
}

TEST(H2Norm, StaticZeroGainIsZero) {
  const StateSpace gain(Eigen::MatrixXd(0, 0), Eigen::MatrixXd(0, 2), Eigen::MatrixXd(1, 0),
                        Eigen::MatrixXd::Zero(1, 2));
  EXPECT_EQ(h2Norm(gain), 0.0);
}

TEST(SolveLyapunov, ResidualVanishesAndSolutionIsSymmetric) {
  for (unsigned seed = 300; seed < 310; ++seed) {
    const int n = 1 + static_cast<int>(seed % 9);
    const StateSpace system = randomStableSystem(n, 2, 1, seed);
    Eigen::MatrixXd Q = Eigen::MatrixXd::Random(n, n);
    Q = (Q + Q.transpose()).eval();  // symmetric but indefinite: solveLyapunov must not need Q >= 0
    const Eigen::MatrixXd X = solveLyapunov(system.A, Q);
    const Eigen::MatrixXd residual = system.A * X + X * system.A.transpose() + Q;
    EXPECT_LT(residual.norm(), 1e-11 * (system.A.norm() * X.norm() + Q.norm())) << "seed " << seed;
    EXPECT_EQ((X - X.transpose()).norm(), 0.0);
  }
}

TEST(SolveLyapunov, WorksForUnstableAWithoutMirroredEigenvalues) {
  // Eigenvalues 1 and -3: lambda_i + lambda_j is never 0, so a unique (indefinite) solution exists.
  Eigen::MatrixXd A(2, 2);
  A << 1.0, 2.0, 0.0, -3.0;
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd X = solveLyapunov(A, Q);
  EXPECT_LT((A * X + X * A.transpose() + Q).norm(), 1e-13);
}

TEST(SolveLyapunov, ControllabilityGramianOfFirstOrderSystem) {
  // a Wc + Wc a + 1 = 0  =>  Wc = 1/(2a).
  EXPECT_NEAR(controllabilityGramian(firstOrder(4.0))(0, 0), 0.125, 1e-15);
  EXPECT_NEAR(observabilityGramian(firstOrder(4.0))(0, 0), 0.125, 1e-15);
  EXPECT_THROW(controllabilityGramian(firstOrder(-4.0)), std::invalid_argument);
}

TEST(SolveLyapunov, RejectsBadInputs) {
  EXPECT_THROW(solveLyapunov(Eigen::MatrixXd::Ones(2, 3), Eigen::MatrixXd::Identity(2, 2)), std::invalid_argument);
  EXPECT_THROW(solveLyapunov(-Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(3, 3)),
               std::invalid_argument);
  Eigen::MatrixXd asymmetric = Eigen::MatrixXd::Identity(2, 2);
  asymmetric(0, 1) = 0.5;
  EXPECT_THROW(solveLyapunov(-Eigen::MatrixXd::Identity(2, 2), asymmetric), std::invalid_argument);
  EXPECT_EQ(solveLyapunov(Eigen::MatrixXd(0, 0), Eigen::MatrixXd(0, 0)).size(), 0);
}

TEST(SolveLyapunov, SingularEquationThrows) {
  // Eigenvalues +1 and -1: lambda_1 + lambda_2 = 0, A X + X A^T is singular as a map.
  Eigen::MatrixXd A(2, 2);
  A << 1.0, 0.0, 0.0, -1.0;
  EXPECT_THROW(solveLyapunov(A, Eigen::MatrixXd::Identity(2, 2)), std::runtime_error);
}

}  // namespace
}  // namespace lpvfe::lti
