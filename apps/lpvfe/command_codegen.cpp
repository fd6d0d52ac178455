// lpvfe codegen --gains GAINS [--float] -o DIR [--json]
// Writes DIR/lpvfe_observer.h and .c (the gains file's data and the API), DIR/lpvfe_config.h and the run-time
// kernel DIR/lpvfe_kernel.h and .c (the library's own code, copied): the complete run-time estimator of the
// gains file (damper model, rate estimate, LPV observer with its frozen band, output low-pass, fault alarm) as
// dependency-free C99 for a microcontroller, with the run-time options `estimate` and `simulate` use
// (codegen/observer_codegen.h, docs/embedded.md). --float makes every real a float. A gains file with a
// missing field, made for another model or holding a model the generator does not know is refused (exit 2).
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "lpvfe/workflow/verdict_defaults.h"
#include "lpvfe/workflow/gains_loading.h"
#include "lpvfe/codegen/observer_codegen.h"
#include "lpvfe/error.h"
#include "lpvfe/io/gains_file.h"
#include "lpvfe/io/json.h"
#include "lpvfe/io/output_transaction.h"

namespace lpvfe::cli {
namespace {

struct CodegenCommandOptions {
  std::string gains;
  std::string output;
  bool single = false;
  bool measured_rate = false;
  bool allow_edited_gains = false;
  bool json = false;
};

int runCodegen(const CodegenCommandOptions& options) {
  const io::GainsFile gains = workflow::loadGains(options.gains, options.allow_edited_gains, "codegen", std::cerr);
  codegen::CodegenOptions settings;
  settings.precision = options.single ? codegen::Precision::kFloat : codegen::Precision::kDouble;
  settings.alarm = workflow::defaultAlarm();
  settings.measured_rate = options.measured_rate;
  const codegen::GeneratedObserver generated = codegen::generateObserver(gains, settings);
  // The five files appear together or not at all; a directory made for them is removed on failure.
  io::OutputTransaction outputs;
  outputs.createDirectories(options.output);
  codegen::writeObserver(generated, options.output);
  outputs.commit();
  std::cerr << "codegen: wrote " << (std::filesystem::path(options.output) / codegen::kHeaderName).string() << ", "
            << codegen::kSourceName << ", " << codegen::kConfigName << ", " << codegen::kKernelHeaderName << " and "
            << codegen::kKernelSourceName << " (" << (options.single ? "float" : "double") << ", " << generated.flops.total()
            << " flops per step, " << generated.table_bytes << " bytes of tables)\n";
  if (options.json) {
    io::Json summary;
    summary["header"] = (std::filesystem::path(options.output) / codegen::kHeaderName).string();
    summary["source"] = (std::filesystem::path(options.output) / codegen::kSourceName).string();
    summary["kernel_source"] = (std::filesystem::path(options.output) / codegen::kKernelSourceName).string();
    summary["precision"] = options.single ? "float" : "double";
    summary["flops_per_step"] = generated.flops.total();
    summary["math_calls_per_step"] = generated.flops.mathCalls();
    summary["table_bytes"] = generated.table_bytes;
    summary["needs_math_library"] = generated.needs_math_library;
    std::cout << summary.dump() << "\n";
  }
  return 0;
}

}  // namespace

void registerCodegen(CLI::App& app) {
  static CodegenCommandOptions options;
  auto* sub = app.add_subcommand("codegen", "Generate the estimator as dependency-free C99 for a microcontroller");
  sub->add_option("--gains", options.gains, "gains file written by lpvfe design")->required();
  sub->add_option("-o,--output", options.output, "directory for lpvfe_observer.h and lpvfe_observer.c")->required();
  sub->add_flag("--float", options.single, "single precision: every real a float (FPUs like the Cortex-M4's)");
  sub->add_flag("--measured-rate", options.measured_rate,
                "compile the measured-rate path (has_z_def_dot = 1 honoured); without it the rate is always estimated");
  addAllowEditedGainsFlag(sub, options.allow_edited_gains);
  sub->add_flag("--json", options.json, "print a one-line JSON summary on stdout");
  addCommand(sub, [] { return guarded("codegen", &options.json, [] { return runCodegen(options); }); });
}

}  // namespace lpvfe::cli
