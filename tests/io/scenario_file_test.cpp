// Scenario files: the docs/interfaces.md schema parses into io::Scenario, paths resolve relative to the
// scenario file, and every invalid value is rejected with a message naming the file and the key.
#include "lpvfe/io/scenario_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "io/io_test_support.h"
#include "lpvfe/io/vehicle_file.h"

namespace lpvfe::io {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;
using testing::inputErrorMessage;
using testing::TemporaryDirectory;
using testing::writeText;
using FaultKind = vehicle::FaultSpec::Kind;
using PwmKind = vehicle::PwmSpec::Kind;
using RoadKind = vehicle::RoadSpec::Kind;

const std::string kSourceDir = LPVFE_SOURCE_DIR;

// Minimal valid scenario: only the required keys.
const std::string kMinimal = R"(duration = 80.0
dt = 0.001
[plant]
model = "quarter-car-nonlinear"
[road]
kind = "sine"
)";

class ScenarioFile : public ::testing::Test {
 protected:
  void SetUp() override { setDataDirectory(kSourceDir); }
  void TearDown() override { setDataDirectory(""); }
  std::string write(const std::string& text, const std::string& name = "x.toml") {
    return writeText(directory_.file(name), text);
  }
  std::string errorOf(const std::string& text) {
    const std::string path = write(text);
    const std::string message = inputErrorMessage([&] { loadScenario(path); });
    EXPECT_THAT(message, StartsWith(path + ": "));
    return message.substr(std::min(message.size(), path.size() + 2));  // without "<file>: "
  }
  TemporaryDirectory directory_;
};

TEST_F(ScenarioFile, TheDesignExampleParses) {
  const std::string path = write(R"(
duration = 80.0        # s
dt = 0.001             # s
vehicle = "soben-car"
[plant]
model = "quarter-car-nonlinear"
[road]
kind = "sine"
amplitude = 0.005
frequency = 5.0
[pwm]
steps = [[0.0, 0.10], [20.0, 0.25]]
[fault]
kind = "ramp"
t_start = 25.0
t_end = 55.0
alpha_end = 0.5
[sensors]
z_def_noise = 1e-4
zs_ddot_noise = 0.05
z_def_quantum = 1e-6
seed = 7
[observer]
road_frequency_error = 0.15
[estimators]
run = ["lpv", "smo", "ekf"]
[metrics]
window = [5.0, 80.0]
)");
  const io::Scenario scenario = loadScenario(path);
  EXPECT_EQ(scenario.source, path);
  EXPECT_EQ(scenario.duration, 80.0);
  EXPECT_EQ(scenario.dt, 0.001);
  EXPECT_EQ(scenario.vehicle, kSourceDir + "/vehicles/soben-car.toml");
  EXPECT_EQ(scenario.plant, io::PlantModel::kQuarterCarNonlinear);
  EXPECT_EQ(scenario.road.kind, RoadKind::kSine);
  EXPECT_EQ(scenario.road.amplitude, 0.005);
  EXPECT_EQ(scenario.road.frequency, 5.0);
  EXPECT_EQ(scenario.pwm.kind, PwmKind::kSteps);
  EXPECT_EQ(scenario.pwm.steps, (std::vector<std::pair<double, double>>{{0.0, 0.10}, {20.0, 0.25}}));
  EXPECT_EQ(scenario.fault.kind, FaultKind::kRamp);
  EXPECT_EQ(scenario.fault.t_start, 25.0);
  EXPECT_EQ(scenario.fault.t_end, 55.0);
  EXPECT_EQ(scenario.fault.alpha_end, 0.5);
  EXPECT_EQ(scenario.sensors.z_def_noise, 1e-4);
  EXPECT_EQ(scenario.sensors.zs_ddot_noise, 0.05);
  EXPECT_EQ(scenario.sensors.z_def_quantum, 1e-6);
  EXPECT_EQ(scenario.sensors.zs_ddot_quantum, 0.0);
  EXPECT_EQ(scenario.sensors.seed, 7u);
  EXPECT_EQ(scenario.road_frequency_error, 0.15);
  EXPECT_EQ(scenario.estimators, (std::vector<std::string>{"lpv", "smo", "ekf"}));
  EXPECT_EQ(scenario.metrics_window, (std::array<double, 2>{5.0, 80.0}));
  EXPECT_TRUE(scenario.corner_faults.empty());
  EXPECT_TRUE(scenario.corner_pwm.empty());
}

TEST_F(ScenarioFile, AbsentTablesKeepTheDefaults) {
  const io::Scenario scenario = loadScenario(write(kMinimal));
  const io::Scenario defaults;
  EXPECT_EQ(scenario.vehicle, kSourceDir + "/vehicles/soben-car.toml");
  EXPECT_EQ(scenario.pwm.kind, defaults.pwm.kind);
  EXPECT_EQ(scenario.pwm.constant, defaults.pwm.constant);
  EXPECT_EQ(scenario.fault.kind, FaultKind::kNone);
  EXPECT_EQ(scenario.road.amplitude, defaults.road.amplitude);
  EXPECT_EQ(scenario.sensors.zs_ddot_noise, defaults.sensors.zs_ddot_noise);
  EXPECT_EQ(scenario.estimators, defaults.estimators);
  EXPECT_EQ(scenario.metrics_window, defaults.metrics_window);
}

TEST_F(ScenarioFile, DefaultMetricsWindowFollowsTheDuration) {
  std::string text = kMinimal;
  text.replace(0, 15, "duration = 10.0");
  EXPECT_EQ(loadScenario(write(text)).metrics_window, (std::array<double, 2>{2.5, 10.0}));
}

TEST_F(ScenarioFile, RoadKindsMapTheirKeys) {
  io::Scenario scenario = loadScenario(write(
      "duration = 20\ndt = 0.002\n[plant]\nmodel = \"full-vehicle\"\n[road]\nkind = \"iso8608\"\nclass = \"D\"\n"
      "speed = 15.0\nseed = 42\nn_max = 10\nright_track_scale = 0.8\nright_track_delay = 0.01\n"));
  EXPECT_EQ(scenario.plant, io::PlantModel::kFullVehicle);
  EXPECT_EQ(scenario.road.kind, RoadKind::kIso8608);
  EXPECT_EQ(scenario.road.iso_class, 'D');
  EXPECT_EQ(scenario.road.speed, 15.0);
  EXPECT_EQ(scenario.road.seed, 42u);
  EXPECT_EQ(scenario.road.iso_n_min, vehicle::RoadSpec{}.iso_n_min);
  EXPECT_EQ(scenario.road.iso_n_max, 10.0);
  EXPECT_EQ(scenario.road.right_track_scale, 0.8);
  EXPECT_EQ(scenario.road.right_track_delay, 0.01);

  scenario = loadScenario(write("duration = 5\ndt = 0.001\n[plant]\nmodel = \"quarter-car-linear\"\n[road]\n"
                                "kind = \"bump\"\nheight = 0.02\nlength = 0.3\ntime = 1.5\n"));
  EXPECT_EQ(scenario.plant, io::PlantModel::kQuarterCarLinear);
  EXPECT_EQ(scenario.road.kind, RoadKind::kBump);
  EXPECT_EQ(scenario.road.bump_height, 0.02);
  EXPECT_EQ(scenario.road.bump_length, 0.3);
  EXPECT_EQ(scenario.road.bump_time, 1.5);
}

TEST_F(ScenarioFile, DataFilesResolveRelativeToTheScenario) {
  const std::string road = writeText(directory_.file("data/road.csv"), "t,z_r\n0,0\n");
  const std::string pwm = writeText(directory_.file("scenarios/pwm.csv"), "t,d_c\n0,0.2\n");
  const std::string alpha = writeText(directory_.file("alpha.csv"), "t,alpha\n0,1\n");
  const std::string vehicle = writeText(directory_.file("vehicles/mine.toml"), "");
  const std::string path = write(R"(duration = 10
dt = 0.001
vehicle = "../vehicles/mine.toml"
[plant]
model = "quarter-car-nonlinear"
[road]
kind = "file"
file = "../data/road.csv"
[pwm]
file = "pwm.csv"
[fault]
kind = "file"
file = ")" + alpha + "\"\n",
                                 "scenarios/run.toml");
  const io::Scenario scenario = loadScenario(path);
  EXPECT_EQ(scenario.vehicle, vehicle);
  EXPECT_EQ(scenario.road.kind, RoadKind::kFile);
  EXPECT_EQ(scenario.road.file, road);
  EXPECT_EQ(scenario.pwm.kind, PwmKind::kFile);
  EXPECT_EQ(scenario.pwm.file, pwm);
  EXPECT_EQ(scenario.fault.kind, FaultKind::kFile);
  EXPECT_EQ(scenario.fault.file, alpha);
}

TEST_F(ScenarioFile, FaultKinds) {
  io::Scenario scenario = loadScenario(write(kMinimal + "[fault]\nkind = \"step\"\nt_start = 3.0\nalpha_end = 0.4\n"));
  EXPECT_EQ(scenario.fault.kind, FaultKind::kStep);
  EXPECT_EQ(scenario.fault.t_start, 3.0);
  EXPECT_EQ(scenario.fault.alpha_end, 0.4);
  scenario = loadScenario(
      write(kMinimal + "[fault]\nkind = \"first-order\"\nt_start = 3\nalpha_end = 0\ntime_constant = 2.5\n"));
  EXPECT_EQ(scenario.fault.kind, FaultKind::kFirstOrder);
  EXPECT_EQ(scenario.fault.alpha_end, 0.0);
  EXPECT_EQ(scenario.fault.time_constant, 2.5);
  scenario = loadScenario(write(kMinimal + "[fault]\nkind = \"none\"\n[pwm]\nconstant = 1\n"));
  EXPECT_EQ(scenario.fault.kind, FaultKind::kNone);
  EXPECT_EQ(scenario.pwm.kind, PwmKind::kConstant);
  EXPECT_EQ(scenario.pwm.constant, 1.0);
}

TEST_F(ScenarioFile, RandomPwmAndIntermittentFault) {
  std::string text = kMinimal;
  text.replace(0, 15, "duration = 30.0");
  io::Scenario scenario = loadScenario(write(text + R"([pwm]
kind = "random"
min = 0.05
max = 0.45
hold_min = 0.1
hold_max = 0.5
seed = 3
[fault]
kind = "intermittent"
t_start = 5.0
alpha_end = 0.3
on_time = 0.5
off_time = 1.5
)"));
  EXPECT_EQ(scenario.pwm.kind, PwmKind::kRandom);
  EXPECT_EQ(scenario.pwm.random_min, 0.05);
  EXPECT_EQ(scenario.pwm.random_max, 0.45);
  EXPECT_EQ(scenario.pwm.hold_min, 0.1);
  EXPECT_EQ(scenario.pwm.hold_max, 0.5);
  EXPECT_EQ(scenario.pwm.seed, 3u);
  EXPECT_EQ(scenario.fault.kind, FaultKind::kIntermittent);
  EXPECT_EQ(scenario.fault.t_start, 5.0);
  EXPECT_EQ(scenario.fault.alpha_end, 0.3);
  EXPECT_EQ(scenario.fault.on_time, 0.5);
  EXPECT_EQ(scenario.fault.off_time, 1.5);
  // The run's end is where lastChangeStart() looks back from (fault_profile.h).
  EXPECT_EQ(scenario.fault.horizon, 30.0);
  // The seed is optional; `kind` may also name the original forms.
  scenario = loadScenario(write(kMinimal + "[pwm]\nkind = \"random\"\nmin = 0.2\nmax = 0.2\nhold_min = 1\nhold_max = 1\n"));
  EXPECT_EQ(scenario.pwm.seed, 1u);
  scenario = loadScenario(write(kMinimal + "[pwm]\nkind = \"constant\"\nconstant = 0.25\n"));
  EXPECT_EQ(scenario.pwm.kind, PwmKind::kConstant);
  EXPECT_EQ(scenario.pwm.constant, 0.25);
}

TEST_F(ScenarioFile, PerCornerIntermittentFaultsGetTheRunsEnd) {
  std::string text = kMinimal;
  text.replace(text.find("quarter-car-nonlinear"), 21, "full-vehicle");
  const io::Scenario scenario = loadScenario(write(text + R"([corners.rear-right.fault]
kind = "intermittent"
t_start = 10.0
alpha_end = 0.5
on_time = 2.0
off_time = 3.0
[corners.front-left.pwm]
kind = "random"
min = 0.1
max = 0.3
hold_min = 0.2
hold_max = 0.4
)"));
  ASSERT_EQ(scenario.corner_faults.size(), 4u);
  EXPECT_EQ(scenario.corner_faults[vehicle::kRearRight].kind, FaultKind::kIntermittent);
  EXPECT_EQ(scenario.corner_faults[vehicle::kRearRight].horizon, 80.0);
  EXPECT_EQ(scenario.corner_faults[vehicle::kFrontLeft].kind, FaultKind::kNone);
  ASSERT_EQ(scenario.corner_pwm.size(), 4u);
  EXPECT_EQ(scenario.corner_pwm[vehicle::kFrontLeft].kind, PwmKind::kRandom);
  EXPECT_EQ(scenario.corner_pwm[vehicle::kFrontLeft].random_max, 0.3);
  EXPECT_EQ(scenario.corner_pwm[vehicle::kRearLeft].kind, PwmKind::kConstant);
}

TEST_F(ScenarioFile, PerCornerOverridesFillFourEntries) {
  std::string text = kMinimal;
  text.replace(text.find("quarter-car-nonlinear"), 21, "full-vehicle");
  text += R"([pwm]
constant = 0.3
[fault]
kind = "ramp"
t_start = 25.0
t_end = 55.0
alpha_end = 0.5
[corners.rear-left.fault]
kind = "step"
t_start = 10.0
alpha_end = 0.2
[corners.front-right.pwm]
steps = [[0.0, 0.5]]
)";
  const io::Scenario scenario = loadScenario(write(text));
  ASSERT_EQ(scenario.corner_faults.size(), 4u);
  ASSERT_EQ(scenario.corner_pwm.size(), 4u);
  EXPECT_EQ(scenario.corner_faults[vehicle::kFrontLeft].kind, FaultKind::kRamp);
  EXPECT_EQ(scenario.corner_faults[vehicle::kFrontRight].kind, FaultKind::kRamp);
  EXPECT_EQ(scenario.corner_faults[vehicle::kRearLeft].kind, FaultKind::kStep);
  EXPECT_EQ(scenario.corner_faults[vehicle::kRearLeft].alpha_end, 0.2);
  EXPECT_EQ(scenario.corner_faults[vehicle::kRearRight].t_end, 55.0);
  EXPECT_EQ(scenario.corner_pwm[vehicle::kFrontLeft].kind, PwmKind::kConstant);
  EXPECT_EQ(scenario.corner_pwm[vehicle::kFrontRight].kind, PwmKind::kSteps);
  EXPECT_EQ(scenario.corner_pwm[vehicle::kFrontRight].steps.front().second, 0.5);
  EXPECT_EQ(scenario.corner_pwm[vehicle::kRearRight].constant, 0.3);
}

struct BadScenario {
  const char* what;
  std::string text;
  std::string expected;  // the message without "<file>: ", or a substring of it if `exact` is false
  bool exact = true;
};

class ScenarioFileErrors : public ScenarioFile, public ::testing::WithParamInterface<BadScenario> {};

TEST_P(ScenarioFileErrors, NameTheFileAndTheKey) {
  const std::string message = errorOf(GetParam().text);
  if (GetParam().exact) {
    EXPECT_EQ(message, GetParam().expected);
  } else {
    EXPECT_THAT(message, HasSubstr(GetParam().expected));
  }
}

// kMinimal with `find` replaced by `replace`.
std::string minimalWith(const std::string& find, const std::string& replace) {
  std::string text = kMinimal;
  const std::size_t at = text.find(find);
  EXPECT_NE(at, std::string::npos) << find;
  if (at != std::string::npos) text.replace(at, find.size(), replace);
  return text;
}

INSTANTIATE_TEST_SUITE_P(
    ScenarioFile, ScenarioFileErrors,
    ::testing::Values(
        BadScenario{"MissingDuration", minimalWith("duration = 80.0\n", ""), "missing required key 'duration'"},
        BadScenario{"MissingDt", minimalWith("dt = 0.001\n", ""), "missing required key 'dt'"},
        BadScenario{"MissingPlant", minimalWith("[plant]\nmodel = \"quarter-car-nonlinear\"\n", ""),
                    "missing required key 'plant.model'"},
        BadScenario{"MissingModel", minimalWith("model = \"quarter-car-nonlinear\"\n", ""),
                    "missing required key 'plant.model'"},
        BadScenario{"MissingRoadKind", minimalWith("kind = \"sine\"\n", "amplitude = 0.01\n"),
                    "missing required key 'road.kind'"},
        BadScenario{"UnknownModel", minimalWith("quarter-car-nonlinear", "quarter-car-foo"),
                    "'plant.model' is 'quarter-car-foo'; expected one of quarter-car-linear, quarter-car-nonlinear, "
                    "full-vehicle"},
        BadScenario{"UnknownRoadKind", minimalWith("\"sine\"", "\"sinus\""),
                    "'road.kind' is 'sinus'; expected one of sine, iso8608, bump, file"},
        BadScenario{"AmplitudeString", kMinimal + "amplitude = \"5 mm\"\n",
                    "key 'road.amplitude' must be a non-negative number, got a string"},
        BadScenario{"NegativeDuration", minimalWith("duration = 80.0", "duration = -1"),
                    "key 'duration' must be a positive number, got -1"},
        BadScenario{"DtAboveDuration", minimalWith("duration = 80.0", "duration = 0.0005"),
                    "key 'dt' must not exceed duration (0.0005), got 0.001"},
        BadScenario{"DtTooLarge", minimalWith("dt = 0.001", "dt = 0.02"),
                    "key 'dt' must be at most 0.01 s so the wheel-hop mode (about 37 Hz for the Soben-car) is "
                    "sampled at least a few times per period, got 0.02"},
        BadScenario{"UnknownTopLevelKey", "durration = 1\n" + kMinimal,
                    "unknown key 'durration'; known keys at the top level: duration, dt, vehicle, plant, road, pwm, "
                    "fault, corners, sensors, observer, estimators, metrics, control"},
        BadScenario{"UnknownRoadKey", kMinimal + "amplitdue = 0.01\n",
                    "unknown key 'road.amplitdue'; known keys in [road]: kind, speed, right_track_scale, "
                    "right_track_delay, amplitude, frequency, phase"},
        BadScenario{"KeyOfAnotherRoadKind", kMinimal + "class = \"C\"\n", "unknown key 'road.class'", false},
        BadScenario{"IsoClass", minimalWith("kind = \"sine\"", "kind = \"iso8608\"\nclass = \"Z\""),
                    "key 'road.class' must be one of the ISO 8608 classes A, B, C, D, E, F, G, H, got 'Z'"},
        BadScenario{"IsoBandReversed", minimalWith("kind = \"sine\"", "kind = \"iso8608\"\nn_min = 3.0"),
                    "key 'road.n_max' must be greater than n_min (3 cycles/m), got 2.83"},
        BadScenario{"SeedNotInteger", kMinimal + "[sensors]\nseed = 1.5\n",
                    "key 'sensors.seed' must be a non-negative integer, got 1.5"},
        BadScenario{"NegativeNoise", kMinimal + "[sensors]\nzs_ddot_noise = -0.05\n",
                    "key 'sensors.zs_ddot_noise' must be a non-negative number, got -0.05"},
        BadScenario{"DutyAsPercentage", kMinimal + "[pwm]\nconstant = 30\n",
                    "key 'pwm.constant' must be a number in [0, 1], got 30"},
        BadScenario{"StepDutyOutOfRange", kMinimal + "[pwm]\nsteps = [[0.0, 0.1], [20.0, 25]]\n",
                    "key 'pwm.steps' entry 2 has duty cycle 25; duty cycles are fractions in [0, 1], not percentages"},
        BadScenario{"StepsUnsorted", kMinimal + "[pwm]\nsteps = [[0.0, 0.1], [20.0, 0.2], [10.0, 0.3]]\n",
                    "key 'pwm.steps' must be sorted by strictly increasing time, but entry 3 (t = 10) does not come "
                    "after t = 20"},
        BadScenario{"StepNotAPair", kMinimal + "[pwm]\nsteps = [[0.0, 0.1, 0.2]]\n",
                    "key 'pwm.steps' entry 1 must be a [time, duty] pair, got 3 numbers"},
        BadScenario{"StepNotANumber", kMinimal + "[pwm]\nsteps = [[0.0, \"low\"]]\n",
                    "key 'pwm.steps' must hold finite numbers, but element 2 of entry 1 is a string"},
        BadScenario{"TwoPwmSources", kMinimal + "[pwm]\nconstant = 0.3\nsteps = [[0.0, 0.1]]\n",
                    "[pwm] must give exactly one of 'constant', 'steps' or 'file', got 2"},
        BadScenario{"RampEndBeforeStart", kMinimal + "[fault]\nkind = \"ramp\"\nt_start = 25\nt_end = 20\nalpha_end = 0.5\n",
                    "key 'fault.t_end' must be greater than t_start (25), got 20"},
        BadScenario{"AlphaAboveOne", kMinimal + "[fault]\nkind = \"step\"\nt_start = 25\nalpha_end = 1.5\n",
                    "key 'fault.alpha_end' must be a number in [0, 1], got 1.5"},
        BadScenario{"RampWithoutEnd", kMinimal + "[fault]\nkind = \"ramp\"\nt_start = 25\nalpha_end = 0.5\n",
                    "missing required key 'fault.t_end'"},
        BadScenario{"UnknownFaultKind", kMinimal + "[fault]\nkind = \"sudden\"\n",
                    "'fault.kind' is 'sudden'; expected one of none, step, ramp, first-order, file, intermittent"},
        BadScenario{"FaultKeyOfAnotherKind", kMinimal + "[fault]\nkind = \"step\"\nt_start = 1\nalpha_end = 0.5\nt_end = 3\n",
                    "unknown key 'fault.t_end'; known keys in [fault]: kind, t_start, alpha_end"},
        BadScenario{"WindowOutside", kMinimal + "[metrics]\nwindow = [5.0, 90.0]\n",
                    "key 'metrics.window' must satisfy 0 <= start < end <= duration (80), got [5, 90]"},
        BadScenario{"WindowReversed", kMinimal + "[metrics]\nwindow = [50.0, 10.0]\n",
                    "key 'metrics.window' must satisfy 0 <= start < end <= duration (80), got [50, 10]"},
        BadScenario{"UnknownEstimator", kMinimal + "[estimators]\nrun = [\"lpv\", \"kalman\"]\n",
                    "key 'estimators.run' names the unknown estimator 'kalman'; known estimators: lpv, smo, ekf, lti"},
        BadScenario{"RepeatedEstimator", kMinimal + "[estimators]\nrun = [\"lpv\", \"lpv\"]\n",
                    "key 'estimators.run' names the estimator 'lpv' twice"},
        BadScenario{"RoadFrequencyError", kMinimal + "[observer]\nroad_frequency_error = -1.0\n",
                    "key 'observer.road_frequency_error' must be greater than -1", false},
        BadScenario{"CornersOnAQuarterCar", kMinimal + "[corners.front-left.fault]\nkind = \"none\"\n",
                    "[corners] is only meaningful for plant.model = \"full-vehicle\"", false},
        BadScenario{"UnknownVehicle", "vehicle = \"soben-kar\"\n" + kMinimal,
                    "key 'vehicle' cannot be resolved: unknown vehicle 'soben-kar'", false},
        BadScenario{"MissingRoadFile", minimalWith("kind = \"sine\"", "kind = \"file\"\nfile = \"nowhere.csv\""),
                    "key 'road.file' names the file 'nowhere.csv', which does not exist", false},
        BadScenario{"RandomPwmWithoutRange", kMinimal + "[pwm]\nkind = \"random\"\nhold_min = 0.1\nhold_max = 0.5\n",
                    "missing required key 'pwm.min'"},
        BadScenario{"RandomPwmMaxBelowMin", kMinimal + "[pwm]\nkind = \"random\"\nmin = 0.4\nmax = 0.2\nhold_min = 0.1\nhold_max = 0.5\n",
                    "key 'pwm.max' must not be below min (0.4), got 0.2"},
        BadScenario{"RandomPwmPercent", kMinimal + "[pwm]\nkind = \"random\"\nmin = 5\nmax = 45\nhold_min = 0.1\nhold_max = 0.5\n",
                    "key 'pwm.min' must be a number in [0, 1], got 5"},
        BadScenario{"RandomPwmZeroHold", kMinimal + "[pwm]\nkind = \"random\"\nmin = 0.1\nmax = 0.2\nhold_min = 0\nhold_max = 0.5\n",
                    "key 'pwm.hold_min' must be a positive number, got 0"},
        BadScenario{"RandomPwmHoldsReversed", kMinimal + "[pwm]\nkind = \"random\"\nmin = 0.1\nmax = 0.2\nhold_min = 0.5\nhold_max = 0.1\n",
                    "key 'pwm.hold_max' must not be below hold_min (0.5 s), got 0.1"},
        BadScenario{"RandomPwmSeed", kMinimal + "[pwm]\nkind = \"random\"\nmin = 0.1\nmax = 0.2\nhold_min = 0.1\nhold_max = 0.5\nseed = -1\n",
                    "key 'pwm.seed' must be an integer in [0, 4294967295], got -1"},
        BadScenario{"RandomPwmWithConstant", kMinimal + "[pwm]\nkind = \"random\"\nconstant = 0.3\n",
                    "unknown key 'pwm.constant'; known keys in [pwm]: kind, min, max, hold_min, hold_max, seed"},
        BadScenario{"UnknownPwmKind", kMinimal + "[pwm]\nkind = \"chirp\"\n",
                    "'pwm.kind' is 'chirp'; expected one of constant, steps, file, random"},
        BadScenario{"PwmKindWithoutItsKey", kMinimal + "[pwm]\nkind = \"steps\"\nconstant = 0.3\n",
                    "key 'pwm.kind' is \"steps\" but the key 'pwm.steps' is missing"},
        BadScenario{"IntermittentWithoutOffTime",
                    kMinimal + "[fault]\nkind = \"intermittent\"\nt_start = 5\nalpha_end = 0.5\non_time = 1\n",
                    "missing required key 'fault.off_time'"},
        BadScenario{"IntermittentZeroOnTime",
                    kMinimal + "[fault]\nkind = \"intermittent\"\nt_start = 5\nalpha_end = 0.5\non_time = 0\noff_time = 1\n",
                    "key 'fault.on_time' must be a positive number, got 0"},
        BadScenario{"IntermittentWithRampEnd",
                    kMinimal + "[fault]\nkind = \"intermittent\"\nt_start = 5\nalpha_end = 0.5\non_time = 1\noff_time = 1\nt_end = 9\n",
                    "unknown key 'fault.t_end'; known keys in [fault]: kind, t_start, alpha_end, on_time, off_time"},
        BadScenario{"SyntaxError", kMinimal + "[fault\nkind = \"none\"\n", "TOML syntax error at line 7, column", false}),
    [](const ::testing::TestParamInfo<BadScenario>& param_info) { return std::string(param_info.param.what); });

TEST_F(ScenarioFile, EveryShippedScenarioLoads) {
  std::size_t count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kSourceDir + "/scenarios")) {
    if (entry.path().extension() != ".toml") continue;
    ++count;
    SCOPED_TRACE(entry.path().string());
    const io::Scenario scenario = loadScenario(entry.path().string());
    EXPECT_TRUE(std::filesystem::is_regular_file(scenario.vehicle));
  }
  EXPECT_GT(count, 0u);
}

TEST_F(ScenarioFile, UnknownCornerInAFullVehicle) {
  std::string text = kMinimal;
  text.replace(text.find("quarter-car-nonlinear"), 21, "full-vehicle");
  EXPECT_EQ(errorOf(text + "[corners.front-centre.fault]\nkind = \"none\"\n"),
            "unknown key 'corners.front-centre'; known keys in [corners]: front-left, front-right, rear-left, "
            "rear-right");
  EXPECT_EQ(errorOf(text + "[corners.front-left.fault]\nkind = \"step\"\nt_start = 1\nalpha_end = 2\n"),
            "key 'corners.front-left.fault.alpha_end' must be a number in [0, 1], got 2");
}

}  // namespace
}  // namespace lpvfe::io
