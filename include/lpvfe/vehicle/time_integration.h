#pragma once
// Time integration of the plant models with Boost.Odeint, one output sample at a time.
//
// Default: classical fixed-step RK4 with `substeps` steps per output sample (dt = 1 ms, 4 substeps:
// h = 0.25 ms, so h * w_wheel_hop ~ 0.06 for the Soben-car and RK4's phase and amplitude error per
// period is ~1e-7). Why not an adaptive stepper by default: the damper's sign(z_def_dot) is
// discontinuous at every zero crossing of the deflection rate (ten per second on a 5 Hz road), where
// an error-controlled stepper shrinks its step to nothing and thrashes; a fixed step crosses it at a cost
// of O(h) local error in the force state only. The Dormand-Prince 5(4) dense-output stepper with tight
// tolerances is offered for smooth problems and as an accuracy reference in the tests.
#include <Eigen/Dense>
#include <boost/numeric/odeint.hpp>
#include <boost/numeric/odeint/external/eigen/eigen.hpp>  // norm_inf for Eigen states

#include <utility>

namespace lpvfe::vehicle {

enum class Stepper { kRungeKutta4, kDormandPrince5 };

struct IntegrationSettings {
  Stepper stepper = Stepper::kRungeKutta4;
  int substeps = 4;               // RK4 steps per output sample
  double absolute_tolerance = 1e-12;  // Dormand-Prince only
  double relative_tolerance = 1e-10;  // Dormand-Prince only
};

// Advances x from t to t + dt. rhs(x, dxdt, time) evaluates the model with its time-varying inputs.
// GCC 12 reports a false -Wmaybe-uninitialized inside odeint's dopri5 stepper state with Eigen vectors.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
template <class State, class Rhs>
void advance(State& x, double t, double dt, Rhs&& rhs, const IntegrationSettings& settings) {
  namespace odeint = boost::numeric::odeint;
  if (settings.stepper == Stepper::kRungeKutta4) {
    odeint::runge_kutta4<State, double, State, double, odeint::vector_space_algebra> stepper;
    const double h = dt / settings.substeps;
    for (int k = 0; k < settings.substeps; ++k) stepper.do_step(rhs, x, t + k * h, h);
  } else {
    using Base = odeint::runge_kutta_dopri5<State, double, State, double, odeint::vector_space_algebra>;
    auto stepper = odeint::make_controlled(settings.absolute_tolerance, settings.relative_tolerance, Base());
    odeint::integrate_adaptive(stepper, rhs, x, t, t + dt, dt);
  }
}
#pragma GCC diagnostic pop

}  // namespace lpvfe::vehicle
