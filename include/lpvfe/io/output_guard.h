#pragma once
// Refuses an output path that names one of the command's own inputs (`lpvfe estimate --data l.csv -o l.csv`
// would replace the user's log with the run): InputError naming both the option and the input, unless the
// user asked for it (`--overwrite-input`). "The same file" is decided by the file system (same device and
// inode, so a different spelling, a symbolic or a hard link count too), not by comparing the strings; an
// output that does not exist yet cannot be an input.
#include <string>
#include <utility>
#include <vector>

namespace lpvfe::io {

struct NamedInput {
  std::string what;  // how the user gave it: "--data", "--gains", "the scenario"
  std::string path;  // may be empty (an input not given)
};

// `output_option` names the option the output came from ("-o"), for the message.
void refuseOverwritingInputs(const std::string& output, const std::string& output_option,
                             const std::vector<NamedInput>& inputs, bool overwrite_allowed);

}  // namespace lpvfe::io
