#pragma once
// Norm bounds of the delivered gains, each certified with its own Lyapunov matrix.
//
// The synthesis (observer_synthesis.h) finds L with ONE P for the decay, H2 and H-inf LMIs together; its
// trace(N) and gamma_inf are what that shared P can certify, and the H-inf level is a price paid in the
// shared P, not a property of the observer (docs/synthesis.md, "The H-inf level"). Once L is fixed the
// error system e' = A_cl(rho) e + B_w dw + (B_nu - L D_nu) nu, e_alpha = E e, with A_cl = A_a - L C_a, is
// known, and each norm is bounded by an analysis LMI of its own, linear in P because L is fixed:
//   H2 (nu -> e_alpha):    He(P A_cl(rho_k)) + E^T E <= 0, P >= 0;   bound^2 = trace(B^T P B), B = B_nu - L D_nu
//   H-inf (dw -> e_alpha): [[He(P A_cl(rho_k)) + E^T E, P B], [*, -h I]] <= 0, P >= 0,
//                          B = B_w - L D_w;   bound = sqrt(h)
// each minimised over P (and h). Non-strict LMIs are sound here: A_cl is Hurwitz by the synthesis's strict
// decay LMI (so P >= the observability Gramian for H2, and the KYP bound holds on the imaginary axis), and for
// rho varying in time V = e^T P e >= 0 integrates to ||e_alpha||_2 <= sqrt(h) ||dw||_2 from e(0) = 0.
// Scope, the design's own (observer_synthesis.h):
//   - kBanded: one P, commuting with T, at rho_eps and rho_max. A_cl is affine in rho there (L is constant),
//     so the vertex LMIs hold on [rho_eps, rho_max] and, by T, on [-rho_max, -rho_eps]: the bounds hold for
//     every frozen rho in the scope and for rho varying arbitrarily fast inside it.
//   - kPaperVertex: the guarantee is claimed at the two vertices only, frozen, so each vertex has its own P
//     and the bound is the larger vertex's (in exact arithmetic the worst frozen norm there).
// Solver status is not proof, and CSDP's point meets the LMIs only to its tolerance (a bounded-real level
// below the true frozen norm passed the lmi layer's relative check). So the bounds reported are not CSDP's
// objective but what its Lyapunov matrices certify in double precision: P_k >= 0 (eigenvalues), and for the
// smallest scaling c >= 1 of P that works (a few values tried), c He(P A_k) + E^T E <= 0 (largest eigenvalue
// <= 0), H2: bound^2 = c trace(B^T P B); H-inf: bound^2 = max_k lambda_max(c^2 B^T P_k R_k^-1 P_k B) with
// R_k = -(c He(P_k A_k) + E^T E) > 0 (Cholesky), the Schur complement of the bounded-real LMI. A bound that
// no scaling certifies is left infinite (not certified).
// Conditioning: the LMIs are written in the synthesis's scaled coordinates (synthesisScaling), and each
// channel is normalised by the largest frozen norm w at the design points (SLICOT), so the level is O(1) for
// CSDP: H2 divides the input by w, H-inf the input and the output each by sqrt(w). This scales the problem
// only; the certificate is the double-precision check above.
// Units: h2 dimensionless (nu is unit white noise), hinf in 1/m (alpha per metre of road error).
#include <limits>
#include <string>

#include "lpvfe/lpv/observer_synthesis.h"
#include "lpvfe/vehicle/parameters.h"

namespace lpvfe::lpv {

// The H-inf bound for a damper force of one sign that varies at a bounded rate (banded designs), certified
// with a parameter-dependent Lyapunov function. The grid-based analysis of Wu, Yang, Packard and Becker
// (1996), as in the grid LPV designs of Sename's LPV book (ch. 5), on the delivered gains:
//   theta = (rho - rho_eps) / (rho_max - rho_eps) in [0, 1],  P(theta) = P0 + theta P1  (P0, P1 full),
//   [[He(P(theta) A_cl(theta)) + s nu P1 + E^T E, P(theta) B], [*, -h I]] <= 0,  P(theta) >= 0,
// at `grid` values of theta and both signs s = +-1 of the rate, nu = rate_bound / (rho_max - rho_eps) (1/s),
// B = B_w - L D_w; minimise h. Along any rho(t) in [rho_eps, rho_max] with |rho'| <= rate_bound, V = e^T P e
// then has V' = e^T (He(P A_cl) + theta' P1) e + 2 e^T P B dw <= -|e_alpha|^2 + h |dw|^2 (the inequality is
// affine in theta', so its two extremes cover every rate between), hence ||e_alpha||_2 <= sqrt(h) ||dw||_2 from
// e(0) = 0. By T (A_cl(-rho) = T A_cl(rho) T, T B = B, E T = -E) the same holds on [-rho_max, -rho_eps]
// with the Lyapunov function T P(|rho|) T.
// Not covered: a change of sign of rho. The two sides' Lyapunov functions differ (P does not commute with
// T), so V may jump at a crossing, and inside the band |rho| < rho_eps alpha is held (its error does not
// decay, so no L2 gain to e_alpha holds there). Requiring P0, P1 to commute with T, which would make V
// continuous across a jump between the band edges +-rho_eps, brings the bound back to the common P's
// (measured: 49.6 x the worst frozen norm at rates 0 and 2100 N/s; docs/synthesis.md). Nor rates above the
// bound.
// Solver status is not proof: the bound reported is what the solver's P0, P1 certify in double precision
// (the Schur complement, as for the common-P bound above, with the smallest scaling c >= 1 of (P0, P1)
// that works) at `check_points` values of theta, 20 times the solver's grid, and both rate signs. Between
// those points it is not proven (the inequality is quadratic in theta there); the worst frozen norm at the
// same points is reported beside it. Scaled coordinates and normalisation as above.
struct RateBoundedHinf {
  double rate_bound = 0.0;                                   // N/s, |rho'| <= rate_bound
  double hinf = std::numeric_limits<double>::infinity();     // 1/m; infinite where not certified
  double worst_frozen_hinf = 0.0;                            // 1/m, the largest frozen norm at the check points
  int grid = 0, check_points = 0;
  lmi::SolveSummary summary;
  bool ok() const { return std::isfinite(hinf); }
  double ratio() const { return worst_frozen_hinf > 0.0 ? hinf / worst_frozen_hinf : std::numeric_limits<double>::quiet_NaN(); }
};

// Throws std::invalid_argument for a design that is not banded or has no gains, a negative or non-finite
// rate bound, grid < 2 or check_points < grid.
RateBoundedHinf certifyRateBoundedHinf(const ObserverDesign& design, double rate_bound, const SolveHook& hook = {},
                                       int grid = 11, int check_points = 221);

// The largest |dF_ER/dt| the damper model allows, N/s: tau F' = sat(static force) - F with both terms
// within the force range, so |F'| <= 2 force_range / tau (vehicle::forceRange: force_max, or the unlimited
// damper's scale). The rate bound `lpvfe analyze` uses unless told one.
double damperForceRateBound(const vehicle::DamperParameters& damper);

// The two analysis solves for a design with gains (throws std::invalid_argument without them). `hook`
// sees each problem before it is solved, named "certify-h2" / "certify-hinf". The solver
// options are the design's (design.settings.solver); their margin is not used: every LMI here is non-strict.
CertifiedBounds certifyBounds(const ObserverDesign& design, const SolveHook& hook = {});

}  // namespace lpvfe::lpv
