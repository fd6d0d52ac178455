#include "estimation/baseline_models.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

#include "lpvfe/vehicle/quarter_car.h"

namespace lpvfe::estimation::detail {

std::string describeValue(const std::string& what, double value, const std::string& rule) {
  std::ostringstream text;
  text.precision(6);
  text << what << " = " << value << ' ' << rule;
  return text.str();
}

void requirePositive(const std::string& what, double value, bool allow_zero) {
  const bool ok = std::isfinite(value) && (allow_zero ? value >= 0.0 : value > 0.0);
  if (!ok) throw std::invalid_argument(describeValue(what, value, allow_zero ? "must be finite and >= 0." : "must be finite and > 0."));
}

void validateCommon(const std::string& estimator, const vehicle::VehicleParameters& vehicle, double sample_time,
                    const BaselineRoad& road) {
  const std::string prefix = estimator + ": ";
  requirePositive(prefix + "sample_time (s)", sample_time);
  std::ostringstream road_rate;  // not prefix + name: GCC 12 reports a false -Wrestrict on that concatenation
  road_rate << prefix << road.rateName();
  requirePositive(road_rate.str(), road.rate());
  requirePositive(prefix + "vehicle m_s (kg)", vehicle.corner.m_s);
  requirePositive(prefix + "vehicle m_us (kg)", vehicle.corner.m_us);
  requirePositive(prefix + "vehicle k_s (N/m)", vehicle.corner.k_s);
  requirePositive(prefix + "vehicle k_t (N/m)", vehicle.corner.k_t);
  requirePositive(prefix + "damper tau (s)", vehicle.damper.tau);
  requirePositive(prefix + "damper force range (N)", vehicle::forceRange(vehicle.damper));
}

RoadQuarterCar roadQuarterCar(const vehicle::CornerParameters& corner, const BaselineRoad& road) {
  const vehicle::QuarterCarMatrices q = vehicle::linearQuarterCarMatrices(corner);
  RoadQuarterCar m;
  m.A.setZero();
  m.A.topLeftCorner<4, 4>() = q.A;
  m.A.block<4, 1>(0, 4) = q.B1;  // z_r = first road-model state
  m.A.bottomRightCorner<2, 2>() = road.dynamics();
  m.B_force.setZero();
  m.B_force.head<4>() = q.B2;
  m.C.setZero();
  m.C.leftCols<4>() = q.C;
  m.D = q.D2;
  return m;
}

VehicleScales vehicleScales(const vehicle::VehicleParameters& vehicle) {
  const vehicle::QuarterCarModes modes = vehicle::quarterCarModes(vehicle.corner);
  const double force = vehicle::forceRange(vehicle.damper);
  return {force / vehicle.corner.k_s, modes.wheel_hop, modes.body, force};
}

Eigen::MatrixXd matrixExponential(const Eigen::MatrixXd& M) { return M.exp(); }

DiscreteNoiseModel vanLoan(const Eigen::MatrixXd& F, const Eigen::MatrixXd& GWGt, double T) {
  const Eigen::Index n = F.rows();
  Eigen::MatrixXd block = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  block.topLeftCorner(n, n) = -F * T;
  block.topRightCorner(n, n) = GWGt * T;
  block.bottomRightCorner(n, n) = F.transpose() * T;
  const Eigen::MatrixXd E = matrixExponential(block);
  // E = [[e^{-FT}, e^{-FT} Q_d], [0, e^{F^T T}]]: Phi = (E22)^T, Q_d = Phi * E12.
  DiscreteNoiseModel model;
  model.Phi = E.bottomRightCorner(n, n).transpose();
  model.Q = model.Phi * E.topRightCorner(n, n);
  model.Q = 0.5 * (model.Q + model.Q.transpose()).eval();
  return model;
}

Eigen::MatrixXd solveFilterRiccati(const Eigen::MatrixXd& Phi, const Eigen::MatrixXd& H, const Eigen::MatrixXd& Q,
                                   const Eigen::MatrixXd& R, const std::string& who) {
  const Eigen::Index n = Phi.rows();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  // The filtering DARE is the control DARE of (Phi^T, H^T): SDA with A0 = Phi^T, G0 = H^T R^-1 H, H0 = Q.
  Eigen::MatrixXd A = Phi.transpose();
  Eigen::MatrixXd G = H.transpose() * R.ldlt().solve(H);
  Eigen::MatrixXd X = Q;
  bool converged = false;
  for (int iteration = 0; iteration < 100 && !converged; ++iteration) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> W(I + G * X);
    const Eigen::MatrixXd WinvA = W.solve(A);
    const Eigen::MatrixXd WinvG = W.solve(G);
    const Eigen::MatrixXd X_next = X + A.transpose() * X * WinvA;
    G = G + A * WinvG * A.transpose();
    A = A * WinvA;
    G = 0.5 * (G + G.transpose()).eval();
    const Eigen::MatrixXd X_sym = 0.5 * (X_next + X_next.transpose());
    converged = (X_sym - X).norm() <= 1e-13 * X_sym.norm();
    X = X_sym;
    if (!X.allFinite()) break;
  }
  if (converged) {
    const Eigen::MatrixXd S = H * X * H.transpose() + R;
    const Eigen::MatrixXd step =
        Phi * X * Phi.transpose() - Phi * X * H.transpose() * S.ldlt().solve(H * X * Phi.transpose()) + Q;
    converged = (step - X).norm() <= 1e-8 * X.norm();
  }
  if (!converged) {
    throw std::runtime_error(who +
                             ": the discrete Riccati equation of the steady-state Kalman gain did not converge "
                             "(is the model detectable from z_def and z_s''?).");
  }
  return X;
}

}  // namespace lpvfe::estimation::detail
