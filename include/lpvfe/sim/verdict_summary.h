#pragma once
// What a run says about each damper, from the columns sim/estimation_run.h writes: the verdict at the end
// of the run, the share of time in each verdict, how much of the time alpha was being updated, and how
// much of it the damper model's force was beyond the design's scheduling range (outside the guarantee
// for a varying rho: estimation/lpv_observer.h). Both `simulate` and `estimate` report it in their JSON
// summaries (docs/interfaces.md's keys, extended) and warn on stderr.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "lpvfe/estimation/fault_verdict.h"
#include "lpvfe/io/json.h"
#include "lpvfe/io/time_series.h"

namespace lpvfe::sim {

struct VerdictSummary {
  estimation::Verdict final_verdict = estimation::Verdict::kNotExcited;
  std::array<double, estimation::kVerdictCount> fraction{};  // share of the samples in each verdict, by code
  double excitation = 0.0;            // share of the samples in which alpha was updated
  double outside_design_range = 0.0;  // share of the samples with |rho| > rho_max
};

// The same summary one sample at a time (a streamed log: sim/streaming_estimate.h), from the estimator's
// per-sample outputs: the verdict code, whether alpha was updated, rho (N).
class VerdictAccumulator {
 public:
  explicit VerdictAccumulator(double rho_max) : rho_max_(rho_max) {}
  void add(double verdict, bool updating, double rho);
  VerdictSummary finish() const;

 private:
  double rho_max_;
  std::array<std::size_t, estimation::kVerdictCount> counts_{};
  std::size_t samples_ = 0, updated_ = 0, outside_ = 0;
  double last_verdict_ = 0.0;
};

// `estimator` is the name ("lpv"), `suffix` the corner ("" or "_fl"); rho_max (N) the design's range.
// Throws std::out_of_range (TimeSeries::column) if the run lacks the estimator's columns.
VerdictSummary summarizeVerdicts(const io::TimeSeries& run, const std::string& estimator, double rho_max,
                                 const std::string& suffix = "");

// The share above which a warning is given: samples outside the design range (5 %).
inline constexpr double kOutsideRangeWarning = 0.05;

// {"verdict": "healthy", "verdict_fractions": {"not_excited": .., ...}, "excitation": .., "outside_design_range": ..}
io::Json toJson(const VerdictSummary& summary);

// Sentences for stderr: beyond-range share above kOutsideRangeWarning, a final verdict other than healthy
// or degraded, with what to do. `label` names the estimator and corner ("lpv_fl").
std::vector<std::string> verdictWarnings(const VerdictSummary& summary, const std::string& label, double rho_max);

}  // namespace lpvfe::sim
