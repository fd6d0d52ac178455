#include "lpvfe/lti/discretize.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>

#include "lpvfe/lti/frequency_response.h"
#include "lti/random_systems.h"

namespace lpvfe::lti {
namespace {

using test_support::firstOrder;
using test_support::randomStableSystem;

template <typename Actual, typename Expected>
double relativeError(const Eigen::MatrixBase<Actual>& actual, const Eigen::MatrixBase<Expected>& expected) {
  return (actual - expected).norm() / std::max(1e-300, expected.norm());
}

// Classical fourth-order Runge-Kutta for dx/dt = A x + B u with u held constant: an integration entirely
// independent of the matrix exponential.
Eigen::VectorXd rk4(const StateSpace& system, Eigen::VectorXd x, const Eigen::VectorXd& u, double duration,
                    int steps) {
  const double h = duration / steps;
  const Eigen::VectorXd Bu = system.B * u;
  const auto f = [&](const Eigen::VectorXd& state) -> Eigen::VectorXd { return system.A * state + Bu; };
  for (int k = 0; k < steps; ++k) {
    const Eigen::VectorXd k1 = f(x);
    const Eigen::VectorXd k2 = f(x + 0.5 * h * k1);
    const Eigen::VectorXd k3 = f(x + 0.5 * h * k2);
    const Eigen::VectorXd k4 = f(x + h * k3);
    x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return x;
}

TEST(ZeroOrderHold, FirstOrderSystemMatchesTheAnalyticDiscretisation) {
  for (const double a : {0.1, 1.0, 25.0}) {
    for (const double Ts : {1e-3, 0.05, 1.0}) {
      const DiscreteStateSpace discrete = zeroOrderHold(firstOrder(a), Ts);
      EXPECT_NEAR(discrete.A(0, 0), std::exp(-a * Ts), 1e-14 * std::exp(-a * Ts)) << "a = " << a << ", Ts = " << Ts;
      EXPECT_NEAR(discrete.B(0, 0), -std::expm1(-a * Ts) / a, 1e-14 * (1.0 / a)) << "a = " << a << ", Ts = " << Ts;
      EXPECT_EQ(discrete.C(0, 0), 1.0);
      EXPECT_EQ(discrete.D(0, 0), 0.0);
      EXPECT_EQ(discrete.Ts, Ts);
    }
  }
}

TEST(ZeroOrderHold, DoubleIntegratorIsExactDespiteASingularA) {
  // A^-1 (e^(A Ts) - I) B does not exist here; the block exponential must still give the exact result.
  Eigen::MatrixXd A(2, 2);
  A << 0.0, 1.0, 0.0, 0.0;
  Eigen::MatrixXd B(2, 1);
  B << 0.0, 1.0;
  const double Ts = 0.1;
  const DiscreteStateSpace discrete =
      zeroOrderHold(StateSpace::strictlyProper(A, B, Eigen::MatrixXd::Identity(2, 2)), Ts);
  Eigen::MatrixXd expected_A(2, 2);
  expected_A << 1.0, Ts, 0.0, 1.0;
  Eigen::MatrixXd expected_B(2, 1);
  expected_B << Ts * Ts / 2.0, Ts;
  EXPECT_LT((discrete.A - expected_A).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((discrete.B - expected_B).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(ZeroOrderHold, RandomSystemMatchesAFineRungeKuttaIntegrationOfTheStep) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const StateSpace system = randomStableSystem(6, 2, 3, seed, /*with_feedthrough=*/true);
    const double Ts = 0.05;
    const DiscreteStateSpace discrete = zeroOrderHold(system, Ts);

    Eigen::VectorXd u(2);
    u << 1.0, -0.5;  // a step on both inputs, held over every period as a ZOH assumes
    Eigen::VectorXd x_discrete = Eigen::VectorXd::Zero(6);
    Eigen::VectorXd x_continuous = Eigen::VectorXd::Zero(6);
    for (int k = 1; k <= 40; ++k) {
      x_discrete = discrete.A * x_discrete + discrete.B * u;
      x_continuous = rk4(system, x_continuous, u, Ts, 200);
      const Eigen::VectorXd y_discrete = discrete.C * x_discrete + discrete.D * u;
      const Eigen::VectorXd y_continuous = system.C * x_continuous + system.D * u;
      ASSERT_LT(relativeError(y_discrete, y_continuous), 1e-10) << "seed " << seed << ", sample " << k;
    }
  }
}

TEST(ZeroOrderHold, StateTransitionAgreesWithZohTransition) {
  const StateSpace system = randomStableSystem(5, 1, 1, 11);
  const double Ts = 0.2;
  EXPECT_LT(relativeError(zeroOrderHold(system, Ts).A, zohTransition(system.A, Ts)), 1e-13);
}

TEST(ZeroOrderHold, PreservesTheDcGain) {
  const StateSpace system = randomStableSystem(4, 2, 2, 3, /*with_feedthrough=*/true);
  const DiscreteStateSpace discrete = zeroOrderHold(system, 0.3);
  EXPECT_LT(relativeError(frequencyResponse(discrete, 0.0), frequencyResponse(system, 0.0)), 1e-12);
}

TEST(ZohTransition, DiagonalMatrixGivesElementwiseExponentials) {
  const Eigen::Vector3d lambda(-1.0, -0.25, 2.0);
  const double Ts = 0.7;
  const Eigen::MatrixXd transition = zohTransition(lambda.asDiagonal().toDenseMatrix(), Ts);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(transition(i, i), std::exp(lambda(i) * Ts), 1e-14 * std::exp(lambda(i) * Ts));
  }
  EXPECT_NEAR((transition - Eigen::MatrixXd(transition.diagonal().asDiagonal())).cwiseAbs().maxCoeff(), 0.0,
              1e-15);
}

TEST(ZohTransition, RejectsBadArguments) {
  EXPECT_THROW(zohTransition(Eigen::MatrixXd::Ones(2, 3), 0.1), std::invalid_argument);
  EXPECT_THROW(zohTransition(Eigen::MatrixXd::Ones(2, 2), 0.0), std::invalid_argument);
  EXPECT_THROW(zeroOrderHold(firstOrder(1.0), -0.1), std::invalid_argument);
  EXPECT_THROW(zeroOrderHold(firstOrder(1.0), std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  EXPECT_THROW(tustin(firstOrder(1.0), 0.0), std::invalid_argument);
}

TEST(Tustin, FirstOrderSystemMatchesTheBilinearFormula) {
  // 1/(s + a) with s = (2/T)(z - 1)/(z + 1): pole at z = (1 - aT/2)/(1 + aT/2).
  const double a = 3.0;
  const double Ts = 0.1;
  const DiscreteStateSpace discrete = tustin(firstOrder(a), Ts);
  const double M = 1.0 + a * Ts / 2.0;
  EXPECT_NEAR(discrete.A(0, 0), (1.0 - a * Ts / 2.0) / M, 1e-15);
  EXPECT_NEAR(discrete.B(0, 0), Ts / M, 1e-15);
  EXPECT_NEAR(discrete.C(0, 0), 1.0 / M, 1e-15);
  EXPECT_NEAR(discrete.D(0, 0), Ts / (2.0 * M), 1e-15);  // (Ts/2) C M^-1 B
}

TEST(Tustin, PreservesTheDcGain) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const StateSpace system = randomStableSystem(5, 2, 3, seed, /*with_feedthrough=*/true);
    const DiscreteStateSpace discrete = tustin(system, 0.05);
    EXPECT_LT(relativeError(frequencyResponse(discrete, 0.0), frequencyResponse(system, 0.0)), 1e-12)
        << "seed " << seed;
  }
}

TEST(Tustin, IsTheContinuousResponseAtTheWarpedFrequency) {
  const StateSpace system = randomStableSystem(4, 2, 2, 21, /*with_feedthrough=*/true);
  const double Ts = 0.1;
  const DiscreteStateSpace discrete = tustin(system, Ts);
  for (const double omega : {0.01, 1.0, 10.0, 30.0}) {  // below the Nyquist frequency pi/Ts = 31.4 rad/s
    const double warped = (2.0 / Ts) * std::tan(omega * Ts / 2.0);
    EXPECT_LT(relativeError(frequencyResponse(discrete, omega), frequencyResponse(system, warped)), 1e-11)
        << "omega = " << omega;
  }
}

TEST(Tustin, MapsStableToInsideTheUnitCircleAndPolesByTheBilinearMap) {
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const StateSpace system = randomStableSystem(6, 1, 1, seed, false, /*margin=*/1e-3);
    const double Ts = 0.5;
    const DiscreteStateSpace discrete = tustin(system, Ts);
    EXPECT_LT(discrete.spectralRadius(), 1.0) << "seed " << seed;
    // Every continuous pole lambda becomes (1 + lambda Ts/2)/(1 - lambda Ts/2).
    const Eigen::VectorXcd continuous_poles = system.poles();
    const Eigen::VectorXcd discrete_poles = discrete.poles();
    for (Eigen::Index i = 0; i < continuous_poles.size(); ++i) {
      const std::complex<double> lambda = continuous_poles(i);
      const std::complex<double> mapped = (1.0 + lambda * Ts / 2.0) / (1.0 - lambda * Ts / 2.0);
      double closest = std::numeric_limits<double>::infinity();
      for (Eigen::Index j = 0; j < discrete_poles.size(); ++j) {
        closest = std::min(closest, std::abs(discrete_poles(j) - mapped));
      }
      EXPECT_LT(closest, 1e-9) << "seed " << seed << ", pole " << lambda;
    }
  }
}

TEST(Tustin, MapsUnstableToOutsideTheUnitCircle) {
  StateSpace system = randomStableSystem(4, 1, 1, 5);
  system.A += 0.5 * Eigen::MatrixXd::Identity(4, 4) - system.spectralAbscissa() * Eigen::MatrixXd::Identity(4, 4);
  ASSERT_NEAR(system.spectralAbscissa(), 0.5, 1e-12);
  EXPECT_GT(tustin(system, 0.1).spectralRadius(), 1.0);
}

TEST(Tustin, ThrowsWhenAHasAnEigenvalueAtTwoOverTs) {
  const double Ts = 0.1;
  const StateSpace system = StateSpace::strictlyProper(Eigen::MatrixXd::Constant(1, 1, 2.0 / Ts),
                                                       Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Ones(1, 1));
  EXPECT_THROW(tustin(system, Ts), std::invalid_argument);
}

TEST(Discretize, StaticGainPassesThrough) {
  const StateSpace gain(Eigen::MatrixXd(0, 0), Eigen::MatrixXd(0, 2), Eigen::MatrixXd(1, 0),
                        Eigen::MatrixXd::Constant(1, 2, 3.0));
  EXPECT_EQ(zeroOrderHold(gain, 0.1).D, gain.D);
  EXPECT_EQ(tustin(gain, 0.1).D, gain.D);
  EXPECT_EQ(zeroOrderHold(gain, 0.1).states(), 0);
}

}  // namespace
}  // namespace lpvfe::lti
