#include "lpvfe/estimation/baselines.h"

#include <stdexcept>

#include "lpvfe/estimation/kalman_estimator.h"
#include "lpvfe/estimation/lti_estimator.h"
#include "lpvfe/estimation/sliding_mode_estimator.h"

namespace lpvfe::estimation {

std::vector<std::string> baselineNames() { return {"smo", "ekf", "lti"}; }

std::unique_ptr<FaultEstimator> makeBaseline(const std::string& name, const vehicle::VehicleParameters& vehicle,
                                             double sample_time, double omega_road) {
  if (name == "smo") return std::make_unique<SlidingModeEstimator>(vehicle, sample_time, omega_road);
  if (name == "ekf") return std::make_unique<KalmanEstimator>(vehicle, sample_time, omega_road);
  if (name == "lti") return std::make_unique<LtiEstimator>(vehicle, sample_time, omega_road);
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
