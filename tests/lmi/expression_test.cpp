// Affine expression algebra: every operation is checked against direct evaluation with Eigen at random
// points, so value(x) of a compound expression must equal the same formula applied to the values.
#include "lpvfe/lmi/expression.h"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "lpvfe/lmi/problem.h"

namespace lpvfe::lmi {
namespace {

Eigen::MatrixXd randomMatrix(Eigen::Index rows, Eigen::Index cols, std::mt19937& generator) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd matrix(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) matrix(i, j) = normal(generator);
  return matrix;
}

TEST(AffineMatrix, ConstantAndVariableBasics) {
  const AffineMatrix zero = AffineMatrix::zero(2, 3);
  EXPECT_EQ(zero.rows(), 2);
  EXPECT_EQ(zero.cols(), 3);
  EXPECT_TRUE(zero.isConstant());
  EXPECT_EQ(zero.maxVariable(), -1);

  Eigen::MatrixXd coefficient(2, 2);
  coefficient << 1, 2, 3, 4;
  const AffineMatrix x3 = AffineMatrix::variable(3, coefficient);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(4);
  x(3) = 2.5;
  EXPECT_TRUE(x3.value(x).isApprox(2.5 * coefficient));
  EXPECT_EQ(x3.maxVariable(), 3);
  EXPECT_TRUE(x3.coefficient(3).isApprox(coefficient));
  EXPECT_TRUE(x3.coefficient(1).isZero());
  EXPECT_THROW(x3.value(Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

TEST(AffineMatrix, TermsAreMergedAndZerosDropped) {
  const Eigen::MatrixXd c = Eigen::MatrixXd::Ones(2, 2);
  const AffineMatrix e(Eigen::MatrixXd::Zero(2, 2), {{5, c}, {1, c}, {5, c}, {2, c}, {2, -c}});
  ASSERT_EQ(e.terms().size(), 2U);  // x2 cancels, x5 summed
  EXPECT_EQ(e.terms()[0].variable, 1);
  EXPECT_EQ(e.terms()[1].variable, 5);
  EXPECT_TRUE(e.terms()[1].coefficient.isApprox(2 * c));

  const AffineMatrix difference = e - e;
  EXPECT_TRUE(difference.isConstant());
}

TEST(AffineMatrix, CompoundExpressionsMatchEigen) {
  std::mt19937 generator(42);
  Problem problem;
  const MatrixVariable P = problem.symmetric(3, "P");
  const MatrixVariable Q = problem.full(3, 2, "Q");
  const ScalarVariable g = problem.scalar("g");
  const Eigen::MatrixXd A = randomMatrix(3, 3, generator);
  const Eigen::MatrixXd B = randomMatrix(3, 2, generator);
  const Eigen::MatrixXd C = randomMatrix(2, 3, generator);
  const Eigen::MatrixXd K = randomMatrix(2, 2, generator);

  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd x = randomMatrix(problem.numVariables(), 1, generator);
    const Eigen::MatrixXd Pv = P.value(x);
    const Eigen::MatrixXd Qv = Q.value(x);
    const double gv = g.value(x)(0, 0);
    ASSERT_TRUE(Pv.isApprox(Pv.transpose()));

    // The observer-synthesis shapes: He(P A - Q C), P B - Q K, g I, trace.
    const AffineMatrix H = He(P * A - Q * C);
    EXPECT_TRUE(H.value(x).isApprox(Pv * A - Qv * C + (Pv * A - Qv * C).transpose()));
    const AffineMatrix W = P * B - Q * K;
    EXPECT_TRUE(W.value(x).isApprox(Pv * B - Qv * K));
    const AffineMatrix lyapunov = A.transpose() * P + P * A;
    EXPECT_TRUE(lyapunov.value(x).isApprox(A.transpose() * Pv + Pv * A));
    const AffineMatrix scaled_identity = g * Eigen::MatrixXd::Identity(2, 2);
    EXPECT_TRUE(scaled_identity.value(x).isApprox(gv * Eigen::MatrixXd::Identity(2, 2)));
    const AffineMatrix right_scaled = Eigen::MatrixXd(K) * g;
    EXPECT_TRUE(right_scaled.value(x).isApprox(gv * K));
    const AffineMatrix combination = 2.0 * P - P * 0.5 + (-P);
    EXPECT_TRUE(combination.value(x).isApprox(0.5 * Pv));
    EXPECT_NEAR(trace(P * A).value(x)(0, 0), (Pv * A).trace(), 1e-12);
    EXPECT_TRUE(transpose(Q).value(x).isApprox(Qv.transpose()));
    EXPECT_TRUE(symmetrize(P * A).value(x).isApprox(0.5 * (Pv * A + A.transpose() * Pv)));
    // Scalar times scalar expression products (1 x 1 both ways).
    EXPECT_NEAR((Eigen::MatrixXd::Constant(1, 1, 3.0) * g).value(x)(0, 0), 3.0 * gv, 1e-14);

    // The bounded-real-lemma block with a zero block and a constant block.
    const AffineMatrix brl = block({{A.transpose() * P + P * A, P * B, C.transpose()},
                                    {transpose(P * B), -g * Eigen::MatrixXd::Identity(2, 2), Zero},
                                    {C, Zero, -g * Eigen::MatrixXd::Identity(2, 2)}});
    Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(7, 7);
    expected.block(0, 0, 3, 3) = A.transpose() * Pv + Pv * A;
    expected.block(0, 3, 3, 2) = Pv * B;
    expected.block(0, 5, 3, 2) = C.transpose();
    expected.block(3, 0, 2, 3) = (Pv * B).transpose();
    expected.block(3, 3, 2, 2) = -gv * Eigen::MatrixXd::Identity(2, 2);
    expected.block(5, 0, 2, 3) = C;
    expected.block(5, 5, 2, 2) = -gv * Eigen::MatrixXd::Identity(2, 2);
    EXPECT_TRUE(brl.value(x).isApprox(expected));
    EXPECT_EQ(brl.asymmetry(), 0.0);
  }
}

TEST(AffineMatrix, SizeAndAffinityErrorsThrow) {
  Problem problem;
  const MatrixVariable P = problem.symmetric(2, "P");
  const MatrixVariable Q = problem.full(3, 2, "Q");
  EXPECT_THROW(P + Q, std::invalid_argument);
  EXPECT_THROW(P - Q, std::invalid_argument);
  EXPECT_THROW(P * P, std::invalid_argument);  // bilinear
  EXPECT_THROW(Eigen::MatrixXd::Ones(3, 3) * P, std::invalid_argument);
  EXPECT_THROW(trace(Q), std::invalid_argument);
  EXPECT_THROW(He(Q), std::invalid_argument);
  EXPECT_THROW(block({{P, Q}}), std::invalid_argument);  // rows 2 vs 3
  EXPECT_THROW(block({{P, Zero}, {Zero, Zero}}), std::invalid_argument);  // unknown size
  EXPECT_THROW(block({{P, P}, {P}}), std::invalid_argument);  // ragged
  Eigen::MatrixXd bad = Eigen::MatrixXd::Zero(2, 2);
  bad(0, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(AffineMatrix{bad}, std::invalid_argument);
  EXPECT_THROW(AffineMatrix::variable(-1, Eigen::MatrixXd::Ones(1, 1)), std::invalid_argument);
}

TEST(AffineMatrix, NonSymmetricConstraintThrowsNamingTheLabel) {
  Problem problem;
  const MatrixVariable P = problem.symmetric(2, "P");
  Eigen::MatrixXd A(2, 2);
  A << -1, 2, 0, -3;
  try {
    problem.addNegativeDefinite(P * A, "missing transpose");  // P A alone is not symmetric
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("missing transpose"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("not symmetric"), std::string::npos) << error.what();
  }
  EXPECT_THROW(problem.addPositiveDefinite(AffineMatrix(A), "constant"), std::invalid_argument);
  EXPECT_THROW(problem.addPositiveDefinite(AffineMatrix::zero(2, 3), "rectangular"), std::invalid_argument);
  EXPECT_THROW(problem.addPositiveDefinite(P, "negative margin", -1.0), std::invalid_argument);
  EXPECT_NO_THROW(problem.addNegativeDefinite(He(P * A), "He(P A)"));

  Problem other;
  const MatrixVariable R = other.symmetric(3, "R");
  EXPECT_THROW(problem.addPositiveDefinite(R, "foreign variable"), std::invalid_argument);
  EXPECT_THROW(problem.minimize(P), std::invalid_argument);  // not 1 x 1
}

TEST(AffineMatrix, VariablesAreNamedAndLaidOutAsDocumented) {
  Problem problem;
  const MatrixVariable P = problem.symmetric(3, "P");
  const MatrixVariable Q = problem.full(2, 2, "Q");
  const ScalarVariable g = problem.scalar("g");
  EXPECT_EQ(P.numVariables(), 6);
  EXPECT_EQ(Q.firstVariable(), 6);
  EXPECT_EQ(g.index(), 10);
  EXPECT_EQ(problem.numVariables(), 11);
  EXPECT_EQ(problem.variableName(1), "P(0,1)");
  EXPECT_EQ(problem.variableName(7), "Q(1,0)");
  EXPECT_EQ(problem.variableName(10), "g");
  EXPECT_TRUE(P.isSymmetric());
  EXPECT_FALSE(Q.isSymmetric());
  EXPECT_THROW(problem.symmetric(0, "empty"), std::invalid_argument);
  EXPECT_THROW(problem.variableName(11), std::invalid_argument);
}

}  // namespace
}  // namespace lpvfe::lmi
