// lpvfe: the command-line tool. One file per subcommand (command_*.cpp); this file only dispatches.
#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>
#include <string_view>

#include "commands.h"
#include "error_json.h"
#include "lpvfe/io/batch_allocator.h"
#include "lpvfe/io/data_directory.h"
#include "lpvfe/io/temporary_registry.h"
#include "lpvfe/version.h"

int main(int argc, char** argv) {
  CLI::App app{"lpvfe: fault estimation for electro-rheological dampers (LPV observer)"};
  app.set_version_flag("--version", lpvfe::kVersion);
  app.require_subcommand(1);
  // The built-in vehicles, designs, scenarios and campaigns: <prefix>/share/lpvfe beside an installed binary,
  // <build>/share/lpvfe beside a built one (io/data_directory.h); $LPVFE_DATA_DIR comes first.
  lpvfe::io::setDataDirectory(lpvfe::io::executableDataDirectory());
  // SIGINT/SIGTERM remove the temporaries of the outputs being written (io/temporary_registry.h).
  lpvfe::io::installSignalCleanup();
  // Freed memory stays for the next case or run instead of being faulted in again (io/batch_allocator.h).
  lpvfe::io::useBatchAllocator();
  lpvfe::cli::registerCommands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    // CLI11 returns 0 for --help/--version; every other parse error is bad input: exit 2, and under --json
    // the one error object on stdout like any other failure (docs/interfaces.md).
    const int code = app.exit(error);
    if (code == 0) return 0;
    for (int i = 1; i < argc; ++i) {
      if (std::string_view(argv[i]) == "--json") {
        std::cout << lpvfe::io::toJsonLine(lpvfe::cli::errorJson(error.what())) << "\n";
        break;
      }
    }
    return 2;
  }
  return lpvfe::cli::runSelected(app);
}
