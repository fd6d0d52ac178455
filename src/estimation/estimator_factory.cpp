#include "lpvfe/estimation/estimator_factory.h"

#include "lpvfe/error.h"
#include "lpvfe/estimation/baselines.h"
#include "lpvfe/estimation/lpv_observer.h"

namespace lpvfe::estimation {

std::vector<std::string> estimatorNames() { return {"lpv", "smo", "ekf", "lti"}; }

std::vector<std::unique_ptr<FaultEstimator>> makeEstimators(const std::vector<std::string>& names, const io::GainsFile& gains) {
  std::vector<std::unique_ptr<FaultEstimator>> estimators;
  const double omega = gains.roadKind() == io::RoadKind::kSine ? gains.road_parameter : 0.0;
  for (const std::string& name : names) {
    if (name == "lpv") {
      estimators.push_back(std::make_unique<LpvObserver>(gains));
    } else if (name == "smo" || name == "ekf" || name == "lti") {
      if (omega <= 0.0) {
        throw InputError("estimator '" + name + "' needs a sine road model; " + gains.source + " has '" + io::toName(gains.road_model) + "'");
      }
      estimators.push_back(makeBaseline(name, gains.vehicle, gains.sample_time, omega, gains.rho_eps));
    } else {
      throw InputError("unknown estimator '" + name + "'; known: lpv, smo, ekf, lti");
    }
  }
  return estimators;
}

}  // namespace lpvfe::estimation
