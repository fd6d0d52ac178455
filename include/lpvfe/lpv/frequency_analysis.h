#pragma once
// Frequency-domain analysis of the estimation error at frozen rho (the paper's Sec 4.5, Figs 6 and 7):
// the largest singular value of T_{e_alpha dw}(j w) (Fig 6, 1/m) and of T_{e_alpha nu}(j w) (Fig 7) over a
// frequency grid, at a few frozen values of rho. Where the curve has no meaning it is not computed:
//   "frozen"       banded design, |rho| < rho_eps: alpha is held, e_alpha does not respond (T = 0);
//   "unobservable" rho = 0 without freezing: an eigenvalue at exactly 0 (an integrator): |T| -> inf at w -> 0.
#include <string>
#include <vector>

#include "lpvfe/lpv/observer_synthesis.h"

namespace lpvfe::lpv {

enum class ErrorInput { kRoadError, kNoise };

struct SigmaCurve {
  double rho = 0.0;
  std::string status;          // "ok", "frozen", "unobservable"
  std::vector<double> sigma;   // per frequency (empty unless status == "ok")
  double peak = 0.0;           // max over the grid
};

// The paper's {rho_min, -10, 0, 10, rho_max} for the Soben-car; for another rho_max the inner points scale
// by rho_max / 21.
std::vector<double> figureRhoValues(double rho_max);

std::vector<SigmaCurve> sigmaCurves(const ObserverDesign& design, const std::vector<double>& rhos,
                                    const std::vector<double>& omegas, ErrorInput input);

}  // namespace lpvfe::lpv
