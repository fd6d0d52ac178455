#pragma once
// Verification of an observer design independent of its LMI certificate (docs/paper-notes.md 4.2: solver status is not
// proof). On a dense grid of frozen rho over [-rho_max, rho_max] it computes, from the gains alone:
//   - the spectral abscissa of A_a(rho) - L(rho) C_a(rho) (Eigen), and whether it is <= -beta; whether every
//     eigenvalue lies in the design's pole disk and damping sector;
//   - the frozen H2 norm nu -> e_alpha (SLICOT AB13BD) against sqrt(trace N);
//   - the frozen H-inf norm dw -> e_alpha (SLICOT AB13DD) against gamma_inf;
// and flags every rho inside the design's claimed scope where one fails. Two special cases are reported,
// not hidden behind a number:
//   - frozen band (banded design, |rho| < rho_eps): the alpha row of L is zero, alpha's error is held and not
//     driven by nu or dw (both norms are 0); the decay check applies to the other modes;
//   - unobservable alpha (rho = 0 without freezing): the alpha column of A_a and C_a vanishes, so
//     A_a - L C_a has an eigenvalue at 0 whatever L is, and the norms are infinite.
#include <string>
#include <vector>

#include "lpvfe/lpv/observer_synthesis.h"

namespace lpvfe::lpv {

// Frozen rho values of the independent verification by default: the design default (io/design_choices.h),
// used by `lpvfe design`, `analyze`, `reproduce` and the default design alike.
inline constexpr int kDefaultVerificationPoints = io::kDesignDefaults.verification_points;

struct FrozenRhoCheck {
  double rho = 0.0;                  // N
  bool in_scope = false;             // inside the range the design claims its guarantee for
  bool alpha_frozen = false;         // the run-time observer holds alpha here
  bool alpha_unobservable = false;   // rho = 0 and alpha not frozen: an eigenvalue at exactly 0
  double spectral_abscissa = 0.0;    // 1/s, of the non-held modes
  double h2 = 0.0;                   // ||T_{e_alpha nu}||_2 (+inf if not stable)
  double hinf = 0.0;                 // ||T_{e_alpha dw}||_inf, 1/m (+inf if not stable)
  bool decay_ok = false, h2_ok = false, hinf_ok = false;
  // Every (non-held) eigenvalue in the design's pole disk and damping sector (SynthesisSettings), within the
  // eigenvalues' accuracy; true when the design sets no region.
  bool region_ok = true;
  bool ok() const { return decay_ok && h2_ok && hinf_ok && region_ok; }
};

struct VerificationReport {
  std::vector<FrozenRhoCheck> points;  // sorted by rho
  int failures_in_scope = 0;           // points in scope where a check fails
  int failures_out_of_scope = 0;       // informational: where the design claims nothing
  double worst_abscissa_in_scope = 0.0;
  double worst_h2_in_scope = 0.0;
  double worst_hinf_in_scope = 0.0;
  bool guaranteeHolds() const { return failures_in_scope == 0; }
};

// Whether `rho` lies where the design claims its guarantee: banded: rho_eps <= |rho| <= rho_max for the
// norms, and every rho for the decay of the non-held modes; paper vertex: the two vertices only.
bool inGuaranteeScope(const ObserverDesign& design, double rho);

// A grid of `points` rho values over [-rho_max, rho_max] that always contains 0, +-rho_eps and +-rho_max.
std::vector<double> verificationGrid(const ObserverDesign& design, int points);

// `threads`: the points are checked on that many threads (each point is independent, and the report is
// the same for any count); a campaign whose workers would wait for the design lends them to it.
VerificationReport verifyDesign(const ObserverDesign& design, int points = kDefaultVerificationPoints, int threads = 1);

// The spectral abscissa max Re(lambda) of A (1/s), computed on A balanced by a diagonal similarity, and
// the accuracy to which it is known: 1000 eps ||balanced A||_F, on the scale of the eigenvalues and not of
// A's entries (which mix units). "Stable" and "decays at rate beta" are decided with this tolerance.
Eigen::MatrixXd balanced(const Eigen::MatrixXd& A);
// Whether every eigenvalue of A lies in the settings' pole disk |lambda + pole_disk_center| <= max_pole_magnitude
// and damping sector (damping >= min_damping_ratio), each within `tolerance` (1/s).
bool inPoleRegion(const SynthesisSettings& settings, const Eigen::MatrixXd& A, double tolerance);
double spectralAbscissa(const Eigen::MatrixXd& A);
double eigenvalueTolerance(const Eigen::MatrixXd& A);

// The frozen error system at rho: (A_a - L C_a, [B_nu - L D_nu | B_w - L D_w], E, 0) with the inputs split.
struct FrozenErrorSystem {
  Eigen::MatrixXd A, B_nu, B_w;
  Eigen::RowVectorXd E;
};
FrozenErrorSystem frozenErrorSystem(const ObserverDesign& design, double rho);

}  // namespace lpvfe::lpv
