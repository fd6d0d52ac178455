#include "lpvfe/lpv/augmented_model.h"

#include <sstream>
#include <stdexcept>

#include "lpvfe/vehicle/quarter_car.h"

namespace lpvfe::lpv {

RoadModel sineRoadModel(double omega) {
  if (!(omega > 0.0)) {
    std::ostringstream message;
    message << "sine road model: omega must be > 0 rad/s, got " << omega;
    throw std::invalid_argument(message.str());
  }
  RoadModel road;
  road.kind = io::RoadKind::kSine;
  road.A_mw.resize(2, 2);
  road.A_mw << 0.0, 1.0, -omega * omega, 0.0;
  road.height = Eigen::RowVector2d(1.0, 0.0);
  return road;
}

RoadModel firstOrderRoadModel(double corner) {
  if (!(corner > 0.0)) {
    std::ostringstream message;
    message << "first-order road model: corner must be > 0 rad/s, got " << corner;
    throw std::invalid_argument(message.str());
  }
  RoadModel road;
  road.kind = io::RoadKind::kFirstOrder;
  road.A_mw = Eigen::MatrixXd::Constant(1, 1, -corner);
  road.height = Eigen::RowVectorXd::Ones(1);
  return road;
}

AugmentedModel buildAugmentedModel(const vehicle::CornerParameters& corner, const RoadModel& road,
                                   const NoiseWeights& noise) {
  const int road_states = static_cast<int>(road.A_mw.rows());
  if (road_states < 1 || road.A_mw.cols() != road_states || road.height.size() != road_states) {
    std::ostringstream message;
    message << "road model '" << io::toName(road.kind) << "': A_mw must be square and match the height row";
    throw std::invalid_argument(message.str());
  }
  const vehicle::QuarterCarMatrices q = vehicle::linearQuarterCarMatrices(corner);
  const int n = 5 + road_states;
  const int alpha = 4;
  AugmentedModel m;
  m.alpha_index = alpha;
  m.road = road;
  m.corner = corner;
  m.noise = noise;

  m.A0 = Eigen::MatrixXd::Zero(n, n);
  m.A0.topLeftCorner(4, 4) = q.A;
  m.A0.block(0, 5, 4, road_states) = q.B1 * road.height;  // the road model's height drives the tyre
  m.A0.bottomRightCorner(road_states, road_states) = road.A_mw;
  m.A1 = Eigen::MatrixXd::Zero(n, n);
  m.A1.block(0, alpha, 4, 1) = q.B2;  // B2 rho alpha

  m.C0 = Eigen::MatrixXd::Zero(2, n);
  m.C0.leftCols(4) = q.C;
  m.C1 = Eigen::MatrixXd::Zero(2, n);
  m.C1.col(alpha) = q.D2;  // D2 rho alpha

  m.B_w = Eigen::MatrixXd::Zero(n, 1);
  m.B_w.topRows(4) = q.B1;
  m.D_w = Eigen::MatrixXd::Zero(2, 1);

  // nu = [nu_road (one per road state); nu_z_def; nu_zs_ddot; nu_force]
  m.B_nu = Eigen::MatrixXd::Zero(n, road_states + 3);
  m.B_nu.block(5, 0, road_states, road_states) = noise.road_height * Eigen::MatrixXd::Identity(road_states, road_states);
  m.B_nu.block(0, road_states + 2, 4, 1) = noise.damper_force * q.B2;
  m.D_nu = Eigen::MatrixXd::Zero(2, road_states + 3);
  m.D_nu(0, road_states) = noise.z_def;
  m.D_nu(1, road_states + 1) = noise.zs_ddot;
  m.D_nu.block(0, road_states + 2, 2, 1) = noise.damper_force * q.D2;

  m.E = Eigen::RowVectorXd::Zero(n);
  m.E(alpha) = 1.0;
  m.T = Eigen::MatrixXd::Identity(n, n);
  m.T(alpha, alpha) = -1.0;
  return m;
}

}  // namespace lpvfe::lpv
