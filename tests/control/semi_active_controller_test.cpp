// The semi-active laws and the duty mapping: the tolerant duty reproduces the healthy force when alpha_hat
// is exact, the estimate is used only when the verdict allows and within its bounds, and over closed-loop
// runs every law keeps its duty range, requests only dissipative forces and never feeds net energy.
#include "lpvfe/control/semi_active_controller.h"

#include <gtest/gtest.h>

#include <cmath>

#include "control_test_support.h"
#include "lpvfe/error.h"

namespace lpvfe::control {
namespace {

using estimation::Verdict;

TEST(DutyMapping, WithTheExactAlphaTheTolerantDutyReproducesTheHealthyForce) {
  const vehicle::VehicleParameters car = io::loadVehicle(testing::sobenPath());
  const vehicle::ErDamper damper(car.damper);
  const double beta1 = car.damper.beta1, force_max = car.damper.force_max;
  int feasible = 0;
  for (double alpha : {0.5, 0.7, 0.9}) {
    for (double z : {-0.006, -0.001, 0.0, 0.002, 0.005}) {
      for (double v : {-0.2, -0.05, -0.01, 0.01, 0.04, 0.15}) {
        for (double d_healthy : {0.0, 0.1, 0.25, 0.4}) {
          // The healthy damper's static force at d_healthy, which the controller asks of the faulty one.
          const double passive = car.damper.k_nom * z + car.damper.c_nom * v;
          const double healthy = passive + beta1 * d_healthy * (v > 0 ? 1.0 : -1.0);
          // Feasible by hand: the faulty damper delivers alpha (passive + beta1 d sign v), so it needs
          // d = (healthy / alpha - passive) sign(v) / beta1 in [0, 1] and |healthy / alpha| <= force_max.
          const double d_needed = (healthy / alpha - passive) * (v > 0 ? 1.0 : -1.0) / beta1;
          if (!(d_needed >= 0.0 && d_needed <= 1.0 && std::abs(healthy / alpha) <= force_max)) continue;
          ++feasible;
          const DutyCommand command = dutyForRequest(damper, healthy, z, v, alpha, 0.0, 1.0);
          EXPECT_NEAR(command.d_c, d_needed, 1e-12);
          EXPECT_FALSE(command.saturated);
          // What the faulty damper then delivers (the plant's u_f = alpha sat(static)):
          EXPECT_NEAR(alpha * damper.saturatedStaticForce(z, v, command.d_c), healthy, 1e-9)
              << "alpha " << alpha << " z " << z << " v " << v << " d " << d_healthy;
          // The nominal mapping (alpha 1) returns the healthy duty itself.
          EXPECT_NEAR(dutyForRequest(damper, healthy, z, v, 1.0, 0.0, 1.0).d_c, d_healthy, 1e-12);
        }
      }
    }
  }
  EXPECT_GT(feasible, 40);
}

TEST(DutyMapping, AnInfeasibleRequestIsSaturatedToTheDutyRange) {
  const vehicle::ErDamper damper(io::loadVehicle(testing::sobenPath()).damper);
  // Beyond force_max: the hardest duty, flagged.
  DutyCommand command = dutyForRequest(damper, 30.0, 0.0, 0.1, 1.0, 0.1, 0.8);
  EXPECT_TRUE(command.saturated);
  EXPECT_LE(command.d_c, 0.8);
  // Below the passive force (c_nom v = 6 N): the softest duty, flagged.
  command = dutyForRequest(damper, 1.0, 0.0, 0.1, 1.0, 0.1, 0.8);
  EXPECT_TRUE(command.saturated);
  EXPECT_DOUBLE_EQ(command.d_c, 0.1);
}

TEST(DutyMapping, TheEstimateIsUsedOnlyWithAHealthyOrDegradedVerdictAndBounded) {
  ControllerSpec spec;
  spec.fault_tolerant = true;
  spec.alpha_floor = 0.3;
  EXPECT_DOUBLE_EQ(alphaForMapping(spec, 0.6, Verdict::kDegraded), 0.6);
  EXPECT_DOUBLE_EQ(alphaForMapping(spec, 0.95, Verdict::kHealthy), 0.95);
  EXPECT_DOUBLE_EQ(alphaForMapping(spec, 0.1, Verdict::kDegraded), 0.3);
  EXPECT_DOUBLE_EQ(alphaForMapping(spec, 1.15, Verdict::kHealthy), 1.0);
  EXPECT_DOUBLE_EQ(alphaForMapping(spec, 0.5, Verdict::kNotExcited), 1.0);
  EXPECT_DOUBLE_EQ(alphaForMapping(spec, 0.5, Verdict::kModelMismatch), 1.0);
  EXPECT_DOUBLE_EQ(alphaForMapping(spec, std::nan(""), Verdict::kDegraded), 1.0);
  spec.fault_tolerant = false;
  EXPECT_DOUBLE_EQ(alphaForMapping(spec, 0.5, Verdict::kDegraded), 1.0);
}

TEST(ControllerSpec, BadValuesNameTheFileAndTheKey) {
  ControllerSpec spec;
  spec.hard_duty = 1.5;
  try {
    checkControllerSpec(spec, "car.toml [control]");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("car.toml [control]: hard_duty = 1.5"), std::string::npos) << e.what();
  }
  spec = ControllerSpec{};
  spec.alpha_floor = 0.0;
  EXPECT_THROW(checkControllerSpec(spec, "f"), InputError);
  EXPECT_THROW(parseControlLaw("skyhock", "f [control]"), InputError);
  EXPECT_EQ(parseControlLaw("sh_add", "f"), ControlLaw::kSkyhookAdd);
  for (ControlLaw law : {ControlLaw::kPassiveSoft, ControlLaw::kPassiveHard, ControlLaw::kSkyhook,
                         ControlLaw::kGroundhook, ControlLaw::kHybrid, ControlLaw::kSkyhookAdd}) {
    EXPECT_EQ(parseControlLaw(toString(law), "f"), law);
  }
}

TEST(Controller, TheBodyVelocityIsTheLeakyIntegralOfTheAcceleration) {
  // A 4 Hz body acceleration A cos(w t): v_s tends to the integral (A / w) sin(w t) (the leak at 0.16 Hz
  // changes its amplitude by 1 / sqrt(1 + 1 / (w tau)^2) = 1 - 3e-5 and its phase by 0.04 rad).
  ControllerSpec spec;
  const vehicle::VehicleParameters car = io::loadVehicle(testing::sobenPath());
  SemiActiveController controller(spec, car.damper, 1e-3);
  const double w = 2 * M_PI * 4.0, amplitude = 3.0;
  double worst = 0.0;
  for (int k = 0; k < 8000; ++k) {
    const double t = k * 1e-3;
    const ControlOutput out = controller.step({0.0, amplitude * std::cos(w * t), 1.0, Verdict::kHealthy});
    const double lag = std::atan(1.0 / (w * spec.velocity_leak_time));
    if (t > 6.0) worst = std::max(worst, std::abs(out.v_s - amplitude / w * std::sin(w * t + lag)));
  }
  EXPECT_LT(worst, 1e-3 * amplitude / w);
}

class EveryLaw : public ::testing::TestWithParam<ControlLaw> {};

TEST_P(EveryLaw, KeepsItsDutyRangeRequestsOnlyDissipativeForcesAndNeverFeedsNetEnergy) {
  ClosedLoopSpec spec;
  // A random road (ISO 8608 class A at 14.9 m/s, the 1/5 car's scale) and a damper at 50 %, fault-tolerant:
  // every branch of the laws and of the mapping is taken.
  spec.scenario = testing::sineScenario(3.0, 0.5);
  spec.scenario.road.kind = vehicle::RoadSpec::Kind::kIso8608;
  spec.scenario.road.iso_class = 'A';
  spec.scenario.road.speed = 14.9;
  spec.scenario.road.iso_geometric_scale = 0.2;
  spec.scenario.metrics_window = {0.0, 3.0};
  spec.controller.law = GetParam();
  spec.controller.soft_duty = 0.05;
  spec.controller.hard_duty = 0.9;
  spec.controller.fault_tolerant = true;
  spec.record = true;
  const ClosedLoopResult result = runClosedLoop(spec, testing::sobenGains());
  const ClosedLoopTraces& r = result.traces;
  ASSERT_TRUE(result.finite);
  const bool force_law = GetParam() == ControlLaw::kSkyhook || GetParam() == ControlLaw::kGroundhook ||
                         GetParam() == ControlLaw::kHybrid;
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    ASSERT_GE(r.d_c[k], 0.05) << r.t[k];
    ASSERT_LE(r.d_c[k], 0.9) << r.t[k];
    if (force_law) {
      ASSERT_GE(r.request[k] * r.z_def_dot_hat[k], 0.0) << r.t[k];
    }
  }
  // The damper's delivered power u_f z_def_dot (true values): its passive spring-like term and lag return
  // some energy at instants, but over every 0.25 s (a road period of the body mode) it takes energy out.
  const std::size_t window = 250;
  for (std::size_t start = 0; start + window <= r.t.size(); start += window) {
    double energy = 0.0;
    for (std::size_t k = start; k < start + window; ++k) energy += r.u_f[k] * r.z_def_dot[k] * 1e-3;
    EXPECT_GT(energy, 0.0) << "from t = " << r.t[start];
  }
  EXPECT_GT(result.metrics.damper_energy, 0.0);
  EXPECT_LE(result.metrics.damper_energy_returned, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Laws, EveryLaw,
                         ::testing::Values(ControlLaw::kPassiveSoft, ControlLaw::kPassiveHard, ControlLaw::kSkyhook,
                                           ControlLaw::kGroundhook, ControlLaw::kHybrid, ControlLaw::kSkyhookAdd),
                         [](const auto& law) { return std::string(toString(law.param)); });

}  // namespace
}  // namespace lpvfe::control
