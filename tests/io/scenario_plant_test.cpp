// Scenario files, [plant] damper keys: damper_model, [plant.damper] scales and force_max, [plant.hysteresis];
// the defaults change nothing, and every bad key is an InputError naming the file and the dotted key.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "io/io_test_support.h"
#include "lpvfe/io/scenario_file.h"
#include "lpvfe/io/vehicle_file.h"

namespace lpvfe::io {
namespace {

using ::testing::StartsWith;
using testing::inputErrorMessage;
using testing::TemporaryDirectory;
using testing::writeText;
using Model = io::PlantDamperSpec::Model;

const std::string kHeader = R"(duration = 10.0
dt = 0.001
[road]
kind = "sine"
[plant]
model = "quarter-car-nonlinear"
)";

class ScenarioPlant : public ::testing::Test {
 protected:
  void SetUp() override { setDataDirectory(LPVFE_SOURCE_DIR); }
  void TearDown() override { setDataDirectory(""); }
  io::Scenario load(const std::string& plant_keys) {
    return loadScenario(writeText(directory_.file("plant.toml"), kHeader + plant_keys));
  }
  // The message without "<file>: ", checked to start with the file.
  std::string errorOf(const std::string& plant_keys) {
    const std::string path = writeText(directory_.file("bad.toml"), kHeader + plant_keys);
    const std::string message = inputErrorMessage([&] { loadScenario(path); });
    EXPECT_THAT(message, StartsWith(path + ": "));
    return message.substr(std::min(message.size(), path.size() + 2));
  }
  TemporaryDirectory directory_;
};

TEST_F(ScenarioPlant, AbsentKeysChangeNothing) {
  const io::PlantDamperSpec spec = load("").plant_damper;
  EXPECT_EQ(spec.model, Model::kEr);
  EXPECT_EQ(spec.k_nom_scale, 1.0);
  EXPECT_EQ(spec.c_nom_scale, 1.0);
  EXPECT_EQ(spec.tau_scale, 1.0);
  EXPECT_EQ(spec.beta1_scale, 1.0);
  EXPECT_EQ(spec.beta2_scale, 1.0);
  EXPECT_FALSE(spec.force_max.has_value());
}

TEST_F(ScenarioPlant, ScalesForceMaxAndHysteresisParse) {
  const io::PlantDamperSpec spec = load(R"(damper_model = "bouc-wen"
[plant.damper]
k_nom_scale = 1.1
c_nom_scale = 0.85
tau_scale = 2
beta1_scale = 1.15
beta2_scale = 0.9
force_max = 30.0
[plant.hysteresis]
x0 = 0.001
n = 3
beta = 0.6
gamma = -0.2
)")
                                         .plant_damper;
  EXPECT_EQ(spec.model, Model::kBoucWen);
  EXPECT_EQ(spec.k_nom_scale, 1.1);
  EXPECT_EQ(spec.c_nom_scale, 0.85);
  EXPECT_EQ(spec.tau_scale, 2.0);
  EXPECT_EQ(spec.beta1_scale, 1.15);
  EXPECT_EQ(spec.beta2_scale, 0.9);
  EXPECT_EQ(spec.force_max, 30.0);
  EXPECT_EQ(spec.hysteresis.x0, 0.001);
  EXPECT_EQ(spec.hysteresis.n, 3.0);
  EXPECT_EQ(spec.hysteresis.beta, 0.6);
  EXPECT_EQ(spec.hysteresis.gamma, -0.2);
}

TEST_F(ScenarioPlant, ForceMaxNoneIsNoLimitAndHysteresisDefaultsAreTheStandardOnes) {
  const io::PlantDamperSpec spec = load("damper_model = \"bouc-wen\"\n[plant.damper]\nforce_max = \"none\"\n").plant_damper;
  ASSERT_TRUE(spec.force_max.has_value());
  EXPECT_EQ(*spec.force_max, std::numeric_limits<double>::infinity());
  EXPECT_EQ(spec.hysteresis.x0, 5e-4);
  EXPECT_EQ(spec.hysteresis.n, 2.0);
  EXPECT_EQ(spec.hysteresis.beta, 0.5);
  EXPECT_EQ(spec.hysteresis.gamma, 0.5);
  EXPECT_EQ(spec.hysteresis.a(), 1.0);
  EXPECT_EQ(load("damper_model = \"er\"\n").plant_damper.model, Model::kEr);
}

TEST_F(ScenarioPlant, AFullVehicleTakesTheSameKeys) {
  std::string text = "[plant.damper]\nc_nom_scale = 0.5\n";
  const std::string path = writeText(directory_.file("full.toml"),
                                     "duration = 10.0\ndt = 0.001\n[road]\nkind = \"sine\"\n[plant]\nmodel = \"full-vehicle\"\n"
                                     "damper_model = \"bouc-wen\"\n" + text);
  const io::Scenario scenario = loadScenario(path);
  EXPECT_EQ(scenario.plant, io::PlantModel::kFullVehicle);
  EXPECT_EQ(scenario.plant_damper.model, Model::kBoucWen);
  EXPECT_EQ(scenario.plant_damper.c_nom_scale, 0.5);
}

TEST_F(ScenarioPlant, BadKeysNameTheFileAndTheKey) {
  EXPECT_EQ(errorOf("damper_model = \"bingham\"\n"),
            "'plant.damper_model' is 'bingham'; expected one of er, bouc-wen");
  EXPECT_EQ(errorOf("dampr_model = \"er\"\n"),
            "unknown key 'plant.dampr_model'; known keys in [plant]: model, damper_model, damper, hysteresis");
  EXPECT_EQ(errorOf("[plant.damper]\nc_nom_scale = 0\n"),
            "key 'plant.damper.c_nom_scale' must be a positive number, got 0");
  EXPECT_EQ(errorOf("[plant.damper]\ntau_scale = -2\n"), "key 'plant.damper.tau_scale' must be a positive number, got -2");
  EXPECT_EQ(errorOf("[plant.damper]\nbeta1_scale = \"big\"\n"),
            "key 'plant.damper.beta1_scale' must be a positive number, got a string");
  EXPECT_EQ(errorOf("[plant.damper]\nbeta1 = 30\n"),
            "unknown key 'plant.damper.beta1'; known keys in [plant.damper]: k_nom_scale, c_nom_scale, tau_scale, "
            "beta1_scale, beta2_scale, force_max");
  EXPECT_EQ(errorOf("[plant.damper]\nforce_max = -1\n"),
            "key 'plant.damper.force_max' must be a positive number or \"none\" (no limit), got -1");
  EXPECT_EQ(errorOf("[plant.damper]\nforce_max = \"unlimited\"\n"),
            "key 'plant.damper.force_max' must be a positive number or \"none\" (no limit), got \"unlimited\"");
  EXPECT_EQ(errorOf("[plant.hysteresis]\nx0 = 0.001\n"),
            "key 'plant.hysteresis' is only meaningful with plant.damper_model = \"bouc-wen\" (the ER model has no "
            "hysteresis)");
  const std::string bouc_wen = "damper_model = \"bouc-wen\"\n[plant.hysteresis]\n";
  EXPECT_EQ(errorOf(bouc_wen + "x0 = 0\n"), "key 'plant.hysteresis.x0' must be a positive number, got 0");
  EXPECT_EQ(errorOf(bouc_wen + "n = 0.5\n"), "key 'plant.hysteresis.n' must be at least 1, got 0.5");
  EXPECT_EQ(errorOf(bouc_wen + "beta = -0.5\n"), "key 'plant.hysteresis.beta' must be a positive number, got -0.5");
  EXPECT_EQ(errorOf(bouc_wen + "gamma = 0.7\n"),
            "key 'plant.hysteresis.gamma' must satisfy -beta < gamma <= beta (beta = 0.5), got 0.7");
  EXPECT_EQ(errorOf(bouc_wen + "gamma = -0.5\n"),
            "key 'plant.hysteresis.gamma' must satisfy -beta < gamma <= beta (beta = 0.5), got -0.5");
  EXPECT_EQ(errorOf(bouc_wen + "A = 1\n"),
            "unknown key 'plant.hysteresis.A'; known keys in [plant.hysteresis]: x0, n, beta, gamma");
}

}  // namespace
}  // namespace lpvfe::io
