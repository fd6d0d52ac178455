#pragma once
// Internal: the discretised ER damper force model shared by the identification and the fault mimic,
// templated on the scalar so Ceres' Jets differentiate it (see damper_identification.h for the math):
//   F_0 = u_0^start,  F_k+1 = a F_k + w0 u_k^start + w1 u_k^end,
//   a = e^(-h/tau), w1 = 1 - tau (1 - a)/h, w0 = 1 - a - w1   (exact for u linear over the interval),
//   u_k^start = sat(k z_k + c v_k^start + beta1 d_k^beta2 S_k), u_k^end = sat(k z_k+1 + c v_k^end + ... S_k+1)
// with d_k = d_c[k] at both ends (the duty is held over the interval) and, for the viscous term, either the
// chord slope v_k^start = v_k^end = (z_k+1 - z_k)/h (z_def_dot derived) or the samples v_k, v_k+1 (measured).
// Exception: with the exact sign, the Coulomb term beta1 d^beta2 S(v) is a step, not a ramp, where v changes
// sign inside the interval; FOH would smear it over the interval (a model error of ~beta1 d h / tau at each
// reversal, 0.05-0.1 N rms on a bench log). There the crossing is put at theta h, theta = v_k / (v_k - v_k+1)
// (v linear between samples), and the lag of the two constant pieces is integrated exactly:
//   C (S_k (e^(-(1-theta) h/tau) - a) + S_k+1 (1 - e^(-(1-theta) h/tau)))   in place of the Coulomb FOH terms
// (used when neither end saturates; otherwise the clipped FOH).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

namespace lpvfe::ident::detail {

struct LagModelData {
  const std::vector<double>* t = nullptr;
  const std::vector<double>* z = nullptr;
  const std::vector<double>* v = nullptr;     // sampled z_def_dot (measured or filtered)
  const std::vector<double>* duty = nullptr;
  std::vector<double> sign;                   // S(v_k), precomputed
  bool chord_viscous = true;                  // viscous term from the chord slope of z
  bool exact_sign = true;                     // S = sign (not tanh): locate zero crossings inside intervals
  // crossing[k] in [0, 1]: where in interval k the sign flips (theta); empty: from v by interpolation.
  std::vector<double> crossing;
  double force_max = std::numeric_limits<double>::infinity();
  // restart[k] finite: F_k is the measured force restart[k], not the recursion's value (samples where the
  // rate's sign is uncertain, damper_identification.h). Empty, or NaN at k: no restart at k.
  std::vector<double> restart;
};

// Calls sink(k, F_k) for k = 0 .. N-1, with the force limit `limit` (N, +infinity: none) in place of
// data.force_max: the limit is a parameter too (force-limit identification, damper_identification.h), and
// F depends on it through the clip of the static force (derivative: the lagged indicator of the clipped
// samples, which Ceres' Jets carry through the recursion).
template <typename T, typename Sink>
void runLagModelWithLimit(const LagModelData& data, const T& k_nom, const T& c_nom, const T& beta1,
                          const T& beta2, const T& tau, const T& limit, Sink&& sink) {
  using std::abs;
  using std::exp;
  using std::expm1;
  using std::pow;
  const std::vector<double>& t = *data.t;
  const std::vector<double>& z = *data.z;
  const std::vector<double>& v = *data.v;
  const std::vector<double>& d = *data.duty;
  const std::size_t n = t.size();
  const auto clip = [&](const T& u) {
    if (u > limit) return T(limit);
    if (u < -limit) return T(-limit);
    return u;
  };
  // beta1 d^beta2; d_c = 0 gives no controlled force (and no d^beta2 at 0, whose beta2-derivative is log 0).
  const auto controlled = [&](double duty) { return duty > 0.0 ? T(beta1 * pow(duty, beta2)) : T(0.0); };
  const auto viscousRate = [&](std::size_t i, bool end) {
    if (!data.chord_viscous) return v[end ? i + 1 : i];
    return (z[i + 1] - z[i]) / (t[i + 1] - t[i]);
  };
  if (n == 0) return;
  T force = clip(k_nom * z[0] + c_nom * (n > 1 ? viscousRate(0, false) : v[0]) + controlled(d[0]) * data.sign[0]);
  const auto restarted = [&](std::size_t k) { return !data.restart.empty() && std::isfinite(data.restart[k]); };
  if (restarted(0)) force = T(data.restart[0]);
  sink(std::size_t{0}, force);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double h = t[i + 1] - t[i];
    const T x = h / tau;
    const T a = exp(-x);
    const T one_minus_a = -expm1(-x);
    const T w1 = T(1.0) - one_minus_a / x;
    const T w0 = one_minus_a - w1;
    const T passive_start = k_nom * z[i] + c_nom * viscousRate(i, false);
    const T passive_end = k_nom * z[i + 1] + c_nom * viscousRate(i, true);
    const T control = controlled(d[i]);  // the duty is held over the interval
    const double s0 = data.sign[i], s1 = data.sign[i + 1];
    const T u_start = passive_start + control * s0;
    const T u_end = passive_end + control * s1;
    if (data.exact_sign && s0 * s1 < 0.0 && abs(u_start) <= limit && abs(u_end) <= limit) {
      // The sign flips inside the interval: at theta h, where the linear interpolation of z_def_dot crosses
      // zero. The Coulomb part is piecewise constant, and its lag is integrated exactly on both pieces.
      const double theta = data.crossing.empty() || data.crossing[i] < 0.0
                               ? std::clamp(v[i] / (v[i] - v[i + 1]), 0.0, 1.0)
                               : data.crossing[i];
      const T after = -expm1(-(1.0 - theta) * x);  // 1 - e^(-(1 - theta) h / tau)
      force = a * force + w0 * passive_start + w1 * passive_end +
              control * (s0 * (one_minus_a - after) + s1 * after);
    } else {
      force = a * force + w0 * clip(u_start) + w1 * clip(u_end);
    }
    if (restarted(i + 1)) force = T(data.restart[i + 1]);
    sink(i + 1, force);
  }
}

// The same with the limit data.force_max.
template <typename T, typename Sink>
void runLagModel(const LagModelData& data, const T& k_nom, const T& c_nom, const T& beta1, const T& beta2,
                 const T& tau, Sink&& sink) {
  runLagModelWithLimit(data, k_nom, c_nom, beta1, beta2, tau, T(data.force_max), std::forward<Sink>(sink));
}

}  // namespace lpvfe::ident::detail
