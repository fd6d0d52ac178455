#pragma once
// The report tests use the CLI tests' scratch directory and file helpers.
#include <filesystem>
#include <fstream>
#include <string>

#include "cli/cli_test_support.h"

namespace lpvfe::testing {

using ScratchDirectory = TemporaryDirectory;

inline std::string slurp(const std::filesystem::path& path) { return readWhole(path); }

inline void spit(const std::filesystem::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

}  // namespace lpvfe::testing
