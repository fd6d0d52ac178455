#pragma once
// Shared by the codegen tests: shell commands, a scratch directory, the paper scenarios' logged sensors with
// their gains (designed in-process, cached), the library's estimator run on them, and the generated C
// compiled (its data and the kernel) with a small driver that reads sensor samples and prints every output with %.17g.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

#include "cli/cli_test_support.h"
#include "lpvfe/vehicle/er_damper.h"
#include "lpvfe/codegen/observer_codegen.h"
#include "lpvfe/estimation/fault_alarm.h"
#include "lpvfe/estimation/fault_verdict.h"
#include "lpvfe/estimation/lpv_observer.h"
#include "lpvfe/io/scenario_file.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/lpv/gains_export.h"
#include "lpvfe/sim/plant_simulation.h"

namespace lpvfe::codegen::testing {

using lpvfe::testing::readWhole;
using Scratch = lpvfe::testing::TemporaryDirectory;  // a fresh directory, removed by the destructor

struct ShellResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

inline ShellResult shell(const std::string& command, const Scratch& scratch) {
  const auto log = scratch.path() / "shell-output.txt";
  const int status = std::system((command + " > '" + log.string() + "' 2>&1").c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, readWhole(log)};
}

// Fails the test (not skips it) when a compiler the tests need is missing: CI installs them.
inline bool haveTool(const std::string& tool, const Scratch& scratch) {
  const bool found = shell("command -v " + tool, scratch).exit_code == 0;
  EXPECT_TRUE(found) << tool << " is not on PATH; install it (scripts/setup.sh installs gcc and gcc-arm-none-eabi)";
  return found;
}

// The gains file's design for a corner of `vehicle_file` and a sine road of `road_hz`, as `lpvfe simulate`
// makes it (cli/estimator_setup.cpp defaultGains), cached per argument.
inline const io::GainsFile& designFor(const std::string& vehicle_file, double road_hz) {
  static std::map<std::pair<std::string, double>, io::GainsFile> cache;
  const auto key = std::make_pair(vehicle_file, road_hz);
  if (auto it = cache.find(key); it != cache.end()) return it->second;
  const vehicle::VehicleParameters vehicle = io::loadVehicle(vehicle_file);
  const lpv::AugmentedModel model = lpv::buildAugmentedModel(vehicle.corner, lpv::sineRoadModel(2.0 * M_PI * road_hz));
  const lpv::ObserverDesign design = lpv::synthesizeObserver(model, vehicle::forceRange(vehicle.damper), lpv::SynthesisSettings{});
  EXPECT_TRUE(design.ok());
  lpv::GainsExportOptions options;
  options.vehicle_file = vehicle_file;
  io::GainsFile gains = lpv::toGainsFile(design, lpv::verifyDesign(design, 101), vehicle, options);
  gains.source = "the test design for " + vehicle_file;
  return cache.emplace(key, std::move(gains)).first->second;
}

// A paper scenario shortened to `duration` s with its faults moved to start at 4 s, simulated (cached).
struct Logged {
  sim::Scenario scenario;
  io::TimeSeries run;
  const io::GainsFile* gains = nullptr;
  std::vector<std::string> suffixes;  // "" or the four corners
};

inline const Logged& logged(const std::string& name, double duration) {
  static std::map<std::string, Logged> cache;
  if (auto it = cache.find(name); it != cache.end()) return it->second;
  io::setDataDirectory(LPVFE_SOURCE_DIR);
  Logged l;
  l.scenario = io::loadScenario(std::string(LPVFE_SOURCE_DIR) + "/scenarios/" + name + ".toml");
  l.scenario.duration = duration;
  std::vector<vehicle::FaultSpec*> faults = {&l.scenario.fault};
  for (auto& f : l.scenario.corner_faults) faults.push_back(&f);
  double first = 1e300;
  for (const auto* f : faults) {
    if (f->kind != vehicle::FaultSpec::Kind::kNone) first = std::min(first, f->t_start);
  }
  for (auto* f : faults) {
    if (f->kind == vehicle::FaultSpec::Kind::kNone || first > 1e299) continue;
    f->t_start -= first - 4.0;
    f->t_end -= first - 4.0;
  }
  l.run = sim::simulatePlant(l.scenario);
  l.gains = &designFor(l.scenario.vehicle, l.scenario.road.frequency * (1.0 + l.scenario.road_frequency_error));
  l.suffixes = l.scenario.plant == sim::PlantModel::kFullVehicle
                   ? std::vector<std::string>(sim::kCornerSuffixes.begin(), sim::kCornerSuffixes.end())
                   : std::vector<std::string>{""};
  return cache.emplace(name, std::move(l)).first->second;
}

// Every output of one estimator run, per sample.
struct Outputs {
  std::vector<double> alpha_hat, severity, rho;
  std::vector<int> alarm, updating, verdict;
};

// The sensors of one corner as the driver reads them: z_def zs_ddot d_c has_rate rate.
inline std::string sensorText(const io::TimeSeries& run, const std::string& suffix, bool measured_rate) {
  const auto& z = run.column("z_def" + suffix);
  const auto& a = run.column("zs_ddot" + suffix);
  const auto& d = run.column("d_c" + suffix);
  const auto* rate = measured_rate ? &run.column("z_def_dot_true" + suffix) : nullptr;
  std::string text;
  char line[160];
  for (std::size_t k = 0; k < z.size(); ++k) {
    std::snprintf(line, sizeof line, "%.17g %.17g %.17g %d %.17g\n", z[k], a[k], d[k], rate ? 1 : 0, rate ? (*rate)[k] : 0.0);
    text += line;
  }
  return text;
}

// The library's estimator on the same samples, as sim::runEstimators runs it (observer, then the alarm).
// `as_float`: the samples rounded to float first, as the float version receives them.
inline Outputs runLibrary(const io::GainsFile& gains, const io::TimeSeries& run, const std::string& suffix, bool measured_rate,
                          bool as_float = false) {
  const auto rounded = [as_float](double v) { return as_float ? static_cast<double>(static_cast<float>(v)) : v; };
  estimation::LpvObserver observer(gains);
  estimation::FaultVerdict verdict(estimation::VerdictOptions{}, gains.sample_time);
  const auto& z = run.column("z_def" + suffix);
  const auto& a = run.column("zs_ddot" + suffix);
  const auto& d = run.column("d_c" + suffix);
  const auto* rate = measured_rate ? &run.column("z_def_dot_true" + suffix) : nullptr;
  Outputs out;
  for (std::size_t k = 0; k < z.size(); ++k) {
    estimation::SensorSample sample;
    sample.z_def = rounded(z[k]);
    sample.zs_ddot = rounded(a[k]);
    sample.d_c = rounded(d[k]);
    if (rate != nullptr) sample.z_def_dot = rounded((*rate)[k]);
    const estimation::EstimatorOutput o = observer.step(sample);
    const estimation::VerdictState v = verdict.step(o.alpha_hat, o.alpha_updating);
    const estimation::AlarmState& s = v.alarm;
    out.alpha_hat.push_back(o.alpha_hat);
    out.rho.push_back(o.rho);
    out.updating.push_back(o.alpha_updating ? 1 : 0);
    out.alarm.push_back(s.active ? 1 : 0);
    out.severity.push_back(s.severity);
    out.verdict.push_back(static_cast<int>(v.verdict));
  }
  return out;
}

// Reads the sensor file (argv[1]) and writes every output (argv[2]); with argv[3] = "2" it then resets the
// observer and runs the file a second time, appending the outputs.
inline constexpr const char* kDriver = R"(#include <stdio.h>
#include <stdlib.h>
#include "lpvfe_observer.h"

static lpvfe_observer observer; /* caller-owned state */

static int run(const char *in_path, FILE *out)
{
  FILE *in = fopen(in_path, "r");
  double z, a, d, rate;
  int has_rate;
  lpvfe_observer_input input;
  lpvfe_observer_output output;
  if (in == NULL) return 1;
  while (fscanf(in, "%lf %lf %lf %d %lf", &z, &a, &d, &has_rate, &rate) == 5) {
    input.z_def = (lpvfe_real)z;
    input.zs_ddot = (lpvfe_real)a;
    input.d_c = (lpvfe_real)d;
    input.has_z_def_dot = has_rate;
    input.z_def_dot = (lpvfe_real)rate;
    lpvfe_observer_step(&observer, &input, &output);
    fprintf(out, "%.17g %d %.17g %.17g %d %d\n", (double)output.alpha_hat, output.alarm_active, (double)output.severity,
            (double)output.rho, output.alpha_updating, output.verdict);
  }
  fclose(in);
  return 0;
}

int main(int argc, char **argv)
{
  FILE *out;
  if (argc < 3) return 2;
  out = fopen(argv[2], "w");
  if (out == NULL) return 1;
  lpvfe_observer_init(&observer);
  if (run(argv[1], out) != 0) return 1;
  if (argc > 3 && atoi(argv[3]) == 2) {
    lpvfe_observer_reset(&observer);
    if (run(argv[1], out) != 0) return 1;
  }
  return fclose(out) == 0 ? 0 : 1;
}
)";

inline constexpr const char* kStrictC99 = "gcc -std=c99 -Wall -Wextra -Werror -pedantic";

// Writes the generated files and the driver into `scratch` and builds the driver; false (with a test failure
// showing the compiler's output) if it does not compile.
inline bool buildDriver(const GeneratedObserver& generated, const Scratch& scratch, const std::string& name) {
  const auto dir = scratch.path() / name;
  std::filesystem::create_directories(dir);
  writeObserver(generated, dir.string());
  std::ofstream(dir / "driver.c") << kDriver;
  const ShellResult r = shell(std::string(kStrictC99) + " -O2 -I'" + dir.string() + "' '" + (dir / "driver.c").string() + "' '" +
                                  (dir / kSourceName).string() + "' '" + (dir / kKernelSourceName).string() + "' -o '" +
                                  (dir / "driver").string() + "' -lm",
                              scratch);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return r.exit_code == 0;
}

inline Outputs runDriver(const Scratch& scratch, const std::string& name, const std::string& sensors, int passes = 1) {
  const auto dir = scratch.path() / name;
  const auto in = dir / "sensors.txt", out = dir / "outputs.txt";
  std::ofstream(in) << sensors;
  // A stream, not operator+ chains: GCC 12 reports a false -Wrestrict in those once inlined (its PR 105329).
  std::ostringstream command;
  command << "'" << (dir / "driver").string() << "' '" << in.string() << "' '" << out.string() << "' " << passes;
  const ShellResult r = shell(command.str(), scratch);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  Outputs o;
  std::ifstream lines(out);
  double alpha, severity, rho;
  int alarm, updating, verdict;
  while (lines >> alpha >> alarm >> severity >> rho >> updating >> verdict) {
    o.alpha_hat.push_back(alpha);
    o.alarm.push_back(alarm);
    o.severity.push_back(severity);
    o.rho.push_back(rho);
    o.updating.push_back(updating);
    o.verdict.push_back(verdict);
  }
  return o;
}

struct Comparison {
  double alpha = 0.0, rho = 0.0, severity = 0.0;  // max |difference|
  int alarm_mismatches = 0, updating_mismatches = 0, verdict_mismatches = 0;
  int mismatch_samples = 0;  // samples the library calls model_mismatch (the comparison reached that code)
};

inline Comparison compare(const Outputs& library, const Outputs& generated) {
  Comparison c;
  EXPECT_EQ(library.alpha_hat.size(), generated.alpha_hat.size());
  const std::size_t n = std::min(library.alpha_hat.size(), generated.alpha_hat.size());
  if (n == 0) c.alpha = 1e300;
  for (std::size_t k = 0; k < n; ++k) {
    c.alpha = std::max(c.alpha, std::abs(library.alpha_hat[k] - generated.alpha_hat[k]));
    c.rho = std::max(c.rho, std::abs(library.rho[k] - generated.rho[k]));
    c.severity = std::max(c.severity, std::abs(library.severity[k] - generated.severity[k]));
    c.alarm_mismatches += library.alarm[k] != generated.alarm[k];
    c.updating_mismatches += library.updating[k] != generated.updating[k];
    c.verdict_mismatches += library.verdict[k] != generated.verdict[k];
    c.mismatch_samples += library.verdict[k] == static_cast<int>(estimation::Verdict::kModelMismatch);
  }
  return c;
}

}  // namespace lpvfe::codegen::testing
