#pragma once
// Shared by simulate, estimate and reproduce: the estimators a run names, and the default observer design
// used when no gains file is given.
#include <memory>
#include <string>
#include <vector>

#include "lpvfe/estimation/fault_alarm.h"
#include "lpvfe/estimation/fault_verdict.h"
#include "lpvfe/estimation/fault_estimator.h"
#include "lpvfe/io/gains_file.h"

namespace lpvfe::cli {

// "lpv" is the LPV observer of `gains`; "smo", "ekf", "lti" are the baselines, built for the gains file's
// vehicle, sample time and road model. InputError for an unknown name.
std::vector<std::unique_ptr<estimation::FaultEstimator>> makeEstimators(const std::vector<std::string>& names,
                                                                         const io::GainsFile& gains);

// The banded design with the built-in defaults for `vehicle_file` and `sample_time`, with a sine road model of
// `road_frequency_hz` (> 0) or, for 0, the first-order road model with `road_corner` rad/s (random roads);
// verified. Throws std::runtime_error if it cannot be made or fails its verification.
io::GainsFile defaultGains(const std::string& vehicle_file, double road_frequency_hz, double road_corner, double sample_time);

// The alarm settings every command uses (fault_alarm.h defaults), and the verdict built on them.
estimation::AlarmOptions defaultAlarm();
estimation::VerdictOptions defaultVerdict();

}  // namespace lpvfe::cli
