#include "lpvfe/lmi/solve_summary.h"

#include <cmath>
#include <iomanip>
#include <sstream>

namespace lpvfe::lmi {

std::string toString(SolveStatus status) {
  switch (status) {
    case SolveStatus::kOptimal:
      return "OPTIMAL";
    case SolveStatus::kNearOptimal:
      return "NEAR_OPTIMAL";
    case SolveStatus::kInfeasible:
      return "INFEASIBLE";
    case SolveStatus::kUnbounded:
      return "UNBOUNDED";
    case SolveStatus::kMaxIterations:
      return "MAX_ITERATIONS";
    case SolveStatus::kNumericalFailure:
      return "NUMERICAL_FAILURE";
    case SolveStatus::kConstraintViolated:
      return "CONSTRAINT_VIOLATED";
  }
  return "UNKNOWN";
}

bool SolveSummary::allConstraintsSatisfied() const {
  if (x.size() != num_variables) return false;  // no point, nothing was checked
  for (const ConstraintCheck& check : constraints) {
    if (!check.satisfied) return false;
  }
  return true;
}

bool SolveSummary::allConstraintsStrict() const {
  if (x.size() != num_variables) return false;
  for (const ConstraintCheck& check : constraints) {
    if (!check.strict) return false;
  }
  return true;
}

const ConstraintCheck* SolveSummary::tightestConstraint() const {
  const ConstraintCheck* tightest = nullptr;
  for (const ConstraintCheck& check : constraints) {
    if (std::isnan(check.scaled_excess)) return &check;  // a failed solve's point: worst of all
    if (tightest == nullptr || check.scaled_excess < tightest->scaled_excess) tightest = &check;
  }
  return tightest;
}

namespace {
std::string scientific(double value, int digits) {
  std::ostringstream text;
  text << std::scientific << std::setprecision(digits) << value;
  return text.str();
}
}  // namespace

std::string SolveSummary::BriefReport() const {
  std::ostringstream report;
  report << "CSDP: " << toString(status);
  if (std::isfinite(primal_objective)) {
    report << ", objective " << scientific(primal_objective, 6);
    if (std::isfinite(dual_objective)) {
      report << " (bound " << scientific(dual_objective, 6) << ", gap " << scientific(relative_gap, 1) << ")";
    }
  }
  report << ", " << iterations << " iterations, " << num_variables << " variables";
  if (num_sdp_variables != num_variables) report << " (" << num_sdp_variables << " in the SDP)";
  report << ", " << num_blocks << " blocks (largest " << largest_block << ")";
  if (const ConstraintCheck* tightest = tightestConstraint()) {
    report << ", tightest '" << tightest->label << "' (slack " << scientific(tightest->slack, 1) << ", margin "
           << scientific(tightest->margin, 1) << ")";
  }
  if (!constraints.empty() && !allConstraintsStrict()) report << ", NOT STRICT at x";
  report << ", " << std::setprecision(3) << wall_time_seconds * 1e3 << " ms";
  return report.str();
}

std::string SolveSummary::FullReport() const {
  std::ostringstream report;
  report << BriefReport() << "\n" << message << "\n";
  report.precision(3);
  report << std::scientific;
  for (const ConstraintCheck& check : constraints) {
    report << "  " << (check.satisfied ? "ok  " : "FAIL") << " '" << check.label << "' (" << check.size << " x "
           << check.size << "): slack " << check.slack << (check.strict ? "" : " (not strict)") << ", margin "
           << check.margin << ", scaled excess " << check.scaled_excess << " >= -" << check.tolerance << "\n";
  }
  return report.str();
}

}  // namespace lpvfe::lmi
