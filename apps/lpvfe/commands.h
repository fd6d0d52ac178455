#pragma once
// Registry of the subcommands. Each command_*.cpp registers its options and a run function.
// Exit codes (docs/interfaces.md): 0 success, 2 bad input (InputError), 1 any other failure.
#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace lpvfe::cli {

// Adds one subcommand; `run` is called if it was selected and returns the exit code.
void addCommand(CLI::App* subcommand, std::function<int()> run);

void registerCommands(CLI::App& app);
int runSelected(CLI::App& app);

// Wraps a command body: maps lpvfe::InputError to exit 2 and other exceptions to exit 1, with the
// message on stderr prefixed by "lpvfe <command>: ".
int guarded(const std::string& command, const std::function<int()>& body);
// The same; when *json is true on failure, also prints the error object of error_json.h on stdout.
int guarded(const std::string& command, const bool* json, const std::function<int()>& body);

// Adds the --allow-edited-gains flag to a subcommand that reads a gains file.
void addAllowEditedGainsFlag(CLI::App* subcommand, bool& allow_edited);

// The items of a comma-separated option value ("lpv,smo"), empty items dropped.
std::vector<std::string> commaSeparated(const std::string& text);

}  // namespace lpvfe::cli
