#pragma once
// Time integration of the plant models with Boost.Odeint, one output sample at a time.
//
// Default for the ER plants (advancePlant): classical fixed-step RK4 with every sign switch of an ER damper
// located inside the step (advanceAcrossSignSwitches below), the steps sized by the model's fastest rate:
// one per 1 ms sample for the Soben-car (h * w_wheel_hop ~ 0.22, RK4's amplitude error ~1e-6 and phase
// error ~5e-6 rad per step). Other models (the Bouc-Wen plants) take four unlocated substeps. Why: the damper's
// sign(z_def_dot) makes the force rate jump by 2 beta1 d_c^beta2 / tau at every zero crossing of the
// deflection rate (ten per second on a 5 Hz road). A fixed step that crosses it integrates the wrong
// branch for part of the step, a first-order error in the force state (this is why the plants used to take
// four RK4 substeps per sample); an error-controlled stepper shrinks its step to nothing there and
// thrashes. Located, each part of the step integrates one smooth branch at RK4's full order, so one step
// per sample is more accurate than four unlocated ones, at a quarter of the cost
// (tests/vehicle/sign_switch_integration_test.cpp measures both against a fine reference).
// The Dormand-Prince 5(4) dense-output stepper with tight tolerances is offered for smooth problems and as
// an accuracy reference in the tests.
#include <Eigen/Dense>
#include <boost/numeric/odeint.hpp>
#include <boost/numeric/odeint/external/eigen/eigen.hpp>  // norm_inf for Eigen states

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include <boost/math/tools/toms748_solve.hpp>

namespace lpvfe::vehicle {

enum class Stepper { kRungeKutta4, kDormandPrince5 };

struct IntegrationSettings {
  Stepper stepper = Stepper::kRungeKutta4;
  // RK4 steps per output sample. 0 (automatic): where the sign switches are located (advancePlant), the
  // fewest steps with step x the model's fastest rate <= kLocatedStepRate (one per 1 ms sample for the
  // Soben-car); elsewhere 4 (unlocated switches lose RK4's order; the Bouc-Wen plants' hysteresis state is
  // stiff at 1 ms).
  int substeps = 0;
  double absolute_tolerance = 1e-12;  // Dormand-Prince only
  double relative_tolerance = 1e-10;  // Dormand-Prince only
  bool locate_sign_switches = true;   // RK4 on a model with sign switches (advancePlant): split steps at them
};

// RK4 steps per sample of advance() when IntegrationSettings::substeps is 0.
inline constexpr int kUnlocatedSubsteps = 4;
// The largest step x fastest rate advancePlant's automatic steps take: RK4's error per step on a mode of
// that rate is ~(0.3)^5 / 120 = 2e-5 of it, and its stability limit (2.78 on the real axis) is far off.
inline constexpr double kLocatedStepRate = 0.3;

// The most automatic steps per sample: a model that needs more (a damper lag under 3.3 us at dt = 1 ms)
// is a unit slip far more often than a plant, and would take minutes per simulated second.
inline constexpr int kMaxAutomaticSubsteps = 1000;

// The fewest RK4 steps per sample of dt with step x fastest_rate <= kLocatedStepRate. Throws
// std::invalid_argument (naming the rate) above kMaxAutomaticSubsteps, or for a rate that is not finite.
inline int automaticSubsteps(double dt, double fastest_rate) {
  const double steps = std::ceil(dt * fastest_rate / kLocatedStepRate);
  if (!(steps <= kMaxAutomaticSubsteps)) {
    std::ostringstream message;
    message << "the plant's fastest rate, " << fastest_rate
            << " 1/s (1/tau of a damper, or a wheel on its springs: sqrt((k_t + k_s + bump_stop_k) / m_us)), would need"
               " more than " << kMaxAutomaticSubsteps << " RK4 steps per sample of dt = " << dt
            << " s; check the vehicle's units (tau in s, masses in kg, stiffnesses in N/m) and the plant damper's tau_scale";
    throw std::invalid_argument(message.str());
  }
  return std::max(1, static_cast<int>(steps));
}

// Advances x from t to t + dt. rhs(x, dxdt, time) evaluates the model with its time-varying inputs.
// GCC 12 reports a false -Wmaybe-uninitialized (and, for 18 states, -Wuninitialized) inside odeint's
// dopri5 stepper state with Eigen vectors.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
template <class State, class Rhs>
void advance(State& x, double t, double dt, Rhs&& rhs, const IntegrationSettings& settings) {
  namespace odeint = boost::numeric::odeint;
  if (settings.stepper == Stepper::kRungeKutta4) {
    odeint::runge_kutta4<State, double, State, double, odeint::vector_space_algebra> stepper;
    const int substeps = settings.substeps > 0 ? settings.substeps : kUnlocatedSubsteps;
    const double h = dt / substeps;
    for (int k = 0; k < substeps; ++k) stepper.do_step(rhs, x, t + k * h, h);
  } else {
    using Base = odeint::runge_kutta_dopri5<State, double, State, double, odeint::vector_space_algebra>;
    auto stepper = odeint::make_controlled(settings.absolute_tolerance, settings.relative_tolerance, Base());
    odeint::integrate_adaptive(stepper, rhs, x, t, t + dt, dt);
  }
}

// Signs of the dampers' deflection rates (+1, -1, or 0 at rest), one per damper, held over a step.
template <std::size_t K>
using HeldSigns = std::array<double, K>;

namespace detail {

// The signs of `values`; where a value is exactly 0 (on the surface itself, as at rest) the sign of its
// rate, i.e. the branch about to be entered (0 only when the rate is 0 too). rates() is called only then.
template <std::size_t K, class Rates>
HeldSigns<K> signsOf(const std::array<double, K>& values, Rates&& rates) {
  HeldSigns<K> signs{};
  bool on_surface = false;
  for (std::size_t i = 0; i < K; ++i) on_surface = on_surface || values[i] == 0.0;
  const std::array<double, K> at = on_surface ? rates() : std::array<double, K>{};
  for (std::size_t i = 0; i < K; ++i) {
    const double v = values[i] != 0.0 ? values[i] : at[i];
    signs[i] = static_cast<double>((v > 0.0) - (v < 0.0));
  }
  return signs;
}

// True when a rate that ends a trial step at g1 is no longer on the branch `held`: on the other side of
// zero, or off zero after resting on it (held 0, as at rest before the road moves the car).
inline bool leavesBranch(double held, double g1) { return held * g1 < 0.0 || (held == 0.0 && g1 != 0.0); }

// The instant in (0, h) where the cubic Hermite interpolant of g through (0, g0, r0) and (h, g1, r1)
// crosses zero (g0 and g1 of opposite signs, so it does). Its error is O(h^4) in the instant, far below
// the step's own error.
inline double hermiteZero(double g0, double r0, double g1, double r1, double h) {
  // Rates overflowed to infinity would make the cubic NaN: fall back to the chord, which brackets.
  if (!(std::isfinite(r0) && std::isfinite(r1))) r0 = r1 = (g1 - g0) / h;
  auto p = [&](double s) {
    const double s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * g0 + (s3 - 2 * s2 + s) * h * r0 + (-2 * s3 + 3 * s2) * g1 + (s3 - s2) * h * r1;
  };
  std::uintmax_t iterations = 60;
  const auto bracket = boost::math::tools::toms748_solve(p, 0.0, 1.0, g0, g1, boost::math::tools::eps_tolerance<double>(52),
                                                         iterations);
  return h * 0.5 * (bracket.first + bracket.second);
}

}  // namespace detail

// Advances x from t to t + dt with classical RK4 (settings.substeps steps, 1 if 0), splitting a step where a
// damper's deflection rate changes sign. The model is given as
//   rhs(x, dxdt, time, signs)  the derivative with sign(z_def_dot_i) replaced by signs[i] (held), and
//   surface(x)                 the deflection rates z_def_dot_i, one per damper (a constant 1 for a damper
//                              whose sign is smooth: never located). It must be linear in the state (rates
//                              of positions are) and must not read the states whose rate the signs change,
//                              so that its rate along the flow is surface(dxdt), whatever the signs.
// Each step is first tried with the signs held; if a deflection rate ends it with the opposite sign, the
// trial followed the old branch smoothly past the switch, so the zero of its cubic Hermite interpolant is
// the switch instant (to O(h^4)). The step is taken to that instant on the old branch and continued on the
// new one; the earliest switch first, several in one step (full vehicle) one after another. A switch
// that a step crosses twice (a rate that grazes zero within 1 ms) is not seen, as with unlocated steps.
template <class State, std::size_t K, class SignedRhs, class Surface>
void advanceAcrossSignSwitches(State& x, double t, double dt, SignedRhs&& rhs, Surface&& surface,
                               const IntegrationSettings& settings) {
  namespace odeint = boost::numeric::odeint;
  odeint::runge_kutta4<State, double, State, double, odeint::vector_space_algebra> stepper;
  const int substeps = settings.substeps > 0 ? settings.substeps : 1;
  const double h = dt / substeps;
  // A remainder this short is finished on the current branch: nothing is left to resolve in it.
  const double negligible = 1e-9 * h;
  constexpr int kMaxSplits = 2 * static_cast<int>(K) + 2;
  State rate, trial;
  for (int k = 0; k < substeps; ++k) {
    double now = t + k * h;
    double span = h;  // what is left of this step (exactly h until a split)
    HeldSigns<K> signs = detail::signsOf<K>(surface(x), [&] {
      rhs(x, rate, now, HeldSigns<K>{});  // the surface's rates do not depend on the signs
      return surface(rate);
    });
    for (int split = 0;; ++split) {
      auto branch = [&](const State& s, State& ds, double tau) { rhs(s, ds, tau, signs); };
      stepper.do_step(branch, x, now, trial, span);
      const std::array<double, K> g1 = surface(trial);
      bool left = false;
      for (std::size_t i = 0; i < K; ++i) left = left || detail::leavesBranch(signs[i], g1[i]);
      // A diverged trial (a plant driven beyond its stability, as the closed loops check for) is returned
      // as it is: there is no switch to locate in it.
      if (!left || split == kMaxSplits || span < negligible || !trial.allFinite()) {
        x = trial;
        break;
      }
      rhs(x, rate, now, signs);
      const std::array<double, K> g0 = surface(x), r0 = surface(rate);
      State end_rate;
      rhs(trial, end_rate, now + span, signs);
      const std::array<double, K> r1 = surface(end_rate);
      double first = span;
      std::size_t which = 0;
      for (std::size_t i = 0; i < K; ++i) {
        if (!detail::leavesBranch(signs[i], g1[i])) continue;
        // A rate resting on zero (held sign 0), or already at or past zero here (two corners switching
        // within one split), leaves at this instant.
        const double at = signs[i] * g0[i] <= 0.0 ? 0.0 : detail::hermiteZero(g0[i], r0[i], g1[i], r1[i], span);
        if (at < first) first = at, which = i;
      }
      if (first > 0.0) stepper.do_step(branch, x, now, first);
      now += first;
      span -= first;
      signs[which] = g1[which] > 0.0 ? 1.0 : -1.0;
    }
  }
}

// Advances a plant model from t to t + dt; inputs_at(time) gives its inputs (Model::Inputs) at any instant of
// the step. A model with ER dampers (Model::kSignSwitchCount, deflectionRates(x) and the derivative with
// held signs) is stepped across its sign switches; any other model, or Dormand-Prince, by advance().
template <class Model, class InputsAt>
void advancePlant(const Model& model, typename Model::State& x, double t, double dt, InputsAt&& inputs_at,
                  const IntegrationSettings& settings) {
  using State = typename Model::State;
  if constexpr (requires { Model::kSignSwitchCount; }) {
    if (settings.stepper == Stepper::kRungeKutta4 && settings.locate_sign_switches) {
      constexpr std::size_t kSwitches = Model::kSignSwitchCount;
      auto rhs = [&](const State& s, State& ds, double tau, const HeldSigns<kSwitches>& signs) {
        ds = model.derivative(s, inputs_at(tau), signs);
      };
      auto surface = [&](const State& s) { return model.deflectionRates(s); };
      IntegrationSettings sized = settings;
      if (sized.substeps <= 0) sized.substeps = automaticSubsteps(dt, model.fastestRate());
      advanceAcrossSignSwitches<State, kSwitches>(x, t, dt, rhs, surface, sized);
      return;
    }
  }
  auto rhs = [&](const State& s, State& ds, double tau) { ds = model.derivative(s, inputs_at(tau)); };
  advance(x, t, dt, rhs, settings);
}
#pragma GCC diagnostic pop

}  // namespace lpvfe::vehicle
