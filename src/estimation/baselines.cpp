#include "lpvfe/estimation/baselines.h"

#include <stdexcept>

#include "lpvfe/estimation/kalman_estimator.h"
#include "lpvfe/estimation/lti_estimator.h"
#include "lpvfe/estimation/sliding_mode_estimator.h"

namespace lpvfe::estimation {

std::vector<std::string> baselineNames() { return {"smo", "ekf", "lti"}; }

std::unique_ptr<FaultEstimator> makeBaseline(const std::string& name, const vehicle::VehicleParameters& vehicle,
                                             double sample_time, const BaselineRoad& road, double rho_eps) {
  if (name == "smo") {
    SlidingModeEstimatorOptions options;
    options.rho_eps = rho_eps;
    return std::make_unique<SlidingModeEstimator>(vehicle, sample_time, road, options);
  }
  if (name == "ekf") {
    KalmanEstimatorOptions options;
    options.rho_eps = rho_eps;
    return std::make_unique<KalmanEstimator>(vehicle, sample_time, road, options);
  }
  if (name == "lti") {
    LtiEstimatorOptions options;
    options.rho_eps = rho_eps;
    return std::make_unique<LtiEstimator>(vehicle, sample_time, road, options);
  }
  std::string message = "Unknown baseline estimator '";
  message += name;
  message += "' (known:";
  for (const std::string& known : baselineNames()) {
    message += ' ';
    message += known;
  }
  message += ").";
  throw std::invalid_argument(message);
}

}  // namespace lpvfe::estimation
