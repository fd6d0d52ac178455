#pragma once
// Design the LPV observer (`lpvfe design`, GPL side): the design configuration (io/design_config.h)
// mapped to synthesis settings and checked against the vehicle, the mixed H2/H-inf synthesis
// (lpv/observer_synthesis.h), the independent verification on a dense rho grid (lpv/verification.h) and
// the gains file (io/gains_file.h). A design whose verification fails where it claims its guarantee is not
// written. Settings that contradict each other are bad input (InputError naming the file and key).
#include <ostream>
#include <string>
#include <vector>

#include "lpvfe/io/design_config.h"
#include "lpvfe/io/gains_file.h"
#include "lpvfe/io/json.h"
#include "lpvfe/lpv/gains_export.h"
#include "lpvfe/lpv/observer_synthesis.h"
#include "lpvfe/lpv/verification.h"
#include "lpvfe/vehicle/parameters.h"

namespace lpvfe::workflow {

struct DesignOptions {
  std::string vehicle = "soben-car";  // vehicle file or built-in name
  std::string config;                 // design configuration (TOML); "" = the built-in defaults
  std::string output;                 // gains file written when the design holds; "" = not written
  bool create_output_directory = false;  // create the output's parent directory (the CLI's default out/)
  // Every SDP solved written as EXPORT-<k>-<what>.dat-s (as solved) and .original.dat-s (the caller's
  // scaling), SDPA sparse format; a trailing ".dat-s" is dropped first; "" = none (docs/synthesis.md).
  std::string export_sdp;
};

// The synthesis settings a design configuration asks for (the config's keys, unresolved: 0 = automatic).
lpv::SynthesisSettings synthesisSettings(const io::DesignConfig& config);

struct DesignResult {
  std::string vehicle_file;  // resolved
  vehicle::VehicleParameters vehicle;
  lpv::SynthesisSettings settings;  // as asked (synthesisSettings); design.settings holds them resolved
  lpv::ObserverDesign design;
  lpv::VerificationReport report;  // on the config's verification points; empty if the synthesis failed
  io::GainsFile gains;             // empty if the synthesis failed
  std::vector<std::string> sdp_files;  // written by export_sdp
  // The design holds: solved, and the verification finds no failure where the guarantee is claimed.
  bool ok() const { return design.ok() && report.guaranteeHolds(); }
};

// Runs the design; the solver's and the verification's findings, and the written file, go to `log`
// ("design: ..."). A failed synthesis or verification is a result (ok() false, nothing written), not an
// exception.
DesignResult design(const DesignOptions& options, std::ostream& log);

// The JSON summary of `lpvfe design --json` for a design that holds (`output`: the gains file's path).
io::Json summaryJson(const DesignResult& result, const std::string& output);

}  // namespace lpvfe::workflow
