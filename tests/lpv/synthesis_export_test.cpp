// `lpvfe design --export-sdp`: the SDPs the synthesis solves, written in SDPA sparse format through the
// solve hook, are solved again by Debian's `csdp` binary (package coinor-csdp), which must find the
// library's objective to 1e-6 relative, in both the as-solved (scaled) and the original form.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>

#include "lpvfe/lpv/observer_synthesis.h"

namespace lpvfe::lpv {
namespace {

// csdp's "Dual objective value" (the SDPA file's min c^T x), run in `directory` (no param.csdp there).
std::optional<double> csdpObjective(const std::filesystem::path& file) {
  const std::string binary = "/usr/bin/csdp";
  const std::filesystem::path output = file.string() + ".out";
  const std::string command = "cd '" + file.parent_path().string() + "' && " + binary + " '" + file.string() + "' > '" +
                              output.string() + "' 2>&1";
  if (std::system(command.c_str()) != 0) return std::nullopt;
  std::ifstream in(output);
  std::string line;
  const std::string key = "Dual objective value:";
  while (std::getline(in, line)) {
    if (line.rfind(key, 0) == 0) return std::stod(line.substr(key.size()));
  }
  return std::nullopt;
}

// The caller's objective from the file's objective, as its comment states: "(c^T x) / scale + offset"
// (as solved) or "c^T x + offset" (original).
double callerObjective(const std::filesystem::path& file, double file_objective) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    const std::string scaled = "\"caller's objective = (c^T x) / ", original = "\"caller's objective = c^T x + ";
    std::istringstream rest;
    double scale = 1.0, offset = 0.0;
    char plus = 0;
    if (line.rfind(scaled, 0) == 0) {
      rest.str(line.substr(scaled.size()));
      rest >> scale >> plus >> offset;
      return file_objective / scale + offset;
    }
    if (line.rfind(original, 0) == 0) {
      rest.str(line.substr(original.size()));
      rest >> offset;
      return file_objective + offset;
    }
  }
  ADD_FAILURE() << "no objective comment in " << file;
  return file_objective;
}

TEST(SynthesisExport, CsdpBinaryReproducesTheObjectiveOfAnExportedSolve) {
  if (!std::filesystem::exists("/usr/bin/csdp")) GTEST_SKIP() << "csdp binary not installed (apt-get install coinor-csdp)";
  const std::filesystem::path directory = std::filesystem::temp_directory_path() / "lpvfe_synthesis_export_test";
  std::filesystem::create_directories(directory);
  std::map<std::string, std::filesystem::path> as_solved, original;
  const SolveHook hook = [&](const std::string& name, const lmi::Problem& problem, const lmi::SolverOptions& options) {
    as_solved[name] = directory / (name + ".dat-s");
    original[name] = directory / (name + ".original.dat-s");
    problem.exportSdpa(as_solved[name].string(), lmi::SdpaForm::kAsSolved, options);
    problem.exportSdpa(original[name].string(), lmi::SdpaForm::kOriginal, options);
  };
  const AugmentedModel model = buildAugmentedModel(vehicle::CornerParameters{}, sineRoadModel(2 * M_PI * 6.9));
  const ObserverDesign design = synthesizeObserver(model, 21.0, SynthesisSettings{}, hook);
  ASSERT_TRUE(design.ok()) << design.failure;
  EXPECT_EQ(static_cast<int>(as_solved.size()), design.solves);
  ASSERT_TRUE(as_solved.count("1-h2-only"));
  // The first solve is the H2-only design, whose objective the design reports as trace_n_minimum.
  for (const auto& file : {as_solved["1-h2-only"], original["1-h2-only"]}) {
    const std::optional<double> csdp = csdpObjective(file);
    ASSERT_TRUE(csdp.has_value()) << "csdp failed on " << file;
    EXPECT_NEAR(callerObjective(file, *csdp), design.trace_n_minimum, 1e-6 * design.trace_n_minimum) << file;
  }
  std::filesystem::remove_all(directory);
}

}  // namespace
}  // namespace lpvfe::lpv
