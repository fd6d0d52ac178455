#pragma once
// Where the shipped data is found: the built-in vehicles/, designs/, scenarios/ and campaigns/ (docs/install.md,
// "How data is found"). Never the source tree: an installed binary reads <prefix>/share/lpvfe, found from its own
// location, and a build tree has <build>/share/lpvfe (links to the source folders made by CMake).
//
// Search order: every directory in $LPVFE_DATA_DIR (a ':'-separated list, like PATH; empty entries are skipped),
// then the default set by setDataDirectory (the lpvfe executable sets executableDataDirectory()).
#include <string>
#include <string_view>
#include <vector>

namespace lpvfe::io {

void setDataDirectory(std::string directory);
std::vector<std::string> dataDirectories();

// The data directory beside the running executable (read from /proc/self/exe): <exe dir>/share/lpvfe (a build
// tree) or <exe dir>/../share/lpvfe (an install, <prefix>/bin/lpvfe), the first that holds a vehicles/ folder;
// empty if neither does.
std::string executableDataDirectory();

// One sentence for an error: where the data was looked for and how to point LPVFE_DATA_DIR at it.
std::string dataDirectorySearchText();

// Resolves the name of a shipped file of `folder` ("scenarios", "designs", "campaigns") to its path: a path
// (it contains '/' or ends in ".toml") is returned as given (its reader reports a missing file); a bare name
// such as "paper-sim" is the first <dir>/<folder>/<name>.toml over dataDirectories(). Throws InputError if no
// data directory has it, saying where it looked and which names exist. `what` names the thing in the message
// ("scenario", "design configuration", "campaign").
std::string resolveDataFile(std::string_view folder, const std::string& name_or_path, std::string_view what);

// How an output records an input file: a file of a data directory by its built-in name (the stem,
// "soben-car", for a file directly in vehicles/, scenarios/, designs/ or campaigns/; the path relative to the
// data directory, "scenarios/stress/step.toml", for one deeper), any other path as given. So no output names
// a directory of the machine that made it for a built-in file.
std::string dataFileLabel(const std::string& path);

}  // namespace lpvfe::io
