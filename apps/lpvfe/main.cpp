// lpvfe: the command-line tool. One file per subcommand (command_*.cpp); this file only dispatches.
#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>

#include "commands.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/version.h"

int main(int argc, char** argv) {
  CLI::App app{"lpvfe: fault estimation for electro-rheological dampers (LPV observer)"};
  app.set_version_flag("--version", lpvfe::kVersion);
  app.require_subcommand(1);
  // Built-in vehicles (vehicles/*.toml) are found in the source tree; $LPVFE_DATA_DIR comes first.
  lpvfe::io::setDataDirectory(LPVFE_SOURCE_DIR);
  lpvfe::cli::registerCommands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    // CLI11 returns 0 for --help/--version; every other parse error is bad input: exit 2.
    const int code = app.exit(error);
    return code == 0 ? 0 : 2;
  }
  return lpvfe::cli::runSelected(app);
}
