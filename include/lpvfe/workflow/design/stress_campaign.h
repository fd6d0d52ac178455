#pragma once
// Run a stress campaign (`lpvfe stress`, GPL side: every case designs): the campaign file's cases
// (io/stress_campaign_file.h), each as "calibrate on a healthy drive of that plant, design, estimate"
// (stress/stress_case.h), the table OUT/stress.csv (one row per case and estimator; a failed case's row
// carries its error) and the targets (stress/stress_targets.h).
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "lpvfe/io/json.h"
#include "lpvfe/stress/stress_case.h"
#include "lpvfe/stress/stress_targets.h"

namespace lpvfe::workflow {

struct StressCampaignOptions {
  std::string campaign;  // campaign file; "" = scenarios/stress/stress.toml of the first data directory
  std::string out = "out/stress";  // directory of stress.csv (created)
  std::vector<std::string> only;   // case names to run; empty = all (InputError for a name not in the file)
  bool quick = false;              // only the cases marked quick = true
  bool no_calibrate = false;       // design for the vehicle file's damper (what an uncalibrated user gets)
  std::optional<double> decay_rate;  // 1/s, > 0: replaces every case's and the campaign's
  bool traces = false;  // also write each case's run (plant, sensors, every estimator's columns) as OUT/traces/<case>.csv
};

struct StressCampaignResult {
  std::string campaign;  // the file run
  std::string table;     // the stress.csv written
  std::vector<stress::StressCaseResult> results;  // in the file's order
  stress::TargetReport targets;
};

// Each case's progress line, the table written and every missed target go to `log` ("stress: ...").
StressCampaignResult runStressCampaign(const StressCampaignOptions& options, std::ostream& log);

// The JSON summary of `lpvfe stress --json`: campaign, table, cases, targets_met, misses, versus_smo, versus_ekf.
io::Json summaryJson(const StressCampaignResult& result);

}  // namespace lpvfe::workflow
