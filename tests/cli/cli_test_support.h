#pragma once
// Runs the built `lpvfe` executable (LPVFE_CLI) and captures its exit code, stdout and stderr.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>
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

// The short quarter-car scenario the CLI tests simulate: the Soben-car (quarter-car-nonlinear) on a 6 Hz,
// 5 mm sine road at a constant duty, alpha stepping from 1 to alpha_end at t_start, metrics from
// metrics_from to the end; estimators empty: the scenario's default set (no [estimators] table).
struct SineStepScenario {
  double duration = 1.0;  // s
  double duty = 0.2;      // d_c, fraction
  double t_start = 0.5;   // s
  double alpha_end = 0.7;
  double metrics_from = 0.0;  // s
  std::vector<std::string> estimators;
};

// A TOML float: the shortest text, with ".0" where it would read as an integer (3 -> "3.0").
inline std::string tomlFloat(double value) {
  std::ostringstream text;
  text << value;
  std::string out = text.str();
  if (out.find_first_of(".eE") == std::string::npos) out += ".0";
  return out;
}

inline std::string sineStepScenarioToml(const SineStepScenario& s) {
  std::string text = "duration = " + tomlFloat(s.duration) +
                     "\ndt = 0.001\nvehicle = \"soben-car\"\n[plant]\nmodel = \"quarter-car-nonlinear\"\n"
                     "[road]\nkind = \"sine\"\namplitude = 0.005\nfrequency = 6.0\n[pwm]\nconstant = " +
                     tomlFloat(s.duty) + "\n[fault]\nkind = \"step\"\nt_start = " + tomlFloat(s.t_start) +
                     "\nalpha_end = " + tomlFloat(s.alpha_end) + "\n";
  if (!s.estimators.empty()) {
    text += "[estimators]\nrun = [";
    for (std::size_t i = 0; i < s.estimators.size(); ++i) text += (i ? ", \"" : "\"") + s.estimators[i] + "\"";
    text += "]\n";
  }
  text += "[metrics]\nwindow = [" + tomlFloat(s.metrics_from) + ", " + tomlFloat(s.duration) + "]\n";
  return text;
}

}  // namespace lpvfe::testing
