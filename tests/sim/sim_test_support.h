#pragma once
// The gains file the sim tests estimate with: the default banded design for the Soben-car with a 6.9 Hz
// sine road model, checked on 101 frozen rho values (made once per test program).
#include <cmath>
#include <string>

#include "lpvfe/io/gains_file.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/lpv/gains_export.h"

namespace lpvfe::sim::testing {

inline const io::GainsFile& sobenGains() {
  static const io::GainsFile gains = [] {
    const vehicle::VehicleParameters car = io::loadVehicle(std::string(LPVFE_SOURCE_DIR) + "/vehicles/soben-car.toml");
    const lpv::AugmentedModel model = lpv::buildAugmentedModel(car.corner, lpv::sineRoadModel(2 * M_PI * 6.9));
    const lpv::ObserverDesign design = lpv::synthesizeObserver(model, car.damper.force_max, lpv::SynthesisSettings{});
    io::GainsFile g = lpv::toGainsFile(design, lpv::verifyDesign(design, 101), car, lpv::GainsExportOptions{});
    g.source = "soben-gains.toml";
    return g;
  }();
  return gains;
}

}  // namespace lpvfe::sim::testing
