#pragma once
// Turns a verified observer design into the gains file the run-time observer reads (io/gains_file.h):
// provenance, the model, the vertex gains, and the exact first-order-hold discretisation of the frozen
// observer tabulated on a rho grid.
//
// Discretisation: for frozen rho, x_hat' = M(rho) x_hat + B(rho) v with M = A_a - L C_a, v = [y; u] and
// B = [L, b_u], b_u = B2 - L D2 (a known force u, N, acting like the damper force: the known nonlinear part
// of the spring), is discretised exactly for v linear over the sample (first-order hold):
// expm([[M T, B T, 0], [0, 0, I], [0, 0, 0]]) = [[Phi, Gamma, GammaRamp], [0, I, I], [0, 0, I]]. Within one segment of
// the schedule (banded: [-rho_max, -rho_eps], (-rho_eps, rho_eps), [rho_eps, rho_max]; paper-vertex: one
// segment) M is affine in rho, so Phi and Gamma are smooth in rho and the table interpolates them linearly.
// The grid is refined (doubling the intervals per segment, at most 128) until the interpolation error at
// every interval midpoint, relative to the largest entry of Phi (resp. Gamma), is below
// `interpolation_tolerance`; the achieved relative error is recorded in the file. Linear interpolation is
// second order: the error falls 4x per doubling.
#include <string>

#include "lpvfe/io/gains_file.h"
#include "lpvfe/lpv/observer_synthesis.h"
#include "lpvfe/lpv/verification.h"

namespace lpvfe::lpv {

struct GainsExportOptions {
  double sample_time = 0.001;             // s
  double interpolation_tolerance = 1e-6;  // relative max-norm error of the interpolated Phi and Gamma
  std::string vehicle_file;               // for provenance
};

io::GainsFile toGainsFile(const ObserverDesign& design, const VerificationReport& verification,
                          const vehicle::VehicleParameters& vehicle, const GainsExportOptions& options);

}  // namespace lpvfe::lpv

namespace lpvfe::lpv {
// The design a gains file describes (model, settings, vertex gains), so `lpvfe analyze` can verify a gains
// file on its own: the verification then checks exactly the gains the run-time observer will use.
ObserverDesign designFromGainsFile(const io::GainsFile& gains);
}  // namespace lpvfe::lpv
