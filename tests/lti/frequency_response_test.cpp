#include "lpvfe/lti/frequency_response.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "lpvfe/lti/discretize.h"
#include "lti/random_systems.h"

namespace lpvfe::lti {
namespace {

using test_support::firstOrder;
using test_support::randomStableSystem;
using test_support::secondOrder;
using Complex = std::complex<double>;

TEST(FrequencyResponse, FirstOrderSystem) {
  const double a = 2.0;
  for (const double omega : {0.0, 0.5, 2.0, 100.0, -3.0}) {
    const Eigen::MatrixXcd response = frequencyResponse(firstOrder(a), omega);
    ASSERT_EQ(response.rows(), 1);
    ASSERT_EQ(response.cols(), 1);
    const Complex expected = 1.0 / Complex(a, omega);
    EXPECT_LT(std::abs(response(0, 0) - expected), 1e-15) << "omega = " << omega;
  }
}

TEST(FrequencyResponse, SecondOrderSystemAtItsNaturalFrequencyIsMinusJOverTwoZeta) {
  const double wn = 7.0;
  const double zeta = 0.05;
  const Complex response = frequencyResponse(secondOrder(wn, zeta), wn)(0, 0);
  EXPECT_NEAR(response.real(), 0.0, 1e-12);
  EXPECT_NEAR(response.imag(), -1.0 / (2.0 * zeta), 1e-12);
}

TEST(FrequencyResponse, MimoAgreesWithTheExplicitResolvent) {
  const StateSpace system = randomStableSystem(6, 3, 2, 7, /*with_feedthrough=*/true);
  for (const double omega : {0.0, 0.3, 1.7, 25.0}) {
    const Eigen::MatrixXcd resolvent =
        (Complex(0.0, omega) * Eigen::MatrixXcd::Identity(6, 6) - system.A.cast<Complex>()).inverse();
    const Eigen::MatrixXcd expected =
        system.C.cast<Complex>() * resolvent * system.B.cast<Complex>() + system.D.cast<Complex>();
    EXPECT_LT((frequencyResponse(system, omega) - expected).norm(), 1e-12 * expected.norm()) << "omega = " << omega;
  }
}

TEST(FrequencyResponse, TendsToTheFeedthroughAtHighFrequency) {
  const StateSpace system = randomStableSystem(4, 2, 2, 8, /*with_feedthrough=*/true);
  EXPECT_LT((frequencyResponse(system, 1e9) - system.D.cast<Complex>()).norm(), 1e-7);
}

TEST(FrequencyResponse, NegativeFrequencyIsTheConjugate) {
  const StateSpace system = randomStableSystem(4, 2, 3, 9, /*with_feedthrough=*/true);
  EXPECT_LT((frequencyResponse(system, -1.3) - frequencyResponse(system, 1.3).conjugate()).norm(), 1e-14);
}

TEST(FrequencyResponse, ThrowsOnAPoleOnTheImaginaryAxisAndOnNonFiniteFrequencies) {
  Eigen::MatrixXd A(2, 2);
  A << 0.0, 1.0, -1.0, 0.0;  // undamped oscillator, poles +-j
  const StateSpace oscillator =
      StateSpace::strictlyProper(A, Eigen::MatrixXd::Ones(2, 1), Eigen::MatrixXd::Ones(1, 2));
  EXPECT_THROW(frequencyResponse(oscillator, 1.0), std::invalid_argument);
  EXPECT_NO_THROW(frequencyResponse(oscillator, 2.0));
  EXPECT_THROW(frequencyResponse(firstOrder(1.0), std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  EXPECT_THROW(frequencyResponse(firstOrder(1.0), std::numeric_limits<double>::infinity()), std::invalid_argument);
}

TEST(FrequencyResponse, DiscreteSystemIsEvaluatedOnTheUnitCircle) {
  // x[k+1] = a x[k] + u[k], y = x: G(z) = 1/(z - a).
  const double a = 0.5;
  const double Ts = 0.01;
  const DiscreteStateSpace system(Eigen::MatrixXd::Constant(1, 1, a), Eigen::MatrixXd::Ones(1, 1),
                                  Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Zero(1, 1), Ts);
  for (const double omega : {0.0, 10.0, 314.0}) {
    const Complex expected = 1.0 / (std::polar(1.0, omega * Ts) - a);
    EXPECT_LT(std::abs(frequencyResponse(system, omega)(0, 0) - expected), 1e-14) << "omega = " << omega;
  }
  // Periodic in omega with period 2 pi / Ts.
  EXPECT_LT(std::abs(frequencyResponse(system, 3.0)(0, 0) - frequencyResponse(system, 3.0 + 2.0 * std::numbers::pi / Ts)(0, 0)),
            1e-12);
}

TEST(Logspace, EndsAreExactAndPointsAreEquallySpacedInLog) {
  const std::vector<double> grid = logspace(1e-2, 1e3, 11);
  ASSERT_EQ(grid.size(), 11u);
  EXPECT_EQ(grid.front(), 1e-2);
  EXPECT_EQ(grid.back(), 1e3);
  for (std::size_t k = 1; k < grid.size(); ++k) {
    EXPECT_NEAR(std::log10(grid[k]) - std::log10(grid[k - 1]), 0.5, 1e-12);
  }
  EXPECT_EQ(logspace(3.0, 3.0, 1), std::vector<double>{3.0});
  EXPECT_EQ(logspace(3.0, 3.0, 4).size(), 4u);
}

TEST(Logspace, RejectsBadArguments) {
  EXPECT_THROW(logspace(0.0, 1.0, 10), std::invalid_argument);
  EXPECT_THROW(logspace(-1.0, 1.0, 10), std::invalid_argument);
  EXPECT_THROW(logspace(10.0, 1.0, 10), std::invalid_argument);
  EXPECT_THROW(logspace(1.0, 10.0, 0), std::invalid_argument);
  EXPECT_THROW(logspace(1.0, 10.0, 1), std::invalid_argument);
  EXPECT_THROW(logspace(1.0, std::numeric_limits<double>::infinity(), 5), std::invalid_argument);
}

TEST(SingularValues, RowPerFrequencyDescendingAndMatchingTheResponse) {
  const StateSpace system = randomStableSystem(5, 3, 2, 12, /*with_feedthrough=*/true);
  const std::vector<double> omegas = logspace(1e-2, 1e2, 9);
  const Eigen::MatrixXd values = singularValues(system, omegas);
  ASSERT_EQ(values.rows(), 9);
  ASSERT_EQ(values.cols(), 2);  // min(p, m)
  for (Eigen::Index k = 0; k < values.rows(); ++k) {
    EXPECT_GE(values(k, 0), values(k, 1));
    EXPECT_GE(values(k, 1), 0.0);
    const Eigen::MatrixXcd response = frequencyResponse(system, omegas[static_cast<std::size_t>(k)]);
    // sigma_1^2 + sigma_2^2 = ||G||_F^2 and sigma_max = the operator 2-norm.
    EXPECT_NEAR(values.row(k).squaredNorm(), response.squaredNorm(), 1e-12 * response.squaredNorm());
    EXPECT_NEAR(values(k, 0), maxSingularValue(system, omegas[static_cast<std::size_t>(k)]), 1e-14 * values(k, 0));
  }
}

TEST(SingularValues, SisoIsTheMagnitude) {
  const StateSpace system = secondOrder(3.0, 0.2);
  const std::vector<double> omegas = {0.1, 3.0, 30.0};
  const Eigen::MatrixXd values = singularValues(system, omegas);
  for (std::size_t k = 0; k < omegas.size(); ++k) {
    EXPECT_NEAR(values(static_cast<Eigen::Index>(k), 0), std::abs(frequencyResponse(system, omegas[k])(0, 0)),
                1e-14);
  }
}

TEST(PeakGainOnGrid, FindsTheResonanceOfASecondOrderSystem) {
  const double wn = 4.0;
  const double zeta = 0.1;
  double where = 0.0;
  const double peak = peakGainOnGrid(secondOrder(wn, zeta), logspace(0.1, 100.0, 8001), &where);
  EXPECT_NEAR(peak, 1.0 / (2.0 * zeta * std::sqrt(1.0 - zeta * zeta)), 1e-4);
  EXPECT_NEAR(where, wn * std::sqrt(1.0 - 2.0 * zeta * zeta), 2e-3);
  EXPECT_THROW(peakGainOnGrid(firstOrder(1.0), {}), std::invalid_argument);
}

TEST(PeakGainOnGrid, DiscreteVersionAgreesWithTheDiscretisedSystemsPeak) {
  const StateSpace system = secondOrder(4.0, 0.1);
  const DiscreteStateSpace discrete = zeroOrderHold(system, 1e-3);
  double where = 0.0;
  const double peak = peakGainOnGrid(discrete, logspace(0.1, 100.0, 8001), &where);
  // Fast sampling: close to the continuous resonance.
  EXPECT_NEAR(peak, 1.0 / (2.0 * 0.1 * std::sqrt(1.0 - 0.01)), 0.01);
  EXPECT_NEAR(where, 4.0 * std::sqrt(1.0 - 0.02), 0.01);
}

}  // namespace
}  // namespace lpvfe::lti
