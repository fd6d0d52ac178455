#include "lpvfe/estimation/kalman_estimator.h"

#include <cmath>

#include "estimation/baseline_models.h"

namespace lpvfe::estimation {
namespace {

constexpr const char* kWho = "KalmanEstimator";

const KalmanEstimatorOptions& validated(const KalmanEstimatorOptions& o, const vehicle::VehicleParameters& vehicle,
                                        double sample_time, const BaselineRoad& road) {
  detail::validateCommon(kWho, vehicle, sample_time, road);
  const std::string prefix = std::string(kWho) + ": ";
  detail::requirePositive(prefix + "alpha_noise_intensity (1/s)", o.alpha_noise_intensity);
  detail::requirePositive(prefix + "force_noise_intensity (N^2 s)", o.force_noise_intensity, true);
  detail::requirePositive(prefix + "road_noise (m/sqrt(s))", o.road_noise, true);
  detail::requirePositive(prefix + "z_def_noise (m)", o.z_def_noise);
  detail::requirePositive(prefix + "zs_ddot_noise (m/s^2)", o.zs_ddot_noise);
  detail::requirePositive(prefix + "initial_alpha_std", o.initial_alpha_std);
  detail::requirePositive(prefix + "rho_eps (N)", o.rho_eps, true);
  return o;
}

// [x(4), z_r, z_r'] of RoadQuarterCar -> [x(4), alpha, z_r, z_r'].
constexpr int kOrder[6] = {0, 1, 2, 3, 5, 6};

}  // namespace

KalmanEstimator::KalmanEstimator(const vehicle::VehicleParameters& vehicle, double sample_time, const BaselineRoad& road_model,
                                 const KalmanEstimatorOptions& options)
    : options_(validated(options, vehicle, sample_time, road_model)),
      rho_eps_(options.rho_eps > 0.0 ? options.rho_eps : vehicle::forceRange(vehicle.damper) / 10.0),
      damper_(vehicle.damper, options.rate, sample_time) {
  const detail::RoadQuarterCar road = detail::roadQuarterCar(vehicle.corner, road_model);
  const detail::VehicleScales scales = detail::vehicleScales(vehicle);

  Eigen::MatrixXd F0 = Eigen::MatrixXd::Zero(kStates, kStates);
  Eigen::MatrixXd F1 = Eigen::MatrixXd::Zero(kStates, kStates);  // the alpha column: B2
  Eigen::MatrixXd G_force = Eigen::MatrixXd::Zero(kStates, 1);
  output0_.setZero();
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) F0(kOrder[i], kOrder[j]) = road.A(i, j);
    F1(kOrder[i], kAlphaIndex) = road.B_force(i);
    G_force(kOrder[i], 0) = road.B_force(i);
    for (int r = 0; r < 2; ++r) output0_(r, kOrder[i]) = road.C(r, i);
  }
  output_alpha_ = road.D;

  const double force_intensity = options.force_noise_intensity > 0.0
                                     ? options.force_noise_intensity
                                     : std::pow(0.02 * scales.force, 2) / scales.wheel_hop;
  Eigen::MatrixXd GWGt = force_intensity * G_force * G_force.transpose();
  GWGt(kAlphaIndex, kAlphaIndex) += options.alpha_noise_intensity;
  GWGt(5, 5) += options.road_noise * options.road_noise;
  GWGt(6, 6) += std::pow(options.road_noise * road_model.rate(), 2);

  // Phi and Q_d are affine / quadratic in rho (see the header): three Van Loan evaluations give them exactly.
  const double r = scales.force;
  const detail::DiscreteNoiseModel at0 = detail::vanLoan(F0, GWGt, sample_time);
  const detail::DiscreteNoiseModel atPlus = detail::vanLoan(F0 + r * F1, GWGt, sample_time);
  const detail::DiscreteNoiseModel atMinus = detail::vanLoan(F0 - r * F1, GWGt, sample_time);
  phi0_ = at0.Phi;
  phi1_ = (atPlus.Phi - atMinus.Phi) / (2.0 * r);
  q0_ = at0.Q;
  q1_ = (atPlus.Q - atMinus.Q) / (2.0 * r);
  q2_ = (atPlus.Q + atMinus.Q - 2.0 * at0.Q) / (2.0 * r * r);
  // alpha' = 0 exactly: remove the round-off of the exponentials from alpha's row (else alpha would drift by
  // ~1e-15 per sample while it is held).
  phi0_.row(kAlphaIndex).setZero();
  phi0_(kAlphaIndex, kAlphaIndex) = 1.0;
  phi1_.row(kAlphaIndex).setZero();

  measurement_covariance_.setZero();
  measurement_covariance_(0, 0) = options.z_def_noise * options.z_def_noise;
  measurement_covariance_(1, 1) = options.zs_ddot_noise * options.zs_ddot_noise;

  const double position = scales.position;
  initial_covariance_.setZero();
  initial_covariance_.diagonal() << position * position, std::pow(position * scales.body, 2), position * position,
      std::pow(position * scales.body, 2), options.initial_alpha_std * options.initial_alpha_std, position * position,
      std::pow(position * road_model.rate(), 2);
  reset();
}

void KalmanEstimator::reset() {
  damper_.reset();
  state_.setZero();
  state_(kAlphaIndex) = 1.0;
  covariance_ = initial_covariance_;
  previous_rho_ = 0.0;
  initialised_ = false;
}

double KalmanEstimator::alphaStd() const { return std::sqrt(covariance_(kAlphaIndex, kAlphaIndex)); }

EstimatorOutput KalmanEstimator::step(const SensorSample& raw) {
  EstimatorOutput out;
  const double rho = damper_.step(raw);
  const SensorSample& sample = damper_.aligned();  // the sample rho belongs to (rate_estimator.h)
  out.z_def_dot = sample.z_def_dot;
  out.rho = rho;
  if (!initialised_) {
    state_.setZero();
    state_(0) = sample.z_def;  // at rest, the measured deflection in z_s
    state_(kAlphaIndex) = 1.0;
    covariance_ = initial_covariance_;
    initialised_ = true;
  } else {
    const double rho_mid = 0.5 * (previous_rho_ + rho);
    const StateMatrix phi = phi0_ + rho_mid * phi1_;
    state_ = phi * state_;  // aliasing-safe: Eigen evaluates a product into a temporary (fixed size, on the stack)
    covariance_ = phi * covariance_ * phi.transpose() + q0_ + rho_mid * q1_ + (rho_mid * rho_mid) * q2_;
  }
  previous_rho_ = rho;

  Eigen::Matrix<double, 2, kStates> H = output0_;
  H.col(kAlphaIndex) = rho * output_alpha_;
  const Eigen::Matrix<double, kStates, 2> PHt = covariance_ * H.transpose();
  const Eigen::Matrix2d S = H * PHt + measurement_covariance_;
  Eigen::Matrix<double, kStates, 2> K = PHt * S.inverse();
  out.alpha_updating = std::abs(rho) >= rho_eps_;
  if (!out.alpha_updating) K.row(kAlphaIndex).setZero();
  const Eigen::Vector2d innovation = Eigen::Vector2d(sample.z_def, sample.zs_ddot) - H * state_;
  state_ += K * innovation;
  const StateMatrix IKH = StateMatrix::Identity() - K * H;
  covariance_ = IKH * covariance_ * IKH.transpose() + K * measurement_covariance_ * K.transpose();
  covariance_ = 0.5 * (covariance_ + covariance_.transpose()).eval();

  out.alpha_hat = state_(kAlphaIndex);
  return out;
}

}  // namespace lpvfe::estimation
