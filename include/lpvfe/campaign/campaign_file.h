#pragma once
// Campaign files (TOML, campaigns/*.toml; docs/campaigns.md): many cases built from base scenarios and
// factors, each run as the stress runner runs a case (stress/stress_case.h): [calibrate,] design (cached),
// simulate, every estimator, metrics. Schema:
//
//   seed = 2026                     the seed of every random draw (campaign/sampling.h); default 1
//   scenarios = ["a.toml", ...]     base scenarios (relative to this file); may be empty with [stress]
//   estimators = ["lpv", "smo"]     run on every case (each with the design's road model); default ["lpv"]
//   samples = 10                    random draws per (base, grid point); default 1
//   duration = 12.0                 (optional) s: replaces every base scenario's duration
//   vary_seeds = true               (default true) each case's road, duty and sensor noise seeds are drawn
//                                   from (seed, case): a new road and noise per case
//   calibrate = false               (default false) calibrate each case's damper on a healthy drive first
//   calibration = "drive.toml"      the healthy drive for calibrate = true (the case's plant laid over it)
//   decay_rate = 10.0               (optional) 1/s: the designs' guaranteed decay rate
//   detection_window = 2.0          s: a fault counts as detected if alarmed within this of its onset
//   roc_thresholds = [0.04, ...]    the alarm thresholds of the ROC (loss, in (hysteresis, 1)); default
//                                   0.04 to 0.5 in steps of 0.01
//   [stress]                        (optional) the stress campaign's cases as a case set of this one:
//   file = "../scenarios/stress/stress.toml"   quick = true (only its quick subset)
//   [grid]                          full factorial: every combination of the listed values, once
//   fault.size = [0.2, 0.5]
//   road.class = ["B", "C"]
//   [random]                        one draw per case and factor
//   damper.c_nom_scale = { distribution = "normal", mean = 1.0, sd = 0.05 }
//   road.speed = { distribution = "uniform", min = 8.0, max = 20.0 }
//   damper.tau_scale = { distribution = "lognormal", median = 1.0, sigma = 0.1 }
//
// Factors (docs/campaigns.md): damper.{k_nom,c_nom,tau,beta1,beta2}_scale (the plant's damper parameters
// as factors on the vehicle file's), damper.force_max (N, or "none" in a grid), damper.model ("er",
// "bouc-wen"), road.class (ISO 8608 "A".."H": an ISO road), road.speed (m/s), road.frequency (Hz: a sine
// road), road.amplitude (m), fault.kind ("none", "step", "ramp", "intermittent"), fault.size (the loss
// 1 - alpha, in [0, 1]), fault.onset (s), sensors.noise_scale (a factor on both sensors' noise),
// sensors.z_def_offset (m) and sensors.zs_ddot_offset (m/s^2) (constant sensor offsets, any sign),
// sensors.sample_rate_scale (a factor on the base's sample rate: dt / scale; a design per rate),
// road.file (a road file t, z_r, relative to this file; grid only), duty.constant (a constant duty cycle, in
// [0, 1]) and duty.file (a duty profile t, d_c; grid only). Road and duty files are read when the campaign
// is loaded, so a bad one stops it before any case runs. per_corner = true is refused (quarter-car plants).
// Cases are numbered base-major, then grid point (last factor fastest), then sample; the stress set follows.
// Every error is an lpvfe::InputError naming the file and the dotted key, raised before any case runs.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "lpvfe/io/stress_campaign_file.h"

namespace lpvfe::campaign {

enum class Distribution { kUniform, kNormal, kLogNormal };

// A random factor: uniform on [a, b]; normal with mean a and standard deviation b; log-normal with median
// a and log-standard deviation b.
struct RandomFactor {
  std::string name;
  Distribution distribution = Distribution::kUniform;
  double a = 0.0, b = 0.0;
  std::uint64_t stream = 0;  // its stream of draws (fixed per factor name, see sampling.h)
};

// A draw of `factor` for case `case_index`: a pure function of its arguments.
double drawFactor(const RandomFactor& factor, std::uint64_t seed, std::uint64_t case_index);

struct FactorValue {
  bool is_text = false;
  double number = 0.0;
  std::string text;
  std::string toString() const;  // the text, or the number in its shortest round-trip form
};

struct GridFactor {
  std::string name;
  std::vector<FactorValue> values;
};

struct CampaignCase {
  std::size_t index = 0;
  std::string name;  // "c<index>" or the stress case's name
  std::string base;  // the base scenario's file (or the stress file)
  std::vector<std::pair<std::string, FactorValue>> factors;  // in Campaign::factor_names order
  io::StressCaseSpec spec;
};

struct Campaign {
  std::string source;
  std::uint64_t seed = 1;
  std::vector<std::string> estimators;
  bool calibrate = false;
  double detection_window = 2.0;  // s
  std::vector<double> roc_thresholds;
  std::vector<GridFactor> grid;
  std::vector<RandomFactor> random;
  std::vector<std::string> factor_names;  // the factor columns of the tables (grid then random)
  std::vector<CampaignCase> cases;
  std::string fingerprint;  // of the file's text: a resumed run refuses cases of another campaign
};

// The most cases one campaign file may hold: every case is built (and its scenario copied) when the file is
// read, about 3 KB each (measured on campaigns/quick.toml: 318 MB of resident memory for 10^5 cases), so the
// count is bounded before that. 10^5 cases of 30 s are about 830 hours of driving and, at 15 cases/s on two
// cores (docs/campaigns.md), 2 hours of work: split a larger study into several files. (The bound was 10^6
// until the campaign fuzzer read 524,289 cases past its 2 GB memory limit.)
inline constexpr std::size_t kMaxCampaignCases = 100000;

// InputError naming the file and key for a bad campaign, among them one of more than `max_cases` cases
// (named at `samples`). A smaller `max_cases` is for callers that read many files under a time budget (the
// fuzz harness: a case costs about 100 us to build under AddressSanitizer, so 10^5 cases reach libFuzzer's
// 10 s timeout); it cannot be raised above kMaxCampaignCases.
Campaign loadCampaign(const std::string& path, std::size_t max_cases = kMaxCampaignCases);

// The factor names the file may use, in the order they are applied to a case.
const std::vector<std::string>& factorNames();

}  // namespace lpvfe::campaign
