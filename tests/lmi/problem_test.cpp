// lmi::Problem solved by CSDP: Lyapunov feasibility and infeasibility checked independently with Eigen
// eigenvalues, the degenerate cases the standard-form reduction handles, scaling, silence and threads.
#include "lpvfe/lmi/problem.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include "lmi/standard_form.h"

namespace lpvfe::lmi {
namespace {

double minEigenvalue(const Eigen::MatrixXd& symmetric) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(symmetric).eigenvalues().minCoeff();
}
double maxEigenvalue(const Eigen::MatrixXd& symmetric) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(symmetric).eigenvalues().maxCoeff();
}

struct LyapunovResult {
  SolveSummary summary;
  Eigen::MatrixXd P;
};

LyapunovResult solveLyapunov(const Eigen::MatrixXd& A, const SolverOptions& options = {}) {
  Problem problem;
  const MatrixVariable P = problem.symmetric(static_cast<int>(A.rows()), "P");
  problem.addPositiveDefinite(P, "P > 0");
  problem.addNegativeDefinite(A.transpose() * P + P * A, "A'P + PA < 0");
  LyapunovResult result{problem.solve(options), {}};
  if (result.summary.x.size() == problem.numVariables()) result.P = problem.value(P, result.summary);
  return result;
}

Eigen::MatrixXd stableTestMatrix() {
  Eigen::MatrixXd A(3, 3);
  A << -1.0, 2.0, 0.0,  //
      -2.0, -1.0, 0.5,  //
      0.0, 0.3, -4.0;
  return A;
}

TEST(Problem, LyapunovStableMatrixGivesVerifiedCertificate) {
  const Eigen::MatrixXd A = stableTestMatrix();
  ASSERT_LT(Eigen::EigenSolver<Eigen::MatrixXd>(A).eigenvalues().real().maxCoeff(), 0.0);
  const LyapunovResult result = solveLyapunov(A);
  ASSERT_TRUE(result.summary.ok()) << result.summary.FullReport();
  // Independent check with Eigen, not the solver status.
  EXPECT_GT(minEigenvalue(result.P), 0.0);
  EXPECT_LT(maxEigenvalue(A.transpose() * result.P + result.P * A), 0.0);
  EXPECT_TRUE(result.summary.allConstraintsSatisfied());
  ASSERT_EQ(result.summary.constraints.size(), 2U);
  for (const ConstraintCheck& check : result.summary.constraints) {
    EXPECT_TRUE(check.satisfied) << check.label;
    EXPECT_GT(check.slack, 0.0) << check.label;
  }
  EXPECT_GT(result.summary.iterations, 0);  // counted through CSDP's user_exit hook
  EXPECT_EQ(result.summary.csdp_return_code, 0);
  EXPECT_EQ(result.summary.num_sdp_variables, 6);
}

TEST(Problem, LyapunovUnstableMatrixIsInfeasible) {
  Eigen::MatrixXd A = stableTestMatrix();
  A(2, 2) = 0.2;  // one eigenvalue in the right half plane
  ASSERT_GT(Eigen::EigenSolver<Eigen::MatrixXd>(A).eigenvalues().real().maxCoeff(), 0.0);
  const LyapunovResult result = solveLyapunov(A);
  EXPECT_FALSE(result.summary.ok());
  EXPECT_EQ(result.summary.status, SolveStatus::kInfeasible) << result.summary.FullReport();
  EXPECT_LT(result.summary.certificate_residual, 1e-6);
  EXPECT_NE(result.summary.message.find("infeasible"), std::string::npos);
  EXPECT_NE(result.summary.BriefReport().find("INFEASIBLE"), std::string::npos);
}

TEST(Problem, MarginallyStableMatrixIsInfeasibleWithMargin) {
  // A = [[0, 1], [-1, 0]] has eigenvalues +-j: A'P + PA < 0 has no solution (only = 0 with P = I).
  Eigen::MatrixXd A(2, 2);
  A << 0.0, 1.0, -1.0, 0.0;
  const LyapunovResult result = solveLyapunov(A);
  EXPECT_FALSE(result.summary.ok()) << result.summary.FullReport();
  EXPECT_EQ(result.summary.status, SolveStatus::kInfeasible) << result.summary.FullReport();
  EXPECT_FALSE(result.summary.allConstraintsSatisfied());  // the returned point is no certificate
}

TEST(Problem, BadlyScaledQuarterCarLyapunovIsSolvedAndVerified) {
  // A quarter car in SI units with a damper: entries from 1 to ~5e4, eigenvalues from ~-1 to ~-200.
  const double m_s = 2.27, m_us = 0.25, k_s = 1396.8, k_t = 12269.81, c = 59.97;
  Eigen::MatrixXd A(4, 4);
  A << 0, 1, 0, 0,                                          //
      -k_s / m_s, -c / m_s, k_s / m_s, c / m_s,              //
      0, 0, 0, 1,                                            //
      k_s / m_us, c / m_us, -(k_s + k_t) / m_us, -c / m_us;  //
  ASSERT_LT(Eigen::EigenSolver<Eigen::MatrixXd>(A).eigenvalues().real().maxCoeff(), 0.0);
  for (const bool equilibrate : {true, false}) {
    SolverOptions options;
    options.equilibrate = equilibrate;
    const LyapunovResult result = solveLyapunov(A, options);
    if (!equilibrate) {
      continue;  // without scaling CSDP may or may not cope; only the scaled solve is promised
    }
    ASSERT_TRUE(result.summary.ok()) << result.summary.FullReport();
    EXPECT_GT(minEigenvalue(result.P), 0.0);
    EXPECT_LT(maxEigenvalue(A.transpose() * result.P + result.P * A), 0.0);
  }
}

TEST(Problem, DependentVariablesAreRemovedAndObjectiveChecked) {
  // X full 2 x 2 used only through He(X): its skew part is unrestricted. Minimising trace(X) is fine (the
  // trace sees only the symmetric part); minimising X(0,1) alone is unbounded along the skew direction.
  Problem problem;
  const MatrixVariable X = problem.full(2, 2, "X");
  problem.addPositiveDefinite(He(X), "He(X) > 0");
  problem.addNegativeDefinite(He(X) - 4.0 * Eigen::MatrixXd::Identity(2, 2), "He(X) < 4 I");
  problem.minimize(trace(X));
  const SolveSummary summary = problem.solve();
  ASSERT_TRUE(summary.ok()) << summary.FullReport();
  EXPECT_EQ(summary.num_sdp_variables, 3);
  EXPECT_NEAR(summary.primal_objective, 0.0, 1e-4);  // trace(He(X))/2 -> 0 from above
  const Eigen::MatrixXd Xv = problem.value(X, summary);
  EXPECT_GT(minEigenvalue(Xv + Xv.transpose()), 0.0);

  problem.minimize(AffineMatrix::variable(X.firstVariable() + 2, Eigen::MatrixXd::Ones(1, 1)));  // X(0,1)
  const SolveSummary unbounded = problem.solve();
  EXPECT_EQ(unbounded.status, SolveStatus::kUnbounded) << unbounded.FullReport();
  EXPECT_NE(unbounded.message.find("X("), std::string::npos) << unbounded.message;
}

TEST(Problem, UnboundedObjectiveIsReported) {
  // min -t s.t. t > 0: CSDP's primal is infeasible, so the LMI problem is unbounded.
  Problem problem;
  const ScalarVariable t = problem.scalar("t");
  problem.addPositiveDefinite(t, "t > 0");
  problem.minimize(-1.0 * t);
  const SolveSummary summary = problem.solve();
  EXPECT_EQ(summary.status, SolveStatus::kUnbounded) << summary.FullReport();
  EXPECT_FALSE(summary.ok());
}

TEST(Problem, ScalarOptimumAndMargins) {
  // min t s.t. t - 2 > 0 with margin m (no equilibration: the block is 1 x 1 with entries ~1): t* = 2 + m.
  for (const double margin : {1e-3, 1e-6}) {
    Problem problem;
    const ScalarVariable t = problem.scalar("t");
    problem.addPositiveDefinite(t - Eigen::MatrixXd::Constant(1, 1, 2.0), "t > 2", margin);
    problem.minimize(t);
    SolverOptions options;
    options.tolerance = 1e-9;  // about CSDP's limit: at 1e-10 its objective perturbation stalls this one
    const SolveSummary summary = problem.solve(options);
    ASSERT_TRUE(summary.ok()) << summary.FullReport();
    EXPECT_NEAR(problem.scalarValue(t, summary), 2.0 + margin, 1e-7);
    EXPECT_NEAR(summary.dual_objective, 2.0 + margin, 1e-7);
    EXPECT_NEAR(summary.constraints[0].slack, margin, 1e-7);
  }
}

TEST(Problem, ConstantConstraintsAreDecidedWithoutCsdp) {
  Problem feasible;
  feasible.addPositiveDefinite(AffineMatrix(Eigen::MatrixXd::Identity(2, 2)), "I > 0");
  const SolveSummary yes = feasible.solve();
  EXPECT_TRUE(yes.ok()) << yes.FullReport();
  EXPECT_EQ(yes.csdp_return_code, -1);

  Problem infeasible;
  const ScalarVariable unused = infeasible.scalar("unused");
  infeasible.addNegativeDefinite(AffineMatrix(Eigen::MatrixXd::Identity(2, 2)), "I < 0");
  const SolveSummary no = infeasible.solve();
  EXPECT_EQ(no.status, SolveStatus::kInfeasible) << no.FullReport();
  EXPECT_NE(no.message.find("I < 0"), std::string::npos);
  (void)unused;
}

TEST(Problem, ValueRejectsAForeignSummary) {
  Problem small;
  const ScalarVariable t = small.scalar("t");
  small.addPositiveDefinite(t, "t > 0");
  Problem large;
  const MatrixVariable P = large.symmetric(2, "P");
  large.addPositiveDefinite(P, "P > 0");
  const SolveSummary summary = large.solve();
  EXPECT_THROW(small.value(t, summary), std::invalid_argument);
  SolverOptions bad;
  bad.margin = -1.0;
  EXPECT_THROW(large.solve(bad), std::invalid_argument);
  bad = SolverOptions{};
  bad.max_iterations = 0;
  EXPECT_THROW(large.solve(bad), std::invalid_argument);
}

TEST(Problem, MaxIterationsIsNotSuccess) {
  // min trace(P) over the Lyapunov LMIs needs ~10 iterations; stop CSDP after 2.
  const Eigen::MatrixXd A = stableTestMatrix();
  Problem problem;
  const MatrixVariable P = problem.symmetric(3, "P");
  problem.addPositiveDefinite(P, "P > 0");
  problem.addNegativeDefinite(A.transpose() * P + P * A, "Lyapunov");
  problem.minimize(trace(P));
  SolverOptions options;
  options.max_iterations = 2;
  const SolveSummary summary = problem.solve(options);
  EXPECT_EQ(summary.status, SolveStatus::kMaxIterations) << summary.FullReport();
  EXPECT_FALSE(summary.ok());
  EXPECT_EQ(summary.iterations, 2);
  // The interior point CSDP stopped at is still a usable (verified) point, just not optimal.
  EXPECT_TRUE(summary.allConstraintsSatisfied()) << summary.FullReport();
}

TEST(Problem, SolveIsSilentAndIgnoresParamCsdpInTheWorkingDirectory) {
  // CSDP's easy_sdp() would read ./param.csdp: this one would make it print and stop after 1 iteration.
  const std::filesystem::path directory = std::filesystem::temp_directory_path() / "lpvfe_lmi_param_test";
  std::filesystem::create_directories(directory);
  {
    std::ofstream param(directory / "param.csdp");
    param << "axtol=1.0e-8\natytol=1.0e-8\nobjtol=1.0e-8\npinftol=1.0e8\ndinftol=1.0e8\nmaxiter=1\n"
             "minstepfrac=0.90\nmaxstepfrac=0.97\nminstepp=1.0e-8\nminstepd=1.0e-8\nusexzgap=1\ntweakgap=0\n"
             "affine=0\nprintlevel=3\nperturbobj=1\nfastmode=0\n";
  }
  const std::filesystem::path previous = std::filesystem::current_path();
  std::filesystem::current_path(directory);
  testing::internal::CaptureStdout();
  Problem problem;
  const MatrixVariable P = problem.symmetric(3, "P");
  const Eigen::MatrixXd A = stableTestMatrix();
  problem.addPositiveDefinite(P, "P > 0");
  problem.addNegativeDefinite(A.transpose() * P + P * A, "Lyapunov");
  problem.minimize(trace(P));
  const SolveSummary summary = problem.solve();
  const std::string printed = testing::internal::GetCapturedStdout();
  std::filesystem::current_path(previous);
  std::filesystem::remove_all(directory);
  EXPECT_TRUE(printed.empty()) << printed;
  EXPECT_TRUE(summary.ok()) << summary.FullReport();
  EXPECT_GT(summary.iterations, 1);
}

TEST(Problem, ConcurrentSolvesAreSerialisedAndCorrect) {
  // Different stable matrices A - 0.5 i I, solved from four threads at once.
  std::vector<Eigen::MatrixXd> matrices;
  for (int i = 0; i < 4; ++i) matrices.push_back(stableTestMatrix() - 0.5 * i * Eigen::MatrixXd::Identity(3, 3));
  std::vector<LyapunovResult> results(matrices.size());
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < matrices.size(); ++i) {
    threads.emplace_back([&results, &matrices, i]() { results[i] = solveLyapunov(matrices[i]); });
  }
  for (std::thread& thread : threads) thread.join();
  for (std::size_t i = 0; i < matrices.size(); ++i) {
    const Eigen::MatrixXd& A = matrices[i];
    ASSERT_TRUE(results[i].summary.ok()) << results[i].summary.FullReport();
    EXPECT_GT(minEigenvalue(results[i].P), 0.0);
    EXPECT_LT(maxEigenvalue(A.transpose() * results[i].P + results[i].P * A), 0.0);
    EXPECT_GT(results[i].summary.iterations, 0);
  }
}

TEST(Problem, BriefReportIsOneLine) {
  const LyapunovResult result = solveLyapunov(stableTestMatrix());
  const std::string report = result.summary.BriefReport();
  EXPECT_EQ(report.find('\n'), std::string::npos) << report;
  EXPECT_EQ(report.rfind("CSDP: OPTIMAL", 0), 0U) << report;
  EXPECT_NE(report.find("iterations"), std::string::npos) << report;
}

TEST(StandardForm, RuizEquilibrationBalancesRows) {
  Eigen::MatrixXd S(3, 3);
  S << 1e8, 1e4, 1.0,  //
      1e4, 1.0, 1e-3,  //
      1.0, 1e-3, 1e-6;
  const Eigen::VectorXd d = detail::ruizEquilibration(S);
  const Eigen::MatrixXd balanced = d.asDiagonal() * S * d.asDiagonal();
  for (Eigen::Index r = 0; r < 3; ++r) {
    EXPECT_GT(balanced.row(r).maxCoeff(), 0.5);
    EXPECT_LT(balanced.row(r).maxCoeff(), 2.0);
    EXPECT_EQ(std::exp2(std::round(std::log2(d(r)))), d(r));  // powers of two
  }
}

}  // namespace
}  // namespace lpvfe::lmi
