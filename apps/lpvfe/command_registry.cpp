// The list of subcommands, in the order `lpvfe --help` shows them.
#include "commands.h"

namespace lpvfe::cli {

void registerSimulate(CLI::App& app);

void registerCommands(CLI::App& app) {
  registerSimulate(app);
}

}  // namespace lpvfe::cli
