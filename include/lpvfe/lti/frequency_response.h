#pragma once
// Frequency response of state-space models and its singular values on a grid.
//
//   continuous:  G(j w)        = C (j w I - A)^-1 B + D,   w in rad/s
//   discrete:    G(e^(j w Ts)) = C (e^(j w Ts) I - A)^-1 B + D,   w in rad/s, physical frequency
//                (the Nyquist frequency is pi/Ts)
//
// Each evaluation factorises (j w I - A) with partial pivoting and solves for B (no explicit inverse), so a
// point costs O(n^3 + n^2 m). sigma_max(G(j w)) on a grid is a lower bound of the H-infinity norm, used
// to plot gains and to cross-check hinfNorm() (norms.h); a grid can miss a sharp resonance, so it is never
// a substitute for it.
//
// Errors: a non-finite w throws std::invalid_argument; so does a w at which j w is (numerically) an
// eigenvalue of A, i.e. a pole on the imaginary axis or unit circle, where G is not defined.
#include <Eigen/Dense>
#include <vector>

#include "lpvfe/lti/state_space.h"

namespace lpvfe::lti {

// G(j omega), p x m complex.
Eigen::MatrixXcd frequencyResponse(const StateSpace& system, double omega);
// G(e^(j omega Ts)), p x m complex.
Eigen::MatrixXcd frequencyResponse(const DiscreteStateSpace& system, double omega);

// n points from w_min to w_max equally spaced in log10 (both ends included, exactly). Requires
// 0 < w_min <= w_max (finite) and n >= 1; n = 1 gives {w_min}, which then must equal w_max.
std::vector<double> logspace(double w_min, double w_max, int n);

// Singular values of G(j omega_k): row k holds the min(p, m) singular values at omegas[k], descending.
Eigen::MatrixXd singularValues(const StateSpace& system, const std::vector<double>& omegas);
Eigen::MatrixXd singularValues(const DiscreteStateSpace& system, const std::vector<double>& omegas);

// sigma_max(G(j omega)) at one frequency; 0 when m or p is 0.
double maxSingularValue(const StateSpace& system, double omega);
double maxSingularValue(const DiscreteStateSpace& system, double omega);

// The largest sigma_max over the grid (a lower bound of ||G||_inf), and optionally the grid frequency that
// attains it. Throws std::invalid_argument for an empty grid.
double peakGainOnGrid(const StateSpace& system, const std::vector<double>& omegas,
                      double* peak_frequency = nullptr);
double peakGainOnGrid(const DiscreteStateSpace& system, const std::vector<double>& omegas,
                      double* peak_frequency = nullptr);

}  // namespace lpvfe::lti
