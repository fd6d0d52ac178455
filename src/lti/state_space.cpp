#include "lpvfe/lti/state_space.h"

#include "lti/text.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace lpvfe::lti {
namespace {

using detail::number;
using detail::sizeOf;

// Shared by the continuous and the discrete model: the sizes are the same contract.
void validateMatrices(const char* model, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                      const Eigen::MatrixXd& C, const Eigen::MatrixXd& D) {
  const auto fail = [model](const std::string& sentence) {
    throw std::invalid_argument(std::string(model) + ": " + sentence);
  };
  if (A.rows() != A.cols()) {
    fail("the state matrix A must be square, but it is " + sizeOf(A) + ".");
  }
  const Eigen::Index n = A.rows();
  if (B.rows() != n) {
    fail("the input matrix B must have " + std::to_string(n) + " rows (the states of A), but it is " +
         sizeOf(B) + ".");
  }
  if (C.cols() != n) {
    fail("the output matrix C must have " + std::to_string(n) + " columns (the states of A), but it is " +
         sizeOf(C) + ".");
  }
  if (D.rows() != C.rows() || D.cols() != B.cols()) {
    fail("the feedthrough matrix D must be " + std::to_string(C.rows()) + "x" + std::to_string(B.cols()) +
         " (outputs of C x inputs of B), but it is " + sizeOf(D) + ".");
  }
  const std::pair<const char*, const Eigen::MatrixXd*> named[] = {{"A", &A}, {"B", &B}, {"C", &C}, {"D", &D}};
  for (const auto& [name, matrix] : named) {
    if (!matrix->allFinite()) {
      fail(std::string("the matrix ") + name + " contains a NaN or infinite entry.");
    }
  }
}

Eigen::VectorXcd eigenvalues(const Eigen::MatrixXd& A) {
  if (A.rows() == 0) {
    return Eigen::VectorXcd(0);
  }
  Eigen::EigenSolver<Eigen::MatrixXd> solver(A, /*computeEigenvectors=*/false);
  if (solver.info() != Eigen::Success) {
    throw std::runtime_error("lti: the eigenvalue (QR) iteration on the state matrix A did not converge.");
  }
  return solver.eigenvalues();
}

}  // namespace

StateSpace::StateSpace(Eigen::MatrixXd state_matrix, Eigen::MatrixXd input_matrix, Eigen::MatrixXd output_matrix,
                       Eigen::MatrixXd feedthrough_matrix)
    : A(std::move(state_matrix)),
      B(std::move(input_matrix)),
      C(std::move(output_matrix)),
      D(std::move(feedthrough_matrix)) {
  validate();
}

StateSpace StateSpace::strictlyProper(Eigen::MatrixXd state_matrix, Eigen::MatrixXd input_matrix,
                                      Eigen::MatrixXd output_matrix) {
  const Eigen::Index p = output_matrix.rows();
  const Eigen::Index m = input_matrix.cols();
  return StateSpace(std::move(state_matrix), std::move(input_matrix), std::move(output_matrix),
                    Eigen::MatrixXd::Zero(p, m));
}

void StateSpace::validate() const { validateMatrices("StateSpace", A, B, C, D); }

Eigen::VectorXcd StateSpace::poles() const {
  validate();
  return eigenvalues(A);
}

double StateSpace::spectralAbscissa() const {
  const Eigen::VectorXcd lambda = poles();
  if (lambda.size() == 0) {
    return -std::numeric_limits<double>::infinity();
  }
  return lambda.real().maxCoeff();
}

bool StateSpace::isStable() const { return spectralAbscissa() < 0.0; }

DiscreteStateSpace::DiscreteStateSpace(Eigen::MatrixXd state_matrix, Eigen::MatrixXd input_matrix,
                                       Eigen::MatrixXd output_matrix, Eigen::MatrixXd feedthrough_matrix,
                                       double sample_time)
    : A(std::move(state_matrix)),
      B(std::move(input_matrix)),
      C(std::move(output_matrix)),
      D(std::move(feedthrough_matrix)),
      Ts(sample_time) {
  validate();
}

void DiscreteStateSpace::validate() const {
  validateMatrices("DiscreteStateSpace", A, B, C, D);
  if (!(std::isfinite(Ts) && Ts > 0.0)) {
    throw std::invalid_argument("DiscreteStateSpace: the sample time Ts must be finite and > 0 s, but it is " +
                                number(Ts) + ".");
  }
}

Eigen::VectorXcd DiscreteStateSpace::poles() const {
  validate();
  return eigenvalues(A);
}

double DiscreteStateSpace::spectralRadius() const {
  const Eigen::VectorXcd lambda = poles();
  if (lambda.size() == 0) {
    return 0.0;
  }
  return lambda.cwiseAbs().maxCoeff();
}

bool DiscreteStateSpace::isStable() const { return spectralRadius() < 1.0; }

}  // namespace lpvfe::lti
