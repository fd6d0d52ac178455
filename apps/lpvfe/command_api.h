#pragma once
// In-process entry points of the subcommands `lpvfe reproduce` chains (design, analyze, simulate,
// identify). Each run function is exactly what the subcommand runs after parsing its options: same files,
// same stderr text, and with `json` set the same one JSON object on stdout. The callers map exceptions the
// way `guarded` does (commands.h): lpvfe::InputError is bad input, anything else a failure.
#include <string>
#include <vector>

namespace lpvfe::cli {

struct DesignOptions {
  std::string vehicle = "soben-car";
  std::string config;
  std::string output = "out/gains.toml";
  bool json = false;
};
int runDesign(const DesignOptions& options);

struct AnalyzeOptions {
  std::string gains;
  std::string out = "out/analysis";
  int points = 1001;
  bool json = false;
  bool allow_edited_gains = false;  // after json: `lpvfe reproduce` fills the fields above positionally
};
int runAnalyze(const AnalyzeOptions& options);

struct SimulateOptions {
  std::string scenario;
  std::string gains;
  std::string output;
  bool json = false;
  // After json: `lpvfe reproduce` fills the fields above positionally.
  bool allow_edited_gains = false;
  bool overwrite_input = false;
};
int runSimulate(const SimulateOptions& options);

struct IdentifyOptions {
  std::string data;
  std::string output;
  std::string prior;
  std::string fit_csv;
  std::string loss = "huber";
  double loss_scale = 0.0;
  std::string force_column = "F_ER";
  double derivative_cutoff = 0.0;
  double max_relative_error = 0.5;
  std::string force_limit = "identify";  // identify | prior
  bool json = false;
};
int runIdentify(const IdentifyOptions& options);

// lpvfe calibrate: the damper from a healthy drive's own sensors (ident/damper_calibration.h).
struct CalibrateOptions {
  std::string vehicle;
  std::string data;
  std::string output;
  std::string fit_csv;
  std::vector<std::string> maps;  // NAME=COLUMN
  std::string loss = "huber";
  double loss_scale = 0.0;
  double derivative_cutoff = 0.0;
  double max_relative_error = 0.0;  // not given (0): ident::calibrationIdentificationDefaults(rate)
  std::string force_limit = "identify";
  std::string rate = "estimator";  // estimator | filter (ident/damper_calibration.h, estimator_rate)
  bool json = false;
  double uncertain_sign = -1.0;  // x the rate noise, 0: off; not given (-1): the defaults for the rate
};
int runCalibrate(const CalibrateOptions& options);

}  // namespace lpvfe::cli
