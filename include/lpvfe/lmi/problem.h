#pragma once
// An LMI problem: matrix decision variables, linear matrix inequalities, a linear objective, and its
// solution by the semidefinite programming solver CSDP.
//
//     minimize    c^T x + c0                          (minimize(); 0 for a feasibility problem)
//     subject to  F_j(x) <  0   or   F_j(x) > 0        (addNegativeDefinite / addPositiveDefinite)
//
// with every F_j an AffineMatrix (expression.h) that must be symmetric. Variables come from symmetric(),
// full() and scalar(); each is a matrix of scalar decision variables (a symmetric n x n variable has
// n(n+1)/2 of them) and is itself an AffineMatrix, so it goes straight into expressions:
//
//     lmi::Problem problem;
//     auto P = problem.symmetric(n, "P");
//     problem.addPositiveDefinite(P, "P > 0");
//     problem.addNegativeDefinite(A.transpose() * P + P * A, "Lyapunov");
//     lmi::SolveSummary summary = problem.solve();
//     if (summary.ok()) Eigen::MatrixXd P_value = problem.value(P, summary);
//
// Strictness. An interior-point solver cannot impose F < 0 exactly, so "F < 0" is solved as
//     F(x) <= -margin I        (and "F > 0" as F(x) >= margin I),
// an ABSOLUTE margin in the caller's units. Each constraint may carry its own margin; otherwise
// SolverOptions::margin applies. margin = 0 asks for the non-strict LMI. The scaling below never changes
// this problem, only how CSDP sees it (D F D <= -margin D^2 is the same set of x).
//   Why not a margin relative to the equilibrated block (margin I on D F D, i.e. margin D^-2 on F)? It
//   was tried: on the SI-unit quarter-car bounded real lemma the large rows of A'P + PA got absolute
//   margins of ~1e-4, and the minimal gamma came out 377 instead of ||G||_inf = 12.04. Even the absolute
//   default margin 1e-6 gives 60.8 there: in SI units the worst-case state is ~1e4 times the input, and
//   the optimum moves by ~margin |x|^2/|w|^2 (docs/paper-notes.md 4.2). Callers must scale states and outputs to
//   comparable sizes before synthesis; then margin 1e-6 moves such optima by ~1e-6 relative.
//
// Scaling, done inside solve() (SI-unit LMIs are badly scaled; docs/paper-notes.md 4.2):
//   1. Each constraint, written in positive form M(x) = M0 + sum x_i M_i >= margin I (M = -F for F < 0),
//      is replaced by the congruence D M D, D = diag(d) > 0. Congruence keeps the inertia of every matrix,
//      so D M(x) D > 0 exactly when M(x) > 0: feasibility of the strict LMI is unchanged. d is found by
//      symmetric Ruiz equilibration of the entrywise magnitude S = max(|M0|, |M_1|, ..., |M_n|):
//      d_r <- d_r / sqrt(max_c d_r S_rc d_c), repeated until every row of D S D has its largest entry
//      near 1, then rounded to powers of two (so the scaling itself adds no rounding error).
//   2. Each variable is rescaled, x_i = t_i y_i, so its largest coefficient over all scaled blocks is ~1.
//   3. The objective is divided by its largest scaled coefficient (a power of two).
//   4. The SDP's right-hand side C (below) is divided by its largest entry s^-1, and y multiplied by s:
//      homogeneous LMIs (Lyapunov, M0 = 0) otherwise hand CSDP a C = margin D^2 of size 1e-6, too small
//      for its infeasibility test to fire.
//   Results (x, objectives) are mapped back; the checks in SolveSummary use the caller's expressions.
//   With equilibrate = false the data go to CSDP as given: the optimum is the same, only the accuracy
//   and the iteration count differ.
//
// Variables that no constraint restricts (they occur in no constraint, or only in combinations that other
// variables already span, e.g. the skew part of a full X used only through He(X)) are removed before
// CSDP sees the problem, because CSDP needs linearly independent constraint matrices; they are set to 0
// (for a dependent one: its effect is carried by the independent ones). If the objective depends on such
// a direction the problem is reported kUnbounded without calling CSDP.
//
// CSDP mapping. CSDP solves max tr(C X) s.t. tr(A_i X) = a_i, X >= 0, and its dual
// min a^T y s.t. Z = sum_i y_i A_i - C >= 0. The decision variables are y; Z is block diagonal with one
// block per constraint: A_i = t_i D M_i D, C = s (-D M0 D + margin D^2), a_i = sigma t_i c_i,
// x_i = (t_i / s) y_i.
// CSDP's objective perturbation (perturbobj) is off: it shifts C by ~1e-6 ||C||, the size of the margin,
// and left the returned points short of it. CSDP is not thread-safe: solve() serialises all solves in the process with one mutex. It never prints
// unless SolverOptions::verbose (then CSDP writes its iteration log to stdout) and never reads the
// param.csdp file that CSDP's easy_sdp() would pick up from the working directory. The iteration count is
// taken through CSDP's user_exit() hook, which this library defines (so no other user_exit() may be
// linked into the same program).
//
// Errors: caller mistakes (bad sizes, non-symmetric constraint, negative margin, a variable of another
// problem) throw std::invalid_argument with a sentence naming the label or value; solve() itself does not
// throw for infeasible or failed problems, it reports them in the summary.
#include <Eigen/Dense>

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "lpvfe/lmi/expression.h"
#include "lpvfe/lmi/solve_summary.h"

namespace lpvfe::lmi {

struct SolverOptions {
  // Default strictness margin (see "Strictness" above), for constraints added without their own.
  double margin = 1e-6;
  // CSDP iteration limit (CSDP's maxiter).
  int max_iterations = 200;
  // CSDP's relative primal infeasibility, dual infeasibility and duality-gap tolerances (axtol, atytol,
  // objtol; CSDP's default is 1e-8). Tighter values give more digits of the optimum.
  double tolerance = 1e-8;
  // The certificate check (solve_summary.h) accepts lambda_min(D (M(x) - margin I) D) down to
  // -factor * tolerance * (1 + ||C||_F) / s: factor 1 is exactly what CSDP's convergence test guarantees;
  // the default 10 leaves room for CSDP's reduced-accuracy result (its code 3).
  double certificate_tolerance_factor = 10.0;
  // Equilibration and variable/objective scaling (see "Scaling" above); false solves the data as given.
  bool equilibrate = true;
  // Let CSDP print its iteration log on stdout (printlevel 1). Off by default: the CLI's --json mode
  // needs a clean stdout.
  bool verbose = false;
};

// A matrix of decision variables; an AffineMatrix with one variable per free entry.
class MatrixVariable : public AffineMatrix {
 public:
  const std::string& name() const { return name_; }
  bool isSymmetric() const { return symmetric_; }
  // Index of its first scalar variable; the rest follow contiguously (column-major over the free entries:
  // the upper triangle of a symmetric variable, all entries of a full one).
  int firstVariable() const { return first_variable_; }
  int numVariables() const { return num_variables_; }

 private:
  friend class Problem;
  MatrixVariable(AffineMatrix expression, std::string name, bool symmetric, int first_variable, int count)
      : AffineMatrix(std::move(expression)),
        name_(std::move(name)),
        symmetric_(symmetric),
        first_variable_(first_variable),
        num_variables_(count) {}

  std::string name_;
  bool symmetric_ = false;
  int first_variable_ = 0;
  int num_variables_ = 0;
};

// A single scalar decision variable (a 1 x 1 MatrixVariable; `g * I` scales I, see expression.h).
class ScalarVariable : public MatrixVariable {
 public:
  int index() const { return firstVariable(); }

 private:
  friend class Problem;
  explicit ScalarVariable(MatrixVariable variable) : MatrixVariable(std::move(variable)) {}
};

enum class Definiteness {
  kNegative,  // F(x) < 0
  kPositive,  // F(x) > 0
};

// One LMI as added (the expression is stored exactly symmetrised: (F + F^T)/2).
struct LmiConstraint {
  std::string label;
  Definiteness definiteness = Definiteness::kNegative;
  AffineMatrix expression;       // F
  std::optional<double> margin;  // its own margin, or SolverOptions::margin
  // M = -F for kNegative, F for kPositive: the constraint reads M(x) > 0.
  AffineMatrix positiveForm() const;
};

// What exportSdpa() writes.
enum class SdpaForm {
  kAsSolved,  // exactly the SDP handed to CSDP: scaled, unrestricted variables removed
  kOriginal,  // the caller's variables and units, margins folded into F_0 (same feasible set as solved).
              // A generic solver may reject it if a variable occurs in no constraint.
};

class Problem {
 public:
  Problem() = default;

  // A symmetric n x n matrix variable (n(n+1)/2 scalars), n >= 1.
  MatrixVariable symmetric(int n, std::string name);
  // A rows x cols matrix variable (rows * cols scalars), rows, cols >= 1.
  MatrixVariable full(int rows, int cols, std::string name);
  // One scalar variable.
  ScalarVariable scalar(std::string name);

  // F(x) < 0 (negative definite) / F(x) > 0. F must be square, non-empty, symmetric to round-off
  // (|F - F^T| <= 1e-10 times its largest entry, checked per coefficient; the symmetric part is kept) and
  // use only this problem's variables; margin, if given, must be finite and >= 0. Throws
  // std::invalid_argument naming the label otherwise.
  void addNegativeDefinite(const AffineMatrix& F, std::string label, std::optional<double> margin = std::nullopt);
  void addPositiveDefinite(const AffineMatrix& F, std::string label, std::optional<double> margin = std::nullopt);

  // Minimise a 1 x 1 expression (replaces any earlier objective). Without a call: a feasibility problem.
  void minimize(const AffineMatrix& objective);

  // Solves with CSDP (see the header comment). Does not throw for infeasible, unbounded or failed solves;
  // throws std::invalid_argument for bad options (margin < 0, max_iterations < 1, tolerance <= 0).
  SolveSummary solve(const SolverOptions& options = {}) const;

  // An expression (typically a variable) at the summary's point. Throws std::invalid_argument if the
  // summary has no point for this problem (x.size() != numVariables()).
  Eigen::MatrixXd value(const AffineMatrix& expression, const SolveSummary& summary) const;
  // A scalar variable's (or 1 x 1 expression's) value.
  double scalarValue(const AffineMatrix& expression, const SolveSummary& summary) const;

  // Writes the SDP in SDPA sparse format (.dat-s, readable by csdp, SDPA, SDPT3 and others): comment lines
  // starting with '"' (variables, constraint labels, how the file's objective maps to the caller's), then
  // m, the number of blocks, the block sizes, the objective vector and the entries "mat block i j value"
  // (mat 0 = C, i = A_i; upper triangle). SDPA's "min c^T x s.t. sum x_i F_i - F_0 >= 0" is CSDP's dual
  // with F_i = A_i, F_0 = C. Uses SolverOptions{} for margins and scaling unless options are given.
  // Throws std::runtime_error if the file cannot be written.
  void exportSdpa(const std::string& path, SdpaForm form = SdpaForm::kAsSolved,
                  const SolverOptions& options = {}) const;

  int numVariables() const { return static_cast<int>(variable_names_.size()); }
  // "P(0,1)", "g", ...: the name of one scalar variable.
  const std::string& variableName(int index) const;
  const std::vector<LmiConstraint>& constraints() const { return constraints_; }
  // The objective (1 x 1; the zero expression for a feasibility problem).
  const AffineMatrix& objective() const { return objective_; }

 private:
  void addConstraint(const AffineMatrix& F, std::string label, std::optional<double> margin,
                     Definiteness definiteness);

  std::vector<std::string> variable_names_;
  std::vector<LmiConstraint> constraints_;
  AffineMatrix objective_ = AffineMatrix::zero(1, 1);
};

}  // namespace lpvfe::lmi
