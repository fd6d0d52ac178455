// The list of subcommands, in the order `lpvfe --help` shows them.
#include "commands.h"

namespace lpvfe::cli {

void registerDesign(CLI::App& app);
void registerAnalyze(CLI::App& app);
void registerSimulate(CLI::App& app);
void registerEstimate(CLI::App& app);
void registerIdentify(CLI::App& app);
void registerMimic(CLI::App& app);

void registerCommands(CLI::App& app) {
  registerDesign(app);
  registerAnalyze(app);
  registerSimulate(app);
  registerEstimate(app);
  registerIdentify(app);
  registerMimic(app);
}

}  // namespace lpvfe::cli
