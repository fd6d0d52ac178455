#pragma once
// Error types shared by every module.
//
// InputError: the user's input (a file, a field, a column, an option) is wrong. Its message is one sentence
// that names the file and the key or column, and the bad value. The CLI maps it to exit code 2.
// Anything else thrown (std::runtime_error, ...) is a failure of the computation: exit code 1.
// Internal invariants are checked with assert, not with exceptions.
#include <stdexcept>
#include <string>

namespace lpvfe {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace lpvfe
