// lpvfe stress [CAMPAIGN.toml] [--out DIR] [--quick] [--only A,B] [--no-calibrate] [--check] [--json]: runs a
// stress campaign (io/stress_campaign_file.h; default scenarios/stress/stress.toml), each case as
// "calibrate on a healthy drive of that plant, design, estimate" (stress/stress_case.h), writes
// DIR/stress.csv (one row per case and estimator) and checks the targets (stress/stress_targets.h).
// --check: exit 1 when a target is missed.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>

#include "commands.h"
#include "lpvfe/workflow/verdict_defaults.h"
#include "lpvfe/error.h"
#include "lpvfe/io/atomic_file.h"
#include "lpvfe/io/json.h"
#include "lpvfe/io/stress_campaign_file.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/number_text.h"
#include "lpvfe/stress/stress_case.h"
#include "lpvfe/stress/stress_targets.h"

namespace lpvfe::cli {
namespace {

struct StressCommandOptions {
  std::string campaign;
  std::string out = "out/stress";
  std::string only;
  bool quick = false;
  bool no_calibrate = false;
  bool check = false;
  std::optional<double> decay_rate;  // replaces every case's and the campaign's
  bool json = false;
};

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

int runStress(const StressCommandOptions& options) {
  std::string path = options.campaign;
  if (path.empty()) {
    const std::vector<std::string> directories = io::dataDirectories();
    if (directories.empty()) throw InputError("no data directory to find scenarios/stress/stress.toml in: name the campaign file");
    path = directories.front() + "/scenarios/stress/stress.toml";
  }
  io::StressCampaign campaign = io::loadStressCampaign(path);
  std::vector<io::StressCaseSpec> cases;
  const std::vector<std::string> wanted = commaSeparated(options.only);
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
  std::filesystem::create_directories(options.out);

  stress::StressOptions stress_options;
  stress_options.calibrate = !options.no_calibrate;
  stress_options.verdict = workflow::defaultVerdict();
  if (options.decay_rate) {
    if (!(*options.decay_rate > 0.0) || !std::isfinite(*options.decay_rate)) {
      throw InputError("--decay-rate " + numberText(*options.decay_rate) + " must be a positive rate in 1/s");
    }
    stress_options.synthesis.decay_rate = *options.decay_rate;
    stress_options.override_decay_rate = true;
  }
  std::vector<stress::StressCaseResult> results;
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < cases.size(); ++i) {
    results.push_back(stress::runStressCase(cases[i], campaign.estimators, stress_options));
    const stress::StressCaseResult& r = results.back();
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double eta = elapsed / static_cast<double>(i + 1) * static_cast<double>(cases.size() - i - 1);
    std::cerr << "stress: [" << i + 1 << "/" << cases.size() << "] " << r.name << " (" << numberText(r.wall_seconds, 3)
              << " s, ETA " << numberText(eta, 3) << " s): ";
    if (!r.error.empty()) {
      std::cerr << "FAILED: " << r.error << "\n";
      continue;
    }
    for (const auto& o : r.outcomes) {
      std::cerr << o.estimator << " rmse " << numberText(o.metrics.rmse, 3) << " bias " << numberText(o.metrics.bias_end, 3)
                << " " << estimation::toString(o.verdicts.final_verdict) << "; ";
    }
    std::cerr << "\n";
  }
  const std::string table = (std::filesystem::path(options.out) / "stress.csv").string();
  writeTable(results, table);
  const stress::TargetReport targets = stress::evaluateTargets(results);
  std::cerr << "stress: wrote " << table << "; LPV below SMO on rmse in " << targets.smo_beaten << "/" << targets.smo_compared
            << " cases, within 10 % of the EKF in " << targets.ekf_matched << "/" << targets.ekf_compared << "\n";
  for (const stress::TargetMiss& miss : targets.misses) {
    std::cerr << "stress: target missed: " << (miss.case_name.empty() ? "campaign" : miss.case_name) << ": " << miss.target
              << ": " << miss.detail << "\n";
  }
  if (targets.met()) std::cerr << "stress: every target met\n";
  if (options.json) {
    io::Json summary;
    summary["campaign"] = path;
    summary["table"] = table;
    summary["cases"] = results.size();
    summary["targets_met"] = targets.met();
    io::Json misses = io::Json::array();
    for (const auto& miss : targets.misses) misses.push_back({{"case", miss.case_name}, {"target", miss.target}, {"detail", miss.detail}});
    summary["misses"] = misses;
    summary["versus_smo"] = {{"compared", targets.smo_compared}, {"lpv_better", targets.smo_beaten}};
    summary["versus_ekf"] = {{"compared", targets.ekf_compared}, {"lpv_within_10_percent", targets.ekf_matched}};
    std::cout << io::toJsonLine(summary) << "\n";
  }
  return options.check && !targets.met() ? 1 : 0;
}

}  // namespace

void registerStress(CLI::App& app) {
  static StressCommandOptions options;
  auto* sub = app.add_subcommand("stress", "Run the stress campaign: calibrate, design and estimate on plants that differ from the model");
  sub->add_option("CAMPAIGN", options.campaign, "stress campaign file (default scenarios/stress/stress.toml)");
  sub->add_option("--out", options.out, "output directory for stress.csv")->capture_default_str();
  sub->add_option("--only", options.only, "comma-separated case names to run");
  sub->add_flag("--quick", options.quick, "only the cases marked quick = true (the test suite's subset)");
  sub->add_flag("--no-calibrate", options.no_calibrate, "design for the vehicle file's damper (what an uncalibrated user gets)");
  sub->add_flag("--check", options.check, "exit 1 if a target is missed");
  sub->add_option("--decay-rate", options.decay_rate,
                  "every design's guaranteed decay rate beta, 1/s, replacing the campaign's (what the guarantee costs)");
  sub->add_flag("--json", options.json, "print a one-line JSON summary on stdout");
  addCommand(sub, [] { return guarded("stress", &options.json, [] { return runStress(options); }); });
}

}  // namespace lpvfe::cli
