#pragma once
// Analyze a gains file (`lpvfe analyze`, GPL side): the gains the run-time observer will use verified on
// their own (not the solver's certificate) on a dense frozen-rho grid, and the frequency curves behind the
// paper's Figs 6 and 7, written as CSV data:
//   OUT/verification.csv        rho, in_scope, alpha_frozen, alpha_unobservable, spectral_abscissa, h2, hinf, ok
//   OUT/sigma_road_error.csv    omega (rad/s), then sigma_max of T_{e_alpha dw} (1/m) per frozen rho (Fig 6)
//   OUT/sigma_noise.csv         omega (rad/s), then sigma_max of T_{e_alpha nu} per frozen rho (Fig 7)
//   OUT/pareto.csv              with --pareto N: the weighted-sum front of the file's design problem (Remark
//                               5.1), theta, ok, trace_n, gamma_inf, certified_h2, certified_hinf (1/m),
//                               worst_frozen_h2, worst_frozen_hinf (1/m), failures_in_scope: each design's
//                               bounds beside the frozen norms its gains really have (nan: no design, or a
//                               certified bound the certification could not give)
// A rho where the curve has no meaning (alpha frozen, or unobservable at rho = 0) gets no column; the
// table and the JSON say why. The files appear together or not at all (io/output_transaction.h).
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "lpvfe/io/gains_file.h"
#include "lpvfe/io/json.h"
#include "lpvfe/lpv/certified_bounds.h"
#include "lpvfe/lpv/frequency_analysis.h"
#include "lpvfe/lpv/verification.h"

namespace lpvfe::workflow {

struct AnalyzeOptions {
  std::string out = "out/analysis";  // directory of the CSVs (created, with its parents)
  int points = lpv::kDefaultVerificationPoints;  // frozen rho values verified, >= 3 (InputError otherwise)
  // N/s, the bound on |rho'| of the rate-bounded H-inf bound (banded designs, lpv/certified_bounds.h);
  // 0: the gains file's damper's own, 2 force_range / tau. Negative or not finite: InputError.
  double rate_bound = 0.0;
  // The Pareto front (Remark 5.1's weighted sum theta trace(N) + (1 - theta) gamma_inf) at this many values
  // of theta spread over (0, 1), each design solved again from the gains file's model and settings and
  // verified on pareto_verification_points frozen rho values. 0: no front; 1: InputError (a front needs 2).
  int pareto_points = 0;
  int pareto_verification_points = 101;
};

// One point of the front: the synthesis's bounds, the delivered gains' certified ones and the frozen norms.
struct ParetoFrontPoint {
  double theta = 0.0;
  bool ok = false;
  std::string status;  // the solver's, or what failed
  double trace_n = 0.0, gamma_inf = 0.0;  // 1/m for gamma_inf
  double certified_h2 = 0.0, certified_hinf = 0.0;  // +inf: not certified (lpv::CertifiedBounds)
  double worst_frozen_h2 = 0.0, worst_frozen_hinf = 0.0;
  int failures_in_scope = 0;
};

struct AnalyzeResult {
  lpv::VerificationReport report;
  std::vector<double> figure_rhos;                // N, the rho values of Figs 6-7
  std::vector<lpv::SigmaCurve> road_curves;       // Fig 6: e_alpha from the road-model error dw
  std::vector<lpv::SigmaCurve> noise_curves;      // Fig 7: e_alpha from the noise nu
  // Banded designs: the H-inf bound for rho of one sign varying at |rho'| <= rate_bound (certified_bounds.h).
  std::optional<lpv::RateBoundedHinf> rate_bounded;
  std::vector<ParetoFrontPoint> pareto;  // with pareto_points > 0, in increasing theta
  bool guaranteeHolds() const { return report.guaranteeHolds(); }
};

// InputError for options out of range (before any work; analyze checks them too).
void checkAnalyzeOptions(const AnalyzeOptions& options);

AnalyzeResult analyze(const io::GainsFile& gains, const AnalyzeOptions& options);

// The verification as a table on `text`: the figure rhos and the band edges (the CSV has every point),
// the counts, the guarantee and the files written. `gains_path` names the gains file.
void printAnalysis(const AnalyzeResult& result, const io::GainsFile& gains, const std::string& gains_path,
                   const AnalyzeOptions& options, std::ostream& text);

// The JSON summary of `lpvfe analyze --json`: gains, scheduling, trace_n, gamma_inf, certified_h2,
// certified_hinf, rate_bounded_hinf (null for a paper-vertex design: rate_bound N/s, bound 1/m or null if
// not certified, worst_frozen 1/m, ratio, scope), verification, figure_6, figure_7 (rho, status and peak
// per curve), pareto (null without --pareto; else a list of pareto.csv's rows as objects, unbounded
// numbers as null), out.
io::Json summaryJson(const AnalyzeResult& result, const io::GainsFile& gains, const std::string& gains_path,
                     const AnalyzeOptions& options);

}  // namespace lpvfe::workflow
