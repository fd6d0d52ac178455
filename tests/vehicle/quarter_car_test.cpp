// Quarter-car model: matrices against the paper's structure, modes against the analytic roots, the
// nonlinear model against an exact linear solution, and energy passivity.
#include "lpvfe/vehicle/quarter_car.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <unsupported/Eigen/MatrixFunctions>

#include "lpvfe/vehicle/time_integration.h"

namespace lpvfe::vehicle {
namespace {

TEST(LinearQuarterCar, OutputRowTwoIsTheAccelerationRowOfTheDynamics) {
  const QuarterCarMatrices m = linearQuarterCarMatrices(CornerParameters{});
  // y2 = z_s'' must equal row 2 of the dynamics [A B2]: this is what fixes the paper's D2 sign.
  EXPECT_TRUE(m.C.row(1).isApprox(m.A.row(1), 1e-15));
  EXPECT_DOUBLE_EQ(m.D2(1), m.B2(1));
  EXPECT_DOUBLE_EQ(m.D2(0), 0.0);
  // Structural fact of docs/paper-notes.md 2: m_s y2 + k_s y1 = -u_f.
  const CornerParameters c;
  EXPECT_NEAR((c.m_s * m.C.row(1) + c.k_s * m.C.row(0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(c.m_s * m.D2(1), -1.0, 1e-15);
}

TEST(LinearQuarterCar, EigenvaluesAreTheAnalyticBodyAndWheelHopModes) {
  for (const CornerParameters& c : {CornerParameters{}, CornerParameters{300.0, 40.0, 2.0e4, 2.0e5}}) {
    const QuarterCarMatrices m = linearQuarterCarMatrices(c);
    const QuarterCarModes modes = quarterCarModes(c);
    Eigen::EigenSolver<Eigen::Matrix4d> solver(m.A);
    std::vector<double> frequencies;
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(solver.eigenvalues()(i).real(), 0.0, 1e-9 * modes.wheel_hop);  // no damping in A
      if (solver.eigenvalues()(i).imag() > 0) frequencies.push_back(solver.eigenvalues()(i).imag());
    }
    ASSERT_EQ(frequencies.size(), 2u);
    std::sort(frequencies.begin(), frequencies.end());
    EXPECT_NEAR(frequencies[0], modes.body, 1e-9 * modes.body);
    EXPECT_NEAR(frequencies[1], modes.wheel_hop, 1e-9 * modes.wheel_hop);
  }
  // For the Soben-car: body ~ sqrt(k_s k_t / (k_s + k_t) / m_s)-ish, wheel hop ~ 234 rad/s (docs/paper-notes.md 4.6).
  const QuarterCarModes soben = quarterCarModes(CornerParameters{});
  EXPECT_NEAR(soben.wheel_hop, 234.0, 2.0);
}

// With its nonlinear terms off and beta1 = 0 (no sign term) and no saturation, the quarter-car is the
// LTI system s' = M s + N z_r. For z_r = Z sin(w t) the exact solution is the steady state
// Im(X e^{jwt}), X = (jw - M)^-1 N Z, plus exp(M t)(s0 - s_p(0)).
TEST(NonlinearQuarterCar, WithNonlinearTermsOffMatchesTheExactLinearSolution) {
  VehicleParameters vehicle;
  vehicle.damper.beta1 = 0.0;
  vehicle.damper.force_max = 1e9;
  vehicle.spring.k_s3 = 5e6;          // switched off by nonlinear_terms = false
  vehicle.spring.bump_stop_gap = 1e-3;
  vehicle.spring.bump_stop_k = 1e5;
  vehicle.tyre_lift_off = true;
  const QuarterCar model(vehicle, /*nonlinear_terms=*/false);
  const double amplitude = 0.005, w = 2.0 * M_PI * 5.0;

  // Linear matrices of the 5-state model, built independently from the paper's A, B1, B2.
  const QuarterCarMatrices q = linearQuarterCarMatrices(vehicle.corner);
  const DamperParameters& d = vehicle.damper;
  Eigen::Matrix<double, 5, 5> M = Eigen::Matrix<double, 5, 5>::Zero();
  M.topLeftCorner<4, 4>() = q.A;
  M.topRightCorner<4, 1>() = q.B2;  // alpha = 1
  M(4, 0) = d.k_nom / d.tau;
  M(4, 2) = -d.k_nom / d.tau;
  M(4, 1) = d.c_nom / d.tau;
  M(4, 3) = -d.c_nom / d.tau;
  M(4, 4) = -1.0 / d.tau;
  Eigen::Matrix<double, 5, 1> N = Eigen::Matrix<double, 5, 1>::Zero();
  N.head<4>() = q.B1;
  using Complex5 = Eigen::Matrix<std::complex<double>, 5, 1>;
  const Eigen::Matrix<std::complex<double>, 5, 5> jw_minus_M =
      std::complex<double>(0.0, w) * Eigen::Matrix<std::complex<double>, 5, 5>::Identity() - M.cast<std::complex<double>>();
  const Complex5 X = jw_minus_M.partialPivLu().solve(N.cast<std::complex<double>>() * amplitude);
  auto steady = [&](double t) -> QuarterCar::State { return (X * std::exp(std::complex<double>(0.0, w * t))).imag(); };

  QuarterCar::State x = QuarterCar::State::Zero();
  const QuarterCar::State s0 = x;
  auto rhs = [&](const QuarterCar::State& s, QuarterCar::State& ds, double t) {
    ds = model.derivative(s, CornerInputs{amplitude * std::sin(w * t), 0.0, 1.0});
  };
  const IntegrationSettings settings{Stepper::kDormandPrince5, 1, 1e-14, 1e-12};
  const double dt = 1e-3;
  double worst = 0.0, scale = 0.0;
  for (int k = 0; k < 1000; ++k) {
    advance(x, k * dt, dt, rhs, settings);
    const double t = (k + 1) * dt;
    const Eigen::Matrix<double, 5, 5> transition = (M * t).exp();
    const QuarterCar::State exact = steady(t) + transition * (s0 - steady(0.0));
    worst = std::max(worst, (x - exact).norm());
    scale = std::max(scale, exact.norm());
  }
  EXPECT_LT(worst / scale, 1e-6);
  // The default RK4 of advance() (4 substeps per millisecond when no sign switch is located) meets the same bound.
  x = s0;
  worst = 0.0;
  for (int k = 0; k < 1000; ++k) {
    advance(x, k * dt, dt, rhs, IntegrationSettings{});
    const double t = (k + 1) * dt;
    const QuarterCar::State exact = steady(t) + (M * t).exp() * (s0 - steady(0.0));
    worst = std::max(worst, (x - exact).norm());
  }
  EXPECT_LT(worst / scale, 1e-6);
}

TEST(NonlinearQuarterCar, NonlinearTermsChangeTheResponseWhenSwitchedOn) {
  VehicleParameters vehicle;
  vehicle.spring.k_s3 = 5e7;
  const QuarterCar linear(vehicle, false), nonlinear(vehicle, true);
  QuarterCar::State x = QuarterCar::State::Zero();
  x(0) = 0.01;  // 10 mm deflection: k_s3 z^3 = 50 N vs k_s z = 14 N
  EXPECT_GT(std::abs(nonlinear.derivative(x, {}).coeff(1) - linear.derivative(x, {}).coeff(1)), 1.0);
}

TEST(NonlinearQuarterCar, TyreCannotPullTheRoad) {
  VehicleParameters vehicle;
  vehicle.tyre_lift_off = true;
  const QuarterCar model(vehicle, true);
  QuarterCar::State x = QuarterCar::State::Zero();
  x(2) = 0.05;  // wheel 5 cm above equilibrium: k_t * 0.05 = 613 N > static load 24.7 N
  const CornerOutputs out = model.outputs(x, {});
  EXPECT_NEAR(out.tyre_force, -(vehicle.corner.m_s + vehicle.corner.m_us) * 9.81, 1e-12);
}

TEST(NonlinearQuarterCar, PassiveSystemEnergyNeverIncreasesWithoutRoadOrControl) {
  VehicleParameters vehicle;
  const QuarterCar model(vehicle, true);
  QuarterCar::State x;
  x << 0.004, -0.05, -0.001, 0.1, 0.0;  // released from a disturbed state, below saturation (which is not passive)
  for (double alpha : {1.0, 0.5}) {
    QuarterCar::State s = x;
    auto rhs = [&](const QuarterCar::State& state, QuarterCar::State& ds, double) {
      ds = model.derivative(state, CornerInputs{0.0, 0.0, alpha});
    };
    double previous = model.storedEnergy(s, alpha);
    const double initial = previous;
    for (int k = 0; k < 2000; ++k) {
      advance(s, k * 1e-3, 1e-3, rhs, IntegrationSettings{Stepper::kDormandPrince5, 1, 1e-14, 1e-12});
      const double energy = model.storedEnergy(s, alpha);
      ASSERT_LE(energy, previous * (1.0 + 1e-9) + 1e-15) << "step " << k << " alpha " << alpha;
      previous = energy;
    }
    EXPECT_LT(previous, 0.05 * initial);  // and it really dissipates
  }
}

}  // namespace
}  // namespace lpvfe::vehicle
