#pragma once
// Turns a verified observer design into the gains file the run-time observer reads (io/gains_file.h):
// provenance, the model, the vertex gains, and the exact zero-order-hold discretisation of the frozen
// observer tabulated on a rho grid.
//
// Discretisation: for frozen rho (and y held over the sample), x_hat' = M(rho) x_hat + L(rho) y with
// M = A_a - L C_a is discretised exactly: [Phi Gamma; 0 I] = expm([[M, L], [0, 0]] Ts). Within one segment of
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
