#pragma once
// Baseline "smo": sliding-mode fault reconstruction by the equivalent output injection, after Edwards,
// Spurgeon & Patton (2000, Automatica 36: "Sliding mode observers for fault detection and isolation") as
// used by Alwi, Edwards & Marcos (2012) and compared with the LPV observer in the paper's Appendix A.
//
// Fault model. The delivered damper force u_f = alpha rho is the actuator signal; its nominal value rho
// (the OnlineDamperModel's healthy force, N) is a known input and the actuator fault f = u_f - rho =
// (alpha - 1) rho is reconstructed. Then u_f_hat = rho + f_hat and alpha_hat = u_f_hat / rho.
//
// Plant for the observer (7 states, SI), docs/paper-notes.md 1 conventions and the LPV observer's sine road model:
//   xi = [z_s, z_s', z_us, z_us', z_r, z_r', z_f],   xi' = A xi + B (rho + f),   y_o = [z_def, z_f] = C xi
//   z_r'' = -omega_road^2 z_r;  z_f' = a_f (z_s'' - z_f)  (z_s'' = -(k_s z_def + u_f) / m_s).
// (On a first-order road model, [z_r, r2]' = [[-c, 1], [0, -c]] [z_r, r2] takes the place of the sine's two
// states: baseline_road.h; it has no invariant zero of the fault channel either.)
// Why the filtered acceleration z_f: the accelerometer sees u_f through the feed-through D2 (relative degree
// 0) and z_def only at relative degree 2, while Edwards-Spurgeon needs rank(C B) = rank(B) (relative degree
// 1). Passing z_s'' through a first-order filter of bandwidth a_f, run on the measured signal and
// modelled in the observer, is their standard remedy (Edwards & Spurgeon 1998 book, ch. 7; Tan & Edwards
// 2003): with y_o = [z_def, z_f], C B = [0, -a_f / m_s]^T has rank 1 = rank(B). With the sine road model
// (omega_road > 0) the triple (A, B, C) has no invariant zeros (z_def = z_f = 0 forces f = 0, then the wheel
// on a sine road cannot stay still), so the sliding motion can be given any stable dynamics.
// The road is an exactly known model here (not an unknown input): it does not enter like the fault
// (C B1 = 0), so it cannot be decoupled as a second unknown input with two outputs.
//
// Canonical form (ESP 2000, section 3), built numerically in the constructor on the SCALED system
// (positions / force_max / k_s, velocities / (that * omega_wheel_hop), z_f / (force_max / m_s), force /
// force_max, so the injection's norm mixes comparable quantities and every default follows the vehicle):
//   T_c = [N^T; C] (N: orthonormal basis of ker C) makes C = [0 I2];
//   T_d = [[I5, -B1 (B2^T B2)^-1 B2^T], [0, I2]] makes B = [0; B2], B2 = C B = [0; b0] (already of the
//   form [0; D0] of ESP: z_def' does not see the force);
//   L (5 x 1) places the eigenvalues of A11 + L A211 (the sliding motion, A211 = the z_def row of A21) on a
//   5th-order Butterworth pattern of radius sliding_pole_radius (Ackermann in time-scaled coordinates,
//   checked by an eigenvalue solve); T_L = [[I5, [L 0]], [0, I2]] keeps B = [0; B2].
// Observer in those coordinates:   zeta_hat' = A zeta_hat + B rho - G_l e_y + G_n nu,  e_y = C zeta_hat - y_o,
//   G_l = [A12; A22 - A22s], A22s = -lambda I2,  G_n = [0; I2],
// so the error obeys e1' = A11 e1 (stable, independent of the fault) and e_y' = A21 e1 + A22s e_y + nu - B2 f.
// Injection (unit vector with a boundary layer, P_o = I in the scaled outputs):
//   nu = -rho_s e_y / (||e_y|| + delta).
// With delta = 0 this is ESP's discontinuous nu = -rho_s e_y/||e_y||: ideal sliding e_y = 0 is reached in
// finite time when rho_s > ||B2 f|| + ||A21 e1||, and then nu_eq = B2 f - A21 e1 -> B2 f. A sampled
// discontinuous injection chatters at the sample rate with an amplitude ~rho_s h, so a boundary layer
// delta > 0 is used (documented trade-off): inside ||e_y|| < delta the injection is the high-gain linear
// feedback k = rho_s / delta, e_y stays O(delta ||B2 f|| / rho_s) instead of 0, and
//   d_hat = nu + A22s e_y  (= B2 f exactly in steady state inside the layer, nu alone would be low by
//   lambda / (k + lambda))
// tracks B2 f through the first-order lag (k + lambda) / (s + k + lambda). Defaults: rho_s = 2 a_f (covers
// |f| up to 2 force_max), delta such that k h = 0.5 (h the substep: the held injection then converges
// monotonically in discrete time; k h must stay below 2 for stability), lambda = omega_wheel_hop.
// Equivalent injection and reconstruction: f_eq = low-pass_{tau_eq}( B2^+ d_hat ), with d_hat averaged over
// the substeps of each sample; u_f_eq = rho_eq + f_eq, where rho_eq is rho passed through the SAME linear
// chain (the layer lag and the tau_eq low-pass): since alpha is slow, lowpass(alpha rho) ~ alpha lowpass(rho),
// so dividing two equally filtered signals removes the lag-induced bias that dividing a filtered force by
// the unfiltered rho would leave (rho changes sign at wheel-hop frequency). Then
//   alpha_raw = u_f_eq / rho_eq while |rho_eq| >= rho_eps (held otherwise; docs/paper-notes.md 4.1), and
//   alpha_hat = low-pass_{alpha_filter_time}(alpha_raw).
// Discretisation: the linear part (observer plus the measurement filter of z_f) is discretised exactly by
// ZOH over substeps h = T / substeps; within a sample the inputs rho, z_def, z_s'' are interpolated linearly
// between the previous and the current sample (the value at each substep's midpoint is held: second-order
// accurate for the continuous plant), and nu is recomputed at the start of each substep and held. So the
// estimate after step(k) refers to the time of sample k, with no extra delay. Forward Euler is never used:
// A has undamped wheel-hop and road modes.
// Fixed-size Eigen matrices computed in the constructor: step() does not allocate. Eigen and the standard
// library only (no lti/lpv code, no GPL dependency).
#include <Eigen/Dense>
#include <string>

#include "lpvfe/estimation/baseline_road.h"
#include "lpvfe/estimation/derivative_filter.h"
#include "lpvfe/estimation/fault_estimator.h"
#include "lpvfe/estimation/online_damper_model.h"
#include "lpvfe/vehicle/parameters.h"

namespace lpvfe::estimation {

struct SlidingModeEstimatorOptions {
  double output_filter_bandwidth = 0.0;  // a_f, rad/s; 0: omega_wheel_hop
  double injection_margin = 2.0;         // rho_s = margin * a_f: the largest |f| the injection dominates is
                                         // margin * force_max; > 1
  double boundary_layer = 0.0;           // delta (scaled output error, 1 = one force_max of spring/inertia
                                         // force); 0: 2 rho_s h, i.e. layer gain k = rho_s / delta = 0.5 / h
  double output_error_pole = 0.0;        // lambda, 1/s: A22s = -lambda I; 0: omega_wheel_hop
  double sliding_pole_radius = 0.0;      // rad/s: radius of the sliding motion's Butterworth poles;
                                         // 0: 2 max(omega_body, the road model's rate)
  int substeps = 8;                      // ZOH substeps per sample, 1..1000
  double equivalent_injection_time = 0.0;  // tau_eq, s: low-pass giving nu_eq; 0: 1 / omega_wheel_hop
  double alpha_filter_time = 0.3;  // s: low-pass on alpha_raw; 0: none. 0.3 s: the EKF's default time
                                   // scale; 0.1 s doubles the rmse (noise / |rho| and rho's own errors)
  double rho_eps = 0.0;                    // N: frozen band |rho_eq| < rho_eps; 0: force_max / 10
  RateOptions rate;  // how the damper model gets z_def_dot (rate_estimator.h)
};

class SlidingModeEstimator final : public FaultEstimator {
 public:
  static constexpr int kStates = 7;        // xi
  static constexpr int kLinearStates = 8;  // xi_hat and the measurement filter state z_f
  static constexpr int kInputs = 5;        // rho, z_def, z_s'', nu (2)
  using StateVector = Eigen::Matrix<double, kLinearStates, 1>;

  // sample_time (s): the rate step() is called at; road: the road model (baseline_road.h). Throws
  // std::invalid_argument naming any bad value; std::runtime_error if the canonical-form design fails
  // (it cannot for a physical quarter-car: the checks guard the numerics).
  SlidingModeEstimator(const vehicle::VehicleParameters& vehicle, double sample_time, const BaselineRoad& road,
                       const SlidingModeEstimatorOptions& options = {});
  // The sine road model of angular frequency omega_road (rad/s, > 0).
  SlidingModeEstimator(const vehicle::VehicleParameters& vehicle, double sample_time, double omega_road,
                       const SlidingModeEstimatorOptions& options = {})
      : SlidingModeEstimator(vehicle, sample_time, BaselineRoad::sine(omega_road), options) {}

  std::string name() const override { return "smo"; }
  void reset() override;
  EstimatorOutput step(const SensorSample& sample) override;

  // Design results, for tests and inspection.
  double injectionGain() const { return rho_s_; }          // rho_s, 1/s (scaled outputs)
  double boundaryLayer() const { return delta_; }          // delta
  double layerGain() const { return rho_s_ / delta_; }     // k, 1/s
  double outputFilterBandwidth() const { return a_f_; }    // a_f, rad/s
  // Eigenvalues of the sliding motion A11 + L A211 (rad/s).
  const Eigen::VectorXcd& slidingPoles() const { return sliding_poles_; }
  double faultEstimate() const { return f_eq_; }           // f_eq = (alpha - 1) rho, lagged, N
  double rhoEquivalent() const { return rho_eq_; }         // rho_eq, N
  // Scaled output error of the last substep: ||e_y|| / delta < 1 means inside the boundary layer.
  double lastOutputErrorNorm() const { return last_error_norm_; }
  double rhoEps() const { return rho_eps_; }
  const SlidingModeEstimatorOptions& options() const { return options_; }

 private:
  SlidingModeEstimatorOptions options_;
  double rho_eps_;
  double a_f_ = 0.0, rho_s_ = 0.0, delta_ = 0.0, lambda_ = 0.0, force_scale_ = 0.0;
  Eigen::Matrix<double, kLinearStates, kLinearStates> phi_;  // ZOH over one substep
  Eigen::Matrix<double, kLinearStates, kInputs> gamma_;
  Eigen::Matrix<double, 2, kLinearStates> output_error_;     // e_y (scaled) = output_error_ * [xi; z_f] - y_scale * [z_def, 0]
  Eigen::Vector2d inverse_output_scale_;
  Eigen::RowVector2d fault_from_injection_;  // B2^+ * force_max: N per unit of scaled d_hat
  Eigen::VectorXcd sliding_poles_;
  double layer_decay_ = 0.0, eq_decay_ = 0.0, alpha_decay_ = 0.0;
  OnlineDamperModel damper_;
  StateVector state_;
  double previous_rho_ = 0.0, previous_z_def_ = 0.0, previous_zs_ddot_ = 0.0;
  double rho_layer_ = 0.0, rho_eq_ = 0.0, f_eq_ = 0.0, alpha_ = 1.0, last_error_norm_ = 0.0;
  bool initialised_ = false;
};

}  // namespace lpvfe::estimation
