#include "lpvfe/stress/stress_case.h"

#include <chrono>
#include <cmath>
#include <exception>
#include <limits>

#include "lpvfe/error.h"
#include "lpvfe/estimation/estimator_factory.h"
#include "lpvfe/ident/damper_calibration.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/lpv/default_design.h"
#include "lpvfe/sim/estimation_run.h"
#include "lpvfe/sim/plant_simulation.h"
#include "lpvfe/vehicle/fault_profile.h"

namespace lpvfe::stress {
namespace {

// The observer's road model as `lpvfe simulate` chooses it: the sine's frequency off by the scenario's
// road_frequency_error, or the first-order model for any other road.
lpv::RoadModel observerRoadModel(const sim::Scenario& s) {
  if (s.road.kind == vehicle::RoadSpec::Kind::kSine) {
    return lpv::sineRoadModel(2.0 * M_PI * s.road.frequency * (1.0 + s.road_frequency_error));
  }
  return lpv::firstOrderRoadModel(2.0 * M_PI * s.road.iso_n_min * s.road.speed);
}

// The deepest alpha of the run, and when the loss first reached kDetectableLoss.
void trueFault(const io::TimeSeries& run, StressCaseResult& result) {
  const auto& t = run.column("t");
  const auto& alpha = run.column("alpha");
  for (std::size_t k = 0; k < alpha.size(); ++k) {
    result.smallest_alpha = std::min(result.smallest_alpha, alpha[k]);
    if (1.0 - alpha[k] >= kDetectableLoss - 1e-12 && !std::isfinite(result.detectable_onset)) result.detectable_onset = t[k];
  }
}

}  // namespace

const EstimatorOutcome* StressCaseResult::outcome(const std::string& estimator) const {
  for (const EstimatorOutcome& o : outcomes) {
    if (o.estimator == estimator) return &o;
  }
  return nullptr;
}

StressCaseResult runStressCase(const io::StressCaseSpec& spec, const std::vector<std::string>& estimators,
                               const StressOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  StressCaseResult result;
  result.name = spec.name;
  result.calibration_fit_percent = std::numeric_limits<double>::quiet_NaN();
  try {
    if (spec.drive.plant == sim::PlantModel::kFullVehicle) {
      throw InputError(spec.drive.source + ": the stress runner takes quarter-car plants only");
    }
    vehicle::VehicleParameters vehicle = io::loadVehicle(spec.drive.vehicle);
    if (options.calibrate) {
      const io::TimeSeries healthy = sim::simulatePlant(spec.calibration);
      ident::CalibrationOptions calibration;
      calibration.identification.prior_source = spec.drive.vehicle;
      const ident::CalibrationResult calibrated = ident::calibrateDamper(healthy, vehicle, calibration);
      vehicle.damper = calibrated.identification.damper;
      result.calibration_fit_percent = calibrated.identification.fit_percent;
    }
    result.damper = vehicle.damper;
    lpv::SynthesisSettings synthesis = options.synthesis;
    if (spec.decay_rate && !options.override_decay_rate) synthesis.decay_rate = *spec.decay_rate;
    result.decay_rate = synthesis.decay_rate;
    const std::string label = spec.drive.vehicle + (options.calibrate ? " (calibrated)" : "");
    const io::GainsFile gains = options.design ? options.design(vehicle, label, observerRoadModel(spec.drive), spec.drive.dt, synthesis)
                                               : lpv::defaultGains(vehicle, label, observerRoadModel(spec.drive), spec.drive.dt, synthesis);

    io::TimeSeries run = options.simulate ? options.simulate(spec.drive) : sim::simulatePlant(spec.drive);
    // Every estimator runs with the gains file's road model, sine or first-order (baseline_road.h).
    auto running = estimation::makeEstimators(estimators, gains);
    sim::runEstimators(run, running, options.verdict, spec.drive.dt);

    const vehicle::FaultProfile fault(spec.drive.fault);
    result.onset = fault.onset();
    result.faulty = std::isfinite(result.onset);
    trueFault(run, result);
    for (const std::string& name : estimators) {
      EstimatorOutcome outcome;
      outcome.estimator = name;
      outcome.metrics = sim::computeMetrics(run, name, spec.drive.metrics_window[0], spec.drive.metrics_window[1],
                                            fault.onset(), fault.lastChangeStart());
      outcome.verdicts = sim::summarizeVerdicts(run, name, gains.rho_max);
      if (options.inspect) options.inspect(run, name, StressCaseResultView{fault.onset(), spec.drive.duration});
      result.outcomes.push_back(outcome);
    }
  } catch (const std::exception& error) {
    result.error = error.what();
    result.outcomes.clear();
  }
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace lpvfe::stress
