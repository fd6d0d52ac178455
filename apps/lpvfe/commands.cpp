#include "commands.h"

#include <iostream>
#include <map>
#include <sstream>
#include <utility>

#include "error_json.h"
#include "lpvfe/error.h"

namespace lpvfe::cli {
namespace {
std::map<CLI::App*, std::function<int()>>& runners() {
  static std::map<CLI::App*, std::function<int()>> table;
  return table;
}
}  // namespace

void addCommand(CLI::App* subcommand, std::function<int()> run) { runners()[subcommand] = std::move(run); }

int runSelected(CLI::App& app) {
  for (CLI::App* sub : app.get_subcommands()) {
    auto it = runners().find(sub);
    if (it != runners().end()) return it->second();
  }
  std::cerr << "lpvfe: no subcommand given (see lpvfe --help)\n";
  return 2;
}

int guarded(const std::string& command, const std::function<int()>& body) { return guarded(command, nullptr, body); }

int guarded(const std::string& command, const bool* json, const std::function<int()>& body) {
  const auto report = [&](const std::string& message) {
    if (json != nullptr && *json) std::cout << io::toJsonLine(errorJson(message)) << "\n";
  };
  try {
    return body();
  } catch (const InputError& error) {
    std::cerr << "lpvfe " << command << ": " << error.what() << "\n";
    report(error.what());
    return 2;
  } catch (const std::exception& error) {
    std::cerr << "lpvfe " << command << ": error: " << error.what() << "\n";
    report(error.what());
    return 1;
  }
}

void addAllowEditedGainsFlag(CLI::App* subcommand, bool& allow_edited) {
  subcommand->add_flag("--allow-edited-gains", allow_edited,
                       "use a gains file whose content no longer matches its digest (edited after lpvfe design wrote\n"
                       "it), with a warning; its content is still checked");
}

std::vector<std::string> commaSeparated(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream stream(text);
  for (std::string item; std::getline(stream, item, ',');) {
    if (!item.empty()) items.push_back(item);
  }
  return items;
}

}  // namespace lpvfe::cli
