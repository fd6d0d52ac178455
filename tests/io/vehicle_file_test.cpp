// Vehicle files: the shipped files carry the paper's numbers, per-corner overrides apply, and every bad
// input is rejected with a message naming the file and the key.
#include "lpvfe/io/vehicle_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <optional>

#include "io/io_test_support.h"

namespace lpvfe::io {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;
using testing::inputErrorMessage;
using testing::TemporaryDirectory;
using testing::writeText;

const std::string kSourceDir = LPVFE_SOURCE_DIR;

const char* const kValidTables = R"(
[vehicle]
name = "test-car"
m_s = 2.27
m_us = 0.25
k_s = 1396.80
k_t = 12269.81

[damper]
k_nom = 47.2458
c_nom = 59.97
tau = 0.020
beta1 = 35.8
beta2 = 1.0
force_max = 21.0
)";

// A valid vehicle file with `replace` substituted for `find` (to break exactly one thing).
std::string variant(const std::string& find, const std::string& replace) {
  std::string text = kValidTables;
  const std::size_t at = text.find(find);
  EXPECT_NE(at, std::string::npos) << find;
  if (at != std::string::npos) text.replace(at, find.size(), replace);
  return text;
}

TEST(VehicleFile, SobenCarHasTheNumbersOfTables1And2) {
  const vehicle::VehicleParameters car = loadVehicle(kSourceDir + "/vehicles/soben-car.toml");
  EXPECT_EQ(car.name, "soben-car");
  EXPECT_EQ(car.corner.m_s, 2.27);
  EXPECT_EQ(car.corner.m_us, 0.25);
  EXPECT_EQ(car.corner.k_s, 1396.80);
  EXPECT_EQ(car.corner.k_t, 12269.81);
  EXPECT_EQ(car.damper.k_nom, 47.2458);
  EXPECT_EQ(car.damper.c_nom, 59.97);
  EXPECT_EQ(car.damper.tau, 0.020);
  EXPECT_EQ(car.damper.beta1, 35.8);
  EXPECT_EQ(car.damper.beta2, 1.0);
  EXPECT_EQ(car.damper.force_max, 21.0);
  EXPECT_EQ(car.damper.smooth_sign_velocity, 0.0);
  EXPECT_TRUE(car.spring.is_linear());
  EXPECT_FALSE(car.tyre_lift_off);
}

TEST(VehicleFile, SobenCarFullHasFourPaperCornersAndTheGeometry) {
  const vehicle::FullVehicleParameters car = loadFullVehicle(kSourceDir + "/vehicles/soben-car-full.toml");
  EXPECT_EQ(car.name, "soben-car-full");
  EXPECT_EQ(car.wheelbase, 0.52);
  EXPECT_EQ(car.cg_to_front, 0.26);
  EXPECT_EQ(car.track_front, 0.31);
  EXPECT_EQ(car.track_rear, 0.31);
  EXPECT_EQ(car.inertia_pitch, 0.6138);
  EXPECT_EQ(car.inertia_roll, 0.1199);
  for (const auto& corner : car.corners) {
    EXPECT_EQ(corner.corner.m_s, 2.27);
    EXPECT_EQ(corner.corner.k_t, 12269.81);
    EXPECT_EQ(corner.damper.c_nom, 59.97);
    EXPECT_EQ(corner.damper.force_max, 21.0);
  }
  EXPECT_NEAR(car.sprung_mass(), 9.08, 1e-12);
  // The comments' derivations: pitch dynamic index 1 and I_x = 0.55 M (t/2)^2.
  const double mass = car.sprung_mass();
  EXPECT_NEAR(car.inertia_pitch / (mass * car.cg_to_front * car.cg_to_rear()), 1.0, 1e-3);
  EXPECT_NEAR(car.inertia_roll / (mass * 0.25 * car.track_front * car.track_front), 0.55, 1e-3);
}

TEST(VehicleFile, FullSizeCornerLoads) {
  const vehicle::VehicleParameters car = loadVehicle(kSourceDir + "/vehicles/full-size-corner.toml");
  EXPECT_EQ(car.name, "full-size-corner");
  EXPECT_EQ(car.corner.m_s, 300.0);
  EXPECT_EQ(car.corner.m_us, 40.0);
  EXPECT_EQ(car.corner.k_s, 2.0e4);
  EXPECT_EQ(car.corner.k_t, 2.0e5);
  EXPECT_EQ(car.damper.k_nom, 0.0);
  EXPECT_EQ(car.damper.c_nom, 1500.0);
  EXPECT_EQ(car.damper.tau, 0.015);
  EXPECT_EQ(car.damper.beta1, 1500.0);
  EXPECT_EQ(car.damper.force_max, 4000.0);
}

TEST(VehicleFile, QuarterCarFileAsFullVehicleUsesDefaultGeometryAndEqualCorners) {
  const vehicle::FullVehicleParameters car = loadFullVehicle(kSourceDir + "/vehicles/full-size-corner.toml");
  const vehicle::FullVehicleParameters defaults;
  EXPECT_EQ(car.name, "full-size-corner");
  EXPECT_EQ(car.wheelbase, defaults.wheelbase);
  EXPECT_EQ(car.inertia_roll, defaults.inertia_roll);
  for (const auto& corner : car.corners) EXPECT_EQ(corner.corner.m_s, 300.0);
}

TEST(VehicleFile, OptionalTablesAndIntegersAsNumbers) {
  TemporaryDirectory directory;
  const std::string path = writeText(directory.file("my-car.toml"), variant("name = \"test-car\"\n", "") +
                                                                       "[spring]\nk_s3 = 1e5\nbump_stop_gap = 0.02\n"
                                                                       "bump_stop_k = 5000\n[tyre]\nlift_off = true\n");
  const vehicle::VehicleParameters car = loadVehicle(path);
  EXPECT_EQ(car.name, "my-car");  // no name: the file name
  EXPECT_EQ(car.spring.k_s3, 1e5);
  EXPECT_EQ(car.spring.bump_stop_gap, 0.02);
  EXPECT_EQ(car.spring.bump_stop_k, 5000.0);  // a TOML integer is a number
  EXPECT_TRUE(car.tyre_lift_off);
}

TEST(VehicleFile, PerCornerOverridesApplyOnlyToTheirCorner) {
  TemporaryDirectory directory;
  const std::string path = writeText(directory.file("car.toml"), std::string(kValidTables) + R"(
[full_vehicle]
wheelbase = 2.6
cg_to_front = 1.2
track_front = 1.55
track_rear = 1.5
inertia_pitch = 2500.0
inertia_roll = 500.0

[corners.front-left]
m_s = 2.5
damper.c_nom = 55.0

[corners.front-right.vehicle]
k_t = 10000.0

[corners.rear-right.damper]
tau = 0.03

[corners.rear-right.tyre]
lift_off = true
)");
  const vehicle::FullVehicleParameters car = loadFullVehicle(path);
  EXPECT_EQ(car.wheelbase, 2.6);
  EXPECT_EQ(car.cg_to_front, 1.2);
  EXPECT_EQ(car.track_rear, 1.5);
  const auto& front_left = car.corners[vehicle::kFrontLeft];
  const auto& front_right = car.corners[vehicle::kFrontRight];
  const auto& rear_left = car.corners[vehicle::kRearLeft];
  const auto& rear_right = car.corners[vehicle::kRearRight];
  EXPECT_EQ(front_left.corner.m_s, 2.5);
  EXPECT_EQ(front_left.damper.c_nom, 55.0);
  EXPECT_EQ(front_left.damper.tau, 0.020);
  EXPECT_EQ(front_right.corner.k_t, 10000.0);
  EXPECT_EQ(front_right.corner.m_s, 2.27);
  EXPECT_EQ(front_right.damper.c_nom, 59.97);
  EXPECT_EQ(rear_left.corner.m_s, 2.27);
  EXPECT_EQ(rear_left.damper.c_nom, 59.97);
  EXPECT_FALSE(rear_left.tyre_lift_off);
  EXPECT_EQ(rear_right.damper.tau, 0.03);
  EXPECT_TRUE(rear_right.tyre_lift_off);
  // The quarter-car view is the base tables, untouched by the overrides.
  const vehicle::VehicleParameters base = loadVehicle(path);
  EXPECT_EQ(base.corner.m_s, 2.27);
  EXPECT_EQ(base.damper.c_nom, 59.97);
}

struct BadVehicle {
  const char* what;
  std::string text;
  std::string expected;  // a substring of the message, after "<file>: "
};

class VehicleFileErrors : public ::testing::TestWithParam<BadVehicle> {};

TEST_P(VehicleFileErrors, NameTheFileAndTheKey) {
  TemporaryDirectory directory;
  const std::string path = writeText(directory.file("x.toml"), GetParam().text);
  const std::string message = inputErrorMessage([&] { loadVehicle(path); });
  EXPECT_THAT(message, StartsWith(path + ": "));
  EXPECT_THAT(message, HasSubstr(GetParam().expected));
  // The full-vehicle view validates the same file the same way.
  EXPECT_EQ(inputErrorMessage([&] { loadFullVehicle(path); }), message);
}

const std::string kGeometry =
    "[full_vehicle]\nwheelbase = 0.52\ncg_to_front = 0.26\ntrack_front = 0.31\ntrack_rear = 0.31\n"
    "inertia_pitch = 0.6138\ninertia_roll = 0.1199\n";

INSTANTIATE_TEST_SUITE_P(
    VehicleFile, VehicleFileErrors,
    ::testing::Values(
        BadVehicle{"MissingKey", variant("k_t = 12269.81\n", ""), "missing required key 'vehicle.k_t'"},
        BadVehicle{"MissingTable", "[vehicle]\nm_s = 1\nm_us = 1\nk_s = 1\nk_t = 1\n", "missing required table [damper]"},
        BadVehicle{"WrongType", variant("m_s = 2.27", "m_s = \"heavy\""),
                   "key 'vehicle.m_s' must be a positive number, got a string"},
        BadVehicle{"NegativeMass", variant("m_s = 2.27", "m_s = -2.27"),
                   "key 'vehicle.m_s' must be a positive number, got -2.27"},
        BadVehicle{"ZeroTau", variant("tau = 0.020", "tau = 0"), "key 'damper.tau' must be a positive number, got 0"},
        BadVehicle{"NegativeDamping", variant("c_nom = 59.97", "c_nom = -1.5"),
                   "key 'damper.c_nom' must be a non-negative number, got -1.5"},
        BadVehicle{"NanStiffness", variant("k_s = 1396.80", "k_s = nan"),
                   "key 'vehicle.k_s' must be a positive number, got nan"},
        BadVehicle{"ZeroBeta2", variant("beta2 = 1.0", "beta2 = 0.0"),
                   "key 'damper.beta2' must be a positive number, got 0"},
        BadVehicle{"UnknownKey", variant("c_nom = 59.97", "c_nmo = 59.97"),
                   "unknown key 'damper.c_nmo'; known keys in [damper]: k_nom, c_nom, tau, beta1, beta2, "
                   "force_max, smooth_sign_velocity"},
        BadVehicle{"UnknownTable", std::string(kValidTables) + "[suspension]\nk = 1\n",
                   "unknown key 'suspension'; known keys at the top level: vehicle, damper, spring, tyre, "
                   "full_vehicle, corners"},
        BadVehicle{"SyntaxError", variant("m_us = 0.25", "m_us = = 0.25"), "TOML syntax error at line 5, column"},
        BadVehicle{"NameNotAString", variant("name = \"test-car\"", "name = 3"),
                   "key 'vehicle.name' must be a string, got an integer"},
        BadVehicle{"LiftOffNotBoolean", std::string(kValidTables) + "[tyre]\nlift_off = 1\n",
                   "key 'tyre.lift_off' must be true or false, got an integer"},
        BadVehicle{"NegativeBumpStop", std::string(kValidTables) + "[spring]\nbump_stop_k = -3.0\n",
                   "key 'spring.bump_stop_k' must be a non-negative number, got -3"},
        BadVehicle{"PartialGeometry", std::string(kValidTables) + "[full_vehicle]\nwheelbase = 0.52\n",
                   "missing required key 'full_vehicle.cg_to_front'"},
        BadVehicle{"CornerOverrideNegative", std::string(kValidTables) + "[corners.front-left]\ndamper.c_nom = -55.0\n",
                   "key 'corners.front-left.damper.c_nom' must be a non-negative number, got -55"},
        BadVehicle{"CornerOverrideUnknownKey", std::string(kValidTables) + "[corners.rear-left]\nms = 3.0\n",
                   "unknown key 'corners.rear-left.ms'; known keys in [corners.rear-left]: m_s, m_us, k_s, k_t, "
                   "vehicle, damper, spring, tyre"},
        BadVehicle{"CornerOverrideName", std::string(kValidTables) + "[corners.rear-left.vehicle]\nname = \"x\"\n",
                   "unknown key 'corners.rear-left.vehicle.name'"},
        BadVehicle{"CornerGivenTwice", std::string(kValidTables) + "[corners.rear-left]\nm_s = 3.0\nvehicle.m_s = 3.1\n",
                   "key 'corners.rear-left.m_s' is given twice (also as 'corners.rear-left.vehicle.m_s')"},
        BadVehicle{"UnknownCorner", std::string(kValidTables) + "[corners.front-middle]\nm_s = 3.0\n",
                   "unknown key 'corners.front-middle'; known keys in [corners]: front-left, front-right, "
                   "rear-left, rear-right"}),
    [](const ::testing::TestParamInfo<BadVehicle>& param_info) { return std::string(param_info.param.what); });

TEST(VehicleFile, CentreOfGravityMustLieBetweenTheAxles) {
  TemporaryDirectory directory;
  std::string geometry = kGeometry;
  geometry.replace(geometry.find("cg_to_front = 0.26"), 18, "cg_to_front = 0.6");
  const std::string path = writeText(directory.file("x.toml"), std::string(kValidTables) + geometry);
  EXPECT_EQ(inputErrorMessage([&] { loadFullVehicle(path); }),
            path + ": key 'full_vehicle.cg_to_front' must be less than wheelbase (0.52), got 0.6");
}

TEST(VehicleFile, MissingFileIsAnInputError) {
  EXPECT_EQ(inputErrorMessage([] { loadVehicle("/nonexistent/car.toml"); }),
            "/nonexistent/car.toml: cannot open the file for reading");
}

// Restores LPVFE_DATA_DIR and the default data directory after a test that changes them.
class DataDirectories : public ::testing::Test {
 protected:
  testing::ScopedDataDirectories directories_{kSourceDir};
};

// Found by the scenario fuzzer: a vehicle name longer than the OS allows in a path made the file-system
// query throw std::filesystem::filesystem_error (exit 1) instead of "not found" (exit 2).
TEST_F(DataDirectories, ANameTooLongForTheFileSystemIsNotFound) {
  const std::string name(5000, 'V');
  EXPECT_THAT(inputErrorMessage([&] { (void)resolveVehicle(name, ""); }), HasSubstr("unknown vehicle"));
  EXPECT_THAT(inputErrorMessage([&] { (void)resolveVehicle("/tmp/" + name + ".toml", ""); }), HasSubstr("not found"));
}

TEST_F(DataDirectories, BareNameIsFoundInTheDefaultDirectory) {
  EXPECT_EQ(dataDirectories(), std::vector<std::string>{kSourceDir});
  EXPECT_EQ(resolveVehicle("soben-car", ""), kSourceDir + "/vehicles/soben-car.toml");
  EXPECT_EQ(resolveVehicle("soben-car", "/some/where/scenario.toml"), kSourceDir + "/vehicles/soben-car.toml");
}

TEST_F(DataDirectories, EnvironmentDirectoriesComeFirst) {
  TemporaryDirectory first;
  TemporaryDirectory second;
  writeText(second.file("vehicles/soben-car.toml"), kValidTables);
  writeText(second.file("vehicles/mine.toml"), kValidTables);
  const std::string list = first.path().string() + "::" + second.path().string();
  ::setenv("LPVFE_DATA_DIR", list.c_str(), 1);
  EXPECT_EQ(dataDirectories(), (std::vector<std::string>{first.path().string(), second.path().string(), kSourceDir}));
  EXPECT_EQ(resolveVehicle("soben-car", ""), second.file("vehicles/soben-car.toml"));
  EXPECT_EQ(resolveVehicle("mine", ""), second.file("vehicles/mine.toml"));
  EXPECT_EQ(resolveVehicle("full-size-corner", ""), kSourceDir + "/vehicles/full-size-corner.toml");
}

TEST_F(DataDirectories, UnknownNameListsTheBuiltInVehicles) {
  const std::string message = inputErrorMessage([] { resolveVehicle("soben-kar", ""); });
  EXPECT_THAT(message, StartsWith("unknown vehicle 'soben-kar': no vehicles/soben-kar.toml in " + kSourceDir));
  EXPECT_THAT(message, HasSubstr("built-in vehicles: full-size-corner, soben-car, soben-car-full"));
}

TEST_F(DataDirectories, PathsAreRelativeToTheNamingFile) {
  TemporaryDirectory directory;
  const std::string vehicle = writeText(directory.file("vehicles/mine.toml"), kValidTables);
  const std::string scenario = directory.file("scenarios/run.toml");
  EXPECT_EQ(resolveVehicle("../vehicles/mine.toml", scenario), vehicle);
  EXPECT_EQ(resolveVehicle(vehicle, scenario), vehicle);  // absolute: as is
  const std::string message = inputErrorMessage([&] { resolveVehicle("mine.toml", scenario); });
  EXPECT_EQ(message, "vehicle file 'mine.toml' not found (looked for '" + directory.file("scenarios/mine.toml") +
                         "', relative to the directory of '" + scenario + "')");
}

}  // namespace
}  // namespace lpvfe::io
