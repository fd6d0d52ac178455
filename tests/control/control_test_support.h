#pragma once
// Shared by the control tests: the Soben-car, a quarter-car scenario on the paper's 5 mm, 6 Hz sine road,
// and the banded LPV design `lpvfe simulate` would make for it (the road model's frequency 15 % off), made
// once per test program.
#include <cmath>
#include <string>

#include "lpvfe/control/closed_loop_run.h"
#include "lpvfe/io/gains_file.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/lpv/gains_export.h"
#include "lpvfe/vehicle/er_damper.h"

namespace lpvfe::control::testing {

inline std::string sobenPath() { return std::string(LPVFE_SOURCE_DIR) + "/vehicles/soben-car.toml"; }

inline sim::Scenario sineScenario(double duration, double alpha) {
  sim::Scenario s;
  s.source = "control-test.toml";
  s.duration = duration;
  s.dt = 0.001;
  s.vehicle = sobenPath();
  s.plant = sim::PlantModel::kQuarterCarNonlinear;
  s.road.amplitude = 0.005;
  s.road.frequency = 6.0;
  if (alpha < 1.0) {
    s.fault.kind = vehicle::FaultSpec::Kind::kStep;
    s.fault.t_start = 0.0;
    s.fault.alpha_end = alpha;
  }
  s.metrics_window = {duration - 2.0, duration};
  return s;
}

inline const io::GainsFile& sobenGains() {
  static const io::GainsFile gains = [] {
    const vehicle::VehicleParameters car = io::loadVehicle(sobenPath());
    const lpv::AugmentedModel model = lpv::buildAugmentedModel(car.corner, lpv::sineRoadModel(2 * M_PI * 6.0 * 1.15));
    const lpv::ObserverDesign design = lpv::synthesizeObserver(model, vehicle::forceRange(car.damper), lpv::SynthesisSettings{});
    io::GainsFile g = lpv::toGainsFile(design, lpv::verifyDesign(design, 101), car, lpv::GainsExportOptions{});
    g.source = "control-gains.toml";
    return g;
  }();
  return gains;
}

}  // namespace lpvfe::control::testing
