#pragma once
// Linear time-invariant state-space models, the common currency of the `lti`, `lpv` and `lmi` modules.
//
// Continuous time (StateSpace):          Discrete time (DiscreteStateSpace, sample time Ts):
//   dx/dt = A x + B u                      x[k+1] = A x[k] + B u[k]
//   y     = C x + D u                      y[k]   = C x[k] + D u[k]
//
// x has n = states() entries, u has m = inputs(), y has p = outputs(); so A is n x n, B n x m, C p x n and
// D p x m. Any of n, m, p may be 0 (a static gain has n = 0) and Eigen's empty matrices then stand for the
// missing blocks: D must still be p x m (all zeros is fine, e.g. Eigen::MatrixXd::Zero(p, m)).
//
// Both are plain structs with public matrices, as in the paper's notation, so a caller can edit them in
// place. The constructors validate; every algorithm in this module validates again (validate()) because a
// public member may have been changed since. Bad dimensions or non-finite entries throw
// std::invalid_argument with a sentence naming the offending matrix and its size.
//
// Time is in seconds, frequencies in rad/s throughout the module.
#include <Eigen/Dense>

namespace lpvfe::lti {

struct StateSpace {
  Eigen::MatrixXd A;  // n x n state matrix
  Eigen::MatrixXd B;  // n x m input matrix
  Eigen::MatrixXd C;  // p x n output matrix
  Eigen::MatrixXd D;  // p x m feedthrough matrix

  // The empty system (n = m = p = 0).
  StateSpace() = default;
  // Takes the four matrices and validates them (throws std::invalid_argument).
  StateSpace(Eigen::MatrixXd state_matrix, Eigen::MatrixXd input_matrix, Eigen::MatrixXd output_matrix,
             Eigen::MatrixXd feedthrough_matrix);
  // (A, B, C) with D = 0 of the matching size, the common strictly proper case.
  static StateSpace strictlyProper(Eigen::MatrixXd state_matrix, Eigen::MatrixXd input_matrix,
                                   Eigen::MatrixXd output_matrix);

  Eigen::Index states() const { return A.rows(); }
  Eigen::Index inputs() const { return B.cols(); }
  Eigen::Index outputs() const { return C.rows(); }

  // Throws std::invalid_argument if the sizes disagree or an entry is NaN or infinite.
  void validate() const;

  // max Re(lambda_i(A)); -infinity for n = 0 (nothing can grow). The system is asymptotically stable
  // iff this is < 0.
  double spectralAbscissa() const;
  // spectralAbscissa() < 0.
  bool isStable() const;
  // Eigenvalues of A (the poles, when the realisation is minimal).
  Eigen::VectorXcd poles() const;
};

struct DiscreteStateSpace {
  Eigen::MatrixXd A;  // n x n state matrix
  Eigen::MatrixXd B;  // n x m input matrix
  Eigen::MatrixXd C;  // p x n output matrix
  Eigen::MatrixXd D;  // p x m feedthrough matrix
  double Ts = 1.0;    // sample time, s; > 0

  DiscreteStateSpace() = default;
  // Validates the matrices as StateSpace does and requires a finite sample_time > 0.
  DiscreteStateSpace(Eigen::MatrixXd state_matrix, Eigen::MatrixXd input_matrix, Eigen::MatrixXd output_matrix,
                     Eigen::MatrixXd feedthrough_matrix, double sample_time);

  Eigen::Index states() const { return A.rows(); }
  Eigen::Index inputs() const { return B.cols(); }
  Eigen::Index outputs() const { return C.rows(); }

  void validate() const;

  // max |lambda_i(A)|; 0 for n = 0. The system is asymptotically stable iff this is < 1.
  double spectralRadius() const;
  // spectralRadius() < 1.
  bool isStable() const;
  Eigen::VectorXcd poles() const;
};

}  // namespace lpvfe::lti
