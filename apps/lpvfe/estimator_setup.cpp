#include "estimator_setup.h"

#include <cmath>

#include "lpvfe/error.h"
#include "lpvfe/estimation/estimator_factory.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/lpv/default_design.h"

namespace lpvfe::cli {

std::vector<std::unique_ptr<estimation::FaultEstimator>> makeEstimators(const std::vector<std::string>& names,
                                                                         const io::GainsFile& gains) {
  return estimation::makeEstimators(names, gains);
}

io::GainsFile defaultGains(const std::string& vehicle_file, double road_frequency_hz, double road_corner, double sample_time) {
  const lpv::RoadModel road = road_frequency_hz > 0.0 ? lpv::sineRoadModel(2.0 * M_PI * road_frequency_hz)
                                                      : lpv::firstOrderRoadModel(road_corner);
  return lpv::defaultGains(io::loadVehicle(vehicle_file), vehicle_file, road, sample_time);
}

estimation::AlarmOptions defaultAlarm() { return estimation::AlarmOptions{}; }

estimation::VerdictOptions defaultVerdict() {
  estimation::VerdictOptions options;
  options.alarm = defaultAlarm();
  return options;
}

}  // namespace lpvfe::cli
