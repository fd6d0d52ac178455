#include "lpvfe/workflow/design/stress_campaign.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>

#include "lpvfe/error.h"
#include "lpvfe/io/atomic_file.h"
#include "lpvfe/io/stress_campaign_file.h"
#include "lpvfe/io/time_series.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/number_text.h"
#include "lpvfe/workflow/verdict_defaults.h"

namespace lpvfe::workflow {
namespace {

std::string csvNumber(double value) { return std::isfinite(value) ? numberText(value, 6) : std::string(); }

void writeTable(const std::vector<stress::StressCaseResult>& results, const std::string& path) {
  io::writeFileAtomically(path, [&](std::ostream& out) {
    out << "case,estimator,faulty,rmse,bias_end,settle_time,detect_delay,false_alarms,verdict,excitation,"
           "outside_design_range,not_excited,healthy,degraded,model_mismatch,decay_rate,c_nom,beta1,tau,force_max,wall_seconds,"
           "error\n";
    for (const stress::StressCaseResult& r : results) {
      if (!r.error.empty()) {
        std::string error = r.error;
        for (char& c : error) {
          if (c == ',' || c == '\n' || c == '"') c = ' ';
        }
        out << r.name << ",,,,,,,,,,,,,,,,,,,," << csvNumber(r.wall_seconds) << "," << error << "\n";
        continue;
      }
      for (const stress::EstimatorOutcome& o : r.outcomes) {
        const sim::EstimatorMetrics& m = o.metrics;
        out << r.name << "," << o.estimator << "," << (r.faulty ? 1 : 0) << "," << csvNumber(m.rmse) << ","
            << csvNumber(m.bias_end) << "," << csvNumber(m.settle_time) << "," << csvNumber(m.detect_delay) << ","
            << m.false_alarms << "," << estimation::toString(o.verdicts.final_verdict) << ","
            << csvNumber(o.verdicts.excitation) << "," << csvNumber(o.verdicts.outside_design_range);
        for (const double f : o.verdicts.fraction) out << "," << csvNumber(f);
        out << "," << csvNumber(r.decay_rate) << "," << csvNumber(r.damper.c_nom) << "," << csvNumber(r.damper.beta1) << "," << csvNumber(r.damper.tau) << ","
            << (std::isfinite(r.damper.force_max) ? csvNumber(r.damper.force_max) : std::string("none")) << ","
            << csvNumber(r.wall_seconds) << ",\n";
      }
    }
  });
}

// The campaign's cases that `options` select.
std::vector<io::StressCaseSpec> selectedCases(const io::StressCampaign& campaign, const std::string& path,
                                              const StressCampaignOptions& options) {
  std::vector<io::StressCaseSpec> cases;
  const std::vector<std::string>& wanted = options.only;
  for (const io::StressCaseSpec& spec : campaign.cases) {
    const bool named = wanted.empty() || std::find(wanted.begin(), wanted.end(), spec.name) != wanted.end();
    if (named && (!options.quick || spec.quick)) cases.push_back(spec);
  }
  for (const std::string& name : wanted) {
    if (std::none_of(campaign.cases.begin(), campaign.cases.end(), [&](const auto& c) { return c.name == name; })) {
      throw InputError("--only: " + path + " has no case '" + name + "'");
    }
  }
  if (cases.empty()) throw InputError(path + ": no case selected" + std::string(options.quick ? " (none has quick = true)" : ""));
  return cases;
}

stress::StressOptions stressOptions(const StressCampaignOptions& options) {
  stress::StressOptions stress_options;
  stress_options.calibrate = !options.no_calibrate;
  stress_options.verdict = defaultVerdict();
  if (options.decay_rate) {
    if (!(*options.decay_rate > 0.0) || !std::isfinite(*options.decay_rate)) {
      throw InputError("--decay-rate " + numberText(*options.decay_rate) + " must be a positive rate in 1/s");
    }
    stress_options.synthesis.decay_rate = *options.decay_rate;
    stress_options.override_decay_rate = true;
  }
  return stress_options;
}

void logCase(const stress::StressCaseResult& r, std::size_t i, std::size_t count, double elapsed, std::ostream& log) {
  const double eta = elapsed / static_cast<double>(i + 1) * static_cast<double>(count - i - 1);
  log << "stress: [" << i + 1 << "/" << count << "] " << r.name << " (" << numberText(r.wall_seconds, 3) << " s, ETA "
      << numberText(eta, 3) << " s): ";
  if (!r.error.empty()) {
    log << "FAILED: " << r.error << "\n";
    return;
  }
  for (const auto& o : r.outcomes) {
    log << o.estimator << " rmse " << numberText(o.metrics.rmse, 3) << " bias " << numberText(o.metrics.bias_end, 3) << " "
        << estimation::toString(o.verdicts.final_verdict) << "; ";
  }
  log << "\n";
}

}  // namespace

StressCampaignResult runStressCampaign(const StressCampaignOptions& options, std::ostream& log) {
  StressCampaignResult result;
  result.campaign = options.campaign;
  if (result.campaign.empty()) {
    result.campaign = io::resolveDataFile("scenarios/stress", "stress", "stress campaign");
  }
  const io::StressCampaign campaign = io::loadStressCampaign(result.campaign);
  const std::vector<io::StressCaseSpec> cases = selectedCases(campaign, result.campaign, options);
  std::filesystem::create_directories(options.out);
  if (options.traces) std::filesystem::create_directories(std::filesystem::path(options.out) / "traces");
  stress::StressOptions stress_options = stressOptions(options);
  std::string trace_name;  // the case whose run is still to be written (inspect is called once per estimator)
  if (options.traces) {
    stress_options.inspect = [&](const io::TimeSeries& run, const std::string&, const stress::StressCaseResultView&) {
      if (trace_name.empty()) return;
      io::writeTimeSeriesCsv(run, (std::filesystem::path(options.out) / "traces" / (trace_name + ".csv")).string());
      trace_name.clear();
    };
  }
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < cases.size(); ++i) {
    trace_name = cases[i].name;
    result.results.push_back(stress::runStressCase(cases[i], campaign.estimators, stress_options));
    logCase(result.results.back(), i, cases.size(),
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), log);
  }
  result.table = (std::filesystem::path(options.out) / "stress.csv").string();
  writeTable(result.results, result.table);
  result.targets = stress::evaluateTargets(result.results);
  const stress::TargetReport& targets = result.targets;
  log << "stress: wrote " << result.table << "; LPV below SMO on rmse in " << targets.smo_beaten << "/" << targets.smo_compared
      << " cases, within 10 % of the EKF in " << targets.ekf_matched << "/" << targets.ekf_compared << "\n";
  for (const stress::TargetMiss& miss : targets.misses) {
    log << "stress: target missed: " << (miss.case_name.empty() ? "campaign" : miss.case_name) << ": " << miss.target << ": "
        << miss.detail << "\n";
  }
  if (targets.met()) log << "stress: every target met\n";
  return result;
}

io::Json summaryJson(const StressCampaignResult& result) {
  const stress::TargetReport& targets = result.targets;
  io::Json summary;
  summary["campaign"] = io::dataFileLabel(result.campaign);
  summary["table"] = result.table;
  summary["cases"] = result.results.size();
  summary["targets_met"] = targets.met();
  io::Json misses = io::Json::array();
  for (const auto& miss : targets.misses) misses.push_back({{"case", miss.case_name}, {"target", miss.target}, {"detail", miss.detail}});
  summary["misses"] = misses;
  summary["versus_smo"] = {{"compared", targets.smo_compared}, {"lpv_better", targets.smo_beaten}};
  summary["versus_ekf"] = {{"compared", targets.ekf_compared}, {"lpv_within_10_percent", targets.ekf_matched}};
  return summary;
}

}  // namespace lpvfe::workflow
