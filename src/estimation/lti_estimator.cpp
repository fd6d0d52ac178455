#include "lpvfe/estimation/lti_estimator.h"

#include <cmath>

#include "estimation/baseline_models.h"

namespace lpvfe::estimation {
namespace {

constexpr const char* kWho = "LtiEstimator";

const LtiEstimatorOptions& validated(const LtiEstimatorOptions& o, const vehicle::VehicleParameters& vehicle,
                                     double sample_time, const BaselineRoad& road) {
  detail::validateCommon(kWho, vehicle, sample_time, road);
  const std::string prefix = std::string(kWho) + ": ";
  detail::requirePositive(prefix + "force_noise_intensity (N^2/s)", o.force_noise_intensity, true);
  detail::requirePositive(prefix + "road_noise (m/sqrt(s))", o.road_noise, true);
  detail::requirePositive(prefix + "z_def_noise (m)", o.z_def_noise);
  detail::requirePositive(prefix + "zs_ddot_noise (m/s^2)", o.zs_ddot_noise);
  detail::requirePositive(prefix + "rho_eps (N)", o.rho_eps, true);
  detail::requirePositive(prefix + "alpha_filter_time (s)", o.alpha_filter_time, true);
  return o;
}

}  // namespace

LtiEstimator::LtiEstimator(const vehicle::VehicleParameters& vehicle, double sample_time, const BaselineRoad& road_model,
                           const LtiEstimatorOptions& options)
    : options_(validated(options, vehicle, sample_time, road_model)),
      rho_eps_(options.rho_eps > 0.0 ? options.rho_eps : vehicle::forceRange(vehicle.damper) / 10.0),
      damper_(vehicle.damper, options.rate, sample_time),
      alpha_filter_decay_(options.alpha_filter_time > 0.0 ? std::exp(-sample_time / options.alpha_filter_time) : 0.0) {
  const detail::RoadQuarterCar road = detail::roadQuarterCar(vehicle.corner, road_model);
  const detail::VehicleScales scales = detail::vehicleScales(vehicle);
  // Reorder [x(4), z_r, z_r'] + f into [x(4), f, z_r, z_r'].
  const int order[6] = {0, 1, 2, 3, 5, 6};
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(kStates, kStates);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(2, kStates);
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) F(order[i], order[j]) = road.A(i, j);
    F(order[i], kForceIndex) = road.B_force(i);
    for (int r = 0; r < 2; ++r) H(r, order[i]) = road.C(r, i);
  }
  H(0, kForceIndex) = road.D(0);  // element-wise: GCC 12 misreports a vectorised copy into a dynamic column
  H(1, kForceIndex) = road.D(1);

  const double q_force = options.force_noise_intensity > 0.0
                             ? options.force_noise_intensity
                             : scales.force * scales.force * scales.wheel_hop;
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(kStates, kStates);
  W(kForceIndex, kForceIndex) = q_force;
  W(5, 5) = options.road_noise * options.road_noise;
  W(6, 6) = std::pow(options.road_noise * road_model.rate(), 2);
  const detail::DiscreteNoiseModel discrete = detail::vanLoan(F, W, sample_time);
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(2, 2);
  R(0, 0) = options.z_def_noise * options.z_def_noise;
  R(1, 1) = options.zs_ddot_noise * options.zs_ddot_noise;

  const Eigen::MatrixXd P = detail::solveFilterRiccati(discrete.Phi, H, discrete.Q, R, kWho);
  const Eigen::MatrixXd S = H * P * H.transpose() + R;
  gain_ = (P * H.transpose()) * S.inverse();
  phi_ = discrete.Phi;
  output_ = H;
  reset();
}

void LtiEstimator::reset() {
  damper_.reset();
  prediction_.setZero();
  estimate_.setZero();
  initialised_ = false;
  alpha_ = 1.0;
}

EstimatorOutput LtiEstimator::step(const SensorSample& raw) {
  EstimatorOutput out;
  out.rho = damper_.step(raw);
  const SensorSample& sample = damper_.aligned();  // the sample rho belongs to (rate_estimator.h)
  out.z_def_dot = sample.z_def_dot;
  const Eigen::Vector2d y(sample.z_def, sample.zs_ddot);
  if (!initialised_) {
    // At rest with the measured deflection (all of it in z_s) and a healthy force.
    prediction_.setZero();
    prediction_(0) = sample.z_def;
    prediction_(kForceIndex) = out.rho;
    initialised_ = true;
  }
  estimate_.noalias() = prediction_ + gain_ * (y - output_ * prediction_);
  prediction_.noalias() = phi_ * estimate_;

  out.alpha_updating = std::abs(out.rho) >= rho_eps_;
  if (out.alpha_updating) {
    alpha_ = alpha_filter_decay_ * alpha_ + (1.0 - alpha_filter_decay_) * (estimate_(kForceIndex) / out.rho);
  }
  out.alpha_hat = alpha_;
  return out;
}

}  // namespace lpvfe::estimation
