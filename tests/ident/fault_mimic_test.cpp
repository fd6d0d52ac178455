// Fault mimic (eq 19): the duty found must reproduce alpha times the nominal force through the forward model,
// and every sample where it cannot must be flagged with the right reason and force_error.
#include "lpvfe/ident/fault_mimic.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "lpvfe/error.h"
#include "lpvfe/vehicle/er_damper.h"

namespace lpvfe::ident {
namespace {

MimicInput sineInput(double amplitude, double frequency, double d_c_bar, double alpha, double duration = 2.0) {
  MimicInput input;
  const double w = 2.0 * std::numbers::pi * frequency;
  for (double t = 0.0; t <= duration; t += 1e-3) {
    input.t.push_back(t);
    input.z_def.push_back(amplitude * std::sin(w * t + 0.3));
    input.z_def_dot.push_back(amplitude * w * std::cos(w * t + 0.3));
    input.d_c_bar.push_back(d_c_bar);
    input.alpha.push_back(alpha);
  }
  return input;
}

TEST(FaultMimic, ForwardModelReproducesAlphaTimesTheNominalForceWhereFeasibleAndFlagsTheRest) {
  const vehicle::DamperParameters damper;  // Table 2
  const vehicle::ErDamper model(damper);
  // 8 mm at 6 Hz: |z_def_dot| up to 0.30 m/s, c_nom v up to 18 N: at alpha = 0.6 the fast part of each
  // stroke asks for less than the passive force (wrong sign), the slow part is feasible.
  const MimicInput input = sineInput(0.008, 6.0, 0.3, 0.6);
  const MimicResult result = mimicFault(input, damper);
  std::size_t feasible = 0, wrong_sign = 0;
  for (std::size_t k = 0; k < input.t.size(); ++k) {
    const double z = input.z_def[k], v = input.z_def_dot[k];
    const double target = 0.6 * model.saturatedStaticForce(z, v, 0.3);
    EXPECT_NEAR(result.force_target[k], target, 1e-12);
    const double produced = model.staticForce(z, v, result.d_c[k]);
    EXPECT_GE(result.d_c[k], 0.0);
    EXPECT_LE(result.d_c[k], 1.0);
    EXPECT_NEAR(result.force_error[k], produced - target, 1e-12);
    if (result.feasible(k)) {
      ++feasible;
      EXPECT_NEAR(produced, target, 1e-9) << "t = " << input.t[k];
    } else {
      EXPECT_GT(std::abs(result.force_error[k]), 1e-9);
      if (result.status[k] == MimicStatus::kWrongSign) {
        ++wrong_sign;
        EXPECT_EQ(result.d_c[k], 0.0);
        // d_c = 0 leaves the passive force, which exceeds the request along the motion.
        EXPECT_GT(result.force_error[k] * model.sign(v), 0.0);
      }
    }
  }
  EXPECT_GT(feasible, input.t.size() / 4);
  EXPECT_GT(wrong_sign, 0u);
  EXPECT_EQ(result.infeasible, input.t.size() - feasible);
  EXPECT_EQ(result.wrong_sign, wrong_sign);
  EXPECT_FALSE(result.stretches.empty());
  double worst = 0.0;
  for (const InfeasibleStretch& s : result.stretches) worst = std::max(worst, std::abs(s.worst_force_error));
  EXPECT_DOUBLE_EQ(worst, result.max_abs_force_error);
}

// Through the lag the equality holds up to the duty's zero-order hold: the inversion is exact at each sample
// instant, while d_c[k] is held to the end of its interval, where the exact duty has moved by O(h).
TEST(FaultMimic, ConstantAlphaGivesAlphaTimesTheLaggedNominalForceWhenAllFeasible) {
  const vehicle::DamperParameters damper;
  // Small, slow strokes keep the passive force below the controlled one: every sample feasible.
  const MimicInput input = sineInput(0.004, 1.0, 0.35, 0.8);
  const MimicResult result = mimicFault(input, damper);
  ASSERT_EQ(result.infeasible, 0u);
  for (std::size_t k = 0; k < input.t.size(); ++k) {
    EXPECT_NEAR(result.force_mimic[k], 0.8 * result.force_nominal[k], 5e-3) << "t = " << input.t[k];
  }
}

TEST(FaultMimic, SaturationAndNoMotionAreReportedWithTheirForceError) {
  vehicle::DamperParameters damper;
  damper.k_nom = 500.0;
  damper.c_nom = 10.0;
  damper.beta1 = 10.0;
  damper.beta2 = 1.0;
  damper.force_max = 100.0;
  MimicInput input;
  input.t = {0.0, 1e-3};
  input.z_def = {-0.05, 0.01};
  input.z_def_dot = {0.1, 0.0};
  input.d_c_bar = {0.5, 0.5};
  input.alpha = {0.5, 0.5};
  const MimicResult result = mimicFault(input, damper);
  // Sample 0: passive -25 + 1 = -24 N, nominal -24 + 5 = -19 N, target -9.5 N needs 14.5 N > beta1 = 10 N.
  EXPECT_EQ(result.status[0], MimicStatus::kSaturation);
  EXPECT_EQ(result.d_c[0], 1.0);
  EXPECT_NEAR(result.force_error[0], (-24.0 + 10.0) - (-9.5), 1e-12);
  // Sample 1: no motion, the controlled force vanishes: the passive 5 N stays against a 2.5 N target.
  EXPECT_EQ(result.status[1], MimicStatus::kNoMotion);
  EXPECT_NEAR(result.force_error[1], 5.0 - 2.5, 1e-12);
  EXPECT_EQ(result.saturation, 1u);
  EXPECT_EQ(result.no_motion, 1u);
  EXPECT_EQ(result.stretches.size(), 1u);
  EXPECT_EQ(result.stretches[0].samples, 2u);
  EXPECT_EQ(toString(MimicStatus::kWrongSign), "wrong sign");
}

TEST(FaultMimic, RejectsAlphaOrDutyOutsideTheUnitInterval) {
  MimicInput input = sineInput(0.004, 1.0, 0.3, 0.8, 0.01);
  input.alpha[3] = 1.5;
  EXPECT_THROW(mimicFault(input, vehicle::DamperParameters{}), InputError);
  input = sineInput(0.004, 1.0, 0.3, 0.8, 0.01);
  input.d_c_bar[2] = 30.0;
  try {
    mimicFault(input, vehicle::DamperParameters{});
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("d_c_bar"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace lpvfe::ident
