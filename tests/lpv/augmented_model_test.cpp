// The augmented model of docs/paper-notes.md section 2: structure, the T-symmetry, and the rho = 0 trap.
#include "lpvfe/lpv/augmented_model.h"

#include <gtest/gtest.h>

#include "lpvfe/vehicle/quarter_car.h"

namespace lpvfe::lpv {
namespace {

TEST(AugmentedModel, StructureFollowsTheNotes) {
  const vehicle::CornerParameters corner;
  const AugmentedModel m = buildAugmentedModel(corner, sineRoadModel(2 * M_PI * 6.0));
  const vehicle::QuarterCarMatrices q = vehicle::linearQuarterCarMatrices(corner);
  ASSERT_EQ(m.states(), 7);
  EXPECT_TRUE(m.A0.topLeftCorner(4, 4).isApprox(q.A));
  EXPECT_TRUE(m.A1.col(4).head(4).isApprox(q.B2));   // alpha column = B2 rho
  EXPECT_TRUE(m.C1.col(4).isApprox(q.D2));           // and D2 rho in the outputs
  EXPECT_EQ(m.A0.row(4).norm() + m.A1.row(4).norm(), 0.0);  // alpha' = 0
  EXPECT_TRUE(m.A0.col(5).head(4).isApprox(q.B1));   // z_r = w_m(0) drives the tyre
  EXPECT_NEAR(m.A0(6, 5), -std::pow(2 * M_PI * 6.0, 2), 1e-9);
  EXPECT_TRUE(m.B_w.topRows(4).isApprox(q.B1));
  EXPECT_EQ(m.E(4), 1.0);
  // m_s y2 + k_s y1 = -rho alpha: alpha is visible from the two sensors whenever rho != 0.
  const double rho = 7.5;
  const Eigen::RowVectorXd combination = corner.m_s * m.C(rho).row(1) + corner.k_s * m.C(rho).row(0);
  Eigen::RowVectorXd expected = Eigen::RowVectorXd::Zero(7);
  expected(4) = -rho;
  EXPECT_TRUE(combination.isApprox(expected, 1e-12));
}

TEST(AugmentedModel, TSymmetryMapsRhoToMinusRho) {
  const AugmentedModel m = buildAugmentedModel(vehicle::CornerParameters{}, sineRoadModel(30.0));
  for (double rho : {0.3, 5.0, 21.0}) {
    EXPECT_TRUE((m.T * m.A(rho) * m.T).isApprox(m.A(-rho), 1e-14)) << rho;
    EXPECT_TRUE((m.C(rho) * m.T).isApprox(m.C(-rho), 1e-14)) << rho;
  }
  EXPECT_TRUE((m.T * m.T).isIdentity());
  EXPECT_TRUE((m.T * m.B_w).isApprox(m.B_w));
  EXPECT_TRUE((m.E * m.T).isApprox(-m.E));
}

TEST(AugmentedModel, AlphaIsUnobservableAtRhoZero) {
  const AugmentedModel m = buildAugmentedModel(vehicle::CornerParameters{}, sineRoadModel(30.0));
  const Eigen::MatrixXd A = m.A(0.0), C = m.C(0.0);
  // alpha's column of A_a(0) and C_a(0) is zero: e_alpha = E^T is an unobservable direction...
  EXPECT_EQ(A.col(4).norm() + C.col(4).norm(), 0.0);
  // ...and the only one: the other six states are observable (PBH test at each eigenvalue, on the
  // model without alpha; the smallest singular value of [lambda I - A; C] is far from zero).
  Eigen::MatrixXd A6(6, 6), C6(2, 6);
  const int keep[6] = {0, 1, 2, 3, 5, 6};
  for (int i = 0; i < 6; ++i) {
    C6.col(i) = C.col(keep[i]);
    for (int j = 0; j < 6; ++j) A6(i, j) = A(keep[i], keep[j]);
  }
  const Eigen::VectorXcd eigenvalues = A6.eigenvalues();
  for (Eigen::Index k = 0; k < eigenvalues.size(); ++k) {
    Eigen::MatrixXcd pbh(8, 6);
    pbh << eigenvalues(k) * Eigen::MatrixXcd::Identity(6, 6) - A6.cast<std::complex<double>>(), C6.cast<std::complex<double>>();
    const Eigen::VectorXd sigma = Eigen::JacobiSVD<Eigen::MatrixXcd>(pbh).singularValues();
    EXPECT_GT(sigma(5), 1e-6 * sigma(0)) << "eigenvalue " << eigenvalues(k);
  }
}

TEST(AugmentedModel, RejectsBadRoadModels) {
  EXPECT_THROW(sineRoadModel(0.0), std::invalid_argument);
  EXPECT_THROW(firstOrderRoadModel(-1.0), std::invalid_argument);
  EXPECT_EQ(buildAugmentedModel(vehicle::CornerParameters{}, firstOrderRoadModel(1.0)).states(), 6);
}

}  // namespace
}  // namespace lpvfe::lpv
