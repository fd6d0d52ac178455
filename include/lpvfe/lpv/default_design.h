#pragma once
// The observer a user gets without a design config: the banded design with the built-in synthesis
// settings (lpv/observer_synthesis.h) for one vehicle and road model, verified independently on
// kDefaultVerificationPoints frozen rho values (lpv/verification.h) and exported as the run-time table (lpv/gains_export.h).
// `simulate` without --gains, `reproduce` and the stress campaign use it.
#include <string>

#include "lpvfe/io/gains_file.h"
#include "lpvfe/lpv/augmented_model.h"
#include "lpvfe/lpv/observer_synthesis.h"
#include "lpvfe/lpv/verification.h"
#include "lpvfe/vehicle/parameters.h"

namespace lpvfe::lpv {

// `vehicle_file` is recorded as the provenance and in the gains file's `source`. Throws std::runtime_error
// if the synthesis fails or the design fails its verification anywhere in its scope.
// `settings`: the synthesis settings (default: the built-in ones). `verification_threads`: threads of the
// verification (verifyDesign); the result is the same for any count.
io::GainsFile defaultGains(const vehicle::VehicleParameters& vehicle, const std::string& vehicle_file,
                           const RoadModel& road, double sample_time, const SynthesisSettings& settings = {},
                           int verification_threads = 1);

}  // namespace lpvfe::lpv
