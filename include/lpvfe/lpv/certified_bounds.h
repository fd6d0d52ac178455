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
#include <string>

#include "lpvfe/lpv/observer_synthesis.h"

namespace lpvfe::lpv {

// The two analysis solves for a design with gains (throws std::invalid_argument without them). `hook`
// sees each problem before it is solved, named "certify-h2" / "certify-hinf". The solver
// options are the design's (design.settings.solver); their margin is not used: every LMI here is non-strict.
CertifiedBounds certifyBounds(const ObserverDesign& design, const SolveHook& hook = {});

}  // namespace lpvfe::lpv
