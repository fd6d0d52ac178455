#pragma once
// Internal to the io module: a scenario from an already parsed TOML table (scenario_file.h's schema), so
// that a campaign can lay a case's keys over a base scenario (TomlTable::overlaid) and parse the result.
// root.file() is the scenario's path: Scenario::source, and the directory relative paths resolve against.
#include "io/toml_document.h"
#include "lpvfe/io/scenario.h"

namespace lpvfe::io::detail {

io::Scenario parseScenario(const TomlTable& root);

}  // namespace lpvfe::io::detail
