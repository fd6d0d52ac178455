// ER damper model (eqs 12-16): hand-computed forces, the lag's time constant, the inverse map.
#include "lpvfe/vehicle/er_damper.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "lpvfe/vehicle/time_integration.h"

namespace lpvfe::vehicle {
namespace {

TEST(ErDamper, StaticForceMatchesHandComputedValues) {
  const ErDamper damper{DamperParameters{}};
  // k_nom z + c_nom v + beta1 d_c sign(v) = 47.2458*0.002 + 59.97*0.05 + 35.8*0.25 = 12.0429916
  EXPECT_NEAR(damper.staticForce(0.002, 0.05, 0.25), 0.0944916 + 2.9985 + 8.95, 1e-12);
  // Negative rate flips the controlled part only.
  EXPECT_NEAR(damper.staticForce(0.002, -0.05, 0.25), 0.0944916 - 2.9985 - 8.95, 1e-12);
  // d_c = 0.1..0.4 gives a controlled force of 3.58..14.32 N (docs/paper-notes.md 1: d_c is a fraction).
  EXPECT_NEAR(damper.controlledForce(0.1), 3.58, 1e-12);
  EXPECT_NEAR(damper.controlledForce(0.4), 14.32, 1e-12);
  // Saturation at force_max = 21 N.
  EXPECT_DOUBLE_EQ(damper.saturatedStaticForce(0.0, 1.0, 0.4), 21.0);
  EXPECT_DOUBLE_EQ(damper.saturatedStaticForce(0.0, -1.0, 0.4), -21.0);
}

TEST(ErDamper, Beta2ExponentAndSmoothSign) {
  DamperParameters p;
  p.beta2 = 2.0;
  p.smooth_sign_velocity = 0.01;
  const ErDamper damper(p);
  EXPECT_NEAR(damper.controlledForce(0.5), 35.8 * 0.25, 1e-12);
  EXPECT_NEAR(damper.sign(0.01), std::tanh(1.0), 1e-15);
  EXPECT_NEAR(damper.sign(0.0), 0.0, 1e-15);
}

TEST(ErDamper, RejectsPercentDutyAndBadParameters) {
  const ErDamper damper{DamperParameters{}};
  EXPECT_THROW(damper.controlledForce(30.0), std::invalid_argument);
  EXPECT_THROW(damper.controlledForce(-0.1), std::invalid_argument);
  DamperParameters bad;
  bad.tau = 0.0;
  EXPECT_THROW(ErDamper{bad}, std::invalid_argument);
}

TEST(ErDamper, StepResponseHasTimeConstantTau) {
  const ErDamper damper{DamperParameters{}};
  // Constant deflection rate 0.1 m/s, z_def held at 0: target force c v + beta1 d_c.
  const double v = 0.1, d_c = 0.2;
  const double target = damper.saturatedStaticForce(0.0, v, d_c);
  Eigen::Matrix<double, 1, 1> force = Eigen::Matrix<double, 1, 1>::Zero();
  auto rhs = [&](const Eigen::Matrix<double, 1, 1>& f, Eigen::Matrix<double, 1, 1>& df, double) {
    df(0) = damper.forceRate(f(0), 0.0, v, d_c);
  };
  const double tau = damper.parameters().tau;
  const int steps = 200;  // integrate exactly one tau
  for (int k = 0; k < steps; ++k) advance(force, k * tau / steps, tau / steps, rhs, IntegrationSettings{});
  EXPECT_NEAR(force(0) / target, 1.0 - std::exp(-1.0), 1e-9);
}

TEST(ErDamper, InverseOfTheStaticMapReturnsTheDutyAcrossTheRange) {
  for (double beta2 : {1.0, 1.7}) {
    DamperParameters p;
    p.beta2 = beta2;
    const ErDamper damper(p);
    for (int step = 0; step <= 20; ++step) {
      const double d_c = 0.05 * step;
      for (double v : {-0.2, -0.01, 0.03, 0.15}) {
        const double z = 0.003;
        const double force = damper.staticForce(z, v, d_c);
        const DutyForForce inverse = damper.dutyForForce(force, z, v);
        EXPECT_TRUE(inverse.feasible) << d_c << " " << v;
        EXPECT_NEAR(inverse.d_c, d_c, 1e-10) << d_c << " " << v;
      }
    }
  }
}

TEST(ErDamper, InverseFlagsForcesItCannotProduce) {
  const ErDamper damper{DamperParameters{}};
  // Moving up at 0.1 m/s the passive part is ~6 N; 50 N needs more than beta1 = 35.8 N of control.
  DutyForForce too_much = damper.dutyForForce(50.0, 0.0, 0.1);
  EXPECT_FALSE(too_much.feasible);
  EXPECT_DOUBLE_EQ(too_much.d_c, 1.0);
  EXPECT_NEAR(too_much.force_error, 59.97 * 0.1 + 35.8 - 50.0, 1e-9);
  // A force below the passive part would need a negative controlled force.
  DutyForForce wrong_sign = damper.dutyForForce(1.0, 0.0, 0.1);
  EXPECT_FALSE(wrong_sign.feasible);
  EXPECT_DOUBLE_EQ(wrong_sign.d_c, 0.0);
}

}  // namespace
}  // namespace lpvfe::vehicle
