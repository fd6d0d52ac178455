// Observer synthesis checked against independent computations: eigenvalues and SLICOT norms of the
// frozen error systems over a dense rho grid (verification.h), not the solver's status.
#include "lpvfe/lpv/observer_synthesis.h"

#include <gtest/gtest.h>

#include "lpvfe/lpv/verification.h"
#include "lpvfe/lti/norms.h"
#include "lpvfe/lti/state_space.h"

namespace lpvfe::lpv {
namespace {

const vehicle::CornerParameters kSoben{};
constexpr double kSobenForceMax = 21.0;

AugmentedModel sobenModel() { return buildAugmentedModel(kSoben, sineRoadModel(2 * M_PI * 6.9)); }

TEST(ObserverSynthesis, BandedDesignHoldsItsGuaranteeOnADenseGrid) {
  const ObserverDesign design = synthesizeObserver(sobenModel(), kSobenForceMax, SynthesisSettings{});
  ASSERT_TRUE(design.ok()) << design.summary.BriefReport();
  EXPECT_DOUBLE_EQ(design.settings.rho_max, 21.0);
  EXPECT_DOUBLE_EQ(design.settings.rho_eps, 2.1);
  EXPECT_GT(design.gamma_inf_minimum, 0.0);
  EXPECT_NEAR(design.gamma_inf, 2.0 * design.gamma_inf_minimum, 1e-9 * design.gamma_inf);
  const VerificationReport report = verifyDesign(design, 1001);
  EXPECT_GE(report.points.size(), 1001u);
  EXPECT_EQ(report.failures_in_scope, 0);
  EXPECT_LE(report.worst_abscissa_in_scope, -design.settings.decay_rate);
  // The frozen norms are at most the bounds. The H2 bound is not vacuous (within a factor 20 somewhere);
  // the H-inf bound is far from tight (docs/synthesis.md: the road error can be decoupled from e_alpha
  // almost exactly, and the common P of the mixed problem is conservative), so only the bound is checked.
  EXPECT_LE(report.worst_h2_in_scope, design.gammaH2());
  EXPECT_GT(report.worst_h2_in_scope, design.gammaH2() / 20.0);
  EXPECT_LE(report.worst_hinf_in_scope, design.gamma_inf);
  // In the band alpha is held (rho = 0 included), outside it is estimated.
  for (const FrozenRhoCheck& p : report.points) {
    EXPECT_EQ(p.alpha_frozen, std::abs(p.rho) < 2.1) << p.rho;
    EXPECT_FALSE(p.alpha_unobservable) << p.rho;
  }
}

TEST(ObserverSynthesis, BandedGainObeysTheSymmetryAndFreezesAlphaInTheBand) {
  const ObserverDesign design = synthesizeObserver(sobenModel(), kSobenForceMax, SynthesisSettings{});
  ASSERT_TRUE(design.ok());
  const Eigen::MatrixXd& T = design.model.T;
  EXPECT_TRUE(design.gain(-10.0).isApprox(T * design.gain(10.0)));
  EXPECT_TRUE((T * design.P * T).isApprox(design.P, 1e-12));  // P commutes with T
  EXPECT_EQ(design.gain(1.0).row(design.model.alpha_index).norm(), 0.0);
  EXPECT_GT(design.gain(3.0).row(design.model.alpha_index).norm(), 0.0);
  // Saturation: beyond rho_max the gain of rho_max is used.
  EXPECT_TRUE(design.gain(50.0).isApprox(design.gain(21.0)));
}

TEST(ObserverSynthesis, LyapunovCertificateAgreesWithEigenvalues) {
  // The returned P really is a Lyapunov matrix of every frozen error system in scope with decay beta:
  // (A - L C)^T P + P (A - L C) + 2 beta P < 0, checked with Eigen, independently of CSDP's checks.
  const ObserverDesign design = synthesizeObserver(sobenModel(), kSobenForceMax, SynthesisSettings{});
  ASSERT_TRUE(design.ok());
  for (double rho : {2.1, 5.0, 12.0, 21.0, -3.0, -21.0}) {
    const FrozenErrorSystem s = frozenErrorSystem(design, rho);
    const Eigen::MatrixXd lyapunov = s.A.transpose() * design.P + design.P * s.A + 2.0 * design.settings.decay_rate * design.P;
    EXPECT_LT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(lyapunov).eigenvalues().maxCoeff(), 0.0) << rho;
  }
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(design.P).eigenvalues().minCoeff(), 0.0);
}

TEST(ObserverSynthesis, PaperVertexDesignMeetsItsBoundsAtTheVerticesAndFailsAtRhoZero) {
  SynthesisSettings settings;
  settings.scheduling = Scheduling::kPaperVertex;
  const ObserverDesign design = synthesizeObserver(sobenModel(), kSobenForceMax, settings);
  ASSERT_TRUE(design.ok()) << design.summary.BriefReport();
  const VerificationReport report = verifyDesign(design, 1001);
  EXPECT_EQ(report.failures_in_scope, 0);  // the vertices
  int in_scope = 0;
  for (const FrozenRhoCheck& p : report.points) {
    in_scope += p.in_scope;
    if (p.rho == 0.0) {
      EXPECT_TRUE(p.alpha_unobservable);  // the trap of docs/paper-notes.md 4.1, reported
      EXPECT_FALSE(p.decay_ok);
      EXPECT_NEAR(p.spectral_abscissa, 0.0, 1e-9);
    }
  }
  EXPECT_EQ(in_scope, 2);
  EXPECT_GT(report.failures_out_of_scope, 0);  // the paper's claim of stability on the whole range is false
}

TEST(ObserverSynthesis, FixedHinfLevelIsRespectedAndTradesAgainstH2) {
  SynthesisSettings loose, tight;
  loose.gamma_inf = 20.0;
  tight.gamma_inf = 4.0;
  const ObserverDesign a = synthesizeObserver(sobenModel(), kSobenForceMax, loose);
  const ObserverDesign b = synthesizeObserver(sobenModel(), kSobenForceMax, tight);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_DOUBLE_EQ(a.gamma_inf, 20.0);
  EXPECT_LE(a.trace_n, b.trace_n);  // a looser H-inf level cannot cost H2 performance
  EXPECT_LE(verifyDesign(b, 201).worst_hinf_in_scope, 4.0);
}

TEST(ObserverSynthesis, ParetoFrontIsMonotone) {
  const auto front = paretoSweep(sobenModel(), kSobenForceMax, SynthesisSettings{}, 5);
  ASSERT_EQ(front.size(), 5u);
  for (std::size_t i = 0; i < front.size(); ++i) {
    EXPECT_TRUE(front[i].ok) << front[i].status;
    if (i > 0) {
      // more weight on trace N: trace N goes down, gamma_inf up (a weighted-sum front of a convex problem)
      EXPECT_LE(front[i].trace_n, front[i - 1].trace_n * (1 + 1e-6));
      EXPECT_GE(front[i].gamma_inf, front[i - 1].gamma_inf * (1 - 1e-6));
    }
  }
}

TEST(ObserverSynthesis, FullSizeCarCornerSucceedsWithDefaultSettings) {
  const vehicle::CornerParameters corner{300.0, 40.0, 2.0e4, 2.0e5};
  const AugmentedModel model = buildAugmentedModel(corner, sineRoadModel(2 * M_PI * 1.5));
  const ObserverDesign design = synthesizeObserver(model, 4000.0, SynthesisSettings{});
  ASSERT_TRUE(design.ok()) << design.summary.BriefReport();
  const VerificationReport report = verifyDesign(design, 1001);
  EXPECT_EQ(report.failures_in_scope, 0);
}

TEST(ObserverSynthesis, InfeasibleDecayRateIsReportedAsSuch) {
  SynthesisSettings settings;
  settings.decay_rate = 1400.0;  // beyond the pole-magnitude bound r = 1500 in practice: cannot be met
  settings.objective = Objective::kWeightedSum;
  const ObserverDesign design = synthesizeObserver(sobenModel(), kSobenForceMax, settings);
  EXPECT_FALSE(design.ok());
  EXPECT_EQ(design.summary.status, lmi::SolveStatus::kInfeasible) << design.summary.BriefReport();
}

TEST(ObserverSynthesis, RejectsInconsistentSettings) {
  SynthesisSettings settings;
  settings.rho_eps = 30.0;
  EXPECT_THROW(synthesizeObserver(sobenModel(), kSobenForceMax, settings), std::invalid_argument);
  EXPECT_THROW(synthesizeObserver(sobenModel(), -1.0, SynthesisSettings{}), std::invalid_argument);
}

}  // namespace
}  // namespace lpvfe::lpv
