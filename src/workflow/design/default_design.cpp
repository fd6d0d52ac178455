#include "lpvfe/workflow/design/default_design.h"

#include <cmath>

#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/lpv/default_design.h"

namespace lpvfe::workflow {

io::GainsFile defaultDesign(const DefaultDesignRequest& request) {
  const lpv::RoadModel road = request.road_frequency_hz > 0.0 ? lpv::sineRoadModel(2.0 * M_PI * request.road_frequency_hz)
                                                              : lpv::firstOrderRoadModel(request.road_corner);
  return lpv::defaultGains(io::loadVehicle(request.vehicle_file), io::dataFileLabel(request.vehicle_file), road, request.sample_time);
}

}  // namespace lpvfe::workflow
