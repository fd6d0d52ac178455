#include "lpvfe/lpv/frequency_analysis.h"

#include <algorithm>

#include "lpvfe/lpv/verification.h"
#include "lpvfe/lti/frequency_response.h"
#include "lpvfe/lti/state_space.h"

namespace lpvfe::lpv {

std::vector<double> figureRhoValues(double rho_max) {
  const double inner = 10.0 * rho_max / 21.0;
  return {-rho_max, -inner, 0.0, inner, rho_max};
}

std::vector<SigmaCurve> sigmaCurves(const ObserverDesign& design, const std::vector<double>& rhos,
                                    const std::vector<double>& omegas, ErrorInput input) {
  std::vector<SigmaCurve> curves;
  for (double rho : rhos) {
    SigmaCurve curve;
    curve.rho = rho;
    const FrozenErrorSystem s = frozenErrorSystem(design, rho);
    if (design.alphaFrozen(rho)) {
      curve.status = "frozen";
    } else if (s.A.col(design.model.alpha_index).norm() == 0.0) {
      curve.status = "unobservable";
    } else {
      curve.status = "ok";
      const lti::StateSpace system =
          lti::StateSpace::strictlyProper(s.A, input == ErrorInput::kRoadError ? s.B_w : s.B_nu, s.E);
      for (double w : omegas) curve.sigma.push_back(lti::maxSingularValue(system, w));
      curve.peak = *std::max_element(curve.sigma.begin(), curve.sigma.end());
    }
    curves.push_back(std::move(curve));
  }
  return curves;
}

}  // namespace lpvfe::lpv
