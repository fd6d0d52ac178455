#include "lpvfe/lmi/expression.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace lpvfe::lmi {
namespace {

std::string sizeText(Eigen::Index rows, Eigen::Index cols) {
  std::ostringstream text;
  text << rows << " x " << cols;
  return text.str();
}

std::string sizeText(const AffineMatrix& expression) { return sizeText(expression.rows(), expression.cols()); }

// Terms of an already-normalised expression mapped through f (coefficient -> coefficient), dropping
// coefficients that become exactly zero. Order and uniqueness are kept, so no re-sorting is needed.
template <typename Function>
std::vector<AffineMatrix::Term> mapTerms(const std::vector<AffineMatrix::Term>& terms, Function f) {
  std::vector<AffineMatrix::Term> mapped;
  mapped.reserve(terms.size());
  for (const AffineMatrix::Term& term : terms) {
    Eigen::MatrixXd coefficient = f(term.coefficient);
    if (!coefficient.isZero(0.0)) {
      mapped.push_back({term.variable, std::move(coefficient)});
    }
  }
  return mapped;
}

// Merge of two sorted, unique term lists: sum_i x_i (sign_left L_i + sign_right R_i).
std::vector<AffineMatrix::Term> mergeTerms(const std::vector<AffineMatrix::Term>& left,
                                           const std::vector<AffineMatrix::Term>& right, double right_sign) {
  std::vector<AffineMatrix::Term> merged;
  merged.reserve(left.size() + right.size());
  std::size_t i = 0;
  std::size_t j = 0;
  while (i < left.size() || j < right.size()) {
    if (j == right.size() || (i < left.size() && left[i].variable < right[j].variable)) {
      merged.push_back(left[i++]);
    } else if (i == left.size() || right[j].variable < left[i].variable) {
      merged.push_back({right[j].variable, right_sign * right[j].coefficient});
      ++j;
    } else {
      Eigen::MatrixXd sum = left[i].coefficient + right_sign * right[j].coefficient;
      if (!sum.isZero(0.0)) {
        merged.push_back({left[i].variable, std::move(sum)});
      }
      ++i;
      ++j;
    }
  }
  return merged;
}

void requireSquare(const AffineMatrix& operand, const char* operation) {
  if (!operand.isSquare()) {
    throw std::invalid_argument(std::string("lmi::") + operation + " needs a square expression, got " +
                                sizeText(operand) + ".");
  }
}

}  // namespace

AffineMatrix::AffineMatrix(Eigen::MatrixXd constant, std::vector<Term> terms) : constant_(std::move(constant)) {
  if (!constant_.allFinite()) {
    throw std::invalid_argument("lmi::AffineMatrix: the constant part (" + sizeText(constant_.rows(), constant_.cols()) +
                                ") has a NaN or infinite entry.");
  }
  for (const Term& term : terms) {
    if (term.variable < 0) {
      throw std::invalid_argument("lmi::AffineMatrix: variable index " + std::to_string(term.variable) +
                                  " is negative.");
    }
    if (term.coefficient.rows() != constant_.rows() || term.coefficient.cols() != constant_.cols()) {
      throw std::invalid_argument("lmi::AffineMatrix: the coefficient of variable " + std::to_string(term.variable) +
                                  " is " + sizeText(term.coefficient.rows(), term.coefficient.cols()) +
                                  " but the constant part is " + sizeText(constant_.rows(), constant_.cols()) + ".");
    }
    if (!term.coefficient.allFinite()) {
      throw std::invalid_argument("lmi::AffineMatrix: the coefficient of variable " + std::to_string(term.variable) +
                                  " has a NaN or infinite entry.");
    }
  }
  std::stable_sort(terms.begin(), terms.end(),
                   [](const Term& a, const Term& b) { return a.variable < b.variable; });
  // Sum repeated variables, then drop the coefficients that are exactly zero.
  for (Term& term : terms) {
    if (!terms_.empty() && terms_.back().variable == term.variable) {
      terms_.back().coefficient += term.coefficient;
    } else {
      terms_.push_back(std::move(term));
    }
  }
  terms_.erase(std::remove_if(terms_.begin(), terms_.end(), [](const Term& t) { return t.coefficient.isZero(0.0); }),
               terms_.end());
}

AffineMatrix AffineMatrix::zero(Eigen::Index rows, Eigen::Index cols) {
  if (rows < 0 || cols < 0) {
    throw std::invalid_argument("lmi::AffineMatrix::zero: negative size " + sizeText(rows, cols) + ".");
  }
  return AffineMatrix(Eigen::MatrixXd::Zero(rows, cols), {});
}

AffineMatrix AffineMatrix::variable(int variable, Eigen::MatrixXd coefficient) {
  Eigen::MatrixXd constant = Eigen::MatrixXd::Zero(coefficient.rows(), coefficient.cols());
  std::vector<Term> terms;
  terms.push_back({variable, std::move(coefficient)});
  return AffineMatrix(std::move(constant), std::move(terms));
}

Eigen::MatrixXd AffineMatrix::coefficient(int variable) const {
  const auto found = std::lower_bound(terms_.begin(), terms_.end(), variable,
                                      [](const Term& term, int index) { return term.variable < index; });
  if (found != terms_.end() && found->variable == variable) {
    return found->coefficient;
  }
  return Eigen::MatrixXd::Zero(rows(), cols());
}

Eigen::MatrixXd AffineMatrix::value(const Eigen::VectorXd& x) const {
  if (maxVariable() >= x.size()) {
    throw std::invalid_argument("lmi::AffineMatrix::value: the expression uses variable " +
                                std::to_string(maxVariable()) + " but the point has only " +
                                std::to_string(x.size()) + " entries.");
  }
  Eigen::MatrixXd result = constant_;
  for (const Term& term : terms_) {
    result += x(term.variable) * term.coefficient;
  }
  return result;
}

double AffineMatrix::asymmetry() const {
  requireSquare(*this, "AffineMatrix::asymmetry");
  double worst = (constant_ - constant_.transpose()).cwiseAbs().maxCoeff();
  for (const Term& term : terms_) {
    worst = std::max(worst, (term.coefficient - term.coefficient.transpose()).cwiseAbs().maxCoeff());
  }
  return rows() == 0 ? 0.0 : worst;
}

AffineMatrix operator+(const AffineMatrix& left, const AffineMatrix& right) {
  if (left.rows() != right.rows() || left.cols() != right.cols()) {
    throw std::invalid_argument("lmi: cannot add a " + sizeText(left) + " and a " + sizeText(right) +
                                " expression.");
  }
  return AffineMatrix(left.constant() + right.constant(), mergeTerms(left.terms(), right.terms(), 1.0));
}

AffineMatrix operator-(const AffineMatrix& left, const AffineMatrix& right) {
  if (left.rows() != right.rows() || left.cols() != right.cols()) {
    throw std::invalid_argument("lmi: cannot subtract a " + sizeText(right) + " from a " + sizeText(left) +
                                " expression.");
  }
  return AffineMatrix(left.constant() - right.constant(), mergeTerms(left.terms(), right.terms(), -1.0));
}

AffineMatrix operator-(const AffineMatrix& operand) { return -1.0 * operand; }

AffineMatrix operator*(double scale, const AffineMatrix& operand) {
  if (!std::isfinite(scale)) {
    throw std::invalid_argument("lmi: cannot scale an expression by " + std::to_string(scale) + ".");
  }
  return AffineMatrix(scale * operand.constant(),
                      mapTerms(operand.terms(), [scale](const Eigen::MatrixXd& c) { return Eigen::MatrixXd(scale * c); }));
}

AffineMatrix operator*(const AffineMatrix& operand, double scale) { return scale * operand; }

AffineMatrix operator*(const AffineMatrix& left, const AffineMatrix& right) {
  if (!left.isConstant() && !right.isConstant()) {
    throw std::invalid_argument("lmi: the product of a non-constant " + sizeText(left) + " and a non-constant " +
                                sizeText(right) + " expression is not affine in the variables.");
  }
  if (left.cols() == right.rows()) {
    if (left.isConstant()) {
      const Eigen::MatrixXd& factor = left.constant();
      return AffineMatrix(factor * right.constant(),
                          mapTerms(right.terms(), [&factor](const Eigen::MatrixXd& c) { return Eigen::MatrixXd(factor * c); }));
    }
    const Eigen::MatrixXd& factor = right.constant();
    return AffineMatrix(left.constant() * factor,
                        mapTerms(left.terms(), [&factor](const Eigen::MatrixXd& c) { return Eigen::MatrixXd(c * factor); }));
  }
  // MATLAB's rule: a 1 x 1 factor scales the other one.
  if (left.rows() == 1 && left.cols() == 1) {
    if (left.isConstant()) {
      return left.constant()(0, 0) * right;
    }
    const Eigen::MatrixXd& matrix = right.constant();
    return AffineMatrix(left.constant()(0, 0) * matrix,
                        mapTerms(left.terms(), [&matrix](const Eigen::MatrixXd& c) { return Eigen::MatrixXd(c(0, 0) * matrix); }));
  }
  if (right.rows() == 1 && right.cols() == 1) {
    return right * left;  // scaling commutes
  }
  throw std::invalid_argument("lmi: cannot multiply a " + sizeText(left) + " by a " + sizeText(right) +
                              " expression (inner sizes differ and neither factor is 1 x 1).");
}

AffineMatrix transpose(const AffineMatrix& operand) {
  return AffineMatrix(operand.constant().transpose(),
                      mapTerms(operand.terms(), [](const Eigen::MatrixXd& c) { return Eigen::MatrixXd(c.transpose()); }));
}

AffineMatrix He(const AffineMatrix& operand) {
  requireSquare(operand, "He");
  return operand + transpose(operand);
}

AffineMatrix symmetrize(const AffineMatrix& operand) {
  requireSquare(operand, "symmetrize");
  return 0.5 * (operand + transpose(operand));
}

AffineMatrix trace(const AffineMatrix& operand) {
  requireSquare(operand, "trace");
  std::vector<AffineMatrix::Term> terms;
  terms.reserve(operand.terms().size());
  for (const AffineMatrix::Term& term : operand.terms()) {
    terms.push_back({term.variable, Eigen::MatrixXd::Constant(1, 1, term.coefficient.trace())});
  }
  return AffineMatrix(Eigen::MatrixXd::Constant(1, 1, operand.constant().trace()), std::move(terms));
}

AffineMatrix block(const std::vector<std::vector<BlockEntry>>& blocks) {
  if (blocks.empty()) {
    return AffineMatrix();
  }
  const std::size_t block_cols = blocks.front().size();
  for (std::size_t r = 0; r < blocks.size(); ++r) {
    if (blocks[r].size() != block_cols) {
      throw std::invalid_argument("lmi::block: block row " + std::to_string(r) + " has " +
                                  std::to_string(blocks[r].size()) + " blocks but block row 0 has " +
                                  std::to_string(block_cols) + ".");
    }
  }
  // Sizes of every block row and column, from the blocks that are not lmi::Zero.
  std::vector<Eigen::Index> heights(blocks.size(), -1);
  std::vector<Eigen::Index> widths(block_cols, -1);
  for (std::size_t r = 0; r < blocks.size(); ++r) {
    for (std::size_t c = 0; c < block_cols; ++c) {
      const auto& entry = blocks[r][c].expression();
      if (!entry) {
        continue;
      }
      if (heights[r] >= 0 && heights[r] != entry->rows()) {
        throw std::invalid_argument("lmi::block: block (" + std::to_string(r) + ", " + std::to_string(c) + ") has " +
                                    std::to_string(entry->rows()) + " rows but its block row has " +
                                    std::to_string(heights[r]) + ".");
      }
      if (widths[c] >= 0 && widths[c] != entry->cols()) {
        throw std::invalid_argument("lmi::block: block (" + std::to_string(r) + ", " + std::to_string(c) + ") has " +
                                    std::to_string(entry->cols()) + " columns but its block column has " +
                                    std::to_string(widths[c]) + ".");
      }
      heights[r] = entry->rows();
      widths[c] = entry->cols();
    }
  }
  for (std::size_t r = 0; r < heights.size(); ++r) {
    if (heights[r] < 0) {
      throw std::invalid_argument("lmi::block: block row " + std::to_string(r) +
                                  " has only lmi::Zero blocks, so its height is unknown.");
    }
  }
  for (std::size_t c = 0; c < widths.size(); ++c) {
    if (widths[c] < 0) {
      throw std::invalid_argument("lmi::block: block column " + std::to_string(c) +
                                  " has only lmi::Zero blocks, so its width is unknown.");
    }
  }
  std::vector<Eigen::Index> row_offsets(heights.size() + 1, 0);
  std::vector<Eigen::Index> col_offsets(widths.size() + 1, 0);
  for (std::size_t r = 0; r < heights.size(); ++r) row_offsets[r + 1] = row_offsets[r] + heights[r];
  for (std::size_t c = 0; c < widths.size(); ++c) col_offsets[c + 1] = col_offsets[c] + widths[c];
  const Eigen::Index rows = row_offsets.back();
  const Eigen::Index cols = col_offsets.back();

  Eigen::MatrixXd constant = Eigen::MatrixXd::Zero(rows, cols);
  std::vector<AffineMatrix::Term> terms;
  for (std::size_t r = 0; r < blocks.size(); ++r) {
    for (std::size_t c = 0; c < block_cols; ++c) {
      const auto& entry = blocks[r][c].expression();
      if (!entry) {
        continue;
      }
      constant.block(row_offsets[r], col_offsets[c], heights[r], widths[c]) = entry->constant();
      for (const AffineMatrix::Term& term : entry->terms()) {
        Eigen::MatrixXd placed = Eigen::MatrixXd::Zero(rows, cols);
        placed.block(row_offsets[r], col_offsets[c], heights[r], widths[c]) = term.coefficient;
        terms.push_back({term.variable, std::move(placed)});
      }
    }
  }
  return AffineMatrix(std::move(constant), std::move(terms));  // sums the per-block pieces of each variable
}

}  // namespace lpvfe::lmi
