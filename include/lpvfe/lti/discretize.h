#pragma once
// Continuous-to-discrete conversion of state-space models (c2d).
//
// Zero-order hold (exact for inputs held constant over each sample period Ts):
//   expm([[A, B], [0, 0]] Ts) = [[Ad, Bd], [0, I]]   so  Ad = e^(A Ts),  Bd = int_0^Ts e^(A s) ds B,
//   Cd = C, Dd = D. The discrete state is the continuous state at the sampling instants, x[k] = x(k Ts).
//   One block exponential gives both Ad and Bd, and it stays exact when A is singular (where the textbook
//   A^-1 (Ad - I) B fails), e.g. for the observer's integrator-like alpha state.
//
// Tustin (bilinear, trapezoidal rule, s = (2/Ts) (z - 1)/(z + 1)), the "usual" non-balanced form (the one
// of scipy.signal.cont2discrete(method="bilinear") and Franklin-Powell-Workman): with M = I - A Ts/2,
//   Ad = M^-1 (I + A Ts/2),  Bd = Ts M^-1 B,  Cd = C M^-1,  Dd = D + (Ts/2) C M^-1 B.
//   Its state is w[k] = M x(k Ts) - (Ts/2) B u[k], so x[k] = M^-1 (w[k] + (Ts/2) B u[k]); the transfer
//   function is exactly G((2/Ts)(z-1)/(z+1)). It maps the open left half plane onto the open unit disc, keeps
//   the DC gain (z = 1 <-> s = 0) and warps frequency: w_continuous = (2/Ts) tan(w_discrete Ts / 2).
//   (The sqrt(Ts)-balanced variant scales Bd and Cd by sqrt(Ts) each instead; same transfer function.)
//   Requires M invertible, i.e. no eigenvalue of A at 2/Ts.
//
// Ts in seconds; each function throws std::invalid_argument unless Ts is finite and > 0.
#include <Eigen/Dense>

#include "lpvfe/lti/state_space.h"

namespace lpvfe::lti {

// e^(A Ts), the state transition over one sample period (n x n; A must be square).
Eigen::MatrixXd zohTransition(const Eigen::MatrixXd& A, double Ts);

// Exact zero-order-hold discretisation (see above).
DiscreteStateSpace zeroOrderHold(const StateSpace& system, double Ts);

// Bilinear (Tustin) discretisation in the usual form (see above). Throws std::invalid_argument if
// I - A Ts/2 is singular (an eigenvalue of A at 2/Ts).
DiscreteStateSpace tustin(const StateSpace& system, double Ts);

}  // namespace lpvfe::lti
