// lpvfe design [--vehicle F] [--config F] [-o GAINS] [--json] [--export-sdp FILE]: synthesises, verifies
// and writes the LPV observer's gains file (workflow/design/design.h). A design whose verification fails
// where it claims its guarantee is not written (exit 1); contradicting settings are bad input (exit 2).
#include <iostream>

#include "commands.h"
#include "lpvfe/workflow/design/design.h"

namespace lpvfe::cli {
namespace {

const std::string kDefaultOutput = "out/gains.toml";

struct DesignCommandOptions {
  workflow::DesignOptions run;
  bool json = false;
};

int runDesign(const DesignCommandOptions& options) {
  workflow::DesignOptions run = options.run;
  run.create_output_directory = run.output == kDefaultOutput;
  const workflow::DesignResult result = workflow::design(run, std::cerr);
  if (!result.ok()) return 1;
  if (options.json) std::cout << workflow::summaryJson(result, run.output).dump() << "\n";
  return 0;
}

}  // namespace

void registerDesign(CLI::App& app) {
  static DesignCommandOptions options;
  options.run.output = kDefaultOutput;
  auto* sub = app.add_subcommand("design", "Synthesise and verify the LPV observer; write its gains file");
  sub->add_option("--vehicle", options.run.vehicle, "vehicle file or built-in name")->capture_default_str();
  sub->add_option("--config", options.run.config, "design configuration (TOML; designs/default.toml lists every key)");
  sub->add_option("-o,--output", options.run.output, "gains file to write")->capture_default_str();
  sub->add_flag("--json", options.json, "print a one-line JSON summary on stdout");
  sub->add_option("--export-sdp", options.run.export_sdp,
                  "write every SDP solved as FILE-<k>-<what>.dat-s (as solved) and .original.dat-s (SDPA sparse format)");
  addCommand(sub, [] { return guarded("design", &options.json, [] { return runDesign(options); }); });
}

}  // namespace lpvfe::cli
