#pragma once
// JSON for machine-readable output (`--json` summaries, docs/interfaces.md). `Json` keeps keys in
// insertion order so summaries read in the order they were built (nlohmann::json would sort them).
#include <nlohmann/json.hpp>
#include <string>

namespace lpvfe::io {

using Json = nlohmann::ordered_json;

// One compact line, no trailing newline: what `--json` prints on stdout. Invalid UTF-8 in strings (a file
// name from a user's disk) is replaced by U+FFFD instead of throwing; NaN and infinities become null, as
// nlohmann::json always does (JSON has no NaN).
inline std::string toJsonLine(const Json& value) {
  return value.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

}  // namespace lpvfe::io
