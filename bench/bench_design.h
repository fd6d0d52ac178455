#pragma once
// The observer the run-time benchmarks step: the default banded design for the built-in vehicle (the
// Soben-car) with the paper-sim road model (6.9 Hz), checked on 11 frozen rho values (the benchmarks time
// the estimator, not the dense verification, which synthesis_bench measures).
#include <cmath>

#include "lpvfe/vehicle/er_damper.h"
#include "lpvfe/lpv/gains_export.h"

namespace lpvfe::bench {

inline const io::GainsFile& defaultBenchGains() {
  static const io::GainsFile g = [] {
    const vehicle::VehicleParameters vehicle;
    const auto design = lpv::synthesizeObserver(
        lpv::buildAugmentedModel(vehicle.corner, lpv::sineRoadModel(2 * M_PI * 6.9)), vehicle::forceRange(vehicle.damper), {});
    io::GainsFile file = lpv::toGainsFile(design, lpv::verifyDesign(design, 11), vehicle, {});
    file.source = "the benchmarks' default design";
    return file;
  }();
  return g;
}

}  // namespace lpvfe::bench
