#include "lpvfe/lti/state_space.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace lpvfe::lti {
namespace {

using ::testing::HasSubstr;

// Runs `action`, expects std::invalid_argument, and returns its message for content checks.
template <typename Action>
std::string invalidArgumentMessage(Action action) {
  try {
    action();
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  ADD_FAILURE() << "expected std::invalid_argument";
  return {};
}

TEST(StateSpace, ReportsItsDimensions) {
  const StateSpace system(Eigen::MatrixXd::Identity(3, 3) * -1.0, Eigen::MatrixXd::Ones(3, 2),
                          Eigen::MatrixXd::Ones(4, 3), Eigen::MatrixXd::Zero(4, 2));
  EXPECT_EQ(system.states(), 3);
  EXPECT_EQ(system.inputs(), 2);
  EXPECT_EQ(system.outputs(), 4);
  EXPECT_NO_THROW(system.validate());
}

TEST(StateSpace, StrictlyProperFillsAZeroFeedthroughOfTheRightSize) {
  const StateSpace system = StateSpace::strictlyProper(-Eigen::MatrixXd::Identity(2, 2),
                                                       Eigen::MatrixXd::Ones(2, 3), Eigen::MatrixXd::Ones(1, 2));
  EXPECT_EQ(system.D.rows(), 1);
  EXPECT_EQ(system.D.cols(), 3);
  EXPECT_TRUE(system.D.isZero(0.0));
}

TEST(StateSpace, StaticGainHasNoStates) {
  const StateSpace gain(Eigen::MatrixXd(0, 0), Eigen::MatrixXd(0, 2), Eigen::MatrixXd(3, 0),
                        Eigen::MatrixXd::Ones(3, 2));
  EXPECT_EQ(gain.states(), 0);
  EXPECT_EQ(gain.spectralAbscissa(), -std::numeric_limits<double>::infinity());
  EXPECT_TRUE(gain.isStable());
}

TEST(StateSpace, BadDimensionsThrowNamingTheMatrixAndItsSize) {
  const Eigen::MatrixXd A = -Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Ones(2, 1);
  const Eigen::MatrixXd C = Eigen::MatrixXd::Ones(1, 2);
  const Eigen::MatrixXd D = Eigen::MatrixXd::Zero(1, 1);

  EXPECT_THAT(invalidArgumentMessage([&] { (void)StateSpace(Eigen::MatrixXd::Ones(2, 3), B, C, D); }),
              HasSubstr("A must be square, but it is 2x3"));
  EXPECT_THAT(invalidArgumentMessage([&] { (void)StateSpace(A, Eigen::MatrixXd::Ones(3, 1), C, D); }),
              HasSubstr("B must have 2 rows"));
  EXPECT_THAT(invalidArgumentMessage([&] { (void)StateSpace(A, B, Eigen::MatrixXd::Ones(1, 3), D); }),
              HasSubstr("C must have 2 columns"));
  EXPECT_THAT(invalidArgumentMessage([&] { (void)StateSpace(A, B, C, Eigen::MatrixXd::Zero(2, 1)); }),
              HasSubstr("D must be 1x1"));
  EXPECT_THAT(invalidArgumentMessage([&] { (void)StateSpace(A, B, C, Eigen::MatrixXd(0, 0)); }),
              HasSubstr("but it is 0x0"));
}

TEST(StateSpace, NonFiniteEntriesThrow) {
  Eigen::MatrixXd B = Eigen::MatrixXd::Ones(2, 1);
  B(1, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(invalidArgumentMessage([&] {
                (void)StateSpace(-Eigen::MatrixXd::Identity(2, 2), B, Eigen::MatrixXd::Ones(1, 2),
                           Eigen::MatrixXd::Zero(1, 1));
              }),
              HasSubstr("matrix B contains a NaN"));
}

TEST(StateSpace, ValidateCatchesAMemberEditedAfterConstruction) {
  StateSpace system = StateSpace::strictlyProper(-Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Ones(2, 1),
                                                 Eigen::MatrixXd::Ones(1, 2));
  system.B = Eigen::MatrixXd::Ones(5, 1);
  EXPECT_THROW(system.validate(), std::invalid_argument);
  EXPECT_THROW((void)system.spectralAbscissa(), std::invalid_argument);
}

TEST(StateSpace, SpectralAbscissaIsTheLargestRealPartIncludingComplexPairs) {
  // Block diagonal: a pair -0.5 +- 3j, a real pole at -2 and one at -0.7.
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(4, 4);
  A.topLeftCorner(2, 2) << -0.5, 3.0, -3.0, -0.5;
  A(2, 2) = -2.0;
  A(3, 3) = -0.7;
  const StateSpace system = StateSpace::strictlyProper(A, Eigen::MatrixXd::Ones(4, 1), Eigen::MatrixXd::Ones(1, 4));
  EXPECT_NEAR(system.spectralAbscissa(), -0.5, 1e-14);
  EXPECT_TRUE(system.isStable());
  EXPECT_EQ(system.poles().size(), 4);

  A(3, 3) = 0.25;
  const StateSpace unstable = StateSpace::strictlyProper(A, Eigen::MatrixXd::Ones(4, 1), Eigen::MatrixXd::Ones(1, 4));
  EXPECT_NEAR(unstable.spectralAbscissa(), 0.25, 1e-14);
  EXPECT_FALSE(unstable.isStable());
}

TEST(StateSpace, AnIntegratorIsNotAsymptoticallyStable) {
  const StateSpace integrator = StateSpace::strictlyProper(Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Ones(1, 1),
                                                           Eigen::MatrixXd::Ones(1, 1));
  EXPECT_EQ(integrator.spectralAbscissa(), 0.0);
  EXPECT_FALSE(integrator.isStable());
}

TEST(DiscreteStateSpace, SpectralRadiusIsTheLargestEigenvalueModulus) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(3, 3);
  A.topLeftCorner(2, 2) << 0.6, 0.8, -0.8, 0.6;  // modulus 1 (rotation)
  A(2, 2) = -0.3;
  const DiscreteStateSpace system(A * 0.9, Eigen::MatrixXd::Ones(3, 1), Eigen::MatrixXd::Ones(1, 3),
                                  Eigen::MatrixXd::Zero(1, 1), 0.01);
  EXPECT_NEAR(system.spectralRadius(), 0.9, 1e-14);
  EXPECT_TRUE(system.isStable());
  EXPECT_DOUBLE_EQ(system.Ts, 0.01);

  const DiscreteStateSpace rotation(A, Eigen::MatrixXd::Ones(3, 1), Eigen::MatrixXd::Ones(1, 3),
                                    Eigen::MatrixXd::Zero(1, 1), 0.01);
  EXPECT_NEAR(rotation.spectralRadius(), 1.0, 1e-14);
}

TEST(DiscreteStateSpace, SampleTimeMustBePositiveAndFinite) {
  const auto make = [](double Ts) {
    return DiscreteStateSpace(Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Ones(1, 1),
                              Eigen::MatrixXd::Zero(1, 1), Ts);
  };
  EXPECT_THAT(invalidArgumentMessage([&] { make(0.0); }), HasSubstr("sample time Ts must be finite and > 0"));
  EXPECT_THAT(invalidArgumentMessage([&] { make(-1e-9); }), HasSubstr("-1e-09"));
  EXPECT_THROW(make(std::numeric_limits<double>::infinity()), std::invalid_argument);
  EXPECT_THROW(make(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  EXPECT_NO_THROW(make(1e-6));
}

TEST(DiscreteStateSpace, BadDimensionsThrow) {
  EXPECT_THROW(DiscreteStateSpace(Eigen::MatrixXd::Zero(2, 2), Eigen::MatrixXd::Ones(1, 1),
                                  Eigen::MatrixXd::Ones(1, 2), Eigen::MatrixXd::Zero(1, 1), 0.1),
               std::invalid_argument);
}

}  // namespace
}  // namespace lpvfe::lti
