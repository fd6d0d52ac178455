#include "lpvfe/lmi/problem.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "lmi/csdp_backend.h"
#include "lmi/standard_form.h"

namespace lpvfe::lmi {
namespace {

std::string formatValue(double value) {
  std::ostringstream text;
  text.precision(3);
  text << std::scientific << value;
  return text.str();
}

void requireValidSize(int size, const char* what, const std::string& name) {
  if (size < 1) {
    throw std::invalid_argument(std::string("lmi::Problem: variable '") + name + "' needs " + what + " >= 1, got " +
                                std::to_string(size) + ".");
  }
}

// lambda_min of a symmetric matrix (NaN if it has non-finite entries: a failed solve's point).
double minEigenvalue(const Eigen::MatrixXd& symmetric) {
  if (!symmetric.allFinite()) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(symmetric, Eigen::EigenvaluesOnly).eigenvalues()(0);
}

// The certificate check of one constraint at x, from the caller's expression (not from CSDP's data).
ConstraintCheck checkConstraint(const LmiConstraint& constraint, const detail::SdpBlock& block,
                                const detail::StandardForm& form, const Eigen::VectorXd& x,
                                const SolverOptions& options) {
  ConstraintCheck check;
  check.label = constraint.label;
  check.size = block.size;
  check.margin = block.margin;
  Eigen::MatrixXd M = constraint.expression.value(x);
  if (constraint.definiteness == Definiteness::kNegative) {
    M = -M;
  }
  M = 0.5 * (M + M.transpose());
  const Eigen::VectorXd& d = block.congruence;
  Eigen::MatrixXd excess = d.asDiagonal() * M * d.asDiagonal();  // D (M - margin I) D
  excess.diagonal() -= block.margin * d.array().square().matrix();
  check.slack = minEigenvalue(M);
  check.scaled_excess = minEigenvalue(excess);
  check.tolerance = options.certificate_tolerance_factor * options.tolerance * form.dual_residual_scale;
  check.satisfied = std::isfinite(check.scaled_excess) && check.scaled_excess >= -check.tolerance;
  check.strict = std::isfinite(check.slack) && check.slack > 0.0;
  return check;
}

const ConstraintCheck* firstViolated(const std::vector<ConstraintCheck>& checks) {
  for (const ConstraintCheck& check : checks) {
    if (!check.satisfied) return &check;
  }
  return nullptr;
}

std::string violationText(const ConstraintCheck& check) {
  return "constraint '" + check.label + "' fails at the returned point (lambda_min = " + formatValue(check.slack) +
         " against margin " + formatValue(check.margin) + "; scaled excess " + formatValue(check.scaled_excess) +
         " < -" + formatValue(check.tolerance) + ")";
}

// max(||A(X)||_2, max_j -lambda_min(X_j)) / tr(C X): how far CSDP's X is from a Farkas certificate that the
// scaled LMIs have no solution (for any y, 0 <= tr(Z X) = y^T A(X) - tr(C X) would be violated).
double infeasibilityResidual(const detail::StandardForm& form, const detail::CsdpOutcome& outcome) {
  double trace_CX = 0.0;
  double worst_negative = 0.0;
  Eigen::VectorXd AX = Eigen::VectorXd::Zero(form.numSdpVariables());
  for (std::size_t j = 0; j < form.blocks.size(); ++j) {
    const Eigen::MatrixXd& X = outcome.X[j];
    trace_CX += (form.blocks[j].C.cwiseProduct(X)).sum();
    worst_negative = std::max(worst_negative, -minEigenvalue(0.5 * (X + X.transpose())));
    for (const auto& [variable, A] : form.blocks[j].A) {
      AX(variable) += A.cwiseProduct(X).sum();
    }
  }
  if (!(trace_CX > 0.0)) return std::numeric_limits<double>::infinity();
  return std::max(AX.norm(), worst_negative) / trace_CX;
}

// max_j -lambda_min(sum_k y_k A_kj) / -a^T y: how far CSDP's y is from a ray along which the objective
// decreases while every constraint stays satisfied.
double unboundednessResidual(const detail::StandardForm& form, const detail::CsdpOutcome& outcome) {
  const double descent = form.a.dot(outcome.y);
  double worst_negative = 0.0;
  for (const detail::SdpBlock& block : form.blocks) {
    Eigen::MatrixXd S = Eigen::MatrixXd::Zero(block.size, block.size);
    for (const auto& [variable, A] : block.A) S += outcome.y(variable) * A;
    worst_negative = std::max(worst_negative, -minEigenvalue(0.5 * (S + S.transpose())));
  }
  if (!(descent < 0.0)) return std::numeric_limits<double>::infinity();
  return worst_negative / -descent;
}

std::string csdpFailureText(int code) {
  switch (code) {
    case 5:
      return "stuck at the edge of primal feasibility (code 5), which often means the objective is unbounded "
             "or the optimum is not attained";
    case 6:
      return "stuck at the edge of dual feasibility (code 6), which usually means the LMIs are only marginally "
             "feasible: try a smaller margin or check the problem";
    case 7:
      return "lack of progress (code 7)";
    case 8:
      return "a singular X, Z or Schur complement matrix (code 8), often from badly scaled or redundant data";
    case 9:
    case 12:
      return "NaN or infinite values (code " + std::to_string(code) + ")";
    case 10:
      return "a stop request (code 10)";
    default:
      return "return code " + std::to_string(code);
  }
}

}  // namespace

AffineMatrix LmiConstraint::positiveForm() const {
  return definiteness == Definiteness::kNegative ? -expression : expression;
}

MatrixVariable Problem::symmetric(int n, std::string name) {
  requireValidSize(n, "n", name);
  const int first = numVariables();
  std::vector<AffineMatrix::Term> terms;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i <= j; ++i) {
      Eigen::MatrixXd coefficient = Eigen::MatrixXd::Zero(n, n);
      coefficient(i, j) = 1.0;
      coefficient(j, i) = 1.0;
      terms.push_back({numVariables(), std::move(coefficient)});
      variable_names_.push_back(name + "(" + std::to_string(i) + "," + std::to_string(j) + ")");
    }
  }
  AffineMatrix expression(Eigen::MatrixXd::Zero(n, n), std::move(terms));
  return MatrixVariable(std::move(expression), std::move(name), true, first, numVariables() - first);
}

MatrixVariable Problem::full(int rows, int cols, std::string name) {
  requireValidSize(rows, "rows", name);
  requireValidSize(cols, "cols", name);
  const int first = numVariables();
  std::vector<AffineMatrix::Term> terms;
  for (int j = 0; j < cols; ++j) {
    for (int i = 0; i < rows; ++i) {
      Eigen::MatrixXd coefficient = Eigen::MatrixXd::Zero(rows, cols);
      coefficient(i, j) = 1.0;
      terms.push_back({numVariables(), std::move(coefficient)});
      variable_names_.push_back(name + "(" + std::to_string(i) + "," + std::to_string(j) + ")");
    }
  }
  AffineMatrix expression(Eigen::MatrixXd::Zero(rows, cols), std::move(terms));
  return MatrixVariable(std::move(expression), std::move(name), false, first, numVariables() - first);
}

ScalarVariable Problem::scalar(std::string name) {
  const int index = numVariables();
  variable_names_.push_back(name);
  AffineMatrix expression = AffineMatrix::variable(index, Eigen::MatrixXd::Ones(1, 1));
  return ScalarVariable(MatrixVariable(std::move(expression), std::move(name), true, index, 1));
}

const std::string& Problem::variableName(int index) const {
  if (index < 0 || index >= numVariables()) {
    throw std::invalid_argument("lmi::Problem::variableName: index " + std::to_string(index) +
                                " is outside 0.." + std::to_string(numVariables() - 1) + ".");
  }
  return variable_names_[static_cast<std::size_t>(index)];
}

void Problem::addNegativeDefinite(const AffineMatrix& F, std::string label, std::optional<double> margin) {
  addConstraint(F, std::move(label), margin, Definiteness::kNegative);
}

void Problem::addPositiveDefinite(const AffineMatrix& F, std::string label, std::optional<double> margin) {
  addConstraint(F, std::move(label), margin, Definiteness::kPositive);
}

void Problem::addConstraint(const AffineMatrix& F, std::string label, std::optional<double> margin,
                            Definiteness definiteness) {
  const std::string where = "lmi::Problem: constraint '" + label + "'";
  if (F.rows() == 0 || !F.isSquare()) {
    throw std::invalid_argument(where + " must be a non-empty square matrix, got " + std::to_string(F.rows()) +
                                " x " + std::to_string(F.cols()) + ".");
  }
  if (F.maxVariable() >= numVariables()) {
    throw std::invalid_argument(where + " uses variable index " + std::to_string(F.maxVariable()) +
                                " but this problem has only " + std::to_string(numVariables()) +
                                " variables (was it built with another Problem's variables?).");
  }
  if (margin && (!std::isfinite(*margin) || *margin < 0.0)) {
    throw std::invalid_argument(where + " has margin " + std::to_string(*margin) + "; it must be finite and >= 0.");
  }
  // Symmetry, per coefficient and relative to its own size: a misplaced transpose shows up as an O(1)
  // asymmetry, round-off from the products that built F as ~1e-16.
  const auto checkSymmetric = [&](const Eigen::MatrixXd& coefficient, const std::string& of) {
    const double size = coefficient.cwiseAbs().maxCoeff();
    const double asymmetry = (coefficient - coefficient.transpose()).cwiseAbs().maxCoeff();
    if (asymmetry > 1e-10 * size) {
      Eigen::Index row = 0;
      Eigen::Index col = 0;
      (coefficient - coefficient.transpose()).cwiseAbs().maxCoeff(&row, &col);
      throw std::invalid_argument(where + " is not symmetric: " + of + " differs from its transpose by " +
                                  formatValue(asymmetry) + " at entry (" + std::to_string(row) + ", " +
                                  std::to_string(col) + ") (largest entry " + formatValue(size) + ").");
    }
  };
  checkSymmetric(F.constant(), "the constant part");
  for (const AffineMatrix::Term& term : F.terms()) {
    checkSymmetric(term.coefficient, "the coefficient of " + variableName(term.variable));
  }
  constraints_.push_back(LmiConstraint{std::move(label), definiteness, symmetrize(F), margin});
}

void Problem::minimize(const AffineMatrix& objective) {
  if (objective.rows() != 1 || objective.cols() != 1) {
    throw std::invalid_argument("lmi::Problem::minimize: the objective must be 1 x 1 (use trace()), got " +
                                std::to_string(objective.rows()) + " x " + std::to_string(objective.cols()) + ".");
  }
  if (objective.maxVariable() >= numVariables()) {
    throw std::invalid_argument("lmi::Problem::minimize: the objective uses variable index " +
                                std::to_string(objective.maxVariable()) + " but this problem has only " +
                                std::to_string(numVariables()) + " variables.");
  }
  objective_ = objective;
}

Eigen::MatrixXd Problem::value(const AffineMatrix& expression, const SolveSummary& summary) const {
  if (summary.x.size() != numVariables()) {
    throw std::invalid_argument("lmi::Problem::value: the summary's point has " + std::to_string(summary.x.size()) +
                                " entries but this problem has " + std::to_string(numVariables()) +
                                " variables (no point was returned, or it belongs to another problem).");
  }
  return expression.value(summary.x);
}

double Problem::scalarValue(const AffineMatrix& expression, const SolveSummary& summary) const {
  if (expression.rows() != 1 || expression.cols() != 1) {
    throw std::invalid_argument("lmi::Problem::scalarValue: the expression is " + std::to_string(expression.rows()) +
                                " x " + std::to_string(expression.cols()) + ", not 1 x 1.");
  }
  return value(expression, summary)(0, 0);
}

SolveSummary Problem::solve(const SolverOptions& options) const {
  if (!std::isfinite(options.margin) || options.margin < 0.0) {
    throw std::invalid_argument("lmi::SolverOptions: margin " + std::to_string(options.margin) +
                                " must be finite and >= 0.");
  }
  if (options.max_iterations < 1) {
    throw std::invalid_argument("lmi::SolverOptions: max_iterations " + std::to_string(options.max_iterations) +
                                " must be >= 1.");
  }
  if (!(options.tolerance > 0.0) || !(options.certificate_tolerance_factor >= 0.0)) {
    throw std::invalid_argument("lmi::SolverOptions: tolerance " + std::to_string(options.tolerance) +
                                " must be > 0 and certificate_tolerance_factor " +
                                std::to_string(options.certificate_tolerance_factor) + " >= 0.");
  }
  const auto start = std::chrono::steady_clock::now();
  SolveSummary summary;
  summary.num_variables = numVariables();
  summary.num_blocks = static_cast<int>(constraints_.size());
  for (const LmiConstraint& constraint : constraints_) {
    summary.largest_block = std::max(summary.largest_block, static_cast<int>(constraint.expression.rows()));
  }
  const auto finish = [&summary, start]() {
    summary.wall_time_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return summary;
  };

  const detail::StandardForm form = detail::buildStandardForm(*this, options);
  summary.num_sdp_variables = form.numSdpVariables();
  if (form.unbounded_reason) {
    summary.status = SolveStatus::kUnbounded;
    summary.message = "The objective is unbounded below wherever the constraints are feasible: " +
                      *form.unbounded_reason + ". CSDP was not called.";
    return finish();
  }
  const auto checkAll = [&](const Eigen::VectorXd& x) {
    summary.constraints.clear();
    for (std::size_t j = 0; j < constraints_.size(); ++j) {
      summary.constraints.push_back(checkConstraint(constraints_[j], form.blocks[j], form, x, options));
    }
  };

  if (form.numSdpVariables() == 0) {
    // No constraint depends on the variables (or there are none): the point 0 settles the question.
    summary.x = Eigen::VectorXd::Zero(numVariables());
    checkAll(summary.x);
    summary.primal_objective = form.objective_offset;
    summary.dual_objective = form.objective_offset;
    summary.relative_gap = 0.0;
    if (const ConstraintCheck* violated = firstViolated(summary.constraints)) {
      summary.status = SolveStatus::kInfeasible;
      summary.message = "No constraint depends on a decision variable and " + violationText(*violated) +
                        ". CSDP was not called.";
      summary.primal_objective = summary.dual_objective = summary.relative_gap =
          std::numeric_limits<double>::quiet_NaN();
    } else {
      summary.status = SolveStatus::kOptimal;
      summary.message = "No constraint depends on a decision variable; every constraint holds (checked at x = 0). "
                        "CSDP was not called.";
    }
    return finish();
  }

  const detail::CsdpOutcome outcome = detail::runCsdp(form, options);
  summary.csdp_return_code = outcome.return_code;
  summary.iterations = outcome.iterations;
  summary.x = form.problemPoint(outcome.y);
  checkAll(summary.x);
  summary.primal_objective = form.objective.dot(summary.x) + form.objective_offset;
  summary.dual_objective = outcome.primal_objective / form.objective_scale + form.objective_offset;
  summary.relative_gap = (outcome.dual_objective - outcome.primal_objective) /
                         (1.0 + std::abs(outcome.dual_objective) + std::abs(outcome.primal_objective));
  const ConstraintCheck* violated = firstViolated(summary.constraints);
  const std::string violation_note =
      violated ? "; " + violationText(*violated) : "; every constraint holds at the returned point";

  switch (outcome.return_code) {
    case 0:
    case 3:
      if (violated) {
        summary.status = SolveStatus::kConstraintViolated;
        summary.message = "CSDP reported convergence (code " + std::to_string(outcome.return_code) + ") but " +
                          violationText(*violated) + ".";
      } else {
        summary.status = outcome.return_code == 0 ? SolveStatus::kOptimal : SolveStatus::kNearOptimal;
        summary.message = outcome.return_code == 0
                              ? "CSDP converged (code 0); every constraint holds at the returned point."
                              : "CSDP converged to slightly reduced accuracy (code 3); every constraint holds at "
                                "the returned point.";
      }
      break;
    case 1:
      summary.status = SolveStatus::kUnbounded;
      summary.certificate_residual = unboundednessResidual(form, outcome);
      summary.message = "The objective is unbounded below: CSDP proved its primal SDP infeasible (code 1), i.e. found "
                        "a direction that keeps every LMI satisfied and decreases the objective (certificate residual " +
                        formatValue(summary.certificate_residual) + ").";
      break;
    case 2:
      summary.status = SolveStatus::kInfeasible;
      summary.certificate_residual = infeasibilityResidual(form, outcome);
      summary.message = "The LMIs are infeasible with the requested margins: CSDP proved its dual SDP infeasible "
                        "(code 2) with a certificate X >= 0, tr(C X) = 1, A(X) = 0 (residual " +
                        formatValue(summary.certificate_residual) + ").";
      break;
    case 4:
      summary.status = SolveStatus::kMaxIterations;
      summary.message = "CSDP stopped at max_iterations = " + std::to_string(options.max_iterations) +
                        " (code 4) with relative gap " + formatValue(summary.relative_gap) + violation_note + ".";
      break;
    default:
      summary.status = SolveStatus::kNumericalFailure;
      summary.message = "CSDP failed: " + csdpFailureText(outcome.return_code) + violation_note + ".";
      break;
  }
  if (summary.status == SolveStatus::kInfeasible || summary.status == SolveStatus::kUnbounded) {
    summary.primal_objective = summary.dual_objective = summary.relative_gap =
        std::numeric_limits<double>::quiet_NaN();
    if (!(summary.certificate_residual <= 1e-6)) {
      summary.message += " The certificate is weak; treat the verdict with caution.";
    }
  }
  return finish();
}

void Problem::exportSdpa(const std::string& path, SdpaForm form, const SolverOptions& options) const {
  const detail::StandardForm standard = detail::buildStandardForm(*this, options);
  std::ofstream file(path);
  if (!file) {
    throw std::runtime_error("lmi::Problem::exportSdpa: cannot open '" + path + "' for writing.");
  }
  detail::writeSdpa(*this, standard, form, file);
  file.flush();
  if (!file) {
    throw std::runtime_error("lmi::Problem::exportSdpa: writing '" + path + "' failed.");
  }
}

}  // namespace lpvfe::lmi
