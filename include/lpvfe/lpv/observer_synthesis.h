#pragma once
// Mixed H2/H-infinity synthesis of the extended-state LPV observer (Lemma 1, reconstructed in docs/paper-notes.md 3):
//
//   x_a_hat' = A_a(rho) x_a_hat + L(rho) (y - C_a(rho) x_a_hat),    alpha_hat = E x_a_hat,
//   e' = (A_a - L C_a) e + B_w dw + (B_nu - L D_nu) nu,              e_alpha = E e.
//
// With a common P > 0 and Q = P L, at every design point rho_k, H_k = He(P A_a(rho_k) - Q_k C_a(rho_k))
// (written strict as in the paper; solved non-strictly but for the decay LMI, see "Strictness" below, so
// the bounds hold as <=):
//   H2 (nu -> e_alpha):   [[H_k, E^T], [E, -I]] < 0,  [[N, (P B_nu - Q_k D_nu)^T], [*, P]] > 0
//                         => ||T_{e_alpha nu}||_2^2 < trace(N)  (the paper's gamma_H2 is this squared norm)
//   H-inf (dw -> e_alpha): [[H_k, P B_w - Q_k D_w, E^T], [*, -g I, 0], [*, *, -g I]] < 0  => ||T||_inf < g
//   decay rate:           H_k + 2 beta P < 0  => every eigenvalue of A_a - L C_a has real part < -beta
//   pole disk:            [[-r P, X_k + c P], [*, -r P]] <= 0, X_k = P A_a - Q_k C_a  => |lambda + c| <= r
//                         (c = 0: the pole magnitude, which keeps the observer implementable at the sample
//                         rate; not in the paper, r = 0 disables it)
//   damping sector:       [[sin t He(X_k), cos t (X_k - X_k^T)], [*, sin t He(X_k)]] <= 0, t = acos(zeta)
//                         => every eigenvalue has damping ratio >= zeta (|Im| <= tan t |Re|; not in the paper)
// Objectives: kFixedHinf fixes g = gamma_inf and minimises trace(N) (the paper, Remark 5.1);
// kWeightedSum minimises theta trace(N) + (1 - theta) g (Remark 5.1's convex sum).
//
// Performance channel (Remark 5.2; docs/synthesis.md, "Remark 5's options"). E is the alpha row by default;
// performance_output = kAllStates puts E = I in the scaled coordinates below: every error state relative to
// its reference (z_ref, v_ref; alpha's scale is 1, so e_alpha is one of the rows, and trace(N) and g still
// bound the alpha channel that the certified bounds and the verification check). Then the H-inf LMI binds
// (the road states' errors cannot be decoupled from dw), and gamma_inf_minimum is a real, attained minimum.
//
// Strictness (docs/synthesis.md, "Strictness"): only the decay-rate LMI carries the strictness margin
// (H_k + 2 beta P <= -margin I, added for beta = 0 too: then it is the Lyapunov inequality); every other
// LMI is solved non-strictly (P >= 0, the H2 and H-inf LMIs <= 0, |lambda| <= r). That is enough: the strict
// decay LMI makes P nonsingular (P v = 0 would give v^T (H_k + 2 beta P) v = 0), hence P > 0 and
// A_a - L C_a Hurwitz, and with a Hurwitz matrix the non-strict H2 and bounded-real LMIs still bound the
// norms (<= instead of <). An absolute margin on the other LMIs set the answer: the optimal P is nearly
// singular in the directions e_alpha does not see (down to 1e-9 of its largest eigenvalue in the scaled
// coordinates), so a floor margin I on P moved trace(N) 14-fold between margins 1e-6 and 1e-5.
//
// The H-inf level. For this model the H-inf constraint never binds by itself: m_s z_s'' + k_s z_def =
// -alpha rho involves neither the road nor the other states, so an alpha row of L proportional to
// (k_s, m_s) decouples e_alpha from dw exactly with a finite gain, and every level g > 0 is reachable under
// the decay and pole constraints (the infimum 0 is not attained: the certificate's P degenerates). What a
// small level costs is the H2 bound of the same common P: trace(N)(g) ~ trace(N)_min + c / g. So the
// automatic level (gamma_inf = 0) is the knee of that front: the smallest g whose design keeps trace(N)
// within gamma_inf_factor x trace(N)_min, the minimum of the H2-only design (no H-inf LMI). The bounds of the
// delivered gains are then certified again, each with its own Lyapunov matrix (certified_bounds.h).
//
// Two scheduling designs, with what each guarantees (verification.h checks it independently):
//  - kBanded (default, docs/paper-notes.md 4.1): one constant Q on [rho_eps, rho_max]; then Q C_a is affine in rho and
//    the vertex LMIs cover the whole interval. P is constrained to commute with T = diag(I4, -1, I)
//    (no P entries couple alpha to the other states), so the same P also certifies L(-rho) = T L(rho) on
//    [-rho_max, -rho_eps]: decay >= beta and both norm bounds hold for every frozen rho and, P being common,
//    for arbitrarily fast variation of rho inside |rho| in [rho_eps, rho_max], sign changes included. In the
//    band |rho| < rho_eps the alpha update is frozen (alpha row of L set to 0): the alpha error is held and
//    the other error states keep decaying (their block of H_k + 2 beta P < 0 does not depend on rho).
//  - kPaperVertex: the paper's design, Q(rho) affine, LMIs at rho = -rho_max and +rho_max only, L(rho)
//    interpolated by eq (49). It guarantees nothing between the vertices: the LMIs are quadratic in rho
//    there, and at rho = 0 the alpha mode is unobservable (an eigenvalue at exactly 0 whatever L is).
//
// Conditioning (docs/paper-notes.md 4.2): the LMIs are written in scaled coordinates x~ = S x, y~ = W y, dw~ = dw/z_ref
// with z_ref = force_max / k_s and velocities scaled by the body mode, so a 1/5-scale car and a full-size
// corner both give O(1) data; the gains are mapped back to SI. Units of the results: gamma_inf in 1/m
// (alpha error per metre of road error), trace(N) dimensionless (nu is unit white noise through B_nu, D_nu).
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "lpvfe/io/design_choices.h"
#include "lpvfe/lmi/problem.h"
#include "lpvfe/lpv/augmented_model.h"

namespace lpvfe::lpv {

// The choices are io's (io/design_choices.h: their names, parse functions and the built-in defaults), so
// that the gains and config readers use the same enums without including lpv.
using io::Objective;
using io::Scheduling;

// lmi's solver options with the design's default strictness margin (io::kDesignDefaults.margin).
inline lmi::SolverOptions designSolverOptions() {
  lmi::SolverOptions options;
  options.margin = io::kDesignDefaults.margin;
  return options;
}

// Every default is the built-in design default, io::kDesignDefaults (io/design_choices.h).
struct SynthesisSettings {
  Scheduling scheduling = io::kDesignDefaults.scheduling;
  double rho_max = io::kDesignDefaults.rho_max;        // N: the scheduling range (eq 22); 0: the damper's force_max
  double rho_eps = io::kDesignDefaults.rho_eps;        // N: half-width of the frozen band (kBanded); 0: rho_max / 10
  double decay_rate = io::kDesignDefaults.decay_rate;  // beta, 1/s
  double max_pole_magnitude = io::kDesignDefaults.max_pole_magnitude;  // r, rad/s (0: no constraint)
  Objective objective = io::kDesignDefaults.objective;
  // 1/m, the fixed H-inf level (kFixedHinf). 0: automatic, the smallest level (to 1 %) whose design has
  // trace(N) <= gamma_inf_factor x trace(N)_min (the knee of the front, see above).
  double gamma_inf = io::kDesignDefaults.gamma_inf;
  double gamma_inf_factor = io::kDesignDefaults.gamma_inf_factor;  // > 1: the H2 bound the automatic level may cost, as a factor
  double theta = io::kDesignDefaults.theta;  // weight of trace(N) (kWeightedSum)
  double force_reference = 0.0;              // N for the scaling z_ref = force_reference / k_s (0: rho_max)
  lmi::SolverOptions solver = designSolverOptions();
  // LMI pole regions beyond the decay half-plane (D-stability, Chilali and Gahinet 1996), 1/s:
  // the disk |lambda + pole_disk_center| <= max_pole_magnitude (center 0: the pole-magnitude bound above), and
  // the conic sector of damping >= min_damping_ratio (|Im lambda| <= tan(acos zeta) |Re lambda|; 0 disables it).
  double pole_disk_center = io::kDesignDefaults.pole_disk_center;
  double min_damping_ratio = io::kDesignDefaults.min_damping_ratio;
  // The paper's Remark 5.2 ("Performance channel" above): what the H2 and H-inf LMIs weigh.
  io::PerformanceOutput performance_output = io::kDesignDefaults.performance_output;
};

// The norm bounds of the delivered gains, each certified by an analysis LMI with its own Lyapunov matrix
// (certified_bounds.h). Infinite where not certified.
struct CertifiedBounds {
  double h2 = std::numeric_limits<double>::infinity();    // ||T_{e_alpha nu}||_2 <= h2 (a norm, not squared)
  double hinf = std::numeric_limits<double>::infinity();  // ||T_{e_alpha dw}||_inf <= hinf, 1/m
  lmi::SolveSummary h2_summary, hinf_summary;
  // Both bounds certified: each solve converged with its LMIs satisfied (lmi::SolveSummary::ok()) and its
  // Lyapunov matrices passed the double-precision check of certified_bounds.h.
  bool ok() const { return std::isfinite(h2) && std::isfinite(hinf); }
};

struct ObserverDesign {
  AugmentedModel model;
  SynthesisSettings settings;
  Eigen::MatrixXd P;                       // Lyapunov matrix, SI coordinates
  std::vector<double> vertex_rho;          // design points, N
  std::vector<Eigen::MatrixXd> vertex_gain;  // L at the design points (kBanded: the same L at both)
  // Bounds on the performance channel's norms (kAllStates: every scaled error state, hence on e_alpha's too).
  double trace_n = 0.0;                    // bound on ||T_{e_alpha nu}||_2^2 (the paper's gamma_H2)
  double gamma_inf = 0.0;                  // bound on ||T_{e_alpha dw}||_inf, 1/m: the level used
  // 1/m: the smallest level reachable under the decay and pole constraints. For the alpha output 0: an
  // infimum, not attained (e_alpha can be decoupled from dw exactly, see above); for kAllStates attained,
  // from one more solve.
  double gamma_inf_minimum = 0.0;
  // The smallest trace(N) reachable under the decay and pole constraints (the H2-only design), computed
  // for the automatic level (else 0). Attained and independent of the margin.
  double trace_n_minimum = 0.0;
  int solves = 0;                          // SDP solves this design took
  lmi::SolveSummary summary;
  std::string failure;  // empty if ok(); else what failed, e.g. "decay_rate 1400 1/s is infeasible ..."
  // The bounds of the delivered gains, certified once L is fixed (certified_bounds.h): each norm with its
  // own Lyapunov matrix, over the same scope as trace_n and gamma_inf. Computed by synthesizeObserver for a
  // successful design; what the design reports as its guarantee (h2Bound(), hinfBound()).
  CertifiedBounds certified;

  bool ok() const { return summary.ok(); }
  // The H2 bound as a norm: sqrt(trace N).
  double gammaH2() const { return std::sqrt(trace_n); }
  // The tightest certified bounds: min(synthesis bound, certified bound of the delivered gains). A design
  // rebuilt from a gains file has only the synthesis bounds.
  double h2Bound() const { return std::min(gammaH2(), certified.h2); }
  double hinfBound() const { return std::min(gamma_inf, certified.hinf); }
  // Whether the run-time observer freezes alpha at this rho (kBanded, |rho| < rho_eps).
  bool alphaFrozen(double rho) const;
  // L(rho) as the run-time observer uses it (saturating rho to [-rho_max, rho_max]): kBanded: L for
  // rho >= rho_eps, T L for rho <= -rho_eps, L with its alpha row zeroed in the band; kPaperVertex: eq (49).
  Eigen::MatrixXd gain(double rho) const;
  // One paragraph: the scope of the guarantee, as stated in the header above, with this design's numbers.
  std::string guarantee() const;
  // "" or, when `certified` holds, the clause saying the bounds are the gains' own and what the synthesis gave.
  std::string certifiedNote() const;
};

// Called before each SDP solve with a name for it ("1-h2-only", "2-level", ..., in solve order), the
// problem and the options it is solved with: `lpvfe design --export-sdp` writes them out.
using SolveHook = std::function<void(const std::string& name, const lmi::Problem& problem, const lmi::SolverOptions& options)>;

// `force_max` (N) is the damper's force range: the default rho_max and the scaling's force reference.
// design.settings holds the settings with every automatic value resolved. Throws std::invalid_argument
// for inconsistent settings (the message names the setting); a failed solve is reported in the summary,
// and design.failure says in one sentence what failed.
ObserverDesign synthesizeObserver(const AugmentedModel& model, double force_max, const SynthesisSettings& settings,
                                  const SolveHook& hook = {});

// The diagonal scaling of the LMIs (see "Conditioning" above): x~ = s .* x, y~ = w .* y, dw~ = dw / dw_scale.
// `force_reference` (N) sets z_ref = force_reference / k_s.
struct SynthesisScaling {
  Eigen::VectorXd s;  // per state
  Eigen::VectorXd w;  // per output
  double dw_scale = 1.0;
};
SynthesisScaling synthesisScaling(const AugmentedModel& model, double force_reference);

// Remark 5's Pareto front: the weighted-sum design for `points` values of theta spread over (0, 1), the
// midpoints of equal intervals. Each point keeps its design (with its certified bounds) for a caller that
// verifies or exports it (`lpvfe analyze --pareto`). Throws std::invalid_argument as synthesizeObserver does.
struct ParetoPoint {
  double theta = 0.0;
  double trace_n = 0.0;
  double gamma_inf = 0.0;
  bool ok = false;
  std::string status;  // the solver's status; for a failed design, what failed (ObserverDesign::failure)
  ObserverDesign design;
};
std::vector<ParetoPoint> paretoSweep(const AugmentedModel& model, double force_max, SynthesisSettings settings,
                                     int points);
// The sweep's theta at point i of `points`: the midpoint of the i-th of equal intervals of (0, 1).
inline double paretoTheta(int i, int points) { return (i + 0.5) / points; }

}  // namespace lpvfe::lpv
