// The full vehicle's wrench allocation (wrench_allocation.h): a feasible wrench is reproduced (checked by
// summing the forces and moments by hand), every corner stays in its range, and an infeasible request gives
// the constrained optimum (checked by its optimality conditions, not by the solver's own numbers).
#include "lpvfe/control/wrench_allocation.h"

#include <gtest/gtest.h>

#include <random>

#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/vehicle/full_vehicle.h"

namespace lpvfe::control {
namespace {

AllocationGeometry sobenGeometry() {
  const vehicle::FullVehicle car(io::loadFullVehicle(std::string(LPVFE_SOURCE_DIR) + "/vehicles/soben-car-full.toml"));
  AllocationGeometry g;
  for (int i = 0; i < kAllocationCorners; ++i) {
    g.x[static_cast<std::size_t>(i)] = car.cornerX(i);
    g.y[static_cast<std::size_t>(i)] = car.cornerY(i);
  }
  return g;
}

// Heave, pitch moment and roll moment of corner forces, summed by hand (full_vehicle.h's conventions).
Eigen::Vector3d wrenchByHand(const AllocationGeometry& g, const CornerArray& f) {
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < f.size(); ++i) {
    w(0) += f[i];
    w(1) += g.x[i] * f[i];
    w(2) += -g.y[i] * f[i];
  }
  return w;
}

TEST(WrenchAllocation, AFeasibleWrenchIsReproducedWithinEveryCornersRange) {
  const AllocationGeometry g = sobenGeometry();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    CornerArray lo{}, hi{}, made{}, preferred{};
    for (std::size_t i = 0; i < 4; ++i) {
      lo[i] = -20.0 * u(rng);
      hi[i] = 20.0 * u(rng);
      made[i] = lo[i] + (hi[i] - lo[i]) * u(rng);  // inside the range: the wrench it makes is feasible
      preferred[i] = 30.0 * (u(rng) - 0.5);
    }
    const Eigen::Vector3d wrench = wrenchByHand(g, made);
    // With a negligible pull towards the request the wrench is reproduced exactly.
    AllocationOptions exact;
    exact.epsilon = 1e-9;
    const AllocationResult a = allocateWrench(wrench, preferred, lo, hi, g, exact);
    const Eigen::Vector3d achieved = wrenchByHand(g, a.force);
    EXPECT_NEAR(achieved(0), wrench(0), 1e-5) << trial;  // N
    EXPECT_NEAR(achieved(1), wrench(1), 1e-5) << trial;  // N m
    EXPECT_NEAR(achieved(2), wrench(2), 1e-5) << trial;
    // With the default epsilon the weighted wrench error is bounded by what `made` itself would cost:
    // e^T W e <= J(optimum) <= J(made) = epsilon |made - preferred|^2.
    const AllocationOptions defaults;
    const AllocationResult d = allocateWrench(wrench, preferred, lo, hi, g, defaults);
    const Eigen::Vector3d e = wrenchByHand(g, d.force) - wrench;
    double distance2 = 0.0;
    for (std::size_t i = 0; i < 4; ++i) distance2 += (made[i] - preferred[i]) * (made[i] - preferred[i]);
    EXPECT_LE(e(0) * e(0), defaults.epsilon * distance2 + 1e-12) << trial;
    for (const AllocationResult* r : {&a, &d}) {
      for (std::size_t i = 0; i < 4; ++i) {
        EXPECT_GE(r->force[i], lo[i]) << trial;
        EXPECT_LE(r->force[i], hi[i]) << trial;
      }
    }
  }
}

// A weak front-left corner (narrow range): the healthy corners take up its share of a heave request.
TEST(WrenchAllocation, AWeakCornersShareGoesToTheHealthyOnes) {
  const AllocationGeometry g = sobenGeometry();
  const CornerArray preferred = {10.0, 10.0, 10.0, 10.0};  // 40 N of heave, no moment, shared evenly
  const CornerArray lo = {0.0, 0.0, 0.0, 0.0}, hi = {5.0, 20.0, 20.0, 20.0};
  const AllocationResult a = allocateWrench(wrenchByHand(g, preferred), preferred, lo, hi, g);
  EXPECT_NEAR(a.force[0], 5.0, 1e-9);  // at its limit
  const Eigen::Vector3d achieved = wrenchByHand(g, a.force);
  EXPECT_NEAR(achieved(0), 40.0, 1e-2);
  EXPECT_NEAR(achieved(1), 0.0, 1e-2);
  EXPECT_NEAR(achieved(2), 0.0, 1e-2);
}

// Infeasible: the optimum of the weighted problem satisfies its optimality conditions, computed here from
// the objective's gradient by finite differences (independent of the solver's algebra).
TEST(WrenchAllocation, AnInfeasibleRequestGivesTheConstrainedOptimum) {
  const AllocationGeometry g = sobenGeometry();
  const CornerArray preferred = {30.0, -30.0, 30.0, 30.0};
  const CornerArray lo = {-5.0, -5.0, -5.0, -5.0}, hi = {5.0, 5.0, 5.0, 5.0};
  const Eigen::Vector3d wrench = wrenchByHand(g, preferred);
  const AllocationOptions options;
  const AllocationResult a = allocateWrench(wrench, preferred, lo, hi, g, options);
  double pitch_arm = 0.0, roll_arm = 0.0;
  for (std::size_t i = 0; i < 4; ++i) {
    pitch_arm += std::abs(g.x[i]) / 4.0;
    roll_arm += std::abs(g.y[i]) / 4.0;
  }
  const auto objective = [&](const CornerArray& f) {
    const Eigen::Vector3d e = wrenchByHand(g, f) - wrench;
    double j = e(0) * e(0) + e(1) * e(1) / (pitch_arm * pitch_arm) + e(2) * e(2) / (roll_arm * roll_arm);
    for (std::size_t i = 0; i < 4; ++i) j += options.epsilon * (f[i] - preferred[i]) * (f[i] - preferred[i]);
    return j;
  };
  for (std::size_t i = 0; i < 4; ++i) {
    ASSERT_GE(a.force[i], lo[i]);
    ASSERT_LE(a.force[i], hi[i]);
    CornerArray up = a.force, down = a.force;
    up[i] += 1e-4;
    down[i] -= 1e-4;
    const double gradient = (objective(up) - objective(down)) / 2e-4;
    if (a.force[i] > lo[i] + 1e-9 && a.force[i] < hi[i] - 1e-9) {
      EXPECT_NEAR(gradient, 0.0, 1e-4) << i;
    }
    if (a.force[i] <= lo[i] + 1e-9) {
      EXPECT_GE(gradient, -1e-4) << i;  // would only get worse going lower
    }
    if (a.force[i] >= hi[i] - 1e-9) {
      EXPECT_LE(gradient, 1e-4) << i;
    }
  }
}

TEST(WrenchAllocation, DeliverableRangeIsAlphaHatTimesTheDutyRangeOnTheBody) {
  const ForceRange r = deliverableRange(4.0, 20.0, 0.5);  // damper forces at soft and hard duty, N
  EXPECT_DOUBLE_EQ(r.lo, -10.0);
  EXPECT_DOUBLE_EQ(r.hi, -2.0);
  const ForceRange s = deliverableRange(-4.0, -20.0, 1.0);
  EXPECT_DOUBLE_EQ(s.lo, 4.0);
  EXPECT_DOUBLE_EQ(s.hi, 20.0);
  const CornerArray bad_lo = {1.0, 0.0, 0.0, 0.0}, bad_hi = {0.0, 1.0, 1.0, 1.0};
  EXPECT_THROW(allocateWrench(Eigen::Vector3d::Zero(), {}, bad_lo, bad_hi, sobenGeometry()), std::invalid_argument);
}

}  // namespace
}  // namespace lpvfe::control
