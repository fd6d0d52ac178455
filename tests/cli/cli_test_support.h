#pragma once
// Runs the built `lpvfe` executable (LPVFE_CLI) and captures its exit code, stdout and stderr.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace lpvfe::testing {

struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string readWhole(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// A fresh directory under the system temporary directory, removed by the destructor.
class TemporaryDirectory {
 public:
  TemporaryDirectory() {
    std::random_device device;
    path_ = std::filesystem::temp_directory_path() / ("lpvfe-cli-" + std::to_string(device()));
    std::filesystem::create_directories(path_);
  }
  ~TemporaryDirectory() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    const auto file = path_ / name;
    std::ofstream(file) << text;
    return file;
  }

 private:
  std::filesystem::path path_;
};

// Runs `command` through the shell, capturing stdout and stderr into `scratch`.
inline CommandResult runShellCommand(const std::string& command, const TemporaryDirectory& scratch) {
  const auto out = scratch.path() / "stdout.txt";
  const auto err = scratch.path() / "stderr.txt";
  const std::string full = command + " > '" + out.string() + "' 2> '" + err.string() + "'";
  const int status = std::system(full.c_str());
  CommandResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = readWhole(out);
  result.err = readWhole(err);
  return result;
}

// `arguments` are appended to the executable path as they are (quote them yourself if needed);
// `environment` ("NAME=VALUE ...") is set for this run only.
inline CommandResult runCli(const std::string& arguments, const TemporaryDirectory& scratch, const std::string& environment = "") {
  return runShellCommand((environment.empty() ? "" : "env " + environment + " ") + std::string(LPVFE_CLI) + " " + arguments, scratch);
}

}  // namespace lpvfe::testing
