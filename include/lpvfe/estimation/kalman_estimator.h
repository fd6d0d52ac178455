#pragma once
// Baseline "ekf": a Kalman filter that carries alpha as a random-walk state, what many engineers would use
// for this problem. Same model as the LPV observer (the augmented model of eq (21), docs/paper-notes.md 2), but the gain
// comes from the Riccati recursion run on line instead of an LMI design.
//
// Model (7 states, SI: m, m/s, -, m, m/s; docs/paper-notes.md 1 conventions):
//   s = [z_s, z_s', z_us, z_us', alpha, z_r, z_r']
//   s' = F(rho) s + G w,   F(rho) = [[A, rho B2, B1, 0], [0 0 0 0 | 0 | 0 0], [0 | 0 | 0 1; -omega^2 0]]
//   y  = [z_def, z_s''] = H(rho) s + v,   H(rho) = [C, rho D2, 0, 0],
//   w: alpha random walk (intensity q_alpha, 1/s), unmodelled force through B2 (force_noise_intensity, N^2 s),
//      road-model noise (road_noise^2 on z_r, (road_noise omega)^2 on z_r');  v ~ N(0, diag(sigma_zdef^2,
//      sigma_zs^2)) per sample (defaults 1e-4 m and 0.05 m/s^2: the scenarios' sensors).
// rho = F_ER (N) is KNOWN at each sample from the OnlineDamperModel, so the model is linear in the state and
// only time-varying through rho: the Kalman filter of this linear time-varying (LTV) model IS the extended
// Kalman filter of the problem, and its "linearisation" is exact (the only nonlinearity, alpha * rho, is
// bilinear in a state and a known signal). It is a genuine EKF only if rho were treated as uncertain.
//
// Discretisation, exact and cheap: alpha' = 0 makes the alpha row of F(rho) zero, so with F = F0 + rho F1
// (F1 = the alpha column rho B2) we have F1 F0 = 0 and F1^2 = 0, hence F(rho)^k = F0^k + rho F0^{k-1} F1 and
//   Phi(rho) = e^{F(rho) T} = Phi0 + rho Phi1           EXACTLY (Phi1 = [int_0^T e^{A s} ds B2] in the alpha
//                                                          column), for rho held over the sample;
//   Q_d(rho) = Q0 + rho Q1 + rho^2 Q2                     EXACTLY (Van Loan's integral is quadratic in rho).
// Both are precomputed in the constructor (Van Loan exponentials at rho = 0, +-force_max), so a step costs
// a few 7x7 products and no matrix exponential. The prediction from sample k-1 to k holds rho at the
// midpoint (rho_{k-1} + rho_k)/2 (the trapezoidal rule for the force's integral: second-order accurate for
// the continuously varying F_ER; holding rho_{k-1} would lag it by half a sample).
// Per sample k: predict s, P with Phi(rho_mid), Q_d(rho_mid); correct with y_k and H(rho_k):
//   K = P H^T (H P H^T + R)^-1, s += K (y - H s), P = (I - K H) P (I - K H)^T + K R K^T (Joseph form: stays
//   symmetric positive definite in double precision with states spanning 1e-4 m to 1).
// Frozen band: while |rho_k| < rho_eps the alpha row of K is zeroed (alpha held, as the LPV observer's
// frozen band; the Joseph form keeps P consistent with that suboptimal gain). The filter would not need it
// for observability (its alpha gain vanishes with rho), but model errors in rho near its zero crossings
// would otherwise leak into alpha.
// Vehicle scaling: the initial covariance uses the vehicle's force_max / k_s as the position scale and the
// default unmodelled-force intensity is (0.02 force_max)^2 / omega_wheel_hop, so another vehicle needs no
// retuning. Fixed-size Eigen matrices preallocated in the class: step() does not allocate. Eigen and the
// standard library only (no lti/lpv code, no GPL dependency).
#include <Eigen/Dense>
#include <string>

#include "lpvfe/estimation/baseline_road.h"
#include "lpvfe/estimation/derivative_filter.h"
#include "lpvfe/estimation/fault_estimator.h"
#include "lpvfe/estimation/online_damper_model.h"
#include "lpvfe/vehicle/parameters.h"

namespace lpvfe::estimation {

struct KalmanEstimatorOptions {
  // q_alpha, 1/s: alpha's random walk (std grows sqrt(q t)). The alpha time constant is ~ sqrt(1/(q I)), I the
  // information rate sum(rho^2)/sigma_f^2 per second (sigma_f ~ sqrt((m_s sigma_zs)^2 + (k_s sigma_zdef)^2)):
  // 1e-5 gives ~0.3 s on the Soben-car (and on a full-size corner, whose rho / sigma_f is similar), the time
  // scale the other baselines average over. Faster (1e-3: ~30 ms) follows the online damper model's
  // errors near every zero crossing of rho and triples the rmse.
  double alpha_noise_intensity = 1e-5;
  double force_noise_intensity = 0.0;   // N^2 s: unmodelled force through B2; 0: (0.02 force_max)^2 / omega_hop
  double road_noise = 1e-4;             // m/sqrt(s) on z_r; r2 gets road_noise * the road model's rate
  double z_def_noise = 1e-4;            // m, per-sample std
  double zs_ddot_noise = 0.05;          // m/s^2, per-sample std
  double initial_alpha_std = 0.1;       // prior std of alpha around 1
  double rho_eps = 0.0;                 // N: frozen band |rho| < rho_eps; 0: force_max / 10
  RateOptions rate;  // how the damper model gets z_def_dot (rate_estimator.h)
};

class KalmanEstimator final : public FaultEstimator {
 public:
  static constexpr int kStates = 7;
  static constexpr int kAlphaIndex = 4;
  using StateVector = Eigen::Matrix<double, kStates, 1>;
  using StateMatrix = Eigen::Matrix<double, kStates, kStates>;

  // sample_time (s): the rate step() is called at; road: the road model (baseline_road.h; z_r' above is its
  // second state r2). Throws std::invalid_argument naming any bad value.
  KalmanEstimator(const vehicle::VehicleParameters& vehicle, double sample_time, const BaselineRoad& road,
                  const KalmanEstimatorOptions& options = {});
  // The sine road model of angular frequency omega_road (rad/s, > 0).
  KalmanEstimator(const vehicle::VehicleParameters& vehicle, double sample_time, double omega_road,
                  const KalmanEstimatorOptions& options = {})
      : KalmanEstimator(vehicle, sample_time, BaselineRoad::sine(omega_road), options) {}

  std::string name() const override { return "ekf"; }
  void reset() override;
  EstimatorOutput step(const SensorSample& sample) override;

  const StateVector& state() const { return state_; }
  const StateMatrix& covariance() const { return covariance_; }
  double alphaStd() const;  // sqrt(P_alpha,alpha): the filter's own confidence
  // Phi(rho) = phi0 + rho phi1 (exact for rho held over the sample), for tests and inspection.
  StateMatrix transition(double rho) const { return phi0_ + rho * phi1_; }
  double rhoEps() const { return rho_eps_; }
  const KalmanEstimatorOptions& options() const { return options_; }

 private:
  KalmanEstimatorOptions options_;
  double rho_eps_;
  StateMatrix phi0_, phi1_;
  StateMatrix q0_, q1_, q2_;
  Eigen::Matrix<double, 2, kStates> output0_;  // H(rho) = output0_ + rho * e_alpha D2
  Eigen::Vector2d output_alpha_;               // D2
  Eigen::Matrix2d measurement_covariance_;
  StateMatrix initial_covariance_;
  OnlineDamperModel damper_;
  StateVector state_;
  StateMatrix covariance_;
  double previous_rho_ = 0.0;
  bool initialised_ = false;
};

}  // namespace lpvfe::estimation
