#pragma once
// What lmi::Problem::solve() returns: a status, the point, and a certificate check of that point.
//
// The solver's status is not taken on trust. After every solve the returned point x is substituted into
// each constraint as the caller wrote it (not into the scaled data CSDP saw), and its "positive form"
// M(x) (M = -F for F(x) < 0, M = F for F(x) > 0) is checked:
//     slack         = lambda_min(M(x))                        > 0 means the strict LMI holds at x
//     scaled_excess = lambda_min(D (M(x) - margin I) D)       >= 0 means the margin holds, too
// with D the constraint's equilibration (problem.h, "Scaling"). A constraint is `satisfied` when
// scaled_excess >= -tolerance, the tolerance being what CSDP's own convergence test guarantees:
// tolerance = certificate_tolerance_factor * SolverOptions::tolerance * (1 + ||C||_F) / s (C, s of the
// scaled SDP). So with margin > tolerance a satisfied constraint is also strict; `strict` records it.
// ok() is true only if CSDP converged (kOptimal or kNearOptimal) AND every constraint is satisfied; a
// converged solve whose point fails the check is reported as kConstraintViolated, never as success.
//
// Infeasible and unbounded problems are reported from CSDP's Farkas certificates (for an infeasible LMI
// system a block-diagonal X >= 0 with tr(C X) = 1 and A(X) = 0, which no x can satisfy), whose residual is
// recorded in certificate_residual. Infeasible means infeasible WITH THE MARGIN: a system that is only
// feasible with a smaller margin (or only non-strictly) is reported infeasible.
#include <Eigen/Dense>

#include <limits>
#include <string>
#include <vector>

namespace lpvfe::lmi {

enum class SolveStatus {
  kOptimal,             // CSDP converged to full accuracy and every constraint holds at x
  kNearOptimal,         // CSDP reached a slightly reduced accuracy (its code 3); every constraint holds at x
  kInfeasible,          // the LMIs have no solution with the requested margins (CSDP: dual infeasible)
  kUnbounded,           // the objective is unbounded below on the feasible set (CSDP: primal infeasible)
  kMaxIterations,       // SolverOptions::max_iterations reached
  kNumericalFailure,    // CSDP stopped: stuck at an edge, lack of progress, singular system, NaN
  kConstraintViolated,  // CSDP claimed convergence but a constraint fails the check at x
};

// "OPTIMAL", "NEAR_OPTIMAL", "INFEASIBLE", ... (stable names, used in reports and JSON).
std::string toString(SolveStatus status);

// The check of one constraint at the returned point.
struct ConstraintCheck {
  std::string label;
  int size = 0;                // rows of the (square) constraint
  double margin = 0.0;         // the margin it was solved with, in the caller's units
  double slack = 0.0;          // lambda_min(M(x)), caller's units: > 0 means strictly satisfied
  double scaled_excess = 0.0;  // lambda_min(D (M(x) - margin I) D): >= 0 means the margin holds
  double tolerance = 0.0;      // accepted shortfall of scaled_excess below 0
  bool satisfied = false;      // scaled_excess >= -tolerance
  bool strict = false;         // slack > 0
};

struct SolveSummary {
  SolveStatus status = SolveStatus::kNumericalFailure;
  std::string message;  // one or two sentences: what happened, with CSDP's own code

  // The caller's objective c^T x + c0 at x (0 objective for a pure feasibility problem), computed from the
  // caller's expression, and the lower bound on it proved by CSDP's primal point X (the CSDP "primal
  // objective" tr(C X), mapped back to the caller's units). NaN where not available.
  double primal_objective = std::numeric_limits<double>::quiet_NaN();
  double dual_objective = std::numeric_limits<double>::quiet_NaN();
  // (upper - lower) / (1 + |upper| + |lower|) of the scaled SDP, CSDP's own definition.
  double relative_gap = std::numeric_limits<double>::quiet_NaN();
  // Residual of the Farkas certificate for kInfeasible / kUnbounded (||A(X)|| relative to tr(C X) = 1,
  // resp. ||A^T(y) - Z|| relative to a^T y = -1): small means the verdict is proved. NaN otherwise.
  double certificate_residual = std::numeric_limits<double>::quiet_NaN();

  int iterations = 0;           // CSDP interior-point iterations
  double wall_time_seconds = 0.0;  // the whole solve(): set-up, scaling, CSDP, checks
  int csdp_return_code = -1;    // CSDP's sdp() return code, -1 if CSDP was not called

  int num_variables = 0;      // scalar decision variables of the problem
  int num_sdp_variables = 0;  // after removing variables that no constraint restricts (see problem.h)
  int num_blocks = 0;         // one per constraint
  int largest_block = 0;      // rows of the largest constraint

  Eigen::VectorXd x;  // the point, indexed like the problem's variables (empty if no point exists)
  std::vector<ConstraintCheck> constraints;  // in the order the constraints were added

  // kOptimal or kNearOptimal (both imply every constraint passed its check).
  bool ok() const { return status == SolveStatus::kOptimal || status == SolveStatus::kNearOptimal; }
  // Every constraint passed its check at x (true also for, e.g., kMaxIterations with a usable point).
  bool allConstraintsSatisfied() const;
  // Every constraint holds strictly (slack > 0) at x.
  bool allConstraintsStrict() const;
  // The constraint with the smallest scaled excess over its margin, nullptr if there are none.
  const ConstraintCheck* tightestConstraint() const;

  // One line, Ceres style: "CSDP: OPTIMAL, objective 1.2e+00 (bound 1.2e+00, gap 3e-10), 12 iterations,
  // 29 variables, 2 blocks (largest 7), tightest 'brl' (slack 1.0e-06, margin 1.0e-06), 4.1 ms".
  std::string BriefReport() const;
  // BriefReport(), the message and one line per constraint.
  std::string FullReport() const;
};

}  // namespace lpvfe::lmi
