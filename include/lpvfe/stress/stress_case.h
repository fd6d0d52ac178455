#pragma once
// One case of a stress campaign (io/stress_campaign_file.h), run as a user would on a car whose damper
// the project did not model itself:
//   1. simulate the healthy calibration drive of the case's plant (its damper may be scaled, unlimited or
//      hysteretic, its sensors noisier: sim/scenario.h's PlantDamperSpec);
//   2. calibrate the damper from that drive with the car's own sensors (ident/damper_calibration.h), or,
//      with calibrate = false, keep the vehicle file's damper (what an uncalibrated user gets);
//   3. design the default observer for the calibrated vehicle and the drive's road model
//      (lpv/default_design.h; the road model as `lpvfe simulate` chooses it);
//   4. simulate the case's drive (its fault) and run every estimator on it, each with the design's road
//      model (sine or first-order: estimation/baseline_road.h), with the verdicts (estimation/fault_verdict.h);
//   5. the metrics (sim/metrics.h) and the verdict summary (sim/verdict_summary.h) per estimator.
// A failing case is recorded with its error; it does not stop the others.
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "lpvfe/estimation/fault_verdict.h"
#include "lpvfe/io/gains_file.h"
#include "lpvfe/io/stress_campaign_file.h"
#include "lpvfe/io/time_series.h"
#include "lpvfe/lpv/augmented_model.h"
#include "lpvfe/lpv/observer_synthesis.h"
#include "lpvfe/sim/metrics.h"
#include "lpvfe/sim/scenario.h"
#include "lpvfe/sim/verdict_summary.h"
#include "lpvfe/vehicle/parameters.h"

namespace lpvfe::stress {

// The loss of effectiveness every alarm must catch (stress_targets.h): 1 - alpha >= 0.2.
inline constexpr double kDetectableLoss = 0.2;

// What StressOptions::inspect is told about the case besides the run (s; +inf without a fault).
struct StressCaseResultView {
  double onset;
  double duration;
};

struct StressOptions {
  bool calibrate = true;
  estimation::VerdictOptions verdict;
  lpv::SynthesisSettings synthesis;  // of every case's design (the built-in defaults)
  // false: a case's (or the campaign's) decay_rate replaces synthesis.decay_rate; true: it does not
  bool override_decay_rate = false;
  // The design of a case (lpv::defaultGains's arguments). Empty: lpv::defaultGains itself. A campaign
  // (campaign/campaign_runner.h) passes a cache here, so that one design serves every case of the same
  // vehicle, road model, sample time and settings.
  std::function<io::GainsFile(const vehicle::VehicleParameters&, const std::string& vehicle_file, const lpv::RoadModel&,
                              double sample_time, const lpv::SynthesisSettings&)>
      design;
  // Called once per estimator after its metrics, with the whole run (the estimators' columns included), so
  // that a campaign can derive more statistics from the traces without storing them. Empty: not called.
  std::function<void(const io::TimeSeries& run, const std::string& estimator, const StressCaseResultView& view)> inspect;
  // The drive's plant run (sim::simulatePlant of the spec's drive). Empty: simulatePlant itself. A campaign
  // passes the runs its idle workers simulated ahead while a design was being made (the same pure function
  // of the drive, so the results do not change).
  std::function<io::TimeSeries(const sim::Scenario& drive)> simulate;
};

struct EstimatorOutcome {
  std::string estimator;
  sim::EstimatorMetrics metrics;
  sim::VerdictSummary verdicts;
};

struct StressCaseResult {
  std::string name;
  bool faulty = false;             // the drive has a fault
  double onset = 0.0;              // s; +inf without a fault
  double smallest_alpha = 1.0;     // the fault's deepest alpha (1 without a fault)
  // s: when the true loss first reaches kDetectableLoss (a step's onset; later for a ramp); +inf if never
  double detectable_onset = std::numeric_limits<double>::infinity();
  vehicle::DamperParameters damper;  // the damper the observer was designed with (calibrated or nominal)
  double decay_rate = 0.0;           // 1/s: the design's guaranteed decay rate beta
  double calibration_fit_percent = 0.0;  // of the calibration's force fit (NaN without calibration)
  std::vector<EstimatorOutcome> outcomes;
  double wall_seconds = 0.0;
  std::string error;               // non-empty: the case failed, nothing else is valid

  const EstimatorOutcome* outcome(const std::string& estimator) const;
};

StressCaseResult runStressCase(const io::StressCaseSpec& spec, const std::vector<std::string>& estimators,
                               const StressOptions& options = {});

}  // namespace lpvfe::stress
