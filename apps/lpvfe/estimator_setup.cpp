#include "estimator_setup.h"

#include <cmath>

#include "lpvfe/error.h"
#include "lpvfe/estimation/baselines.h"
#include "lpvfe/estimation/lpv_observer.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/lpv/gains_export.h"

namespace lpvfe::cli {

std::vector<std::unique_ptr<estimation::FaultEstimator>> makeEstimators(const std::vector<std::string>& names,
                                                                         const io::GainsFile& gains) {
  std::vector<std::unique_ptr<estimation::FaultEstimator>> estimators;
  const double omega = gains.road_model == "sine" ? gains.road_parameter : 0.0;
  for (const std::string& name : names) {
    if (name == "lpv") {
      estimators.push_back(std::make_unique<estimation::LpvObserver>(gains));
    } else if (name == "smo" || name == "ekf" || name == "lti") {
      if (omega <= 0.0) throw InputError("estimator '" + name + "' needs a sine road model; " + gains.source + " has '" + gains.road_model + "'");
      estimators.push_back(estimation::makeBaseline(name, gains.vehicle, gains.sample_time, omega));
    } else {
      throw InputError("unknown estimator '" + name + "'; known: lpv, smo, ekf, lti");
    }
  }
  return estimators;
}

io::GainsFile defaultGains(const std::string& vehicle_file, double road_frequency_hz, double road_corner, double sample_time) {
  const vehicle::VehicleParameters vehicle = io::loadVehicle(vehicle_file);
  const lpv::RoadModel road = road_frequency_hz > 0.0 ? lpv::sineRoadModel(2.0 * M_PI * road_frequency_hz)
                                                      : lpv::firstOrderRoadModel(road_corner);
  const lpv::AugmentedModel model = lpv::buildAugmentedModel(vehicle.corner, road);
  const lpv::ObserverDesign design = lpv::synthesizeObserver(model, vehicle.damper.force_max, lpv::SynthesisSettings{});
  if (!design.ok()) throw std::runtime_error("the default observer design failed: " + design.summary.message);
  const lpv::VerificationReport report = lpv::verifyDesign(design, 1001);
  if (!report.guaranteeHolds()) {
    throw std::runtime_error("the default observer design fails its verification at " +
                             std::to_string(report.failures_in_scope) + " points");
  }
  lpv::GainsExportOptions options;
  options.sample_time = sample_time;
  options.vehicle_file = vehicle_file;
  io::GainsFile gains = lpv::toGainsFile(design, report, vehicle, options);
  gains.source = "the default design for " + vehicle_file;
  return gains;
}

estimation::AlarmOptions defaultAlarm() { return estimation::AlarmOptions{}; }

}  // namespace lpvfe::cli
