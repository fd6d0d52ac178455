#include "lpvfe/sim/verdict_summary.h"

#include <cmath>

#include "lpvfe/number_text.h"

namespace lpvfe::sim {

void VerdictAccumulator::add(double verdict, bool updating, double rho) {
  const auto code = static_cast<std::size_t>(verdict);
  if (code < counts_.size()) ++counts_[code];
  if (updating) ++updated_;
  if (std::abs(rho) > rho_max_) ++outside_;
  last_verdict_ = verdict;
  ++samples_;
}

VerdictSummary VerdictAccumulator::finish() const {
  VerdictSummary summary;
  if (samples_ == 0) return summary;
  const double total = static_cast<double>(samples_);
  for (std::size_t v = 0; v < counts_.size(); ++v) summary.fraction[v] = static_cast<double>(counts_[v]) / total;
  summary.final_verdict = static_cast<estimation::Verdict>(static_cast<int>(last_verdict_));
  summary.excitation = static_cast<double>(updated_) / total;
  summary.outside_design_range = static_cast<double>(outside_) / total;
  return summary;
}

VerdictSummary summarizeVerdicts(const io::TimeSeries& run, const std::string& estimator, double rho_max,
                                 const std::string& suffix) {
  const std::string name = estimator + suffix;
  const auto& verdict = run.column("verdict_" + name);
  const auto& updating = run.column("updating_" + name);
  const auto& rho = run.column("rho_" + name);
  VerdictAccumulator summary(rho_max);
  for (std::size_t k = 0; k < verdict.size(); ++k) summary.add(verdict[k], updating[k] > 0.5, rho[k]);
  return summary.finish();
}

io::Json toJson(const VerdictSummary& summary) {
  io::Json fractions = io::Json::object();
  for (int v = 0; v < estimation::kVerdictCount; ++v) {
    fractions[estimation::toString(static_cast<estimation::Verdict>(v))] = summary.fraction[static_cast<std::size_t>(v)];
  }
  return {{"verdict", estimation::toString(summary.final_verdict)},
          {"verdict_fractions", fractions},
          {"excitation", summary.excitation},
          {"outside_design_range", summary.outside_design_range}};
}

std::vector<std::string> verdictWarnings(const VerdictSummary& summary, const std::string& label, double rho_max) {
  std::vector<std::string> warnings;
  const auto percent = [](double share) { return numberText(100.0 * share, 3) + " %"; };
  if (summary.outside_design_range > kOutsideRangeWarning) {
    warnings.push_back(label + ": the damper force is beyond the design range (|rho| > " + numberText(rho_max, 4) +
                       " N) in " + percent(summary.outside_design_range) +
                       " of the samples, where the gain is the range edge's and the decay guarantee holds only for a "
                       "frozen force; design with a larger synthesis.rho_max (lpvfe design --config) to cover it");
  }
  if (summary.final_verdict == estimation::Verdict::kNotExcited) {
    warnings.push_back(label + ": not_excited at the end of the run (alpha updated in " + percent(summary.excitation) +
                       " of the samples): the data cannot tell whether this damper is healthy");
  } else if (summary.final_verdict == estimation::Verdict::kModelMismatch) {
    warnings.push_back(label + ": model_mismatch: alpha_hat stays above 1, which no damper delivers; the gains file's "
                       "damper model is not this damper's: calibrate it on a healthy drive (lpvfe calibrate) and "
                       "design again");
  }
  return warnings;
}

}  // namespace lpvfe::sim
