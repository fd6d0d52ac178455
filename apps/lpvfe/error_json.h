#pragma once
// The one JSON object a command prints on stdout when it fails under --json (docs/interfaces.md), so a
// script that reads stdout gets the reason: {"error": {"message": ..., "file": ..., "key": ...}}.
// file and key are read off the message, which follows the conventions of lpvfe/error.h and
// io/toml_document.h ("<file>: key '<table.key>' ...", "<file>: column '<name>', row N: ..."): file is the
// leading path when it names an existing file or directory, key the quoted key or column name; either is
// null when the message has none.
#include <string>

#include "lpvfe/io/json.h"

namespace lpvfe::cli {

io::Json errorJson(const std::string& message);

}  // namespace lpvfe::cli
