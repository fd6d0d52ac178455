// `lpvfe simulate` with a [control] table (docs/control.md): the shipped closed-loop scenarios run, their
// JSON summary has the ride metrics and the controller's outcome, and with one damper at 50 % the
// fault-tolerant run holds the road better than the same controller without fault tolerance. Every
// open-loop summary has the ride metrics too (per corner and for the body on a full vehicle).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_test_support.h"
#include "lpvfe/io/time_series.h"

namespace lpvfe::testing {
namespace {

const char* const kRideKeys[] = {"wk_rms", "vdv", "body_rms", "tyre_load_ratio", "travel_used", "z_def_rms", "damper_energy",
                                 "damper_energy_returned"};

nlohmann::json simulateJson(const std::string& scenario, const TemporaryDirectory& scratch, const std::string& output) {
  const CommandResult result = runCli("simulate '" + scenario + "' -o '" + (scratch.path() / output).string() + "' --json", scratch);
  EXPECT_EQ(result.exit_code, 0) << result.err;
  return nlohmann::json::parse(result.out);
}

void expectRideKeys(const nlohmann::json& metrics, const std::string& where) {
  for (const char* key : kRideKeys) {
    ASSERT_TRUE(metrics.contains(key)) << where << ": " << key;
    EXPECT_TRUE(metrics[key].is_number()) << where << ": " << key;
  }
  EXPECT_GT(metrics["wk_rms"].get<double>(), 0.0) << where;
  EXPECT_GT(metrics["tyre_load_ratio"].get<double>(), 0.0) << where;
  EXPECT_GE(metrics["damper_energy"].get<double>(), 0.0) << where;  // a semi-active damper takes energy out
}

TEST(ControlSimulateCli, FaultTolerantSkyhookHoldsTheRoadBetterThanTheUncompensatedOne) {
  TemporaryDirectory scratch;
  const std::string dir = std::string(LPVFE_SOURCE_DIR) + "/scenarios/control/";
  const nlohmann::json faulty = simulateJson(dir + "skyhook-iso-a.toml", scratch, "faulty.csv");
  const nlohmann::json tolerant = simulateJson(dir + "skyhook-iso-a-tolerant.toml", scratch, "tolerant.csv");
  for (const nlohmann::json* summary : {&faulty, &tolerant}) {
    expectRideKeys((*summary)["ride"]["corner"], "ride.corner");
    const nlohmann::json& control = (*summary)["control"];
    EXPECT_EQ(control["law"], "skyhook");
    EXPECT_TRUE(control["finite"].get<bool>());
    EXPECT_LE((*summary)["ride"]["corner"]["travel_used"].get<double>(), 1.0);
  }
  EXPECT_FALSE(faulty["control"]["fault_tolerant"].get<bool>());
  EXPECT_TRUE(tolerant["control"]["fault_tolerant"].get<bool>());
  EXPECT_EQ(faulty["control"]["tolerant_share"].get<double>(), 0.0);
  EXPECT_GT(tolerant["control"]["tolerant_share"].get<double>(), 0.5);  // the verdict read degraded
  EXPECT_LT(tolerant["ride"]["corner"]["tyre_load_ratio"].get<double>(),
            0.9 * faulty["ride"]["corner"]["tyre_load_ratio"].get<double>());
  // The series keeps the plant's columns and adds the controller's.
  const io::TimeSeries series = io::readTimeSeries((scratch.path() / "tolerant.csv").string());
  for (const char* name : {"t", "z_def", "zs_ddot", "d_c", "F_ER", "alpha", "z_def_true", "u_request", "alpha_used"}) {
    EXPECT_TRUE(series.has(name)) << name;
  }
  EXPECT_EQ(series.rows(), 6001u);
}

TEST(ControlSimulateCli, OpenLoopSummariesHaveTheRideMetricsPerCornerAndForTheBody) {
  TemporaryDirectory scratch;
  const auto quarter = scratch.write("quarter.toml", sineStepScenarioToml({.duration = 0.5, .estimators = {}}));
  const nlohmann::json q = simulateJson(quarter.string(), scratch, "quarter.csv");
  expectRideKeys(q["ride"]["corner"], "quarter ride.corner");
  EXPECT_TRUE(q["control"].is_null());
  const auto full = scratch.write("full.toml",
                                  "duration = 0.5\ndt = 0.001\nvehicle = \"soben-car-full\"\n[plant]\nmodel = \"full-vehicle\"\n"
                                  "[road]\nkind = \"sine\"\namplitude = 0.002\nfrequency = 8.0\nspeed = 14.9\n"
                                  "right_track_scale = 0.9\nright_track_delay = 0.005\n[pwm]\nconstant = 0.3\n"
                                  "[fault]\nkind = \"none\"\n[metrics]\nwindow = [0.0, 0.5]\n");
  const nlohmann::json f = simulateJson(full.string(), scratch, "full.csv");
  for (const char* corner : {"fl", "fr", "rl", "rr"}) expectRideKeys(f["ride"][corner], corner);
  for (const char* key : {"wk_rms", "vdv", "heave_rms", "pitch_rms", "roll_rms"}) {
    EXPECT_TRUE(f["ride"]["body"][key].is_number()) << key;
  }
  // The right track is scaled 0.9 and delayed: the body rolls.
  EXPECT_GT(f["ride"]["body"]["roll_rms"].get<double>(), 0.0);
}

TEST(ControlSimulateCli, AFullVehicleWithAControlTableRunsTheClosedLoopPerCorner) {
  TemporaryDirectory scratch;
  const auto full = scratch.write("full-control.toml",
                                  "duration = 1.0\ndt = 0.001\nvehicle = \"soben-car-full\"\n[plant]\nmodel = \"full-vehicle\"\n"
                                  "[road]\nkind = \"iso8608\"\nclass = \"A\"\nspeed = 14.9\ngeometric_scale = 0.2\n"
                                  "[fault]\nkind = \"none\"\n[corners.front-left.fault]\nkind = \"step\"\nt_start = 0.0\n"
                                  "alpha_end = 0.5\n[control]\nlaw = \"skyhook\"\nfault_tolerant = true\n"
                                  "[metrics]\nwindow = [0.5, 1.0]\n");
  const nlohmann::json summary = simulateJson(full.string(), scratch, "full.csv");
  for (const char* corner : {"fl", "fr", "rl", "rr"}) expectRideKeys(summary["ride"][corner], corner);
  EXPECT_TRUE(summary["ride"]["body"]["wk_rms"].is_number());
  EXPECT_EQ(summary["control"]["law"], "skyhook");
  EXPECT_TRUE(summary["control"]["finite"].get<bool>());
  const io::TimeSeries series = io::readTimeSeries((scratch.path() / "full.csv").string());
  for (const char* name : {"z_def_fl", "d_c_rr", "alpha_fl", "u_request_fr", "alpha_used_fl"}) EXPECT_TRUE(series.has(name)) << name;
  EXPECT_DOUBLE_EQ(series.column("alpha_fl").back(), 0.5);
  EXPECT_DOUBLE_EQ(series.column("alpha_fr").back(), 1.0);
}

}  // namespace
}  // namespace lpvfe::testing
