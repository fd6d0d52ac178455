#include "lpvfe/estimation/sliding_mode_estimator.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "estimation/baseline_models.h"

namespace lpvfe::estimation {
namespace {

constexpr const char* kWho = "SlidingModeEstimator";

const SlidingModeEstimatorOptions& validated(const SlidingModeEstimatorOptions& o,
                                             const vehicle::VehicleParameters& vehicle, double sample_time,
                                             const BaselineRoad& road) {
  detail::validateCommon(kWho, vehicle, sample_time, road);
  const std::string prefix = std::string(kWho) + ": ";
  detail::requirePositive(prefix + "output_filter_bandwidth (rad/s)", o.output_filter_bandwidth, true);
  if (!(std::isfinite(o.injection_margin) && o.injection_margin > 1.0)) {
    throw std::invalid_argument(detail::describeValue(
        prefix + "injection_margin", o.injection_margin,
        "must be > 1 (the injection must dominate the largest fault force, force_max)."));
  }
  detail::requirePositive(prefix + "boundary_layer", o.boundary_layer, true);
  detail::requirePositive(prefix + "output_error_pole (1/s)", o.output_error_pole, true);
  detail::requirePositive(prefix + "sliding_pole_radius (rad/s)", o.sliding_pole_radius, true);
  if (o.substeps < 1 || o.substeps > 1000) {
    throw std::invalid_argument(
        detail::describeValue(prefix + "substeps", static_cast<double>(o.substeps), "must be in 1..1000."));
  }
  detail::requirePositive(prefix + "equivalent_injection_time (s)", o.equivalent_injection_time, true);
  detail::requirePositive(prefix + "alpha_filter_time (s)", o.alpha_filter_time, true);
  detail::requirePositive(prefix + "rho_eps (N)", o.rho_eps, true);
  return o;
}

// L such that A11 + L c has the n-th order Butterworth poles of the given radius (the dual of Ackermann's
// formula for the single-output pair (A11, c)). Time is scaled by the radius first so that the
// observability matrix's powers stay O(1).
Eigen::VectorXd placeSlidingPoles(const Eigen::MatrixXd& A11, const Eigen::RowVectorXd& c, double radius,
                                  std::vector<std::complex<double>>& desired) {
  const Eigen::Index n = A11.rows();
  const Eigen::MatrixXd F = A11.transpose() / radius;
  const Eigen::VectorXd g = c.transpose();
  Eigen::MatrixXd W(n, n);
  Eigen::VectorXd column = g;
  for (Eigen::Index i = 0; i < n; ++i) {
    W.col(i) = column;
    column = F * column;
  }
  desired.clear();
  std::vector<std::complex<double>> poly{1.0};  // descending coefficients of prod (s - p_i), unit radius
  for (Eigen::Index i = 0; i < n; ++i) {
    const double angle = std::numbers::pi / 2.0 + std::numbers::pi * (2.0 * static_cast<double>(i) + 1.0) /
                                                      (2.0 * static_cast<double>(n));
    const std::complex<double> p = std::polar(1.0, angle);
    desired.push_back(radius * p);
    std::vector<std::complex<double>> next(poly.size() + 1, 0.0);
    for (std::size_t k = 0; k < poly.size(); ++k) {
      next[k] += poly[k];
      next[k + 1] -= p * poly[k];
    }
    poly = next;
  }
  Eigen::MatrixXd phi = Eigen::MatrixXd::Identity(n, n);
  for (std::size_t k = 1; k < poly.size(); ++k) {
    phi = (phi * F).eval() + poly[k].real() * Eigen::MatrixXd::Identity(n, n);
  }
  Eigen::VectorXd last = Eigen::VectorXd::Zero(n);
  last(n - 1) = 1.0;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(W.transpose());
  if (!lu.isInvertible()) {
    throw std::runtime_error(std::string(kWho) +
                             ": the sliding motion is not observable from z_def (an invariant zero of the "
                             "fault channel); the canonical-form design fails.");
  }
  const Eigen::RowVectorXd K = (lu.solve(last)).transpose() * phi;
  return -(radius * K).transpose();
}

}  // namespace

SlidingModeEstimator::SlidingModeEstimator(const vehicle::VehicleParameters& vehicle, double sample_time,
                                           const BaselineRoad& road_model, const SlidingModeEstimatorOptions& options)
    : options_(validated(options, vehicle, sample_time, road_model)),
      rho_eps_(options.rho_eps > 0.0 ? options.rho_eps : vehicle::forceRange(vehicle.damper) / 10.0),
      damper_(vehicle.damper, options.rate, sample_time) {
  const detail::RoadQuarterCar road = detail::roadQuarterCar(vehicle.corner, road_model);
  const detail::VehicleScales scales = detail::vehicleScales(vehicle);
  const double h = sample_time / options.substeps;
  a_f_ = options.output_filter_bandwidth > 0.0 ? options.output_filter_bandwidth : scales.wheel_hop;
  rho_s_ = options.injection_margin * a_f_;
  delta_ = options.boundary_layer > 0.0 ? options.boundary_layer : 2.0 * rho_s_ * h;
  lambda_ = options.output_error_pole > 0.0 ? options.output_error_pole : scales.wheel_hop;
  const double radius = options.sliding_pole_radius > 0.0 ? options.sliding_pole_radius
                                                           : 2.0 * std::max(scales.body, road_model.rate());
  const double tau_eq = options.equivalent_injection_time > 0.0 ? options.equivalent_injection_time
                                                                : 1.0 / scales.wheel_hop;
  force_scale_ = scales.force;

  // Plant xi = [z_s, z_s', z_us, z_us', z_r, z_r', z_f] with the output filter z_f' = a_f (z_s'' - z_f).
  constexpr int n = kStates;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd B = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(2, n);
  A.topLeftCorner(6, 6) = road.A;
  A.block(6, 0, 1, 6) = a_f_ * road.C.row(1);
  A(6, 6) = -a_f_;
  B.head(6) = road.B_force;
  B(6) = a_f_ * road.D(1);
  C.block(0, 0, 1, 6) = road.C.row(0);
  C(1, 6) = 1.0;

  // Scaling: xi = Sx xi_s, y_o = Sy y_s, u = force_max u_s.
  const double s_p = scales.position, s_v = scales.position * scales.wheel_hop;
  const double s_a = scales.force / vehicle.corner.m_s;
  Eigen::VectorXd sx(n);
  sx << s_p, s_v, s_p, s_v, s_p, s_v, s_a;
  const Eigen::Vector2d sy(s_p, s_a);
  const Eigen::MatrixXd As = sx.cwiseInverse().asDiagonal() * A * sx.asDiagonal();
  const Eigen::VectorXd Bs = sx.cwiseInverse().asDiagonal() * B * scales.force;
  const Eigen::MatrixXd Cs = sy.cwiseInverse().asDiagonal() * C * sx.asDiagonal();

  // T_c = [N^T; C]: C becomes [0 I2].
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(Cs.transpose());
  const Eigen::MatrixXd Q = qr.householderQ();
  Eigen::MatrixXd Tc(n, n);
  Tc.topRows(n - 2) = Q.rightCols(n - 2).transpose();
  Tc.bottomRows(2) = Cs;
  // T_d: removes the fault from the unmeasured coordinates.
  const Eigen::VectorXd Bc = Tc * Bs;
  const Eigen::VectorXd B1 = Bc.head(n - 2);
  const Eigen::Vector2d B2 = Bc.tail(2);
  if (!(B2.norm() > 0.0) || std::abs(B2(0)) > 1e-12 * B2.norm()) {
    throw std::runtime_error(std::string(kWho) + ": C B must be [0; b0] (z_def' cannot see the damper force).");
  }
  Eigen::MatrixXd Td = Eigen::MatrixXd::Identity(n, n);
  Td.topRightCorner(n - 2, 2) = -B1 * B2.transpose() / B2.squaredNorm();
  Eigen::MatrixXd T = Td * Tc;
  Eigen::MatrixXd Ad = T * As * T.inverse();
  // Sliding motion A11 + L A211 with A211 the z_def row of A21.
  const Eigen::MatrixXd A11 = Ad.topLeftCorner(n - 2, n - 2);
  const Eigen::RowVectorXd A211 = Ad.block(n - 2, 0, 1, n - 2);
  std::vector<std::complex<double>> desired;
  const Eigen::VectorXd L = placeSlidingPoles(A11, A211, radius, desired);
  Eigen::MatrixXd TL = Eigen::MatrixXd::Identity(n, n);
  TL.block(0, n - 2, n - 2, 1) = L;
  T = (TL * T).eval();
  const Eigen::MatrixXd Tinv = T.inverse();
  const Eigen::MatrixXd Acan = T * As * Tinv;
  sliding_poles_ = Eigen::EigenSolver<Eigen::MatrixXd>(Acan.topLeftCorner(n - 2, n - 2)).eigenvalues();
  for (const std::complex<double>& p : desired) {
    double closest = std::numeric_limits<double>::infinity();
    for (Eigen::Index i = 0; i < sliding_poles_.size(); ++i) closest = std::min(closest, std::abs(sliding_poles_(i) - p));
    if (!(closest <= 1e-5 * radius)) {
      throw std::runtime_error(detail::describeValue(std::string(kWho) + ": sliding-motion pole placement missed by",
                                                     closest, "rad/s (ill-conditioned canonical form)."));
    }
  }
  const Eigen::Vector2d Bcan = (T * Bs).tail(2);

  // Gains in canonical coordinates, then back to the scaled and the physical coordinates.
  Eigen::MatrixXd Gl_can(n, 2);
  Gl_can.topRows(n - 2) = Acan.topRightCorner(n - 2, 2);
  Gl_can.bottomRows(2) = Acan.bottomRightCorner(2, 2) + lambda_ * Eigen::Matrix2d::Identity();
  Eigen::MatrixXd Gn_can = Eigen::MatrixXd::Zero(n, 2);
  Gn_can.bottomRows(2).setIdentity();
  const Eigen::MatrixXd Gl = sx.asDiagonal() * (Tinv * Gl_can) * sy.cwiseInverse().asDiagonal();  // per y_o
  const Eigen::MatrixXd Gn = sx.asDiagonal() * (Tinv * Gn_can);  // per unit of scaled nu (1/s)

  // Linear part with the measurement filter: w = [xi_hat; z_f_meas], inputs [rho, z_def, z_s'', nu_s(2)].
  constexpr int m = kLinearStates, r = kInputs;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(m + r, m + r);
  M.topLeftCorner(n, n) = A - Gl * C;
  M.block(0, n, n, 1) = Gl.col(1);  // the measured z_f is an output of the filter state
  M(n, n) = -a_f_;
  M.block(0, m, n, 1) = B;          // rho
  M.block(0, m + 1, n, 1) = Gl.col(0);  // z_def
  M(n, m + 2) = a_f_;               // z_s'' into the measurement filter
  M.block(0, m + 3, n, 2) = Gn;
  const Eigen::MatrixXd E = detail::matrixExponential(M * h);
  phi_ = E.topLeftCorner(m, m);
  gamma_ = E.topRightCorner(m, r);

  inverse_output_scale_ = sy.cwiseInverse();
  output_error_.setZero();
  output_error_.block(0, 0, 1, n) = C.row(0) / s_p;
  output_error_(1, n - 1) = 1.0 / s_a;
  output_error_(1, n) = -1.0 / s_a;
  fault_from_injection_ = Bcan.transpose() / Bcan.squaredNorm() * scales.force;

  layer_decay_ = std::exp(-(rho_s_ / delta_ + lambda_) * sample_time);
  eq_decay_ = std::exp(-sample_time / tau_eq);
  alpha_decay_ = options.alpha_filter_time > 0.0 ? std::exp(-sample_time / options.alpha_filter_time) : 0.0;
  reset();
}

void SlidingModeEstimator::reset() {
  damper_.reset();
  state_.setZero();
  previous_rho_ = previous_z_def_ = previous_zs_ddot_ = 0.0;
  rho_layer_ = rho_eq_ = f_eq_ = last_error_norm_ = 0.0;
  alpha_ = 1.0;
  initialised_ = false;
}

EstimatorOutput SlidingModeEstimator::step(const SensorSample& raw) {
  EstimatorOutput out;
  const double rho = damper_.step(raw);
  const SensorSample& sample = damper_.aligned();  // the sample rho belongs to (rate_estimator.h)
  out.z_def_dot = sample.z_def_dot;
  out.rho = rho;
  if (!initialised_) {
    // At rest with the measured deflection in z_s; the filter and its model start on the measured z_s''.
    state_.setZero();
    state_(0) = sample.z_def;
    state_(kStates - 1) = sample.zs_ddot;
    state_(kStates) = sample.zs_ddot;
    previous_rho_ = rho;
    previous_z_def_ = sample.z_def;
    previous_zs_ddot_ = sample.zs_ddot;
    initialised_ = true;
    out.alpha_hat = alpha_;
    return out;
  }
  const int substeps = options_.substeps;
  const double inv = 1.0 / substeps;
  double injection_sum = 0.0;  // sum of B2^+ d_hat over the substeps, scaled force
  Eigen::Matrix<double, kInputs, 1> input;
  for (int j = 0; j < substeps; ++j) {
    const double start = j * inv, mid = (j + 0.5) * inv;
    const double z_def_start = previous_z_def_ + start * (sample.z_def - previous_z_def_);
    Eigen::Vector2d error = output_error_ * state_;
    error(0) -= z_def_start * inverse_output_scale_(0);
    const double norm = error.norm();
    last_error_norm_ = norm;
    const Eigen::Vector2d nu = (-rho_s_ / (norm + delta_)) * error;
    injection_sum += fault_from_injection_ * (nu - lambda_ * error);  // d_hat = nu + A22s e_y
    input << previous_rho_ + mid * (rho - previous_rho_), previous_z_def_ + mid * (sample.z_def - previous_z_def_),
        previous_zs_ddot_ + mid * (sample.zs_ddot - previous_zs_ddot_), nu;
    state_ = phi_ * state_ + gamma_ * input;
  }
  // The injection averaged over [t_{k-1}, t_k] belongs to the interval's midpoint: rho's replica is fed the
  // interval mean of rho too.
  const double rho_mid = 0.5 * (previous_rho_ + rho);
  rho_layer_ = layer_decay_ * rho_layer_ + (1.0 - layer_decay_) * rho_mid;
  rho_eq_ = eq_decay_ * rho_eq_ + (1.0 - eq_decay_) * rho_layer_;
  f_eq_ = eq_decay_ * f_eq_ + (1.0 - eq_decay_) * injection_sum * inv;
  previous_rho_ = rho;
  previous_z_def_ = sample.z_def;
  previous_zs_ddot_ = sample.zs_ddot;

  out.alpha_updating = std::abs(rho_eq_) >= rho_eps_;
  if (out.alpha_updating) alpha_ = alpha_decay_ * alpha_ + (1.0 - alpha_decay_) * ((rho_eq_ + f_eq_) / rho_eq_);
  out.alpha_hat = alpha_;
  return out;
}

}  // namespace lpvfe::estimation
