#pragma once
// System norms and Lyapunov equations of continuous-time LTI models, computed with SLICOT.
//
// H-infinity norm  ||G||_inf = sup_w sigma_max(C (j w I - A)^-1 B + D): the worst-case L2 (energy) gain
//   from u to y, the quantity bounded by gamma_inf in the observer synthesis (docs/paper-notes.md 3). SLICOT AB13DD
//   (Bruinsma-Steinbuch: Hamiltonian eigenvalues locate the frequencies where sigma_max crosses a level,
//   then the level is raised to the best of them; quadratic convergence). The result is a verified lower
//   bound attained at `peak_frequency`, within `tolerance` (relative) of the supremum.
// H2 norm  ||G||_2^2 = (1/2pi) int ||G(j w)||_F^2 dw = trace(C Wc C^T) = trace(B^T Wo B), with the
//   Gramians A Wc + Wc A^T + B B^T = 0 and A^T Wo + Wo A + C^T C = 0: the RMS output for unit white noise
//   inputs (gamma_H2 of the synthesis is its square). SLICOT AB13BD. Finite only if D = 0.
// Lyapunov  A X + X A^T + Q = 0, SLICOT SB03MD (Bartels-Stewart on the real Schur form of A).
//
// Stability. Both norms are defined here for asymptotically stable systems only (spectral abscissa < 0);
// an unstable one has no H2 or H-infinity norm (its impulse response grows), and AB13DD would silently
// return the L-infinity norm instead, which is finite for unstable systems without imaginary-axis poles.
// So both functions THROW std::invalid_argument for an unstable or marginally stable A, naming the spectral
// abscissa; a caller that scans parameters and wants "infinite" should test isStable() first.
//
// Units: the norms carry the units of y per unit of u; frequencies in rad/s.
#include <Eigen/Dense>

#include "lpvfe/lti/state_space.h"

namespace lpvfe::lti {

struct HinfResult {
  double norm = 0.0;            // ||G||_inf
  double peak_frequency = 0.0;  // rad/s where sigma_max(G(j w)) = norm; +infinity if attained at w -> inf
                                // (then the norm is sigma_max(D))
};

// H-infinity norm via AB13DD (DICO='C', JOBE='I', EQUIL='S' to balance badly scaled models such as the
// quarter car's, JOBD='Z' when D == 0 else 'D'). tolerance in [0, 1) is AB13DD's TOL, the relative
// accuracy of the norm. Throws std::invalid_argument for an unstable system or a bad tolerance, and
// std::runtime_error naming AB13DD's INFO code if SLICOT fails. m = 0 or p = 0 gives 0.
HinfResult hinfNorm(const StateSpace& system, double tolerance = 1e-10);

// H2 norm via AB13BD (DICO='C', JOBN='H'). +infinity if D != 0 (the impulse response has a Dirac part).
// Throws std::invalid_argument for an unstable system, std::runtime_error naming AB13BD's INFO code if
// SLICOT fails.
double h2Norm(const StateSpace& system);

// H2 norm as sqrt(trace(C Wc C^T)) from the controllability Gramian (solveLyapunov); an independent route
// to the same number, for cross-checks. Same conventions as h2Norm().
double h2NormFromGramian(const StateSpace& system);

// X with A X + X A^T + Q = 0 (SB03MD, DICO='C', TRANA='T'). A square n x n, Q symmetric n x n (asymmetry
// beyond round-off throws std::invalid_argument; the symmetric part is used). A need not be stable, but
// lambda_i(A) + lambda_j(A) != 0 for all i, j (else the solution is not unique): if SLICOT reports A and
// -A^T have (nearly) common eigenvalues, throws std::runtime_error. The result is symmetrised.
Eigen::MatrixXd solveLyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q);

// Wc with A Wc + Wc A^T + B B^T = 0 (stable A required, else std::invalid_argument).
Eigen::MatrixXd controllabilityGramian(const StateSpace& system);
// Wo with A^T Wo + Wo A + C^T C = 0 (stable A required, else std::invalid_argument).
Eigen::MatrixXd observabilityGramian(const StateSpace& system);

}  // namespace lpvfe::lti
