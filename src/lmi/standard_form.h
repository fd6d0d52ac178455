#pragma once
// Private to the lmi module: a Problem rewritten as the block-diagonal SDP that CSDP solves.
//
//     minimize a^T y   s.t.   Z_j = sum_k y_k A_kj - C_j >= 0   for every constraint block j
//
// with (problem.h, "Scaling" and "CSDP mapping"), for constraint j with positive form M_j(x) >= margin_j,
// congruence D_j = diag(d_j), and SDP variable k standing for problem variable i = sdp_to_variable[k]:
//     A_kj = t_k D_j M_ij D_j,   C_j = s (-D_j M0_j D_j + margin_j D_j^2),   a_k = sigma t_k c_i,
//     x_i = (t_k / s) y_k,   a^T y = sigma s (c^T x),
// where s ~ 1 / max |C| normalises the right-hand side (y -> s y scales Z by s, keeping its inertia).
// variable_scale holds t_k / s and objective_scale sigma s.
// Problem variables outside sdp_to_variable are unrestricted (see problem.h) and are set to 0.
#include <Eigen/Dense>

#include <iosfwd>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "lpvfe/lmi/problem.h"

namespace lpvfe::lmi::detail {

struct SdpBlock {
  std::string label;
  int size = 0;
  double margin = 0.0;
  Eigen::VectorXd congruence;  // d_j (all ones without equilibration)
  Eigen::MatrixXd scaled_constant;  // D M0 D, exactly symmetric
  Eigen::MatrixXd C;           // s (-D M0 D + margin D^2), exactly symmetric (CSDP insists)
  std::vector<std::pair<int, Eigen::MatrixXd>> A;  // (SDP variable k, A_kj), sorted by k, non-zero only
};

struct StandardForm {
  int num_problem_variables = 0;
  std::vector<int> sdp_to_variable;  // problem variable of each SDP variable, ascending
  Eigen::VectorXd variable_scale;    // t_k / s: x_i = variable_scale_k y_k
  Eigen::VectorXd a;                 // SDP objective
  double objective_scale = 1.0;      // sigma s: a^T y = objective_scale (c^T x)
  double objective_offset = 0.0;     // c0
  Eigen::VectorXd objective;         // c, per problem variable (unscaled)
  std::vector<SdpBlock> blocks;      // in the order the constraints were added
  double rhs_scale = 1.0;            // s
  // (1 + ||C||_F) / s over all blocks: CSDP's relative dual infeasibility r bounds, per block,
  // lambda_min(D M(x) D - margin D^2) >= -r * dual_residual_scale (Z >= 0 and ||A^T y - C - Z||_F <= r (1 + ||C||_F)).
  double dual_residual_scale = 1.0;
  // Set when the objective depends on a direction no constraint restricts: the reason, naming a variable.
  std::optional<std::string> unbounded_reason;

  int numSdpVariables() const { return static_cast<int>(sdp_to_variable.size()); }
  // x from y (unrestricted variables 0).
  Eigen::VectorXd problemPoint(const Eigen::VectorXd& y) const;
};

// Symmetric Ruiz equilibration of a non-negative symmetric magnitude matrix: d > 0 such that every row of
// diag(d) S diag(d) has its largest entry within a factor ~1.1 of 1 (rows of S that are all zero keep
// d = 1), rounded to powers of two. Exposed for the tests.
Eigen::VectorXd ruizEquilibration(const Eigen::MatrixXd& magnitude);

StandardForm buildStandardForm(const Problem& problem, const SolverOptions& options);

// The SDPA sparse-format text of the standard form (kAsSolved) or of the caller's problem (kOriginal).
void writeSdpa(const Problem& problem, const StandardForm& form, SdpaForm which, std::ostream& out);

}  // namespace lpvfe::lmi::detail
