#include "lmi/standard_form.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <iomanip>
#include <ostream>
#include <sstream>

namespace lpvfe::lmi::detail {
namespace {

// The power of two nearest to value (> 0) on a log scale: scaling by it is exact in binary floating point.
double nearestPowerOfTwo(double value) {
  assert(value > 0.0 && std::isfinite(value));
  return std::ldexp(1.0, static_cast<int>(std::lround(std::log2(value))));
}

// Entrywise magnitude max(|M0|, |M_1|, ...) of an expression: what the equilibration balances.
Eigen::MatrixXd magnitude(const AffineMatrix& expression) {
  Eigen::MatrixXd result = expression.constant().cwiseAbs();
  for (const AffineMatrix::Term& term : expression.terms()) {
    result = result.cwiseMax(term.coefficient.cwiseAbs());
  }
  return result;
}

// Upper triangle of a symmetric matrix as a vector whose dot products equal trace inner products
// (off-diagonal entries weighted by sqrt(2)), for the rank test of the constraint matrices.
void appendTraceVector(const Eigen::MatrixXd& matrix, Eigen::Ref<Eigen::VectorXd> out) {
  Eigen::Index position = 0;
  for (Eigen::Index j = 0; j < matrix.cols(); ++j) {
    for (Eigen::Index i = 0; i <= j; ++i) {
      out(position++) = i == j ? matrix(i, j) : std::sqrt(2.0) * matrix(i, j);
    }
  }
}

std::string formatNumber(double value) {
  std::ostringstream text;
  text << std::setprecision(17) << value;
  return text.str();
}

}  // namespace

Eigen::VectorXd StandardForm::problemPoint(const Eigen::VectorXd& y) const {
  assert(y.size() == numSdpVariables());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(num_problem_variables);
  for (int k = 0; k < numSdpVariables(); ++k) {
    x(sdp_to_variable[static_cast<std::size_t>(k)]) = variable_scale(k) * y(k);
  }
  return x;
}

Eigen::VectorXd ruizEquilibration(const Eigen::MatrixXd& S) {
  const Eigen::Index n = S.rows();
  Eigen::VectorXd d = Eigen::VectorXd::Ones(n);
  // Each sweep divides row and column r by sqrt of the current row maximum; it converges linearly (the
  // error in log2 roughly halves per sweep), so 60 sweeps are far more than a well-posed block needs.
  for (int sweep = 0; sweep < 60; ++sweep) {
    Eigen::VectorXd row_max = Eigen::VectorXd::Zero(n);
    for (Eigen::Index r = 0; r < n; ++r) {
      for (Eigen::Index c = 0; c < n; ++c) {
        row_max(r) = std::max(row_max(r), d(r) * S(r, c) * d(c));
      }
    }
    double worst = 0.0;
    for (Eigen::Index r = 0; r < n; ++r) {
      if (row_max(r) > 0.0) {
        d(r) /= std::sqrt(row_max(r));
        worst = std::max(worst, std::abs(std::log2(row_max(r))));
      }
    }
    if (worst < 0.1) {
      break;
    }
  }
  for (Eigen::Index r = 0; r < n; ++r) {
    d(r) = nearestPowerOfTwo(d(r));
  }
  return d;
}

StandardForm buildStandardForm(const Problem& problem, const SolverOptions& options) {
  StandardForm form;
  const int n = problem.numVariables();
  form.num_problem_variables = n;
  form.objective = Eigen::VectorXd::Zero(n);
  for (const AffineMatrix::Term& term : problem.objective().terms()) {
    form.objective(term.variable) = term.coefficient(0, 0);
  }
  form.objective_offset = problem.objective().constant()(0, 0);

  // 1. Congruence scaling of each block, in positive form M(x) >= margin I.
  std::vector<AffineMatrix> positive;
  positive.reserve(problem.constraints().size());
  for (const LmiConstraint& constraint : problem.constraints()) {
    positive.push_back(constraint.positiveForm());
    SdpBlock block;
    block.label = constraint.label;
    block.size = static_cast<int>(positive.back().rows());
    block.margin = constraint.margin.value_or(options.margin);
    block.congruence = options.equilibrate ? ruizEquilibration(magnitude(positive.back()))
                                           : Eigen::VectorXd::Ones(block.size);
    form.blocks.push_back(std::move(block));
  }
  // Scaled coefficients D M_i D of every variable in every block, gathered per variable.
  std::vector<std::vector<std::pair<std::size_t, Eigen::MatrixXd>>> by_variable(static_cast<std::size_t>(n));
  for (std::size_t j = 0; j < positive.size(); ++j) {
    const Eigen::VectorXd& d = form.blocks[j].congruence;
    for (const AffineMatrix::Term& term : positive[j].terms()) {
      by_variable[static_cast<std::size_t>(term.variable)].emplace_back(
          j, d.asDiagonal() * term.coefficient * d.asDiagonal());
    }
  }

  // 2. Variable scaling t_i: largest scaled coefficient ~1. Variables occurring nowhere get t = 1.
  Eigen::VectorXd t = Eigen::VectorXd::Ones(n);
  if (options.equilibrate) {
    for (int i = 0; i < n; ++i) {
      double largest = 0.0;
      for (const auto& [block, coefficient] : by_variable[static_cast<std::size_t>(i)]) {
        largest = std::max(largest, coefficient.cwiseAbs().maxCoeff());
      }
      if (largest > 0.0) {
        t(i) = nearestPowerOfTwo(1.0 / largest);
      }
    }
  }

  // 3. Which variables the constraints restrict: a column-pivoted QR of the matrix whose column i is
  //    t_i (D M_i D) over all blocks, as trace vectors. CSDP needs these columns linearly independent.
  Eigen::Index trace_rows = 0;
  std::vector<Eigen::Index> block_offset;
  for (const SdpBlock& block : form.blocks) {
    block_offset.push_back(trace_rows);
    trace_rows += static_cast<Eigen::Index>(block.size) * (block.size + 1) / 2;
  }
  Eigen::MatrixXd columns = Eigen::MatrixXd::Zero(trace_rows, n);
  for (int i = 0; i < n; ++i) {
    for (const auto& [block, coefficient] : by_variable[static_cast<std::size_t>(i)]) {
      const Eigen::Index length = static_cast<Eigen::Index>(form.blocks[block].size) * (form.blocks[block].size + 1) / 2;
      appendTraceVector(t(i) * coefficient, columns.col(i).segment(block_offset[block], length));
    }
  }
  std::vector<int> independent;
  std::vector<int> dependent;
  if (n > 0 && trace_rows > 0) {
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(columns);
    // Columns have entries of size ~1 after scaling, so a relative threshold separates exact dependence
    // (round-off level) from genuinely small but independent coefficients.
    qr.setThreshold(1e-10);
    const Eigen::Index rank = qr.rank();
    for (Eigen::Index k = 0; k < n; ++k) {
      (k < rank ? independent : dependent).push_back(qr.colsPermutation().indices()(k));
    }
  } else {
    for (int i = 0; i < n; ++i) dependent.push_back(i);
  }
  std::sort(independent.begin(), independent.end());
  std::sort(dependent.begin(), dependent.end());

  // The objective must not see the unrestricted directions: with columns_D = columns_S W, the objective
  // along the free direction (x_S, x_D) = (-W v, v) changes by (c_D - W^T c_S)^T v.
  const Eigen::VectorXd scaled_objective = form.objective.cwiseProduct(t);
  if (!dependent.empty() && scaled_objective.cwiseAbs().maxCoeff() > 0.0) {
    Eigen::MatrixXd columns_S(trace_rows, static_cast<Eigen::Index>(independent.size()));
    Eigen::MatrixXd columns_D(trace_rows, static_cast<Eigen::Index>(dependent.size()));
    Eigen::VectorXd c_S(static_cast<Eigen::Index>(independent.size()));
    Eigen::VectorXd c_D(static_cast<Eigen::Index>(dependent.size()));
    for (std::size_t k = 0; k < independent.size(); ++k) {
      columns_S.col(static_cast<Eigen::Index>(k)) = columns.col(independent[k]);
      c_S(static_cast<Eigen::Index>(k)) = scaled_objective(independent[k]);
    }
    for (std::size_t k = 0; k < dependent.size(); ++k) {
      columns_D.col(static_cast<Eigen::Index>(k)) = columns.col(dependent[k]);
      c_D(static_cast<Eigen::Index>(k)) = scaled_objective(dependent[k]);
    }
    Eigen::VectorXd drift = c_D;
    if (!independent.empty()) {
      const Eigen::MatrixXd W = columns_S.colPivHouseholderQr().solve(columns_D);
      drift -= W.transpose() * c_S;
    }
    const double tolerance = 1e-8 * scaled_objective.cwiseAbs().maxCoeff();
    for (std::size_t k = 0; k < dependent.size(); ++k) {
      if (std::abs(drift(static_cast<Eigen::Index>(k))) > tolerance) {
        form.unbounded_reason = "the objective depends on variable '" + problem.variableName(dependent[k]) +
                                "' in a direction that no constraint restricts";
        break;
      }
    }
  }

  // 4. The SDP: variables, objective (normalised), blocks.
  form.sdp_to_variable = independent;
  const Eigen::Index m = static_cast<Eigen::Index>(independent.size());
  form.variable_scale.resize(m);
  form.a.resize(m);
  for (Eigen::Index k = 0; k < m; ++k) {
    form.variable_scale(k) = t(independent[static_cast<std::size_t>(k)]);
    form.a(k) = scaled_objective(independent[static_cast<std::size_t>(k)]);
  }
  if (options.equilibrate && m > 0 && form.a.cwiseAbs().maxCoeff() > 0.0) {
    form.objective_scale = nearestPowerOfTwo(1.0 / form.a.cwiseAbs().maxCoeff());
    form.a *= form.objective_scale;
  }
  std::vector<int> sdp_index(static_cast<std::size_t>(n), -1);
  for (std::size_t k = 0; k < independent.size(); ++k) {
    sdp_index[static_cast<std::size_t>(independent[k])] = static_cast<int>(k);
  }
  for (std::size_t j = 0; j < form.blocks.size(); ++j) {
    SdpBlock& block = form.blocks[j];
    const Eigen::VectorXd& d = block.congruence;
    const Eigen::MatrixXd scaled_constant = d.asDiagonal() * positive[j].constant() * d.asDiagonal();
    block.scaled_constant = 0.5 * (scaled_constant + scaled_constant.transpose());
    // The margin is absolute, in the caller's units: M(x) >= margin I, i.e. D M(x) D >= margin D^2.
    block.C = -block.scaled_constant;
    block.C.diagonal() += block.margin * d.array().square().matrix();
  }
  // 5. Right-hand-side normalisation: C -> s C with s ~ 1 / max |C|, and y -> s y (so Z -> s Z, x = (t/s) y,
  //    a^T y -> s a^T y). Homogeneous LMIs (M0 = 0, C = margin D^2) otherwise leave CSDP a C of size 1e-6,
  //    and its infeasibility test tr(C X) / ||A(X)|| > 1e8 could not fire.
  if (options.equilibrate && m > 0) {
    double largest = 0.0;
    for (const SdpBlock& block : form.blocks) largest = std::max(largest, block.C.cwiseAbs().maxCoeff());
    if (largest > 0.0) {
      form.rhs_scale = nearestPowerOfTwo(1.0 / largest);
      for (SdpBlock& block : form.blocks) block.C *= form.rhs_scale;
      form.variable_scale /= form.rhs_scale;
      form.objective_scale *= form.rhs_scale;
    }
  }
  double c_norm_squared = 0.0;
  for (const SdpBlock& block : form.blocks) c_norm_squared += block.C.squaredNorm();
  form.dual_residual_scale = (1.0 + std::sqrt(c_norm_squared)) / form.rhs_scale;
  for (int i = 0; i < n; ++i) {
    const int k = sdp_index[static_cast<std::size_t>(i)];
    if (k < 0) {
      continue;
    }
    for (auto& [block, coefficient] : by_variable[static_cast<std::size_t>(i)]) {
      Eigen::MatrixXd A = t(i) * coefficient;
      form.blocks[block].A.emplace_back(k, 0.5 * (A + A.transpose()));
    }
  }
  return form;
}

void writeSdpa(const Problem& problem, const StandardForm& form, SdpaForm which, std::ostream& out) {
  const bool original = which == SdpaForm::kOriginal;
  out << "\"lpvfe lmi problem in SDPA sparse format ("
      << (original ? "original variables and units" : "as solved: equilibrated, unrestricted variables removed")
      << ")\n";
  out << "\"SDPA: min c^T x s.t. sum_i x_i F_i - F_0 >= 0 (CSDP: its dual, with A_i = F_i, C = F_0)\n";
  const int m = original ? form.num_problem_variables : form.numSdpVariables();
  for (int k = 0; k < m; ++k) {
    const int variable = original ? k : form.sdp_to_variable[static_cast<std::size_t>(k)];
    out << "\"x" << (k + 1) << " = " << problem.variableName(variable);
    if (!original) {
      out << " / " << formatNumber(form.variable_scale(k));
    }
    out << "\n";
  }
  for (std::size_t j = 0; j < form.blocks.size(); ++j) {
    out << "\"block " << (j + 1) << ": '" << form.blocks[j].label << "' (" << form.blocks[j].size << " x "
        << form.blocks[j].size << ", margin " << formatNumber(form.blocks[j].margin) << ")\n";
  }
  if (original) {
    out << "\"caller's objective = c^T x + " << formatNumber(form.objective_offset) << "\n";
  } else {
    out << "\"caller's objective = (c^T x) / " << formatNumber(form.objective_scale) << " + "
        << formatNumber(form.objective_offset) << "\n";
  }

  out << m << "\n" << form.blocks.size() << "\n";
  for (std::size_t j = 0; j < form.blocks.size(); ++j) {
    out << form.blocks[j].size << (j + 1 < form.blocks.size() ? " " : "\n");
  }
  if (original) {
    for (int k = 0; k < m; ++k) out << formatNumber(form.objective(k)) << (k + 1 < m ? " " : "");
  } else {
    for (int k = 0; k < m; ++k) out << formatNumber(form.a(k)) << (k + 1 < m ? " " : "");
  }
  out << "\n";

  const auto writeMatrix = [&out](int matrix, std::size_t block, const Eigen::MatrixXd& value) {
    for (Eigen::Index c = 0; c < value.cols(); ++c) {
      for (Eigen::Index r = 0; r <= c; ++r) {
        if (value(r, c) != 0.0) {
          out << matrix << " " << (block + 1) << " " << (r + 1) << " " << (c + 1) << " " << formatNumber(value(r, c))
              << "\n";
        }
      }
    }
  };
  std::vector<AffineMatrix> positive;
  if (original) {
    for (const LmiConstraint& constraint : problem.constraints()) positive.push_back(constraint.positiveForm());
  }
  for (std::size_t j = 0; j < form.blocks.size(); ++j) {
    const SdpBlock& block = form.blocks[j];
    if (original) {
      // M(x) >= margin I, i.e. sum x_i M_i - (margin I - M0) >= 0.
      Eigen::MatrixXd F0 = -positive[j].constant();
      F0.diagonal().array() += block.margin;
      writeMatrix(0, j, 0.5 * (F0 + F0.transpose()));
    } else {
      writeMatrix(0, j, block.C);
    }
  }
  for (int k = 0; k < m; ++k) {
    for (std::size_t j = 0; j < form.blocks.size(); ++j) {
      if (original) {
        const Eigen::MatrixXd Fi = positive[j].coefficient(k);
        writeMatrix(k + 1, j, 0.5 * (Fi + Fi.transpose()));
      } else {
        for (const auto& [variable, A] : form.blocks[j].A) {
          if (variable == k) writeMatrix(k + 1, j, A);
        }
      }
    }
  }
}

}  // namespace lpvfe::lmi::detail
