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
  // The automatic level keeps the H2 bound within gamma_inf_factor (2) of its minimum.
  EXPECT_GT(design.trace_n_minimum, 0.0);
  EXPECT_LE(design.trace_n, 2.0 * design.trace_n_minimum);
  EXPECT_GE(design.trace_n, 1.99 * design.trace_n_minimum);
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
  // The failure names the constraints that cannot be met, and CSDP's proof of it.
  EXPECT_NE(design.failure.find("decay_rate 1400 1/s with max_pole_magnitude 1500 rad/s cannot be met"), std::string::npos)
      << design.failure;
  EXPECT_NE(design.failure.find("proved"), std::string::npos) << design.failure;
}

// Build 1 of issue 15: the strictness margin does not set the answer. Three margins a decade apart give
// the same bounds within 1 % (they gave 2.567 / 0.2567 / 0.02567 1/m when every LMI carried the margin).
TEST(ObserverSynthesis, MarginDoesNotSetTheBounds) {
  for (Scheduling scheduling : {Scheduling::kBanded, Scheduling::kPaperVertex}) {
    std::vector<ObserverDesign> designs;
    for (double margin : {1e-5, 1e-6, 1e-7}) {
      SynthesisSettings settings;
      settings.scheduling = scheduling;
      settings.solver.margin = margin;
      designs.push_back(synthesizeObserver(sobenModel(), kSobenForceMax, settings));
      ASSERT_TRUE(designs.back().ok()) << designs.back().failure;
    }
    for (const ObserverDesign& d : designs) {
      EXPECT_NEAR(d.trace_n, designs[1].trace_n, 0.01 * designs[1].trace_n) << io::toName(scheduling);
      EXPECT_NEAR(d.gamma_inf, designs[1].gamma_inf, 0.01 * designs[1].gamma_inf) << io::toName(scheduling);
      EXPECT_NEAR(d.trace_n_minimum, designs[1].trace_n_minimum, 0.01 * designs[1].trace_n_minimum) << io::toName(scheduling);
      // The delivered gains' own H2 bound too. (Not their H-inf bound: e_alpha can be decoupled from dw
      // exactly, and how exactly the solver does it, hence the true frozen H-inf norm, follows the margin.)
      ASSERT_TRUE(d.certified.ok()) << io::toName(scheduling);
      EXPECT_NEAR(d.certified.h2, designs[1].certified.h2, 0.01 * designs[1].certified.h2) << io::toName(scheduling);
    }
  }
}

// Build 2: the automatic level is the smallest g (to 1 %) whose design keeps trace(N) within
// gamma_inf_factor x the H2-only minimum. Checked with independent fixed-level solves on either side.
TEST(ObserverSynthesis, AutomaticLevelIsTheSmallestWithinTheH2Budget) {
  const ObserverDesign automatic = synthesizeObserver(sobenModel(), kSobenForceMax, SynthesisSettings{});
  ASSERT_TRUE(automatic.ok()) << automatic.failure;
  const double target = 2.0 * automatic.trace_n_minimum;
  SynthesisSettings above, below;
  above.gamma_inf = 1.01 * automatic.gamma_inf;
  below.gamma_inf = 0.99 * automatic.gamma_inf;
  const ObserverDesign a = synthesizeObserver(sobenModel(), kSobenForceMax, above);
  const ObserverDesign b = synthesizeObserver(sobenModel(), kSobenForceMax, below);
  ASSERT_TRUE(a.ok() && b.ok()) << a.failure << b.failure;
  EXPECT_LE(a.trace_n, target);  // feasible within the budget at 1.01 x
  EXPECT_GT(b.trace_n, target);  // over the budget at 0.99 x
}

// The H2-only minimum is the H2 norm itself: for this model one common P costs nothing in H2. Checked
// against SLICOT's frozen H2 norms (verification), not against the solver.
TEST(ObserverSynthesis, H2OnlyMinimumIsTheWorstFrozenH2Norm) {
  const ObserverDesign design = synthesizeObserver(sobenModel(), kSobenForceMax, SynthesisSettings{});
  ASSERT_TRUE(design.ok()) << design.failure;
  SynthesisSettings h2_only;
  h2_only.gamma_inf = 1e6;  // a level far above the knee: the H-inf LMI does not bind
  const ObserverDesign loose = synthesizeObserver(sobenModel(), kSobenForceMax, h2_only);
  ASSERT_TRUE(loose.ok()) << loose.failure;
  const VerificationReport report = verifyDesign(loose, 201);
  const double worst = report.worst_h2_in_scope * report.worst_h2_in_scope;
  EXPECT_NEAR(loose.trace_n, design.trace_n_minimum, 1e-3 * design.trace_n_minimum);
  EXPECT_LE(worst, loose.trace_n * (1.0 + 1e-6));
  EXPECT_GE(worst, 0.999 * loose.trace_n);
}

// The smallest reachable H-inf level is 0 (not attained): e_alpha can be decoupled from dw exactly. A level
// a hundred times below the automatic one is feasible and its design passes the verification; the price
// is the H2 bound, which grows about like 1 / gamma_inf.
TEST(ObserverSynthesis, EveryHinfLevelIsReachable) {
  const ObserverDesign automatic = synthesizeObserver(sobenModel(), kSobenForceMax, SynthesisSettings{});
  ASSERT_TRUE(automatic.ok());
  EXPECT_EQ(automatic.gamma_inf_minimum, 0.0);
  SynthesisSettings small;
  small.gamma_inf = automatic.gamma_inf / 100.0;
  const ObserverDesign design = synthesizeObserver(sobenModel(), kSobenForceMax, small);
  ASSERT_TRUE(design.ok()) << design.failure;
  const VerificationReport report = verifyDesign(design, 201);
  EXPECT_EQ(report.failures_in_scope, 0);
  EXPECT_LE(report.worst_hinf_in_scope, small.gamma_inf);
  EXPECT_GT(design.trace_n, 20.0 * automatic.trace_n);
}

// Why every level is reachable, shown without the solver: replace the alpha row of a designed L by one
// proportional to (k_s, m_s), the output combination m_s z_s'' + k_s z_def = -alpha rho that involves neither
// the road nor the other states. Then e_alpha' = -l rho e_alpha is autonomous: the frozen H-inf norm
// dw -> e_alpha is 0 (SLICOT), while every error mode still decays at least at beta and stays below r.
TEST(ObserverSynthesis, AnExactlyDecouplingGainMeetsDecayAndPoleBounds) {
  const ObserverDesign design = synthesizeObserver(sobenModel(), kSobenForceMax, SynthesisSettings{});
  ASSERT_TRUE(design.ok());
  const AugmentedModel& m = design.model;
  const int alpha = m.alpha_index;
  const Eigen::RowVector2d c(kSoben.k_s, kSoben.m_s);  // on y = [z_def, z_s'']
  ASSERT_LT((c * m.C0).norm(), 1e-9 * kSoben.k_s) << "the combination must not see the other states";
  ASSERT_LT((c * m.D_w).norm(), 1e-12);
  const double l = 2.0 * design.settings.decay_rate / design.settings.rho_eps;  // alpha mode at -l rho
  ASSERT_LT(l * design.settings.rho_max, design.settings.max_pole_magnitude);
  Eigen::MatrixXd L = design.vertex_gain[0];
  L.row(alpha) = l * c / (c * m.C1.col(alpha))(0);
  for (double rho : {design.settings.rho_eps, 7.0, design.settings.rho_max}) {
    const Eigen::MatrixXd A = m.A(rho) - L * m.C(rho);
    const Eigen::VectorXcd eigenvalues = Eigen::EigenSolver<Eigen::MatrixXd>(A).eigenvalues();
    EXPECT_LE(eigenvalues.real().maxCoeff(), -design.settings.decay_rate + 1e-9) << rho;
    EXPECT_LE(eigenvalues.cwiseAbs().maxCoeff(), design.settings.max_pole_magnitude) << rho;
    EXPECT_NEAR(A(alpha, alpha), -l * rho, 1e-9 * l * rho);
    EXPECT_LT(A.row(alpha).cwiseAbs().sum() - std::abs(A(alpha, alpha)), 1e-9 * l * rho) << "alpha row decoupled";
    const double hinf = lti::hinfNorm(lti::StateSpace::strictlyProper(A, m.B_w - L * m.D_w, m.E)).norm;
    EXPECT_LT(hinf, 1e-9) << rho;  // 1/m: no road error reaches e_alpha
  }
}

// The paper's own level (Table 3) is now certified instead of failing with "lack of progress".
TEST(ObserverSynthesis, PaperLevelIsFeasible) {
  SynthesisSettings settings;
  settings.scheduling = Scheduling::kPaperVertex;
  settings.gamma_inf = 0.2532;
  const ObserverDesign design = synthesizeObserver(sobenModel(), kSobenForceMax, settings);
  ASSERT_TRUE(design.ok()) << design.failure;
  EXPECT_EQ(verifyDesign(design, 101).failures_in_scope, 0);
}

TEST(ObserverSynthesis, LevelTooSmallToCertifySaysSo) {
  SynthesisSettings settings;
  settings.gamma_inf = 1e-5;
  const ObserverDesign design = synthesizeObserver(sobenModel(), kSobenForceMax, settings);
  EXPECT_FALSE(design.ok());
  EXPECT_NE(design.failure.find("gamma_inf 1e-05 1/m could not be certified"), std::string::npos) << design.failure;
}

TEST(ObserverSynthesis, RejectsInconsistentSettings) {
  SynthesisSettings settings;
  settings.rho_eps = 30.0;
  EXPECT_THROW(synthesizeObserver(sobenModel(), kSobenForceMax, settings), std::invalid_argument);
  settings.rho_eps = 1e-9;  // a degenerate band: the interval would reach rho = 0
  EXPECT_THROW(synthesizeObserver(sobenModel(), kSobenForceMax, settings), std::invalid_argument);
  EXPECT_THROW(synthesizeObserver(sobenModel(), -1.0, SynthesisSettings{}), std::invalid_argument);
}

}  // namespace
}  // namespace lpvfe::lpv
