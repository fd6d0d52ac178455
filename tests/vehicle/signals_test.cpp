// PWM duty cycle and fault profiles: held steps, analytic fault shapes, file variants and validation.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "lpvfe/error.h"
#include "lpvfe/vehicle/fault_profile.h"
#include "lpvfe/vehicle/pwm.h"

namespace lpvfe::vehicle {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string writeFile(const std::string& name, const std::string& content) {
  const std::string path = (std::filesystem::path(testing::TempDir()) / name).string();
  std::ofstream(path) << content;
  return path;
}

template <class F>
void expectInputError(F&& f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "no InputError thrown";
  } catch (const InputError& e) {
    for (const auto& part : parts) EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

// ------------------------------------------------------------------------------------------------- PWM
TEST(DutyCycleSignal, Constant) {
  PwmSpec spec;
  spec.constant = 0.25;
  const DutyCycleSignal d(spec);
  EXPECT_EQ(d.at(-5.0), 0.25);
  EXPECT_EQ(d.at(100.0), 0.25);
  EXPECT_TRUE(d.switchTimes().empty());
}

TEST(DutyCycleSignal, StepsAreHeldUntilTheNextStep) {
  PwmSpec spec;
  spec.kind = PwmSpec::Kind::kSteps;
  spec.steps = {{0.0, 0.10}, {20.0, 0.25}, {40.0, 0.40}};
  const DutyCycleSignal d(spec);
  EXPECT_EQ(d.at(-1.0), 0.10);  // before the first step: its value
  EXPECT_EQ(d.at(0.0), 0.10);
  EXPECT_EQ(d.at(19.999), 0.10);
  EXPECT_EQ(d.at(20.0), 0.25);  // a step takes effect at its own instant
  EXPECT_EQ(d.at(39.0), 0.25);
  EXPECT_EQ(d.at(40.0), 0.40);
  EXPECT_EQ(d.at(1e6), 0.40);
  EXPECT_EQ(d.switchTimes(), (std::vector<double>{0.0, 20.0, 40.0}));
}

TEST(DutyCycleSignal, RejectsOutOfRangeAndUnorderedSteps) {
  PwmSpec spec;
  spec.constant = 30.0;  // a percentage by mistake
  expectInputError([&] { DutyCycleSignal{spec}; }, {"30", "[0, 1]"});
  spec.kind = PwmSpec::Kind::kSteps;
  spec.steps = {{0.0, 0.1}, {5.0, -0.2}};
  expectInputError([&] { DutyCycleSignal{spec}; }, {"-0.2", "t = 5", "step 2"});
  spec.steps = {{0.0, 0.1}, {5.0, 0.2}, {5.0, 0.3}};
  expectInputError([&] { DutyCycleSignal{spec}; }, {"step 3", "increase"});
  spec.steps = {};
  expectInputError([&] { DutyCycleSignal{spec}; }, {"at least one"});
  spec.steps = {{0.0, std::nan("")}};
  expectInputError([&] { DutyCycleSignal{spec}; }, {"nan", "[0, 1]"});
}

TEST(DutyCycleSignal, FileIsHeldNotInterpolated) {
  // A log with more columns works as a PWM file: only t and d_c are read.
  const auto path = writeFile("pwm_ok.csv", "t,z_def,d_c\n0,0.001,0.1\n20,0.002,0.25\n40,0.003,0.1\n");
  PwmSpec spec;
  spec.kind = PwmSpec::Kind::kFile;
  spec.file = path;
  const DutyCycleSignal d(spec);
  EXPECT_EQ(d.at(10.0), 0.1);
  EXPECT_EQ(d.at(20.0), 0.25);
  EXPECT_EQ(d.at(39.9), 0.25);
  EXPECT_EQ(d.at(50.0), 0.1);
}

TEST(DutyCycleSignal, FileValueOutOfRangeNamesFileAndLine) {
  const auto path = writeFile("pwm_bad.csv", "t,d_c\n0,0.1\n# a comment line still counts\n1,1.5\n");
  PwmSpec spec;
  spec.kind = PwmSpec::Kind::kFile;
  spec.file = path;
  expectInputError([&] { DutyCycleSignal{spec}; }, {path, "line 4", "1.5"});
  const auto nocol = writeFile("pwm_nocol.csv", "t,duty\n0,0.1\n");
  spec.file = nocol;
  expectInputError([&] { DutyCycleSignal{spec}; }, {nocol, "line 1", "'d_c'"});
}

// ----------------------------------------------------------------------------------------------- fault
FaultSpec fault(FaultSpec::Kind kind, double t_start, double t_end, double alpha_end, double tc = 1.0) {
  FaultSpec s;
  s.kind = kind;
  s.t_start = t_start;
  s.t_end = t_end;
  s.alpha_end = alpha_end;
  s.time_constant = tc;
  return s;
}

TEST(FaultProfile, NoneIsHealthyForever) {
  const FaultProfile f(FaultSpec{});
  EXPECT_EQ(f.alpha(0.0), 1.0);
  EXPECT_EQ(f.alpha(1e9), 1.0);
  EXPECT_EQ(f.onset(), kInf);
  EXPECT_FALSE(f.faulty());
}

TEST(FaultProfile, Step) {
  const FaultProfile f(fault(FaultSpec::Kind::kStep, 10.0, 0.0, 0.4));
  EXPECT_EQ(f.alpha(9.999), 1.0);
  EXPECT_EQ(f.alpha(10.0), 0.4);
  EXPECT_EQ(f.alpha(80.0), 0.4);
  EXPECT_EQ(f.onset(), 10.0);
  EXPECT_EQ(f.lastChangeStart(), 10.0);
}

TEST(FaultProfile, Ramp) {
  const FaultProfile f(fault(FaultSpec::Kind::kRamp, 25.0, 55.0, 0.5));
  EXPECT_EQ(f.alpha(0.0), 1.0);
  EXPECT_EQ(f.alpha(25.0), 1.0);
  EXPECT_DOUBLE_EQ(f.alpha(40.0), 0.75);
  EXPECT_DOUBLE_EQ(f.alpha(31.0), 1.0 - 0.5 * 6.0 / 30.0);
  EXPECT_EQ(f.alpha(55.0), 0.5);
  EXPECT_EQ(f.alpha(70.0), 0.5);
  EXPECT_EQ(f.onset(), 25.0);
  const FaultProfile instant(fault(FaultSpec::Kind::kRamp, 5.0, 5.0, 0.2));  // zero-length ramp: a step
  EXPECT_EQ(instant.alpha(4.9), 1.0);
  EXPECT_EQ(instant.alpha(5.0), 0.2);
}

TEST(FaultProfile, FirstOrder) {
  const double a = 0.3, tc = 2.0, t0 = 10.0;
  const FaultProfile f(fault(FaultSpec::Kind::kFirstOrder, t0, 0.0, a, tc));
  EXPECT_EQ(f.alpha(t0 - 1.0), 1.0);
  EXPECT_EQ(f.alpha(t0), 1.0);
  EXPECT_NEAR(f.alpha(t0 + tc), 1.0 - (1.0 - a) * (1.0 - std::exp(-1.0)), 1e-15);
  EXPECT_NEAR(f.alpha(t0 + 3 * tc), 1.0 - (1.0 - a) * (1.0 - std::exp(-3.0)), 1e-15);
  EXPECT_NEAR(f.alpha(t0 + 100 * tc), a, 1e-15);
  EXPECT_EQ(f.onset(), t0);
}

TEST(FaultProfile, AlphaEndOfOneIsNoFault) {
  const FaultProfile f(fault(FaultSpec::Kind::kStep, 10.0, 0.0, 1.0));
  EXPECT_EQ(f.alpha(20.0), 1.0);
  EXPECT_EQ(f.onset(), kInf);
  EXPECT_FALSE(f.faulty());
}

TEST(FaultProfile, RejectsInvalidValues) {
  expectInputError([] { FaultProfile(fault(FaultSpec::Kind::kStep, 1.0, 0.0, 1.2)); }, {"alpha_end", "1.2"});
  expectInputError([] { FaultProfile(fault(FaultSpec::Kind::kRamp, 1.0, 0.0, -0.1)); }, {"alpha_end", "-0.1"});
  expectInputError([] { FaultProfile(fault(FaultSpec::Kind::kRamp, 10.0, 5.0, 0.5)); }, {"t_end = 5", "t_start = 10"});
  expectInputError([] { FaultProfile(fault(FaultSpec::Kind::kFirstOrder, 1.0, 0.0, 0.5, 0.0)); },
                   {"time_constant", "0"});
  expectInputError([] { FaultProfile(fault(FaultSpec::Kind::kStep, std::nan(""), 0.0, 0.5)); }, {"t_start"});
}

TEST(FaultProfile, FileInterpolatesAndFindsOnsetAndLastChange) {
  const auto path = writeFile("fault_ok.csv", "t,alpha\n0,1\n10,1\n20,0.6\n30,0.6\n40,0.4\n");
  FaultSpec spec;
  spec.kind = FaultSpec::Kind::kFile;
  spec.file = path;
  const FaultProfile f(spec);
  EXPECT_EQ(f.alpha(5.0), 1.0);
  EXPECT_DOUBLE_EQ(f.alpha(15.0), 0.8);
  EXPECT_DOUBLE_EQ(f.alpha(35.0), 0.5);
  EXPECT_EQ(f.alpha(100.0), 0.4);
  EXPECT_EQ(f.onset(), 10.0);
  EXPECT_EQ(f.lastChangeStart(), 30.0);
  const FaultProfile copy = f;  // copies own their table
  EXPECT_DOUBLE_EQ(copy.alpha(15.0), 0.8);
}

TEST(FaultProfile, FileValueOutOfRangeNamesFileAndLine) {
  const auto path = writeFile("fault_bad.csv", "t,alpha\n0,1\n10,1.01\n");
  FaultSpec spec;
  spec.kind = FaultSpec::Kind::kFile;
  spec.file = path;
  expectInputError([&] { FaultProfile{spec}; }, {path, "line 3", "1.01"});
  const auto nan = writeFile("fault_nan.csv", "t,alpha\n0,1\nNaN,0.5\n");
  spec.file = nan;
  expectInputError([&] { FaultProfile{spec}; }, {nan, "line 3", "'t'", "NaN"});
}

}  // namespace
}  // namespace lpvfe::vehicle
