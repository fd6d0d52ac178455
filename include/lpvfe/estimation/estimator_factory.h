#pragma once
// The estimators of a run by name, all built from one gains file so that they share its vehicle, sample
// time, road model and frozen band: "lpv" is the LPV observer of the gains file (lpv_observer.h); "smo",
// "ekf", "lti" are the baselines (baselines.h) for the gains file's vehicle, with its road model (sine or
// first-order: baseline_road.h) and its rho_eps (every estimator holds alpha in the same band).
#include <memory>
#include <string>
#include <vector>

#include "lpvfe/estimation/fault_estimator.h"
#include "lpvfe/io/gains_file.h"

namespace lpvfe::estimation {

// {"lpv", "smo", "ekf", "lti"}.
std::vector<std::string> estimatorNames();

// Throws lpvfe::InputError for an unknown name, or a baseline asked of a gains file without a sine road
// model (the baselines' road model is a sine).
std::vector<std::unique_ptr<FaultEstimator>> makeEstimators(const std::vector<std::string>& names, const io::GainsFile& gains);

}  // namespace lpvfe::estimation
