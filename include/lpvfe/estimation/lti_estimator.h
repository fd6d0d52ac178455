#pragma once
// Baseline "lti": the linear time-invariant observer an engineer would design before reaching for LPV. It
// estimates the delivered damper force f = u_f = alpha F_ER as an unknown ADDITIVE input (a random-walk
// extra state: the classic unknown-input / proportional-integral / disturbance observer), with ONE constant
// gain, and only afterwards divides by the healthy force rho to get alpha.
//
// Model (7 states, SI: m, m/s, N; docs/paper-notes.md 1 conventions, road model of docs/paper-notes.md 2):
//   s = [z_s, z_s', z_us, z_us', f, z_r, z_r']
//   s' = F s + G w:   [x' ] = [A  B2 B1 0] s + noise,   f' = w_f (random walk, intensity q_f  N^2/s),
//                     z_r'' = -omega_road^2 z_r + noise (intensities road_noise^2, (road_noise omega)^2)
//   y  = [z_def, z_s''] = H s + v,   H = [C  D2  0  0],   v ~ N(0, diag(z_def_noise^2, zs_ddot_noise^2)).
// F does not depend on rho: that is what "designed at one frozen operating point" means here; the model
// is the augmented model of eq (21) with the product alpha rho replaced by a free force.
// Discretisation: exact, Phi = e^{F T} and Q_d by Van Loan's exponential (the wheel-hop mode is undamped in
// A, so forward Euler would be unstable). Gain: the steady-state Kalman gain K = P H^T (H P H^T + R)^-1,
// P the stabilising solution of the filtering discrete Riccati equation, computed ONCE in the constructor
// (doubling iteration of the Riccati recursion to convergence; Eigen only). At run time:
//   s_k|k = s_k|k-1 + K (y_k - H s_k|k-1),     s_k+1|k = Phi s_k|k,
//   alpha_raw = f_hat / rho while |rho| >= rho_eps (held otherwise),  alpha_hat = low-pass(alpha_raw).
// rho comes from the OnlineDamperModel (measured or filtered z_def rate, d_c); it is used only for the
// division. Default q_f = force_max^2 * omega_wheel_hop: f may move by the damper's whole range within
// 1/omega_wheel_hop, i.e. the f channel is wide enough to follow the force through wheel hop; with the
// structural fact of docs/paper-notes.md 2 (m_s y2 + k_s y1 = -f) the gain on f is then close to that static
// combination, so f_hat is nearly the instantaneous force "measured" by the two sensors.
//
// Why this is the honest LTI alternative: it uses the same sensors, the same road model and the same online
// damper model as the LPV observer, an optimal (Kalman) gain, and the same frozen band; only the knowledge
// that the unknown force is alpha times a KNOWN, fast-varying rho is left out, because a constant-gain
// observer cannot use it (the alpha column of the LPV model is rho B2: a constant gain fits one rho only).
// What it lacks: (1) f varies as fast as the damper force (road and wheel-hop frequencies), so the random
// walk must be wide-band and f_hat carries the full sensor noise (~ sqrt((m_s sigma_zs)^2 + (k_s sigma_zdef)^2),
// 0.18 N on the Soben-car); (2) dividing by rho amplifies that noise by 1/|rho|, worst at the edge of the
// band, and weights every sample the same instead of by rho^2 as a model that knows f = alpha rho does
// (the EKF / LPV observer); the post-filter averages it but adds lag; (3) any lag of f_hat behind f becomes
// an alpha error (a phase error divided by rho).
// No allocation in step(): fixed-size Eigen matrices, computed in the constructor. Eigen and the standard
// library only (no lti/lpv code, no GPL dependency).
#include <Eigen/Dense>
#include <string>

#include "lpvfe/estimation/baseline_road.h"
#include "lpvfe/estimation/derivative_filter.h"
#include "lpvfe/estimation/fault_estimator.h"
#include "lpvfe/estimation/online_damper_model.h"
#include "lpvfe/vehicle/parameters.h"

namespace lpvfe::estimation {

struct LtiEstimatorOptions {
  // Random-walk intensity of the additive force f, N^2/s; 0: force_max^2 * omega_wheel_hop (vehicle-scaled).
  double force_noise_intensity = 0.0;
  // Process noise on the road model: z_r gets road_noise^2 (m^2/s), r2 gets (road_noise rate)^2.
  double road_noise = 1e-4;  // m/sqrt(s)
  double z_def_noise = 1e-4;    // m, per-sample std of the deflection sensor
  double zs_ddot_noise = 0.05;  // m/s^2, per-sample std of the accelerometer
  double rho_eps = 0.0;         // N: frozen band |rho| < rho_eps; 0: force_max / 10 (as the LPV design)
  double alpha_filter_time = 0.3;  // s: low-pass on alpha_raw; 0: none. 0.3 s: the EKF's default time
                                   // scale; 0.1 s doubles the rmse (noise / |rho| and rho's own errors)
  RateOptions rate;  // how the damper model gets z_def_dot (rate_estimator.h)
};

class LtiEstimator final : public FaultEstimator {
 public:
  static constexpr int kStates = 7;
  static constexpr int kForceIndex = 4;
  using StateVector = Eigen::Matrix<double, kStates, 1>;
  using StateMatrix = Eigen::Matrix<double, kStates, kStates>;
  using Gain = Eigen::Matrix<double, kStates, 2>;

  // sample_time (s) is the rate step() is called at; road: the road model (baseline_road.h; z_r' above is
  // its second state r2). Throws std::invalid_argument naming any bad value (non-positive sample time, road
  // rate, vehicle masses / stiffnesses / force range, negative noise levels or times).
  LtiEstimator(const vehicle::VehicleParameters& vehicle, double sample_time, const BaselineRoad& road,
               const LtiEstimatorOptions& options = {});
  // The sine road model of angular frequency omega_road (rad/s, > 0).
  LtiEstimator(const vehicle::VehicleParameters& vehicle, double sample_time, double omega_road,
               const LtiEstimatorOptions& options = {})
      : LtiEstimator(vehicle, sample_time, BaselineRoad::sine(omega_road), options) {}

  std::string name() const override { return "lti"; }
  void reset() override;
  EstimatorOutput step(const SensorSample& sample) override;

  // The constant steady-state Kalman gain (a posteriori form) and the transition matrix.
  const Gain& gain() const { return gain_; }
  const StateMatrix& transition() const { return phi_; }
  const StateVector& state() const { return estimate_; }  // s_k|k after the last step
  double forceEstimate() const { return estimate_(kForceIndex); }  // f_hat, N
  double rhoEps() const { return rho_eps_; }
  const LtiEstimatorOptions& options() const { return options_; }

 private:
  LtiEstimatorOptions options_;
  double rho_eps_;
  StateMatrix phi_;
  Eigen::Matrix<double, 2, kStates> output_;  // H
  Gain gain_;
  OnlineDamperModel damper_;
  StateVector prediction_;  // s_k|k-1
  StateVector estimate_;    // s_k|k
  bool initialised_ = false;
  double alpha_filter_decay_;
  double alpha_ = 1.0;
};

}  // namespace lpvfe::estimation
