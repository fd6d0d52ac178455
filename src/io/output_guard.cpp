// Output paths that name an input. See output_guard.h.
#include "lpvfe/io/output_guard.h"

#include <filesystem>
#include <system_error>

#include "lpvfe/error.h"

namespace lpvfe::io {

void refuseOverwritingInputs(const std::string& output, const std::string& output_option,
                             const std::vector<NamedInput>& inputs, bool overwrite_allowed) {
  if (overwrite_allowed || output.empty()) return;
  for (const NamedInput& input : inputs) {
    if (input.path.empty()) continue;
    std::error_code error;
    // false (with `error` set) when either does not exist: a new output replaces nothing.
    if (!std::filesystem::equivalent(output, input.path, error) || error) continue;
    throw InputError("refusing to write '" + output + "' (" + output_option + "): it is the input '" + input.path +
                     "' (" + input.what + "), which the run would replace; write elsewhere, or pass --overwrite-input");
  }
}

}  // namespace lpvfe::io
