#include "lpvfe/estimation/estimator_factory.h"

#include "lpvfe/error.h"
#include "lpvfe/estimation/baselines.h"
#include "lpvfe/estimation/lpv_observer.h"

namespace lpvfe::estimation {

std::vector<std::string> estimatorNames() { return {"lpv", "smo", "ekf", "lti"}; }

std::vector<std::unique_ptr<FaultEstimator>> makeEstimators(const std::vector<std::string>& names, const io::GainsFile& gains) {
  std::vector<std::unique_ptr<FaultEstimator>> estimators;
  // The gains file's road model (road_parameter: omega for a sine, the corner for a first-order road).
  const BaselineRoad road = gains.roadKind() == io::RoadKind::kSine ? BaselineRoad::sine(gains.road_parameter)
                                                                     : BaselineRoad::firstOrder(gains.road_parameter);
  for (const std::string& name : names) {
    if (name == "lpv") {
      estimators.push_back(std::make_unique<LpvObserver>(gains));
    } else if (name == "smo" || name == "ekf" || name == "lti") {
      estimators.push_back(makeBaseline(name, gains.vehicle, gains.sample_time, road, gains.rho_eps));
    } else {
      throw InputError("unknown estimator '" + name + "'; known: lpv, smo, ekf, lti");
    }
  }
  return estimators;
}

}  // namespace lpvfe::estimation
