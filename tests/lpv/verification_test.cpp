// The verification's stability decision: its tolerance is on the scale of the eigenvalues, not of the
// matrix entries (which mix units: ||A_cl||_F ~ 4e5 for the Soben-car observer in SI units).
#include "lpvfe/lpv/verification.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "lpvfe/lpv/observer_synthesis.h"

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

// A design point stable by 1e-6 1/s is verified as stable. The alpha row of a designed L is replaced by an
// exactly decoupling one (k_s, m_s on [z_def, z_s'']) whose alpha mode sits at -l rho = -1e-6 1/s at
// rho_eps; the other modes are the design's. With beta = 0 and bounds that cannot bind, the only question
// is whether the verification sees a stable point (the old tolerance, 1e-9 ||A_cl||_F ~ 4e-4, did not:
// it left the norms infinite and failed the point).
TEST(Verification, DesignPointStableByOneMicroPassesTheVerification) {
  const vehicle::CornerParameters corner{};
  ObserverDesign design = synthesizeObserver(buildAugmentedModel(corner, sineRoadModel(2 * M_PI * 6.9)), 21.0, SynthesisSettings{});
  ASSERT_TRUE(design.ok()) << design.failure;
  const AugmentedModel& m = design.model;
  const Eigen::RowVector2d c(corner.k_s, corner.m_s);
  const double rho = design.settings.rho_eps;
  const double l = 1e-6 / rho;
  design.vertex_gain[0].row(m.alpha_index) = l * c / (c * m.C1.col(m.alpha_index))(0);
  design.settings.decay_rate = 0.0;
  design.trace_n = design.gamma_inf = std::numeric_limits<double>::max();
  design.certified = {};  // the certified bounds belong to the designed gains, not to these
  const FrozenErrorSystem s = frozenErrorSystem(design, rho);
  ASSERT_NEAR(spectralAbscissa(s.A), -1e-6, 1e-9);
  ASSERT_GT(1e-9 * s.A.norm(), 1e-6) << "the old tolerance would not decide this point";
  const VerificationReport report = verifyDesign(design, 11);
  bool seen = false;
  for (const FrozenRhoCheck& p : report.points) {
    if (std::abs(p.rho - rho) > 1e-12) continue;
    seen = true;
    EXPECT_NEAR(p.spectral_abscissa, -1e-6, 1e-9);
    EXPECT_TRUE(p.decay_ok);
    EXPECT_TRUE(std::isfinite(p.h2)) << "stable: its norms are computed";
    EXPECT_TRUE(p.ok());
  }
  EXPECT_TRUE(seen);
}

// The pole-region test on eigenvalues: -3 +- 4i (|lambda| = 5, damping 0.6), -1 and -8 (damping 1).
TEST(Verification, PoleRegionIsDecidedOnTheEigenvalues) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(4, 4);
  A(0, 0) = -3.0, A(0, 1) = 4.0, A(1, 0) = -4.0, A(1, 1) = -3.0;
  A(2, 2) = -1.0, A(3, 3) = -8.0;
  const Eigen::MatrixXd V = Eigen::MatrixXd::Identity(4, 4) + 0.3 * Eigen::MatrixXd::Ones(4, 4);
  A = V * A * V.inverse();  // not normal: the test reads eigenvalues, not entries
  const double tolerance = eigenvalueTolerance(A);
  SynthesisSettings s;
  s.max_pole_magnitude = 8.5;
  EXPECT_TRUE(inPoleRegion(s, A, tolerance));
  s.max_pole_magnitude = 7.9;  // -8 is outside the disk |lambda| <= 7.9
  EXPECT_FALSE(inPoleRegion(s, A, tolerance));
  s.pole_disk_center = 4.0;  // |lambda + 4| <= 7.9: -8 (4), -1 (3), -3 +- 4i (4.1) inside
  EXPECT_TRUE(inPoleRegion(s, A, tolerance));
  s.pole_disk_center = 0.0, s.max_pole_magnitude = 0.0;
  s.min_damping_ratio = 0.59;
  EXPECT_TRUE(inPoleRegion(s, A, tolerance));
  s.min_damping_ratio = 0.61;  // the complex pair has damping 0.6
  EXPECT_FALSE(inPoleRegion(s, A, tolerance));
}

// The points checked on several threads give the report of one thread, point for point and bit for bit
// (each point is independent; the campaign lends its idle workers to a design's verification).
TEST(Verification, ThreadedVerificationEqualsSerial) {
  const ObserverDesign design =
      synthesizeObserver(buildAugmentedModel(vehicle::CornerParameters{}, sineRoadModel(2 * M_PI * 6.9)), 21.0, SynthesisSettings{});
  ASSERT_TRUE(design.ok()) << design.failure;
  const VerificationReport serial = verifyDesign(design, 101, 1);
  for (const int threads : {2, 3}) {
    const VerificationReport threaded = verifyDesign(design, 101, threads);
    ASSERT_EQ(threaded.points.size(), serial.points.size());
    for (std::size_t i = 0; i < serial.points.size(); ++i) {
      EXPECT_EQ(threaded.points[i].rho, serial.points[i].rho) << i;
      EXPECT_EQ(threaded.points[i].spectral_abscissa, serial.points[i].spectral_abscissa) << i;
      EXPECT_EQ(threaded.points[i].h2, serial.points[i].h2) << i;
      EXPECT_EQ(threaded.points[i].hinf, serial.points[i].hinf) << i;
      EXPECT_EQ(threaded.points[i].ok(), serial.points[i].ok()) << i;
    }
    EXPECT_EQ(threaded.failures_in_scope, serial.failures_in_scope);
    EXPECT_EQ(threaded.worst_hinf_in_scope, serial.worst_hinf_in_scope);
    EXPECT_EQ(threaded.worst_abscissa_in_scope, serial.worst_abscissa_in_scope);
  }
  EXPECT_GT(serial.worst_hinf_in_scope, 0.0);  // the norms were computed, not skipped
}

}  // namespace
}  // namespace lpvfe::lpv

