#pragma once
// The three baseline fault estimators the LPV observer is compared with, behind one factory:
//   "smo"  SlidingModeEstimator  (sliding_mode_estimator.h): Edwards-Spurgeon equivalent output injection
//   "ekf"  KalmanEstimator       (kalman_estimator.h): Kalman filter with alpha as a random-walk state
//   "lti"  LtiEstimator          (lti_estimator.h): constant-gain Kalman observer of the additive force
// Each is built with its documented default options, which scale with the vehicle (no hand tuning for
// another car). sample_time (s) is the rate step() will be called at; road is the road model the LPV
// observer is told (baseline_road.h: the gains file's sine or first-order model). rho_eps (N, >= 0): the band
// |rho| < rho_eps where alpha is held; pass the gains file's, so that every estimator of a run holds alpha
// in the same band (0: each baseline's default, a tenth of the damper's force range).
#include <memory>
#include <string>
#include <vector>

#include "lpvfe/estimation/baseline_road.h"
#include "lpvfe/estimation/fault_estimator.h"
#include "lpvfe/vehicle/parameters.h"

namespace lpvfe::estimation {

// {"smo", "ekf", "lti"}.
std::vector<std::string> baselineNames();

// Throws std::invalid_argument naming the unknown name and the known ones, or a bad argument.
std::unique_ptr<FaultEstimator> makeBaseline(const std::string& name, const vehicle::VehicleParameters& vehicle,
                                             double sample_time, const BaselineRoad& road, double rho_eps = 0.0);
// The sine road model of angular frequency omega_road (rad/s, > 0).
inline std::unique_ptr<FaultEstimator> makeBaseline(const std::string& name, const vehicle::VehicleParameters& vehicle,
                                                    double sample_time, double omega_road, double rho_eps = 0.0) {
  return makeBaseline(name, vehicle, sample_time, BaselineRoad::sine(omega_road), rho_eps);
}

}  // namespace lpvfe::estimation
