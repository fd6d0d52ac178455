// The verification's stability decision: its tolerance is on the scale of the eigenvalues, not of the
// matrix entries (which mix units: ||A_cl||_F ~ 4e5 for the Soben-car observer in SI units).
#include "lpvfe/lpv/verification.h"

#include <gtest/gtest.h>

namespace lpvfe::lpv {
namespace {

// Eigenvalues {-1e-6, -3 +- 200 i, -1000} behind a similarity that spreads the entries over 1e-4 .. 1e4,
// as SI units do.
Eigen::MatrixXd badlyScaledMatrix() {
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(4, 4);
  J(0, 0) = -1e-6;
  J(1, 1) = -3.0, J(1, 2) = 200.0, J(2, 1) = -200.0, J(2, 2) = -3.0;
  J(3, 3) = -1000.0;
  Eigen::MatrixXd V(4, 4);
  V << 1.0, 0.3, -0.2, 0.5, 0.1, 1.0, 0.4, -0.3, -0.2, 0.2, 1.0, 0.1, 0.3, -0.1, 0.2, 1.0;
  const Eigen::Vector4d d(1e-4, 1e-1, 1e2, 1e4);
  const Eigen::MatrixXd T = d.asDiagonal() * V;
  return T * J * T.inverse();
}

TEST(Verification, PointStableByOneMicroIsStable) {
  const Eigen::MatrixXd A = badlyScaledMatrix();
  ASSERT_GT(1e-9 * A.norm(), 1e-6) << "the old rule (1e-9 ||A||_F) would call this matrix marginal";
  EXPECT_NEAR(spectralAbscissa(A), -1e-6, 1e-9);
  EXPECT_LT(eigenvalueTolerance(A), 1e-8);
  EXPECT_LT(spectralAbscissa(A), -eigenvalueTolerance(A));  // stable, decided as such
  // Balancing is a similarity: same eigenvalues, entries on the eigenvalues' scale.
  const Eigen::MatrixXd B = balanced(A);
  EXPECT_LT(B.norm(), 1e-3 * A.norm());
  EXPECT_NEAR(B.trace(), A.trace(), 1e-9 * std::abs(A.trace()));
}

TEST(Verification, UnstableByOneMicroIsUnstable) {
  Eigen::MatrixXd A = badlyScaledMatrix();
  A += 2e-6 * Eigen::MatrixXd::Identity(4, 4);  // shifts every eigenvalue by +2e-6
  EXPECT_NEAR(spectralAbscissa(A), 1e-6, 1e-9);
  EXPECT_GT(spectralAbscissa(A), eigenvalueTolerance(A));
}

}  // namespace
}  // namespace lpvfe::lpv
