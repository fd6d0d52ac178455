#pragma once
// Private helpers shared by the three baseline estimators (sliding_mode_estimator, kalman_estimator,
// lti_estimator): argument checks with readable messages, the continuous quarter-car + sine-road model,
// exact discretisation (matrix exponential, Van Loan's process-noise integral) and a discrete Riccati
// solver. Constructor-time only (dynamic Eigen matrices are fine here; step() code never calls these).
// Depends on Eigen (including its unsupported MatrixFunctions module, MPL-2) and the standard library only.
#include <Eigen/Dense>
#include <cmath>
#include <string>

#include "lpvfe/estimation/baseline_road.h"
#include "lpvfe/vehicle/parameters.h"

namespace lpvfe::estimation::detail {

// "<what> = <value> <rule>", value printed with 6 significant digits (std::to_string would print 1e-6 as
// 0.000001 and 1e-9 as 0.000000).
std::string describeValue(const std::string& what, double value, const std::string& rule);
// Throws std::invalid_argument(describeValue(...)) unless value is finite and > 0 (>= 0 when allow_zero).
void requirePositive(const std::string& what, double value, bool allow_zero = false);
// Checks the vehicle numbers a baseline divides by (m_s, m_us, k_s, k_t, tau, force_max > 0) and the
// common constructor arguments (sample_time > 0, the road model's rate > 0), naming `estimator` in the message.
void validateCommon(const std::string& estimator, const vehicle::VehicleParameters& vehicle, double sample_time,
                    const BaselineRoad& road);

// Quarter-car with the road model appended (docs/paper-notes.md 1 and 2), 6 states
//   s = [z_s, z_s', z_us, z_us', z_r, r2],   s' = A s + B_force u_f,   y = [z_def, z_s''] = C s + D u_f,
// with [z_r, r2]' = road.dynamics() [z_r, r2] (baseline_road.h; r2 = z_r' on the sine road). B_force = [B2; 0; 0], D = D2: the damper force u_f = alpha F_ER enters
// exactly like the paper's B2 / D2.
struct RoadQuarterCar {
  Eigen::Matrix<double, 6, 6> A;
  Eigen::Matrix<double, 6, 1> B_force;
  Eigen::Matrix<double, 2, 6> C;
  Eigen::Vector2d D;
};
RoadQuarterCar roadQuarterCar(const vehicle::CornerParameters& corner, const BaselineRoad& road);

// Characteristic scales used to make every default gain follow the vehicle (a 2 kg model car and a 300 kg
// corner get the same behaviour relative to their own size):
struct VehicleScales {
  double position = 0.0;  // m: force_max / k_s, the deflection whose spring force equals the damper's range
  double wheel_hop = 0.0; // rad/s: the undamped wheel-hop frequency of the linear QoV
  double body = 0.0;      // rad/s: the undamped body frequency
  double force = 0.0;     // N: force_max
};
VehicleScales vehicleScales(const vehicle::VehicleParameters& vehicle);

// e^{M t} (Eigen's unsupported MatrixExponential: scaling and squaring with Pade approximants).
Eigen::MatrixXd matrixExponential(const Eigen::MatrixXd& M);

// Exact discretisation of x' = F x + G w, w white noise of intensity W (E[w(t)w(s)^T] = W delta(t-s)), over
// T: Phi = e^{F T} and Q_d = int_0^T e^{F s} G W G^T e^{F^T s} ds, both by one exponential of Van Loan's
// block matrix [[-F, G W G^T], [0, F^T]] T (Van Loan 1978).
struct DiscreteNoiseModel {
  Eigen::MatrixXd Phi;
  Eigen::MatrixXd Q;
};
DiscreteNoiseModel vanLoan(const Eigen::MatrixXd& F, const Eigen::MatrixXd& GWGt, double T);

// Stabilising solution P (the a-priori error covariance of the steady-state Kalman filter) of the filtering
// discrete algebraic Riccati equation
//   P = Phi P Phi^T - Phi P H^T (H P H^T + R)^-1 H P Phi^T + Q.
// Solved by the structure-preserving doubling algorithm (Chu, Fan, Lin & Wang 2004), which is the Riccati
// recursion P_{k+1} = f(P_k) from P_0 = 0 evaluated at horizons 1, 2, 4, 8, ...: each iteration doubles the
// horizon, so a filter whose slowest mode decays over 10^5 samples converges in ~20 iterations instead of
// 10^6. Converged when the relative change of P is below 1e-13; the result is then checked by one plain
// Riccati step (relative residual < 1e-8). Throws std::runtime_error (naming `who`) if it does not converge.
Eigen::MatrixXd solveFilterRiccati(const Eigen::MatrixXd& Phi, const Eigen::MatrixXd& H, const Eigen::MatrixXd& Q,
                                   const Eigen::MatrixXd& R, const std::string& who);

}  // namespace lpvfe::estimation::detail

