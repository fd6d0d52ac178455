#pragma once
// Stress campaign files (TOML, scenarios/stress/stress.toml): cases on plants that differ from the
// estimator's assumptions, each run as "calibrate on a healthy drive of that plant, design, estimate"
// (stress/stress_case.h). Schema:
//
//   calibration = "calibration-drive.toml"   the healthy drive each case's plant is calibrated on (a
//                                            scenario file, relative to this file)
//   estimators = ["lpv", "smo", "ekf"]       default for every case (a case's scenario may narrow it:
//                                            the baselines need a sine road)
//   decay_rate = 10.0                        (optional) the designs' guaranteed decay rate beta, 1/s
//                                            (default: the built-in design's)
//   [[case]]
//   name = "c_nom-15"                        unique, [A-Za-z0-9_.+-]
//   scenario = "step.toml"                   the base scenario of the drive (relative to this file)
//   calibration = "other-drive.toml"         (optional) this case's own calibration drive
//   decay_rate = 2.0                         (optional) this case's design decay rate
//   quick = true                             (optional, default false) part of the shortened subset the
//                                            test suite runs (`lpvfe stress --quick`)
//   set.plant.damper.c_nom_scale = 0.85      (optional) any scenario keys, laid over the base scenario
//   set.road = { kind = "iso8608", class = "B", speed = 14.9 }   (a table with `kind` replaces the base's)
//
// The calibration drive of a case is the calibration scenario with the case's `vehicle`, `dt`, `plant`
// and `sensors` laid over it: the same car, damper and sensors, driven on the calibration road, healthy
// (its fault is forced to none). Every error is an lpvfe::InputError naming the file and the dotted key
// (case[3].set.road.frequency), as the scenario reader reports it.
#include <optional>
#include <string>
#include <vector>

#include "lpvfe/io/scenario.h"

namespace lpvfe::io {

struct StressCaseSpec {
  std::string name;
  bool quick = false;
  std::optional<double> decay_rate;  // 1/s: the case's, else the campaign's; empty: the built-in default
  io::Scenario drive;        // the drive to estimate on (the case's fault)
  io::Scenario calibration;  // the healthy drive of the same plant
};

struct StressCampaign {
  std::string source;
  std::vector<std::string> estimators;
  std::vector<StressCaseSpec> cases;
};

StressCampaign loadStressCampaign(const std::string& path);

}  // namespace lpvfe::io
