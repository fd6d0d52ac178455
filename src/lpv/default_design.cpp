#include "lpvfe/lpv/default_design.h"

#include <stdexcept>

#include "lpvfe/lpv/gains_export.h"
#include "lpvfe/lpv/observer_synthesis.h"
#include "lpvfe/lpv/verification.h"
#include "lpvfe/vehicle/er_damper.h"

namespace lpvfe::lpv {

io::GainsFile defaultGains(const vehicle::VehicleParameters& vehicle, const std::string& vehicle_file,
                           const RoadModel& road, double sample_time, const SynthesisSettings& settings,
                           int verification_threads) {
  const AugmentedModel model = buildAugmentedModel(vehicle.corner, road);
  const ObserverDesign design = synthesizeObserver(model, vehicle::forceRange(vehicle.damper), settings);
  if (!design.ok()) throw std::runtime_error("the default observer design failed: " + design.failure);
  const VerificationReport report = verifyDesign(design, kDefaultVerificationPoints, verification_threads);
  if (!report.guaranteeHolds()) {
    throw std::runtime_error("the default observer design fails its verification at " +
                             std::to_string(report.failures_in_scope) + " points");
  }
  GainsExportOptions options;
  options.sample_time = sample_time;
  options.vehicle_file = vehicle_file;
  io::GainsFile gains = toGainsFile(design, report, vehicle, options);
  gains.source = "the default design for " + vehicle_file;
  return gains;
}

}  // namespace lpvfe::lpv
