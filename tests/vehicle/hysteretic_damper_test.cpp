// Bouc-Wen hysteretic damper: z stays in [-1, 1] and saturates at +-1 under large deflections, the loading
// branch follows the analytic curve of the standard parameters, the force loop's width at z_def = 0 is the
// analytic one, and the lag and saturation are the ER model's.
#include "lpvfe/vehicle/hysteretic_damper.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "lpvfe/vehicle/time_integration.h"

namespace lpvfe::vehicle {
namespace {

// A triangle deflection between -amplitude and +amplitude at speed `rate` (m/s), starting at -amplitude
// going up; and the Bouc-Wen state integrated along it with small RK4 steps aligned to the reversals.
struct TrianglePath {
  double amplitude;
  double rate;
  double halfPeriod() const { return 2.0 * amplitude / rate; }
  double deflection(double t) const {
    const double phase = std::fmod(t, 2.0 * halfPeriod());
    return phase < halfPeriod() ? -amplitude + rate * phase : amplitude - rate * (phase - halfPeriod());
  }
  double velocity(double t) const { return std::fmod(t, 2.0 * halfPeriod()) < halfPeriod() ? rate : -rate; }
};

struct Sample {
  double t, z_def, z_def_dot, z;
};

std::vector<Sample> integrate(const HystereticDamper& damper, const TrianglePath& path, double z0, int half_cycles,
                              int steps_per_half_cycle) {
  using State = Eigen::Matrix<double, 1, 1>;
  State z = State::Constant(z0);
  const double h = path.halfPeriod() / steps_per_half_cycle;
  std::vector<Sample> samples;
  for (int k = 0; k <= half_cycles * steps_per_half_cycle; ++k) {
    const double t = k * h;
    // The rate is constant inside each step (the steps end on the reversals): use the step's midpoint.
    const double v = path.velocity(t + 0.5 * h);
    samples.push_back({t, path.deflection(t), v, z(0)});
    auto rhs = [&](const State& s, State& ds, double) { ds(0) = damper.hysteresisRate(s(0), v); };
    advance(z, t, h, rhs, IntegrationSettings{Stepper::kRungeKutta4, 1});
  }
  return samples;
}

TEST(HystereticDamper, StateStaysInTheUnitIntervalAndSaturatesAtOne) {
  const HystereticDamper damper(DamperParameters{}, HysteresisParameters{});
  const double x0 = damper.hysteresis().x0;
  // A large amplitude (20 x0 = 10 mm): z saturates at +-(A / (beta + gamma))^(1/n) = +-1 in each stroke.
  const TrianglePath path{20.0 * x0, 0.05};
  const auto samples = integrate(damper, path, 0.0, 6, 4000);
  double largest = 0.0;
  for (const Sample& s : samples) largest = std::max(largest, std::abs(s.z));
  EXPECT_LE(largest, 1.0 + 1e-12);
  // At each turning point z is within rounding of +-1 (tanh(39) differs from 1 by 1e-34).
  for (int half = 1; half <= 6; ++half) {
    const Sample& turn = samples[static_cast<std::size_t>(half * 4000)];
    EXPECT_NEAR(std::abs(turn.z), 1.0, 1e-9) << "turning point " << half;
    EXPECT_NEAR(std::abs(turn.z_def), path.amplitude, 1e-12);
  }
  // Starting outside the bound (|z| = 1.5) it is pulled back inside: [-1, 1] attracts.
  const auto outside = integrate(damper, path, 1.5, 2, 4000);
  EXPECT_LE(std::abs(outside.back().z), 1.0 + 1e-9);
}

TEST(HystereticDamper, LoadingBranchFollowsTheAnalyticCurve) {
  const HysteresisParameters h;  // beta = gamma = 0.5, n = 2
  const HystereticDamper damper(DamperParameters{}, h);
  const double amplitude = 10.0 * h.x0;
  const TrianglePath path{amplitude, 0.02};
  // From z = -1 at z_def = -amplitude: for z < 0, dz / dz_def = A / x0 = 1 / x0 (beta and gamma cancel), so
  // z = -1 + (z_def + amplitude) / x0 until z = 0 at z_def = -amplitude + x0; then dz / dz_def = (1 - z^2) / x0,
  // z = tanh((z_def + amplitude - x0) / x0).
  const auto samples = integrate(damper, path, -1.0, 1, 20000);
  double worst = 0.0;
  for (const Sample& s : samples) {
    const double travelled = s.z_def + amplitude;
    const double expected = travelled < h.x0 ? -1.0 + travelled / h.x0 : std::tanh((travelled - h.x0) / h.x0);
    worst = std::max(worst, std::abs(s.z - expected));
  }
  EXPECT_LT(worst, 1e-8);
  // Rate independence: ten times faster, the same curve.
  const auto fast = integrate(damper, TrianglePath{amplitude, 0.2}, -1.0, 1, 20000);
  for (std::size_t k = 0; k < samples.size(); k += 1000) EXPECT_NEAR(fast[k].z, samples[k].z, 1e-12) << k;
}

TEST(HystereticDamper, ForceLoopWidthAtZeroDeflection) {
  const DamperParameters p;
  const HysteresisParameters h;
  const HystereticDamper damper(p, h);
  const double d_c = 0.3, amplitude = 5e-3, rate = 0.05;
  const TrianglePath path{amplitude, rate};
  const int steps = 20000;  // z_def = 0 falls exactly on samples steps/2 (loading) and 3 steps/2 (unloading)
  const auto samples = integrate(damper, path, 0.0, 3, steps);
  const Sample& loading = samples[static_cast<std::size_t>(2 * steps + steps / 2)];
  const Sample& unloading = samples[static_cast<std::size_t>(steps + steps / 2)];
  ASSERT_NEAR(loading.z_def, 0.0, 1e-15);
  ASSERT_NEAR(unloading.z_def, 0.0, 1e-15);
  ASSERT_GT(loading.z_def_dot, 0.0);
  ASSERT_LT(unloading.z_def_dot, 0.0);
  // At the same deflection the two branches differ by the viscous part 2 c_nom v and the hysteretic part
  // beta1 d_c^beta2 (z_up - z_down) = 2 beta1 d_c^beta2 tanh((amplitude - x0) / x0) (analytic branches).
  const double width = damper.staticForce(0.0, loading.z_def_dot, loading.z, d_c) -
                       damper.staticForce(0.0, unloading.z_def_dot, unloading.z, d_c);
  const double z_amplitude = std::tanh((amplitude - h.x0) / h.x0);
  EXPECT_NEAR(loading.z, z_amplitude, 1e-8);
  EXPECT_NEAR(unloading.z, -z_amplitude, 1e-8);
  EXPECT_NEAR(width, 2.0 * p.c_nom * rate + 2.0 * p.beta1 * std::pow(d_c, p.beta2) * z_amplitude, 1e-6);
  // Just after a reversal the hysteretic force has not flipped (the ER model's would have): at the upper
  // turning point plus x0 / 2 of unloading, z = 1 - 0.5 = 0.5, not -1.
  const std::size_t after_turn = static_cast<std::size_t>(steps) + static_cast<std::size_t>(steps * h.x0 / (4.0 * amplitude));
  EXPECT_NEAR(samples[after_turn].z, 0.5, 1e-6);
}

TEST(HystereticDamper, LagAndSaturationAreTheErModels) {
  DamperParameters p;
  const HystereticDamper damper(p, HysteresisParameters{});
  const ErDamper er(p);
  // With z = sign(z_def_dot) the static force is the ER model's.
  EXPECT_DOUBLE_EQ(damper.staticForce(0.002, 0.05, 1.0, 0.25), er.staticForce(0.002, 0.05, 0.25));
  EXPECT_DOUBLE_EQ(damper.staticForce(0.002, -0.05, -1.0, 0.25), er.staticForce(0.002, -0.05, 0.25));
  // k_nom z_def + c_nom v + beta1 d_c z by hand.
  EXPECT_NEAR(damper.staticForce(0.001, 0.02, 0.4, 0.5), 47.2458e-3 + 59.97 * 0.02 + 35.8 * 0.5 * 0.4, 1e-12);
  // Saturation at force_max = 21 N, then the lag tau.
  EXPECT_DOUBLE_EQ(damper.saturatedStaticForce(0.0, 1.0, 1.0, 0.4), 21.0);
  EXPECT_DOUBLE_EQ(damper.forceRate(1.0, 0.0, 1.0, 1.0, 0.4), (21.0 - 1.0) / p.tau);
  // Without a force limit the force is not clipped.
  p.force_max = std::numeric_limits<double>::infinity();
  const HystereticDamper unlimited(p, HysteresisParameters{});
  EXPECT_DOUBLE_EQ(unlimited.saturatedStaticForce(0.0, 1.0, 1.0, 0.4), 59.97 + 35.8 * 0.4);
}

TEST(HystereticDamper, RejectsBadParameters) {
  const auto make = [](HysteresisParameters h) { return HystereticDamper(DamperParameters{}, h); };
  HysteresisParameters h;
  h.x0 = 0.0;
  EXPECT_THROW(make(h), std::invalid_argument);
  h = {};
  h.n = 0.5;
  EXPECT_THROW(make(h), std::invalid_argument);
  h = {};
  h.beta = 0.0;
  EXPECT_THROW(make(h), std::invalid_argument);
  h = {};
  h.gamma = -0.5;  // -beta: A = 0
  EXPECT_THROW(make(h), std::invalid_argument);
  h = {};
  h.gamma = 0.6;  // above beta
  EXPECT_THROW(make(h), std::invalid_argument);
  h = {};
  h.n = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(make(h), std::invalid_argument);
  DamperParameters bad;
  bad.tau = 0.0;
  EXPECT_THROW(HystereticDamper(bad, HysteresisParameters{}), std::invalid_argument);
  EXPECT_THROW(HystereticDamper(DamperParameters{}, HysteresisParameters{}).staticForce(0.0, 0.0, 0.0, 30.0),
               std::invalid_argument);
}

}  // namespace
}  // namespace lpvfe::vehicle
