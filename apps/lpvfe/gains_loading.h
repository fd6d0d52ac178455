#pragma once
// Loading a gains file the way every command does: checked (io/gains_file.h), an edited one refused unless
// --allow-edited-gains, and the reader's warnings (an edited or an old file without a digest) printed as
// "<command>: warning: ..." on stderr and handed back for the command's JSON summary.
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "lpvfe/io/gains_file.h"

namespace lpvfe::cli {

io::GainsFile loadGains(const std::string& path, bool allow_edited, const std::string& command,
                        std::vector<std::string>* warnings = nullptr);

// Adds the --allow-edited-gains flag to a subcommand that reads a gains file.
void addAllowEditedGainsFlag(CLI::App* subcommand, bool& allow_edited);

}  // namespace lpvfe::cli
