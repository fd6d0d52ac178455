// `lpvfe calibrate`: on a healthy drive written by `lpvfe simulate` (Soben-car corner, sine road, duty
// steps, default sensor noise) it writes the whole vehicle file again with a calibrated [damper] that
// io::loadVehicle reads back, prints the JSON keys, and refuses a log without zs_ddot naming the column.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <nlohmann/json.hpp>

#include "cli/cli_test_support.h"
#include "lpvfe/io/time_series.h"
#include "lpvfe/io/vehicle_file.h"

namespace lpvfe::testing {
namespace {

std::string join(std::initializer_list<std::string> pieces) {
  std::string text;
  for (const std::string& piece : pieces) text += piece;
  return text;
}

std::string quoted(const std::filesystem::path& path) { return join({"'", path.string(), "'"}); }

std::filesystem::path sobenCar() { return std::filesystem::path(LPVFE_SOURCE_DIR) / "vehicles/soben-car.toml"; }

// A 12 s healthy drive at 4 mm (at 5 mm more reversals fall in the clipped part, docs/identification.md), three duty levels, the default sensors (0.1 mm, 0.05 m/s^2).
std::string healthyScenario() {
  return join({"duration = 12.0\ndt = 0.001\nvehicle = \"", sobenCar().string(),
               "\"\n[plant]\nmodel = \"quarter-car-nonlinear\"\n"
               "[road]\nkind = \"sine\"\namplitude = 0.004\nfrequency = 6.0\n"
               "[pwm]\nsteps = [[0.0, 0.10], [4.0, 0.25], [8.0, 0.40]]\n"
               "[fault]\nkind = \"none\"\n[estimators]\nrun = []\n"});
}

// The simulated log with zs_ddot renamed to `accel` (so --map is needed) and the force sensor's column
// dropped from the header's meaning (calibrate never reads F_ER).
std::string renameColumn(const std::string& csv, const std::string& from, const std::string& to) {
  const std::size_t end = csv.find('\n');
  std::string header = csv.substr(0, end);
  const std::size_t at = join({",", header, ","}).find(join({",", from, ","}));
  if (at == std::string::npos) return csv;
  header.replace(at, from.size(), to);
  return header + csv.substr(end);
}

TEST(CalibrateCli, CalibratesAHealthyDriveAndWritesTheWholeVehicleFileThatLoadsBack) {
  TemporaryDirectory scratch;
  const auto scenario = scratch.write("healthy.toml", healthyScenario());
  const auto simulated = scratch.path() / "sim.csv";
  const CommandResult sim = runCli(join({"simulate ", quoted(scenario), " -o ", quoted(simulated)}), scratch);
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const auto log = scratch.write("drive.csv", renameColumn(readWhole(simulated), "zs_ddot", "accel"));

  const auto output = scratch.path() / "calibrated.toml";
  const auto fit = scratch.path() / "fit.csv";
  const CommandResult result =
      runCli(join({"calibrate --vehicle ", quoted(sobenCar()), " --data ", quoted(log), " --map zs_ddot=accel -o ",
                   quoted(output), " --fit-csv ", quoted(fit), " --derivative-cutoff 100 --json"}),
             scratch);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const nlohmann::json summary = nlohmann::json::parse(result.out);
  EXPECT_NE(result.err.find("force_max"), std::string::npos) << result.err;  // the table on stderr
  for (const char* key : {"estimates", "standard_errors", "ci95", "identifiable", "parameters", "force_limit",
                          "nrmse", "fit_percent", "rmse", "force_noise_rss", "force_noise_bound", "m_s", "k_s"}) {
    EXPECT_TRUE(summary.contains(key)) << key;
  }
  const vehicle::VehicleParameters calibrated = io::loadVehicle(output.string());
  for (const char* name : {"k_nom", "c_nom", "beta1", "beta2", "tau"}) {
    SCOPED_TRACE(name);
    EXPECT_TRUE(summary["identifiable"].contains(name));
    EXPECT_EQ(summary["ci95"][name].size(), 2u);
  }
  EXPECT_EQ(calibrated.damper.k_nom, summary["estimates"]["k_nom"].get<double>());
  EXPECT_EQ(calibrated.damper.c_nom, summary["estimates"]["c_nom"].get<double>());
  EXPECT_EQ(calibrated.damper.beta1, summary["estimates"]["beta1"].get<double>());
  EXPECT_EQ(calibrated.damper.beta2, summary["estimates"]["beta2"].get<double>());
  EXPECT_EQ(calibrated.damper.tau, summary["estimates"]["tau"].get<double>());
  const nlohmann::json& limit = summary["force_limit"];
  ASSERT_TRUE(limit.contains("status"));
  if (limit["value"].is_string()) {
    EXPECT_EQ(limit["value"].get<std::string>(), "none");
    EXPECT_TRUE(std::isinf(calibrated.damper.force_max));
  } else {
    EXPECT_EQ(calibrated.damper.force_max, limit["value"].get<double>());
  }
  // The Table 2 damper comes back from the force balance alone.
  EXPECT_NEAR(calibrated.damper.c_nom, 59.97, 0.05 * 59.97);
  EXPECT_NEAR(calibrated.damper.beta1, 35.8, 0.05 * 35.8);
  EXPECT_NEAR(calibrated.damper.tau, 0.020, 0.05 * 0.020);
  // The rest of the file is the input's: [vehicle] and its comments.
  EXPECT_EQ(calibrated.name, "soben-car");
  EXPECT_EQ(calibrated.corner.k_s, 1396.80);
  EXPECT_EQ(calibrated.corner.m_s, 2.27);
  const std::string text = readWhole(output);
  EXPECT_NE(text.find("# Soben-car: the 1/5-scale test vehicle"), std::string::npos);
  EXPECT_NE(text.find("k_t = 12269.81     # tyre vertical stiffness, N/m"), std::string::npos);
  EXPECT_NE(text.find("calibrated: standard error"), std::string::npos);
  EXPECT_NE(text.find("F_damper = -(m_s zs_ddot + F_spring(z_def))"), std::string::npos);

  const io::TimeSeries figure = io::readTimeSeries(fit.string());
  EXPECT_EQ(figure.names, (std::vector<std::string>{"t", "F_derived", "F_model"}));
}

TEST(CalibrateCli, AMissingColumnExitsWith2AndNamesIt) {
  TemporaryDirectory scratch;
  std::string rows = "t,z_def,d_c\n";
  for (int k = 0; k < 30; ++k) rows += std::to_string(k * 1e-3) + ",0.001,0.2\n";
  const auto log = scratch.write("no-accel.csv", rows);
  const CommandResult missing = runCli(join({"calibrate --vehicle ", quoted(sobenCar()), " --data ", quoted(log), " -o ",
                                             quoted(scratch.path() / "out.toml")}),
                                       scratch);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("'zs_ddot'"), std::string::npos) << missing.err;
  EXPECT_NE(missing.err.find("no-accel.csv"), std::string::npos) << missing.err;
  EXPECT_FALSE(std::filesystem::exists(scratch.path() / "out.toml"));

  const CommandResult map = runCli(join({"calibrate --vehicle ", quoted(sobenCar()), " --data ", quoted(log),
                                         " --map zs_ddot=accel -o ", quoted(scratch.path() / "out.toml")}),
                                   scratch);
  EXPECT_EQ(map.exit_code, 2);
  EXPECT_NE(map.err.find("'accel'"), std::string::npos) << map.err;

  // An output that is one of the inputs is refused (exit 2), before anything is fitted or written.
  const std::string before = readWhole(log);
  const CommandResult onto_log = runCli(join({"calibrate --vehicle ", quoted(sobenCar()), " --data ", quoted(log), " -o ",
                                              quoted(log)}),
                                        scratch);
  EXPECT_EQ(onto_log.exit_code, 2);
  EXPECT_NE(onto_log.err.find("--data"), std::string::npos) << onto_log.err;
  EXPECT_EQ(readWhole(log), before);
}

// A log in g whose accelerometer is 3 samples late is refused (exit 2) with the fix named; calibrate's own
// --scale and --shift apply that fix, and the calibration then equals the clean log's: the shift copies whole
// samples (the last 3 rows hold the last value), the scale undoes the division to rounding.
TEST(CalibrateCli, ScaleAndShiftRepairALogInGWithALateAccelerometer) {
  TemporaryDirectory scratch;
  const auto scenario = scratch.write("healthy.toml", healthyScenario());
  const auto clean = scratch.path() / "clean.csv";
  const CommandResult sim = runCli(join({"simulate ", quoted(scenario), " -o ", quoted(clean)}), scratch);
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  io::TimeSeries repaired_input = io::readTimeSeries(clean.string());
  const std::size_t column = static_cast<std::size_t>(
      std::find(repaired_input.names.begin(), repaired_input.names.end(), "zs_ddot") - repaired_input.names.begin());
  ASSERT_LT(column, repaired_input.names.size());
  std::vector<double>& accel = repaired_input.columns[column];
  const std::vector<double> logged = accel;
  for (std::size_t k = 0; k < accel.size(); ++k) accel[k] = (k < 3 ? logged[0] : logged[k - 3]) / 9.80665;
  const auto broken = scratch.path() / "broken.csv";
  io::writeTimeSeriesCsv(repaired_input, broken.string());

  const CommandResult refused = runCli(join({"calibrate --vehicle ", quoted(sobenCar()), " --data ", quoted(broken), " -o ",
                                             quoted(scratch.path() / "refused.toml")}),
                                       scratch);
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_NE(refused.err.find("--scale zs_ddot=9.80665"), std::string::npos) << refused.err;
  EXPECT_FALSE(std::filesystem::exists(scratch.path() / "refused.toml"));

  const auto calibrateJson = [&](const std::filesystem::path& log, const std::string& options, const std::string& name) {
    const CommandResult run = runCli(join({"calibrate --vehicle ", quoted(sobenCar()), " --data ", quoted(log), " -o ",
                                           quoted(scratch.path() / name), options, " --json"}),
                                     scratch);
    EXPECT_EQ(run.exit_code, 0) << run.err;
    return run.exit_code == 0 ? nlohmann::json::parse(run.out) : nlohmann::json();
  };
  const nlohmann::json reference = calibrateJson(clean, "", "clean.toml");
  const nlohmann::json repaired =
      calibrateJson(broken, " --scale zs_ddot=9.80665 --shift zs_ddot=-0.003", "repaired.toml");
  ASSERT_TRUE(reference.contains("estimates") && repaired.contains("estimates"));
  for (const char* name : {"k_nom", "c_nom", "beta1", "tau"}) {
    SCOPED_TRACE(name);
    const double expected = reference["estimates"][name].get<double>();
    EXPECT_NEAR(repaired["estimates"][name].get<double>(), expected, 1e-3 * std::abs(expected) + 1e-9);
  }
  // Without the shift the late accelerometer moves the fit (the test would not see a no-op --shift).
  const nlohmann::json scaled_only = calibrateJson(broken, " --scale zs_ddot=9.80665", "scaled.toml");
  ASSERT_TRUE(scaled_only.contains("estimates"));
  EXPECT_GT(std::abs(scaled_only["estimates"]["tau"].get<double>() - reference["estimates"]["tau"].get<double>()),
            1e-2 * reference["estimates"]["tau"].get<double>());

  const CommandResult bad_shift = runCli(join({"calibrate --vehicle ", quoted(sobenCar()), " --data ", quoted(broken),
                                               " --shift nothing=0.001 -o ", quoted(scratch.path() / "bad.toml")}),
                                         scratch);
  EXPECT_EQ(bad_shift.exit_code, 2);
  EXPECT_NE(bad_shift.err.find("'nothing'"), std::string::npos) << bad_shift.err;
}

}  // namespace
}  // namespace lpvfe::testing
