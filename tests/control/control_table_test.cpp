// The [control] table of a scenario file: parsed into sim::ControlSpec, absent by default, bad values refused
// with the file and the key named; a scenario with it gives the closed-loop spec.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "control_test_support.h"
#include "lpvfe/error.h"
#include "lpvfe/io/scenario_file.h"

namespace lpvfe::control {
namespace {

std::string scenarioFile(const std::string& name, const std::string& control) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << "duration = 4.0\ndt = 0.001\nvehicle = \"" << testing::sobenPath() << "\"\n"
                      << "[plant]\nmodel = \"quarter-car-nonlinear\"\n[road]\nkind = \"sine\"\namplitude = 0.005\n"
                      << "frequency = 6.0\n[fault]\nkind = \"step\"\nt_start = 0.0\nalpha_end = 0.5\n"
                      << control;
  return path.string();
}

std::string errorOf(const std::string& control) {
  const std::string path = scenarioFile("lpvfe-control-bad.toml", control);
  try {
    io::loadScenario(path);
  } catch (const InputError& e) {
    std::filesystem::remove(path);
    return e.what();
  }
  std::filesystem::remove(path);
  return "";
}

TEST(ControlTable, IsParsedAndAbsentByDefault) {
  const std::string path = scenarioFile("lpvfe-control.toml",
                                        "[control]\nlaw = \"groundhook\"\nc_ground = 80.0\nsoft_duty = 0.05\n"
                                        "hard_duty = 0.8\nfault_tolerant = true\nalpha_floor = 0.6\ntravel_limit = 0.015\n");
  const sim::Scenario s = io::loadScenario(path);
  std::filesystem::remove(path);
  ASSERT_TRUE(s.control.has_value());
  EXPECT_EQ(s.control->law, ControlLaw::kGroundhook);
  EXPECT_DOUBLE_EQ(s.control->c_ground, 80.0);
  EXPECT_DOUBLE_EQ(s.control->soft_duty, 0.05);
  EXPECT_DOUBLE_EQ(s.control->hard_duty, 0.8);
  EXPECT_TRUE(s.control->fault_tolerant);
  EXPECT_DOUBLE_EQ(s.control->alpha_floor, 0.6);
  EXPECT_DOUBLE_EQ(s.control->travel_limit, 0.015);
  EXPECT_DOUBLE_EQ(s.control->c_sky, ControllerSpec{}.c_sky);  // unset keys keep their defaults
  const ClosedLoopSpec spec = closedLoopSpec(s);
  EXPECT_EQ(spec.controller.law, ControlLaw::kGroundhook);
  // The shipped scenarios have no [control] table: they stay open-loop.
  io::setDataDirectory(LPVFE_SOURCE_DIR);
  for (const char* name : {"paper-sim.toml", "paper-bench.toml", "iso-c-fault-free.toml"}) {
    const sim::Scenario shipped = io::loadScenario(std::string(LPVFE_SOURCE_DIR) + "/scenarios/" + name);
    EXPECT_FALSE(shipped.control.has_value()) << name;
    EXPECT_THROW(closedLoopSpec(shipped), InputError);
  }
}

TEST(ControlTable, BadValuesNameTheFileAndTheKey) {
  const std::string unknown_law = errorOf("[control]\nlaw = \"skyhock\"\n");
  EXPECT_NE(unknown_law.find("lpvfe-control-bad.toml"), std::string::npos) << unknown_law;
  EXPECT_NE(unknown_law.find("control.law"), std::string::npos) << unknown_law;
  const std::string typo = errorOf("[control]\nc_skyy = 100.0\n");
  EXPECT_NE(typo.find("c_skyy"), std::string::npos) << typo;
  const std::string duty = errorOf("[control]\nhard_duty = 1.5\n");
  EXPECT_NE(duty.find("control.hard_duty"), std::string::npos) << duty;
  const std::string order = errorOf("[control]\nsoft_duty = 0.6\nhard_duty = 0.4\n");
  EXPECT_NE(order.find("control.hard_duty"), std::string::npos) << order;
  const std::string floor = errorOf("[control]\nalpha_floor = 0.0\n");
  EXPECT_NE(floor.find("control.alpha_floor"), std::string::npos) << floor;
  const std::string negative = errorOf("[control]\nc_sky = -1.0\n");
  EXPECT_NE(negative.find("control.c_sky"), std::string::npos) << negative;
}

TEST(ControlTable, ACutoffAboveNyquistIsAnInputErrorOfTheRun) {
  ClosedLoopSpec spec;
  spec.scenario = testing::sineScenario(1.0, 1.0);
  spec.controller.rate_cutoff_hz = 600.0;
  try {
    runClosedLoop(spec, testing::sobenGains());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("control-test.toml [control]: rate_cutoff_hz"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lpvfe::control
