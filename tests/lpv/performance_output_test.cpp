// The paper's Remark 5.2 as a design option: the H2 and H-inf LMIs on every estimated state's error
// (performance_output = all-states, E = I in the synthesis's scaled coordinates). Checked against
// independent computations: SLICOT and Lyapunov norms of the frozen error systems with the output
// diag(s) e (every state relative to its reference), not the solver's objective.
#include <gtest/gtest.h>

#include "lpvfe/lpv/observer_synthesis.h"
#include "lpvfe/lpv/verification.h"
#include "lpvfe/lti/norms.h"
#include "lpvfe/lti/state_space.h"

namespace lpvfe::lpv {
namespace {

const vehicle::CornerParameters kSoben{};
constexpr double kSobenForceMax = 21.0;

AugmentedModel sobenModel() { return buildAugmentedModel(kSoben, sineRoadModel(2 * M_PI * 6.9)); }

SynthesisSettings allStates() {
  SynthesisSettings settings;
  settings.performance_output = io::PerformanceOutput::kAllStates;
  return settings;
}

// The frozen error system at rho from input B_in (noise or road) to diag(s) e, every error state scaled.
lti::StateSpace scaledErrorChannel(const ObserverDesign& design, double rho, const Eigen::MatrixXd& B_in,
                                   const Eigen::MatrixXd& D_in) {
  const AugmentedModel& m = design.model;
  const Eigen::MatrixXd L = design.gain(rho);
  const Eigen::VectorXd s = synthesisScaling(m, design.settings.force_reference).s;
  const Eigen::MatrixXd A = m.A(rho) - L * m.C(rho);
  const Eigen::MatrixXd B = B_in - L * D_in;
  return lti::StateSpace(A, B, Eigen::MatrixXd(s.asDiagonal()), Eigen::MatrixXd::Zero(s.size(), B.cols()));
}

TEST(PerformanceOutputAllStates, BoundsCoverEveryStatesFrozenNormsAndTheAlphaChannel) {
  const ObserverDesign design = synthesizeObserver(sobenModel(), kSobenForceMax, allStates());
  ASSERT_TRUE(design.ok()) << design.failure;
  // The alpha state's scale is 1, so e_alpha is one of the weighted outputs as it is.
  EXPECT_EQ(synthesisScaling(design.model, design.settings.force_reference).s(design.model.alpha_index), 1.0);
  double worst_h2 = 0.0, worst_hinf = 0.0;
  for (const double rho : {2.1, 5.0, 10.0, 15.0, 21.0, -2.1, -12.0, -21.0}) {
    const lti::StateSpace noise = scaledErrorChannel(design, rho, design.model.B_nu, design.model.D_nu);
    const lti::StateSpace road = scaledErrorChannel(design, rho, design.model.B_w, design.model.D_w);
    const double h2 = lti::h2Norm(noise);
    EXPECT_NEAR(h2, lti::h2NormFromGramian(noise), 1e-6 * h2) << rho;  // SLICOT against a Lyapunov solve
    worst_h2 = std::max(worst_h2, h2);
    worst_hinf = std::max(worst_hinf, lti::hinfNorm(road).norm);
  }
  EXPECT_LE(worst_h2 * worst_h2, design.trace_n * (1.0 + 1e-6));
  EXPECT_LE(worst_hinf, design.gamma_inf * (1.0 + 1e-6));
  // Here the H-inf LMI binds: the road states' errors cannot be decoupled from dw, so the smallest level is
  // attained and positive, and the automatic level lies above it.
  EXPECT_GT(design.gamma_inf_minimum, 0.0);
  EXPECT_GE(worst_hinf, 0.5 * design.gamma_inf_minimum);  // the minimum is a real lower end, not a residue
  EXPECT_GT(design.gamma_inf, design.gamma_inf_minimum);
  // The alpha channel keeps its guarantee: the independent check passes against the reported bounds.
  const VerificationReport report = verifyDesign(design, 201);
  EXPECT_EQ(report.failures_in_scope, 0);
  EXPECT_LE(report.worst_h2_in_scope, design.h2Bound() * (1.0 + 1e-6));
  EXPECT_LE(report.worst_hinf_in_scope, design.hinfBound() * (1.0 + 1e-6));
}

TEST(PerformanceOutputAllStates, TheSmallestLevelIsFeasibleAbove1PercentAndRefusedBelow) {
  const double minimum = synthesizeObserver(sobenModel(), kSobenForceMax, allStates()).gamma_inf_minimum;
  ASSERT_GT(minimum, 0.0);
  SynthesisSettings above = allStates();
  above.gamma_inf = 1.01 * minimum;
  const ObserverDesign feasible = synthesizeObserver(sobenModel(), kSobenForceMax, above);
  EXPECT_TRUE(feasible.ok()) << feasible.failure;
  EXPECT_NEAR(feasible.gamma_inf, 1.01 * minimum, 1e-9 * minimum);
  SynthesisSettings below = allStates();
  below.gamma_inf = 0.99 * minimum;
  const ObserverDesign infeasible = synthesizeObserver(sobenModel(), kSobenForceMax, below);
  EXPECT_FALSE(infeasible.ok());
  EXPECT_NE(infeasible.failure.find("below the smallest reachable level"), std::string::npos) << infeasible.failure;
}

}  // namespace
}  // namespace lpvfe::lpv
