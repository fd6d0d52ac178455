// The list of subcommands, in the order `lpvfe --help` shows them.
#include "commands.h"

namespace lpvfe::cli {

void registerReproduce(CLI::App& app);
void registerDesign(CLI::App& app);
void registerAnalyze(CLI::App& app);
void registerSimulate(CLI::App& app);
void registerEstimate(CLI::App& app);
void registerIdentify(CLI::App& app);
void registerCalibrate(CLI::App& app);
void registerMimic(CLI::App& app);
void registerCodegen(CLI::App& app);
void registerStress(CLI::App& app);
void registerCampaign(CLI::App& app);
void registerReport(CLI::App& app);

void registerCommands(CLI::App& app) {
  registerReproduce(app);
  registerDesign(app);
  registerAnalyze(app);
  registerSimulate(app);
  registerEstimate(app);
  registerIdentify(app);
  registerCalibrate(app);
  registerMimic(app);
  registerCodegen(app);
  registerStress(app);
  registerCampaign(app);
  registerReport(app);
}

}  // namespace lpvfe::cli
