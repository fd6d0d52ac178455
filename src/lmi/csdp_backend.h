#pragma once
// Private to the lmi module: one call of CSDP's sdp() on a StandardForm.
//
// The only file that includes CSDP's C headers is csdp_backend.cpp. It rebuilds what CSDP's easy_sdp()
// does (allocation, sparsity flags, block cross-links, fill, sorting) so that the parameters and the print
// level come from SolverOptions instead of a param.csdp file in the working directory, and frees every
// CSDP allocation before returning. Calls are serialised by a process-wide mutex.
#include <Eigen/Dense>

#include <vector>

#include "lmi/standard_form.h"
#include "lpvfe/lmi/problem.h"

namespace lpvfe::lmi::detail {

struct CsdpOutcome {
  int return_code = -1;              // sdp()'s code (0 ok, 1 primal infeasible, 2 dual infeasible, 3 ...)
  Eigen::VectorXd y;                 // the SDP variables (CSDP's dual vector)
  std::vector<Eigen::MatrixXd> X;    // CSDP's primal blocks (the Farkas certificate when code 2)
  std::vector<Eigen::MatrixXd> Z;    // CSDP's dual slack blocks
  double primal_objective = 0.0;     // tr(C X)
  double dual_objective = 0.0;       // a^T y
  int iterations = 0;
};

// Requires form.numSdpVariables() >= 1 and at least one block (asserted).
CsdpOutcome runCsdp(const StandardForm& form, const SolverOptions& options);

}  // namespace lpvfe::lmi::detail
