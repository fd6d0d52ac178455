// The plants' integrator across the ER damper's sign switches (vehicle/time_integration.h,
// advanceAcrossSignSwitches): one RK4 step per 1 ms sample with each switch located, against a
// Dormand-Prince 5(4) reference at tight tolerances (error-controlled, so it resolves each switch by
// shrinking its steps), and against the unlocated RK4 with four substeps the plants used before. The
// printed figures are the ones quoted in docs/vehicle-models.md, "Integration".
#include "lpvfe/vehicle/time_integration.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include "lpvfe/vehicle/full_vehicle.h"
#include "lpvfe/vehicle/quarter_car.h"

namespace lpvfe::vehicle {
namespace {

constexpr double kDt = 1e-3;
constexpr double kAmplitude = 0.005;     // m
constexpr double kFrequency = 6.0;       // Hz: twelve switches per second and corner
const IntegrationSettings kReference{Stepper::kDormandPrince5, 1, 1e-12, 1e-11};
const IntegrationSettings kLocated{};    // the default: RK4, 1 step per sample, switches located
const IntegrationSettings kUnlocated4{Stepper::kRungeKutta4, 4, 1e-12, 1e-10, false};  // the former default
const IntegrationSettings kUnlocated1{Stepper::kRungeKutta4, 1, 1e-12, 1e-10, false};

double road(double t) { return kAmplitude * std::sin(2.0 * M_PI * kFrequency * t); }

struct Errors {
  double deflection = 0.0;  // worst |z_def - reference|, m
  double force = 0.0;       // worst |F_ER - reference|, N
};

// Runs the quarter car for `seconds` at duty d_c under each setting and returns the worst deviations
// from the reference run, sample by sample.
Errors quarterCarErrors(const QuarterCar& model, double d_c, double seconds, const IntegrationSettings& settings) {
  QuarterCar::State reference = QuarterCar::State::Zero();
  auto inputs_at = [&](double tau) { return CornerInputs{road(tau), d_c, 1.0}; };
  auto exact_rhs = [&](const QuarterCar::State& s, QuarterCar::State& ds, double tau) {
    ds = model.derivative(s, inputs_at(tau));
  };
  // Both start from the reference's state in motion, 0.1 s in: a start at rest is a case of its own.
  constexpr int kStart = 100;
  for (int k = 0; k < kStart; ++k) advance(reference, k * kDt, kDt, exact_rhs, kReference);
  QuarterCar::State x = reference;
  Errors e;
  const int n = kStart + static_cast<int>(std::lround(seconds / kDt));
  for (int k = kStart; k < n; ++k) {
    advancePlant(model, x, k * kDt, kDt, inputs_at, settings);
    advance(reference, k * kDt, kDt, exact_rhs, kReference);
    e.deflection = std::max(e.deflection, std::abs((x(0) - x(2)) - (reference(0) - reference(2))));
    e.force = std::max(e.force, std::abs(x(4) - reference(4)));
  }
  return e;
}

TEST(SignSwitchIntegration, OneLocatedStepPerSampleIsMoreAccurateThanFourUnlocatedOnes) {
  const QuarterCar model(VehicleParameters{}, true);
  // d_c = 0: no jump (beta1 d_c = 0), so the errors are RK4's on the smooth dynamics at the step size.
  const Errors smooth = quarterCarErrors(model, 0.0, 2.0, kLocated);
  for (double d_c : {0.3, 1.0}) {
    const Errors located = quarterCarErrors(model, d_c, 2.0, kLocated);
    const Errors four = quarterCarErrors(model, d_c, 2.0, kUnlocated4);
    const Errors one = quarterCarErrors(model, d_c, 2.0, kUnlocated1);
    std::printf("d_c %.1f: located 1 step: z_def %.2e m, F %.2e N; unlocated 4: %.2e m, %.2e N; unlocated 1: %.2e m, %.2e N"
                " (no jump, 1 step: %.2e m, %.2e N)\n",
                d_c, located.deflection, located.force, four.deflection, four.force, one.deflection, one.force,
                smooth.deflection, smooth.force);
    // Unlocated, the switch costs the steps their order: four of them are far less accurate than one step on
    // the same dynamics without the jump (the force rate jumps by 2 beta1 d_c / tau, 1,074 N/s at d_c = 0.3).
    EXPECT_GT(four.force, 10.0 * smooth.force) << "d_c " << d_c;
    // Located, one step beats four in both states ...
    EXPECT_LT(located.force, 0.2 * four.force) << "d_c " << d_c;
    EXPECT_LT(located.deflection, 0.2 * four.deflection) << "d_c " << d_c;
  }
  // ... and, where the switches are isolated crossings (d_c = 0.3), stays at the level of the dynamics
  // without a jump. At d_c = 1 the yield force makes the deflection rate graze zero (sticking: switches
  // accumulate, docs/vehicle-models.md) and every fixed step loses accuracy there, located or not.
  const Errors isolated = quarterCarErrors(model, 0.3, 2.0, kLocated);
  EXPECT_LT(isolated.force, 3.0 * smooth.force);
  EXPECT_LT(isolated.deflection, 3.0 * smooth.deflection);
}

TEST(SignSwitchIntegration, AStartAtRestEntersTheBranchTheRoadPushesItOn) {
  // At rest z_def_dot = 0 and so is its rate: sign 0 is held until the step's end shows the branch taken,
  // and the step is taken again on that branch. Unlocated, RK4's first stage sees sign(0) = 0 and the force
  // misses a share of beta1 d_c h / tau = 0.54 N (d_c = 0.3).
  const QuarterCar model(VehicleParameters{}, true);
  auto inputs_at = [](double tau) { return CornerInputs{road(tau), 0.3, 1.0}; };
  auto exact_rhs = [&](const QuarterCar::State& s, QuarterCar::State& ds, double tau) { ds = model.derivative(s, inputs_at(tau)); };
  QuarterCar::State located = QuarterCar::State::Zero(), unlocated = located, reference = located;
  advancePlant(model, located, 0.0, kDt, inputs_at, kLocated);
  advancePlant(model, unlocated, 0.0, kDt, inputs_at, kUnlocated1);
  advance(reference, 0.0, kDt, exact_rhs, kReference);
  EXPECT_GT(std::abs(unlocated(4) - reference(4)), 0.1);  // what the test guards against
  EXPECT_NEAR(located(4), reference(4), 1e-4);
}

TEST(SignSwitchIntegration, ASmoothSignIsNeverSplitAndStepsAsPlainRk4) {
  VehicleParameters vehicle;
  vehicle.damper.smooth_sign_velocity = 0.01;  // tanh(v / v0): no jump to locate
  const QuarterCar model(vehicle, true);
  EXPECT_EQ(model.deflectionRates(QuarterCar::State::Constant(0.3))[0], 1.0);  // never zero: never located
  QuarterCar::State located = QuarterCar::State::Zero(), plain = located;
  auto inputs_at = [&](double tau) { return CornerInputs{road(tau), 0.5, 1.0}; };
  auto rhs = [&](const QuarterCar::State& s, QuarterCar::State& ds, double tau) { ds = model.derivative(s, inputs_at(tau)); };
  for (int k = 0; k < 500; ++k) {
    advancePlant(model, located, k * kDt, kDt, inputs_at, kLocated);
    advance(plain, k * kDt, kDt, rhs, kUnlocated1);
  }
  EXPECT_EQ(located, plain);  // bit for bit: the same RK4 steps
}

TEST(SignSwitchIntegration, AStepThatCrossesNoSwitchIsPlainRk4BitForBit) {
  // Started moving one way with a road that keeps it so for 50 ms: no switch, so nothing is split.
  const QuarterCar model(VehicleParameters{}, true);
  QuarterCar::State located = QuarterCar::State::Zero(), plain = located;
  located(1) = plain(1) = 0.2;  // body moving up: z_def_dot > 0
  auto inputs_at = [](double) { return CornerInputs{0.0, 0.5, 1.0}; };
  auto rhs = [&](const QuarterCar::State& s, QuarterCar::State& ds, double tau) { ds = model.derivative(s, inputs_at(tau)); };
  for (int k = 0; k < 5; ++k) {
    advancePlant(model, located, k * kDt, kDt, inputs_at, kLocated);
    advance(plain, k * kDt, kDt, rhs, kUnlocated1);
    ASSERT_GT(located(1) - located(3), 0.0) << "the test needs a run without a switch";
  }
  EXPECT_EQ(located, plain);
}

TEST(SignSwitchIntegration, TheSwitchInstantIsTheDeflectionRatesZero) {
  // A free run that switches within a few ms. Its errors, sample by sample, stay at those of the same run
  // without the jump (d_c = 0); a switch instant off by ds would add 1,074 N/s x ds to the force.
  const QuarterCar model(VehicleParameters{}, true);
  auto worst = [&](double d_c, const IntegrationSettings& settings, bool& switched) {
    QuarterCar::State x = QuarterCar::State::Zero();
    x(1) = 0.01;  // z_def_dot = 0.01 m/s, decelerated by the damper's force
    x(4) = 1.0;
    QuarterCar::State reference = x;
    auto inputs_at = [d_c](double) { return CornerInputs{0.0, d_c, 1.0}; };
    auto exact_rhs = [&](const QuarterCar::State& s, QuarterCar::State& ds, double tau) { ds = model.derivative(s, inputs_at(tau)); };
    double error = 0.0;
    switched = false;
    for (int k = 0; k < 40; ++k) {
      const bool before = x(1) - x(3) > 0.0;
      advancePlant(model, x, k * kDt, kDt, inputs_at, settings);
      advance(reference, k * kDt, kDt, exact_rhs, kReference);
      switched = switched || (before != (x(1) - x(3) > 0.0));
      error = std::max(error, std::abs(x(4) - reference(4)));
    }
    return error;
  };
  bool switched = false, ignored = false;
  const double smooth = worst(0.0, kLocated, ignored);
  const double located = worst(0.3, kLocated, switched);
  const double unlocated = worst(0.3, kUnlocated1, ignored);
  ASSERT_TRUE(switched) << "the test needs a switch";
  std::printf("free run, worst F_ER error: no jump %.2e N, located %.2e N, unlocated %.2e N\n", smooth, located, unlocated);
  EXPECT_LT(located, 10.0 * smooth);
  EXPECT_GT(unlocated, 1000.0 * located);
}

TEST(SignSwitchIntegration, TheStepIsSizedByTheFastestRate) {
  // A damper lag of 0.2 ms (a plant's tau_scale = 0.01) is beyond RK4's stability at one 1 ms step
  // (h / tau = 5 > 2.78): the automatic steps are cut to step x rate <= kLocatedStepRate (here 17 steps) and
  // the run stays on the reference; one step per sample, forced, diverges. d_c = 0: with a lag this short
  // the controlled force's switches make the deflection stick (Coulomb friction), a case of its own.
  VehicleParameters vehicle;
  vehicle.damper.tau = 2e-4;
  const QuarterCar model(vehicle, true);
  EXPECT_DOUBLE_EQ(model.fastestRate(), 1.0 / vehicle.damper.tau);
  EXPECT_EQ(VehicleParameters{}.damper.tau, 0.02);
  EXPECT_LT(QuarterCar(VehicleParameters{}, true).fastestRate() * kDt, kLocatedStepRate) << "the Soben-car takes one step";
  auto inputs_at = [](double tau) { return CornerInputs{road(tau), 0.0, 1.0}; };
  QuarterCar::State automatic = QuarterCar::State::Zero(), forced = automatic, reference = automatic;
  const IntegrationSettings one_step{Stepper::kRungeKutta4, 1, 1e-12, 1e-10, true};
  // The reference: located steps 4x finer (Dormand-Prince crawls through this stiff lag at tight tolerances).
  const IntegrationSettings fine{Stepper::kRungeKutta4, 68, 1e-12, 1e-10, true};
  double worst = 0.0;
  for (int k = 0; k < 300; ++k) {
    advancePlant(model, automatic, k * kDt, kDt, inputs_at, kLocated);
    advancePlant(model, forced, k * kDt, kDt, inputs_at, one_step);
    advancePlant(model, reference, k * kDt, kDt, inputs_at, fine);
    worst = std::max(worst, std::abs(automatic(4) - reference(4)));
  }
  EXPECT_LT(worst, 1e-4);
  EXPECT_FALSE(std::abs(forced(4)) < 1e3) << "one step per sample at h / tau = 5 should have diverged";
}

TEST(SignSwitchIntegration, ARateThatWouldNeedThousandsOfStepsPerSampleIsRefused) {
  EXPECT_EQ(automaticSubsteps(1e-3, 221.0), 1);
  EXPECT_EQ(automaticSubsteps(1e-3, 5000.0), 17);
  EXPECT_EQ(automaticSubsteps(1e-3, 3e5), 1000);
  for (double rate : {3.1e5, 1e300, std::numeric_limits<double>::infinity(), std::nan("")}) {
    try {
      (void)automaticSubsteps(1e-3, rate);
      ADD_FAILURE() << "rate " << rate << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("check the vehicle's units"), std::string::npos) << e.what();
    }
  }
  VehicleParameters vehicle;
  vehicle.damper.tau = 1e-9;  // a lag typed in the wrong unit
  const QuarterCar model(vehicle, true);
  QuarterCar::State x = QuarterCar::State::Zero();
  auto inputs_at = [](double) { return CornerInputs{}; };
  EXPECT_THROW(advancePlant(model, x, 0.0, kDt, inputs_at, kLocated), std::invalid_argument);
}

TEST(SignSwitchIntegration, TheFullVehicleLocatesEachCornersSwitches) {
  FullVehicleParameters parameters;
  const FullVehicle model(parameters);
  // Different phases per corner: switches at different instants, some within the same step.
  auto inputs_at = [](double tau) {
    FullVehicleInputs in;
    for (std::size_t i = 0; i < kCornerCount; ++i) {
      in.z_r[i] = road(tau + 0.013 * static_cast<double>(i));
      in.d_c[i] = 0.3;
    }
    return in;
  };
  auto exact_rhs = [&](const FullVehicle::State& s, FullVehicle::State& ds, double tau) { ds = model.derivative(s, inputs_at(tau)); };
  // Both start from the reference's state in motion, 0.1 s in.
  FullVehicle::State moving = FullVehicle::State::Zero();
  for (int k = 0; k < 100; ++k) advance(moving, k * kDt, kDt, exact_rhs, kReference);
  auto errors = [&](const IntegrationSettings& settings) {
    FullVehicle::State x = moving, reference = moving;
    double force = 0.0;
    for (int k = 100; k < 1100; ++k) {
      advancePlant(model, x, k * kDt, kDt, inputs_at, settings);
      advance(reference, k * kDt, kDt, exact_rhs, kReference);
      force = std::max(force, (x.tail<4>() - reference.tail<4>()).cwiseAbs().maxCoeff());
    }
    return force;
  };
  const double located = errors(kLocated), four = errors(kUnlocated4);
  std::printf("full vehicle, worst F_ER error: located 1 step %.2e N, unlocated 4 substeps %.2e N\n", located, four);
  // Measured 0.10 N against 0.89 N: the largest error of either is where a corner's deflection rate grazes
  // zero (a step that crosses it twice is not split, time_integration.h), the others are ~1e-2 N.
  EXPECT_LT(located, 0.2 * four);
}

}  // namespace
}  // namespace lpvfe::vehicle
