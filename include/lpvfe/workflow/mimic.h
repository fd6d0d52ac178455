#pragma once
// Mimic a damper fault on the bench (`lpvfe mimic`): the duty cycle d_c(t) that makes a healthy ER damper
// deliver alpha * F_ER(d_c_bar), eq (19) (ident/fault_mimic.h), with every sample where that force cannot be
// produced reported. Writes t, d_c_bar, alpha_desired, d_c, feasible, force_error, status, force_target,
// F_ER_nominal, F_ER_mimic. Run-time side (BSD).
#include <optional>
#include <ostream>
#include <string>

#include "lpvfe/ident/fault_mimic.h"
#include "lpvfe/io/json.h"

namespace lpvfe::workflow {

struct MimicOptions {
  std::optional<double> dc_bar;  // nominal duty cycle, a fraction in [0, 1]; or
  std::string dc_bar_file;       // a CSV with t, d_c (held): exactly one of the two
  std::optional<double> alpha;   // desired loss of effectiveness in [0, 1]; or
  std::string alpha_file;        // a CSV with t, alpha (interpolated): exactly one of the two
  std::string data;              // log with t, z_def (and optionally z_def_dot)
  std::string output;            // "" = out/<log stem>-mimic.csv, out/ created
  std::string vehicle;           // the damper's vehicle file or built-in name; "" = soben-car
  bool causal = false;           // z_def_dot by the causal (real-time) filter, not zero-phase
};

struct MimicResult {
  std::string vehicle_path;
  std::string output;
  ident::MimicResult mimic;
};

// The infeasible share, the worst stretches and the file written go to `log` ("mimic: ...").
MimicResult mimic(const MimicOptions& options, std::ostream& log);

// The JSON summary of `lpvfe mimic --json` (the first 100 stretches).
io::Json summaryJson(const MimicResult& result, const std::string& data);

}  // namespace lpvfe::workflow
