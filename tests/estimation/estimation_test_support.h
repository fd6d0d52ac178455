#pragma once
// Shared by the estimation tests: a verified banded design with the built-in defaults for a vehicle and a
// road model, as `lpvfe design` / `lpvfe simulate` make it (101 verification points: the tests need the
// design, not the dense check).
#include <gtest/gtest.h>

#include "lpvfe/vehicle/er_damper.h"
#include "lpvfe/io/gains_file.h"
#include "lpvfe/lpv/gains_export.h"
#include "lpvfe/sim/scenario.h"

namespace lpvfe::estimation::test_support {

inline io::GainsFile gainsFor(const vehicle::VehicleParameters& vehicle, const lpv::RoadModel& road) {
  const lpv::AugmentedModel model = lpv::buildAugmentedModel(vehicle.corner, road);
  const lpv::ObserverDesign design = lpv::synthesizeObserver(model, vehicle::forceRange(vehicle.damper), lpv::SynthesisSettings{});
  EXPECT_TRUE(design.ok());
  return lpv::toGainsFile(design, lpv::verifyDesign(design, 101), vehicle, lpv::GainsExportOptions{});
}

inline io::GainsFile gainsFor(const vehicle::VehicleParameters& vehicle, double road_hz) {
  return gainsFor(vehicle, lpv::sineRoadModel(2 * M_PI * road_hz));
}

// The observer's road model for a scenario, as `lpvfe simulate` chooses it without --gains: the sine's
// frequency off by the scenario's road_frequency_error, or the first-order model for a random road.
inline lpv::RoadModel roadModelFor(const sim::Scenario& s) {
  if (s.road.kind == vehicle::RoadSpec::Kind::kSine) {
    return lpv::sineRoadModel(2 * M_PI * s.road.frequency * (1.0 + s.road_frequency_error));
  }
  return lpv::firstOrderRoadModel(2 * M_PI * s.road.iso_n_min * s.road.speed);
}

}  // namespace lpvfe::estimation::test_support
