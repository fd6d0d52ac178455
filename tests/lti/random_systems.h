#pragma once
// Reproducible random stable systems for the lti tests (fixed seeds: failures must replay exactly).
#include <Eigen/Dense>
#include <random>

#include "lpvfe/lti/state_space.h"

namespace lpvfe::lti::test_support {

// A random n-state, m-input, p-output system whose A has every eigenvalue with real part <= -margin:
// a random matrix shifted left by its own spectral abscissa plus the margin. Lightly damped modes are
// common this way, which is what makes H-infinity computations interesting.
inline StateSpace randomStableSystem(int n, int m, int p, unsigned seed, bool with_feedthrough = false,
                                     double margin = 0.1) {
  std::mt19937 generator(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const auto randomMatrix = [&](int rows, int cols) {
    Eigen::MatrixXd matrix(rows, cols);
    for (int j = 0; j < cols; ++j) {
      for (int i = 0; i < rows; ++i) {
        matrix(i, j) = normal(generator);
      }
    }
    return matrix;
  };
  Eigen::MatrixXd A = randomMatrix(n, n);
  Eigen::MatrixXd B = randomMatrix(n, m);
  Eigen::MatrixXd C = randomMatrix(p, n);
  Eigen::MatrixXd D = with_feedthrough ? Eigen::MatrixXd(0.5 * randomMatrix(p, m)) : Eigen::MatrixXd::Zero(p, m);
  if (n > 0) {
    const double abscissa = Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues().real().maxCoeff();
    A -= (abscissa + margin) * Eigen::MatrixXd::Identity(n, n);
  }
  return StateSpace(A, B, C, D);
}

// wn^2 / (s^2 + 2 zeta wn s + wn^2) in controllable canonical form.
inline StateSpace secondOrder(double wn, double zeta) {
  Eigen::MatrixXd A(2, 2);
  A << 0.0, 1.0, -wn * wn, -2.0 * zeta * wn;
  Eigen::MatrixXd B(2, 1);
  B << 0.0, wn * wn;
  Eigen::MatrixXd C(1, 2);
  C << 1.0, 0.0;
  return StateSpace::strictlyProper(A, B, C);
}

// 1 / (s + a).
inline StateSpace firstOrder(double a) {
  return StateSpace::strictlyProper(Eigen::MatrixXd::Constant(1, 1, -a), Eigen::MatrixXd::Ones(1, 1),
                                    Eigen::MatrixXd::Ones(1, 1));
}

}  // namespace lpvfe::lti::test_support
