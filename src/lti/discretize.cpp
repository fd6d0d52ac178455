#include "lpvfe/lti/discretize.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

#include "lti/text.h"

namespace lpvfe::lti {
namespace {

void requireSampleTime(const char* function, double Ts) {
  if (!(std::isfinite(Ts) && Ts > 0.0)) {
    throw std::invalid_argument(std::string(function) + ": the sample time Ts must be finite and > 0 s, but it is " +
                                detail::number(Ts) + ".");
  }
}

}  // namespace

Eigen::MatrixXd zohTransition(const Eigen::MatrixXd& A, double Ts) {
  requireSampleTime("zohTransition", Ts);
  if (A.rows() != A.cols()) {
    throw std::invalid_argument("zohTransition: the state matrix A must be square, but it is " +
                                detail::sizeOf(A) + ".");
  }
  if (!A.allFinite()) {
    throw std::invalid_argument("zohTransition: the state matrix A contains a NaN or infinite entry.");
  }
  if (A.rows() == 0) {
    return Eigen::MatrixXd(0, 0);
  }
  // Eigen's exp() is scaling-and-squaring with a Pade approximant (Higham 2005), accurate to roughly
  // machine precision relative to ||e^(A Ts)|| for any A.
  const Eigen::MatrixXd scaled = A * Ts;
  return scaled.exp();
}

DiscreteStateSpace zeroOrderHold(const StateSpace& system, double Ts) {
  system.validate();
  requireSampleTime("zeroOrderHold", Ts);
  const Eigen::Index n = system.states();
  const Eigen::Index m = system.inputs();

  // The block exponential integrates e^(A s) B over the period in the same pass as e^(A Ts).
  Eigen::MatrixXd block = Eigen::MatrixXd::Zero(n + m, n + m);
  block.topLeftCorner(n, n) = system.A * Ts;
  block.topRightCorner(n, m) = system.B * Ts;
  Eigen::MatrixXd Ad(n, n);
  Eigen::MatrixXd Bd(n, m);
  if (n + m > 0) {
    const Eigen::MatrixXd exponential = block.exp();
    Ad = exponential.topLeftCorner(n, n);
    Bd = exponential.topRightCorner(n, m);
  }
  return DiscreteStateSpace(Ad, Bd, system.C, system.D, Ts);
}

DiscreteStateSpace tustin(const StateSpace& system, double Ts) {
  system.validate();
  requireSampleTime("tustin", Ts);
  const Eigen::Index n = system.states();
  if (n == 0) {
    return DiscreteStateSpace(system.A, system.B, system.C, system.D, Ts);
  }
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd M = identity - system.A * (Ts / 2.0);
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(M);
  // rcond is an estimate of 1/cond_1(M); below machine epsilon the solves carry no correct digits.
  if (!(lu.rcond() > std::numeric_limits<double>::epsilon())) {
    throw std::invalid_argument("tustin: I - A Ts/2 is singular for Ts = " + detail::number(Ts) +
                                " s (A has an eigenvalue at 2/Ts = " + detail::number(2.0 / Ts) +
                                " rad/s); choose another sample time.");
  }
  const Eigen::MatrixXd Ad = lu.solve(identity + system.A * (Ts / 2.0));
  const Eigen::MatrixXd MinvB = lu.solve(system.B);
  const Eigen::MatrixXd Bd = Ts * MinvB;
  // C M^-1 = (M^-T C^T)^T: a solve with M^T, not an explicit inverse (Eigen 3.4's PartialPivLU has no
  // transposed solve, so M^T gets its own factorisation; n is small).
  const Eigen::MatrixXd Cd =
      Eigen::PartialPivLU<Eigen::MatrixXd>(M.transpose()).solve(system.C.transpose()).transpose();
  const Eigen::MatrixXd Dd = system.D + (Ts / 2.0) * system.C * MinvB;
  return DiscreteStateSpace(Ad, Bd, Cd, Dd, Ts);
}

}  // namespace lpvfe::lti
