#pragma once
// Affine matrix expressions in scalar decision variables: the language LMIs are written in.
//
// A problem has n scalar decision variables x_0 .. x_{n-1} (lmi::Problem hands them out, grouped into
// matrix variables). An AffineMatrix is a rows x cols matrix that depends affinely on them:
//
//     F(x) = F0 + sum_i x_i F_i
//
// stored as the constant F0 and a sparse list of (variable index i, coefficient F_i), sorted by i, with
// only the variables that actually occur (exactly-zero coefficients are dropped). Everything the LMIs of
// the observer synthesis need is closed over this form:
//   F + G, F - G, -F                same size required
//   s * F, F * s                    s a double
//   K * F, F * K, F * G             ordinary matrix products; at least one factor must be constant
//                                   (a product of two non-constant expressions is not affine: throws)
//   transpose(F), He(F) = F + F^T, symmetrize(F) = (F + F^T)/2, trace(F) (a 1 x 1 expression)
//   block({{F11, F12}, {F21, F22}}) a block matrix of expressions, constant matrices or lmi::Zero
//   value(x)                        evaluates F at a point
// Products follow MATLAB's rule for 1 x 1 factors: a 1 x 1 expression times an m x k matrix (or the other
// way round) scales every entry, so `g * I` with a scalar variable g is the matrix g I. When the inner
// sizes agree the ordinary product is meant (for 1 x 1 factors both readings coincide).
//
// Constant matrices convert implicitly (any Eigen dense expression: A.transpose(), MatrixXd::Identity),
// so `A.transpose() * P + P * A` reads as in the paper. Sizes are Eigen::Index; a mismatch throws
// std::invalid_argument naming both sizes. Non-finite constants throw as well: an SDP solver would
// only fail later, far from the cause.
//
// Coefficients are stored densely (the LMIs here are small: tens of rows, a few hundred variables); the
// sparsity that matters, which variables occur in which block, is kept.
#include <Eigen/Dense>

#include <optional>
#include <utility>
#include <vector>

namespace lpvfe::lmi {

class AffineMatrix {
 public:
  // One variable's contribution x_variable * coefficient.
  struct Term {
    int variable = 0;
    Eigen::MatrixXd coefficient;
  };

  // The empty (0 x 0) expression.
  AffineMatrix() = default;
  // A constant expression. Implicit on purpose: constants mix freely with expressions.
  template <typename Derived>
  AffineMatrix(const Eigen::MatrixBase<Derived>& constant)  // NOLINT(google-explicit-constructor)
      : AffineMatrix(Eigen::MatrixXd(constant), std::vector<Term>{}) {}
  // F0 + sum terms. Terms may come in any order and repeat a variable (they are summed); every coefficient
  // must have F0's size and every variable index must be >= 0 (throws std::invalid_argument otherwise).
  AffineMatrix(Eigen::MatrixXd constant, std::vector<Term> terms);

  // The rows x cols zero matrix.
  static AffineMatrix zero(Eigen::Index rows, Eigen::Index cols);
  // x_variable * coefficient.
  static AffineMatrix variable(int variable, Eigen::MatrixXd coefficient);

  Eigen::Index rows() const { return constant_.rows(); }
  Eigen::Index cols() const { return constant_.cols(); }
  bool isSquare() const { return rows() == cols(); }
  // True if no variable occurs.
  bool isConstant() const { return terms_.empty(); }
  // F0.
  const Eigen::MatrixXd& constant() const { return constant_; }
  // The (variable, F_i) list, sorted by variable, one entry per variable, no zero coefficients.
  const std::vector<Term>& terms() const { return terms_; }
  // Largest variable index that occurs, -1 for a constant.
  int maxVariable() const { return terms_.empty() ? -1 : terms_.back().variable; }
  // The coefficient of x_variable (a zero matrix if it does not occur).
  Eigen::MatrixXd coefficient(int variable) const;

  // F(x). x must have more than maxVariable() entries (throws std::invalid_argument otherwise).
  Eigen::MatrixXd value(const Eigen::VectorXd& x) const;

  // max |F0 - F0^T| and max |F_i - F_i^T| over all coefficients; 0 for an exactly symmetric expression.
  // Throws std::invalid_argument if the expression is not square.
  double asymmetry() const;

 private:
  Eigen::MatrixXd constant_;
  std::vector<Term> terms_;
};

AffineMatrix operator+(const AffineMatrix& left, const AffineMatrix& right);
AffineMatrix operator-(const AffineMatrix& left, const AffineMatrix& right);
AffineMatrix operator-(const AffineMatrix& operand);
AffineMatrix operator*(double scale, const AffineMatrix& operand);
AffineMatrix operator*(const AffineMatrix& operand, double scale);
// Matrix product (one factor must be constant) or, for a 1 x 1 factor with mismatched inner sizes, scaling.
AffineMatrix operator*(const AffineMatrix& left, const AffineMatrix& right);

AffineMatrix transpose(const AffineMatrix& operand);
// He(X) = X + X^T (square X): the "Hermitian part" shorthand of the LMI literature (docs/paper-notes.md 3).
AffineMatrix He(const AffineMatrix& operand);
// (X + X^T) / 2 (square X).
AffineMatrix symmetrize(const AffineMatrix& operand);
// sum_k X(k, k) as a 1 x 1 expression (square X).
AffineMatrix trace(const AffineMatrix& operand);

// Tag for a zero block in block(): its size is taken from the other blocks of its block row and column.
struct ZeroBlock {};
inline constexpr ZeroBlock Zero{};

// One entry of block(): an expression, a constant matrix or lmi::Zero.
class BlockEntry {
 public:
  BlockEntry(const AffineMatrix& expression) : expression_(expression) {}  // NOLINT
  template <typename Derived>
  BlockEntry(const Eigen::MatrixBase<Derived>& constant)  // NOLINT
      : expression_(AffineMatrix(constant)) {}
  BlockEntry(ZeroBlock) {}  // NOLINT
  const std::optional<AffineMatrix>& expression() const { return expression_; }

 private:
  std::optional<AffineMatrix> expression_;  // empty for a zero block
};

// The block matrix [[B11, B12, ...], [B21, ...], ...]. Every block row must have the same number of
// blocks; the blocks of a block row share their row count and the blocks of a block column their column
// count, and every block row and column needs at least one block that is not lmi::Zero to fix its size
// (throws std::invalid_argument naming the block otherwise).
AffineMatrix block(const std::vector<std::vector<BlockEntry>>& blocks);

}  // namespace lpvfe::lmi
