#include "lpvfe/workflow/design/reproduce.h"

#include <toml++/toml.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <map>
#include <sstream>
#include <stdexcept>

#include "lpvfe/control/ftc_experiment.h"
#include "lpvfe/io/atomic_file.h"
#include "lpvfe/io/data_directory.h"
#include "lpvfe/io/scenario_file.h"
#include "lpvfe/report/gnuplot.h"
#include "lpvfe/report/html.h"
#include "lpvfe/report/paper_report.h"
#include "lpvfe/report/staged_directory.h"
#include "lpvfe/version.h"
#include "lpvfe/workflow/design/analyze.h"
#include "lpvfe/workflow/design/default_design.h"
#include "lpvfe/workflow/design/design.h"
#include "lpvfe/workflow/gains_loading.h"
#include "lpvfe/workflow/identify.h"
#include "lpvfe/workflow/simulate.h"

namespace lpvfe::workflow {
namespace {

namespace fs = std::filesystem;

constexpr int kStageCount = 12;

double since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Strings naming files inside the staging directory become relative to the report directory.
void relativize(io::Json& value, const std::string& prefix) {
  if (value.is_string()) {
    const std::string text = value.get<std::string>();
    if (text.rfind(prefix, 0) == 0) value = text.substr(prefix.size());
  } else if (value.is_structured()) {
    for (auto& item : value) relativize(item, prefix);
  }
}

std::string tail(const std::string& path, std::size_t lines) {
  std::ifstream in(path);
  std::vector<std::string> all;
  for (std::string line; std::getline(in, line);) all.push_back(line);
  std::string text;
  for (std::size_t i = all.size() > lines ? all.size() - lines : 0; i < all.size(); ++i) text += "  | " + all[i] + "\n";
  return text;
}

// The quick variant of a scenario: every absolute time scaled so that the run lasts kQuickDuration.
std::string quickScenario(const std::string& path) {
  toml::table root = toml::parse_file(path);
  const double duration = root["duration"].value<double>().value_or(kQuickDuration);
  const double k = std::min(1.0, kQuickDuration / duration);
  root.insert_or_assign("duration", duration * k);
  if (toml::array* steps = root["pwm"]["steps"].as_array()) {
    toml::array scaled;
    for (const toml::node& step : *steps) {
      const toml::array* pair = step.as_array();
      if (pair == nullptr || pair->size() != 2) continue;
      scaled.push_back(toml::array{(*pair)[0].value<double>().value_or(0.0) * k, (*pair)[1].value<double>().value_or(0.0)});
    }
    root["pwm"].as_table()->insert_or_assign("steps", scaled);
  }
  auto scaleFault = [k](toml::table* fault) {
    if (fault == nullptr) return;
    for (const char* key : {"t_start", "t_end"}) {
      if (auto value = (*fault)[key].value<double>()) fault->insert_or_assign(key, *value * k);
    }
  };
  scaleFault(root["fault"].as_table());
  if (toml::table* corners = root["corners"].as_table()) {
    for (auto&& [name, corner] : *corners) {
      if (toml::table* table = corner.as_table()) scaleFault((*table)["fault"].as_table());
    }
  }
  if (toml::array* window = root["metrics"]["window"].as_array(); window != nullptr && window->size() == 2) {
    const double a = (*window)[0].value<double>().value_or(0.0), b = (*window)[1].value<double>().value_or(duration);
    root["metrics"].as_table()->insert_or_assign("window", toml::array{a * k, b * k});
  }
  std::ostringstream text;
  text << "# Quick variant of " << io::dataFileLabel(path) << " written by lpvfe reproduce --quick: every time scaled by " << k
       << " (time constants kept).\n"
       << root << "\n";
  return text.str();
}

// A design configuration: `base` (a designs/*.toml, or none) with the verification grid and, if > 0, the
// sine road model's frequency replaced.
std::string designConfig(const std::string& base, int points, double road_frequency_hz, const std::string& why) {
  toml::table root = base.empty() ? toml::table{} : toml::parse_file(base);
  if (points > 0) {
    if (!root["verification"].as_table()) root.insert_or_assign("verification", toml::table{});
    root["verification"].as_table()->insert_or_assign("points", points);
  }
  if (road_frequency_hz > 0.0) {
    if (!root["road_model"].as_table()) root.insert_or_assign("road_model", toml::table{});
    root["road_model"].as_table()->insert_or_assign("kind", "sine");
    root["road_model"].as_table()->insert_or_assign("frequency", road_frequency_hz);
  }
  std::ostringstream text;
  text << "# Written by lpvfe reproduce: " << why << (base.empty() ? std::string() : " (from " + io::dataFileLabel(base) + ")") << ".\n" << root << "\n";
  return text.str();
}

// What a stage's body hands back: its exit code (0, or a finding the stage accepts) and its JSON summary.
struct StageOutcome {
  int code = 0;
  io::Json summary;
};

class Reproduction {
 public:
  Reproduction(const fs::path& staging, std::ostream& log)
      : log_(log), prefix_(staging.string() + "/"), start_(std::chrono::steady_clock::now()) {
    paper_.dir = staging.string();
  }

  std::string path(const std::string& relative) const { return paper_.path(relative); }
  report::PaperRun& paper() { return paper_; }
  double elapsed() const { return since(start_); }

  // Runs one stage with its log in logs/<name>.log. `accepted` lists the non-zero exit codes that are a
  // finding, not a failure.
  void run(const std::string& name, const std::string& command, const std::string& summary_file,
           const std::function<StageOutcome(std::ostream&)>& body, std::vector<int> accepted = {}) {
    progress(name);
    report::PaperStage stage{name, command, 0.0, "ok", "logs/" + fileName(name) + ".log", summary_file};
    const auto stage_start = std::chrono::steady_clock::now();
    std::ofstream stage_log(path(stage.log));
    stage_log << "$ " << command << "\n";
    StageOutcome outcome;
    try {
      outcome = body(stage_log);
    } catch (const std::exception& error) {
      stage_log << "error: " << error.what() << "\n";
      stage_log.close();
      log_ << "reproduce: stage '" << name << "' failed; its log ends:\n" << tail(path(stage.log), 12);
      throw;
    }
    stage_log.close();
    stage.seconds = since(stage_start);
    if (outcome.code != 0) {
      if (std::find(accepted.begin(), accepted.end(), outcome.code) == accepted.end()) {
        log_ << "reproduce: stage '" << name << "' exited with " << outcome.code << "; its log ends:\n" << tail(path(stage.log), 12);
        throw std::runtime_error("stage '" + name + "' failed (exit code " + std::to_string(outcome.code) + "; see " + stage.log + ")");
      }
      stage.status = "exit " + std::to_string(outcome.code) + " (expected: see the log)";
    }
    if (!summary_file.empty()) {
      // As the command's --json line would read back: NaN and infinities become null.
      io::Json json = io::Json::parse(io::toJsonLine(outcome.summary));
      relativize(json, prefix_);
      io::writeFileAtomically(path(summary_file), [&](std::ostream& o) { o << json.dump(2) << "\n"; });
      paper_.summaries[summary_file] = json;
    }
    paper_.stages.push_back(stage);
  }

  void progress(const std::string& name) {
    ++index_;
    log_ << "reproduce: [" << index_ << "/" << kStageCount << "] " << name << " (" << std::fixed << std::setprecision(1)
         << elapsed() << " s elapsed)\n"
         << std::defaultfloat << std::setprecision(6);
  }
  // A stage done outside run() (figures, report).
  void record(const std::string& name, const std::string& command, double seconds) {
    paper_.stages.push_back({name, command, seconds, "ok", "", ""});
  }

  static std::string fileName(std::string name) {
    for (char& c : name) {
      if (c == ' ') c = '-';
    }
    return name;
  }

 private:
  std::ostream& log_;
  std::string prefix_;
  std::chrono::steady_clock::time_point start_;
  report::PaperRun paper_;
  int index_ = 0;
};

std::string shortResult(const report::PaperRun& r, const report::PaperStage& stage) {
  if (stage.summary_file.empty() || !r.summaries.count(stage.summary_file)) return stage.status;
  const io::Json& j = r.summary(stage.summary_file);
  std::ostringstream s;
  s << std::setprecision(4);
  if (j.contains("trace_n") && j.contains("verification")) {
    s << "trace(N) " << j["trace_n"].get<double>() << ", gamma_inf " << j["gamma_inf"].get<double>() << " 1/m, "
      << j["verification"]["failures_in_scope"].get<long>() << " failures in scope";
  } else if (j.contains("fit_percent")) {
    s << "fit " << j["fit_percent"].get<double>() << " %";
  } else if (j.contains("estimators") && !j["estimators"].empty()) {
    bool first = true;
    for (const auto& [name, m] : j["estimators"].items()) {
      s << (first ? "" : ", ") << name << " rmse " << (m["rmse"].is_number() ? report::formatNumber(m["rmse"].get<double>()) : "-");
      first = false;
    }
  } else if (j.contains("samples")) {
    s << j["samples"].get<long>() << " samples";
  }
  if (stage.status != "ok") s << " [" << stage.status << "]";
  return s.str();
}


StageOutcome designStage(const DesignOptions& options, std::ostream& log) {
  const DesignResult result = design(options, log);
  if (!result.ok()) return {1, {}};
  return {0, summaryJson(result, options.output)};
}

StageOutcome analyzeStage(const std::string& gains_path, const AnalyzeOptions& options, std::ostream& log) {
  checkAnalyzeOptions(options);
  const io::GainsFile gains = loadGains(gains_path, false, "analyze", log);
  const AnalyzeResult result = analyze(gains, options);
  printAnalysis(result, gains, gains_path, options, log);
  return {result.guaranteeHolds() ? 0 : 1, summaryJson(result, gains, gains_path, options)};
}

StageOutcome simulateStage(const std::string& scenario_path, const std::string& gains, const std::string& output,
                           std::ostream& log) {
  const sim::Scenario scenario = io::loadScenario(scenario_path);
  SimulateOptions options;
  options.gains = gains;
  options.output = output;
  options.default_design = defaultDesign;
  refuseUnsafeOutput(scenario, scenario_path, options, "-o", false);
  const SimulateResult result = simulate(scenario, options, log);
  return {0, summaryJson(result, scenario, io::dataFileLabel(scenario_path), output)};
}

// The files the stages read: the shipped scenarios and designs, or in quick mode their compressed variants
// written into inputs/; and the bench's design configuration (its road model) in every mode.
struct StageInputs {
  std::map<std::string, std::string> scenario;  // name -> path given to simulate
  std::string banded_config, vertex_config, vertex_shown, bench_vehicle;
};

StageInputs writeInputs(Reproduction& r, const ReproduceOptions& options) {
  // A shipped file by its folder and name, from the data directories (never the source tree).
  const auto shippedPath = [&](const std::string& folder, const std::string& name) {
    if (!options.data_dir.empty()) return (fs::path(options.data_dir) / folder / (name + ".toml")).string();
    return io::resolveDataFile(folder, name, folder == "scenarios" ? "scenario" : "design configuration");
  };
  const fs::path dir = r.paper().dir;
  StageInputs in;
  for (const char* name : {"bench-identification", "paper-sim", "paper-appendix-a", "paper-bench"}) {
    const std::string shipped = shippedPath("scenarios", name);
    if (options.quick) {
      fs::create_directories(dir / "inputs");
      const std::string text = quickScenario(shipped);
      const std::string relative = std::string("inputs/") + name + ".toml";
      io::writeFileAtomically(r.path(relative), [&](std::ostream& o) { o << text; });
      in.scenario[name] = r.path(relative);
      r.paper().shown[name] = relative;
    } else {
      in.scenario[name] = shipped;
      r.paper().shown[name] = std::string("scenarios/") + name + ".toml";
    }
  }
  const int points = options.quick ? kQuickPoints : 0;
  fs::create_directories(dir / "inputs");
  in.vertex_config = shippedPath("designs", "paper-vertex");
  in.vertex_shown = "designs/paper-vertex.toml";
  if (options.quick) {
    const std::string a = designConfig(shippedPath("designs", "default"), points, 0.0, "the default design, coarse verification grid (--quick)");
    const std::string b = designConfig(in.vertex_config, points, 0.0, "the paper's vertex design, coarse verification grid (--quick)");
    io::writeFileAtomically(r.path("inputs/design-default.toml"), [&](std::ostream& o) { o << a; });
    io::writeFileAtomically(r.path("inputs/design-paper-vertex.toml"), [&](std::ostream& o) { o << b; });
    in.banded_config = r.path("inputs/design-default.toml");
    in.vertex_config = r.path("inputs/design-paper-vertex.toml");
    in.vertex_shown = "inputs/design-paper-vertex.toml";
  }
  // The bench's observer road model: the scenario's sine, off by its observer.road_frequency_error.
  const toml::table bench = toml::parse_file(in.scenario["paper-bench"]);
  const double bench_model_hz = bench["road"]["frequency"].value<double>().value_or(0.0) *
                                (1.0 + bench["observer"]["road_frequency_error"].value<double>().value_or(0.0));
  in.bench_vehicle = bench["vehicle"].value<std::string>().value_or("soben-car");
  const std::string bench_text = designConfig(shippedPath("designs", "default"), points, bench_model_hz,
                                              "the default design with the road model of " + r.paper().shown["paper-bench"]);
  io::writeFileAtomically(r.path("inputs/design-bench.toml"), [&](std::ostream& o) { o << bench_text; });
  return in;
}

// Stages 1-5: the three designs and the two analyses (Figs 6-7, the verification).
void runDesignStages(Reproduction& r, const StageInputs& in, bool quick) {
  r.run("design", std::string("lpvfe design") + (quick ? " --config inputs/design-default.toml" : "") + " -o gains.toml --json > design.json",
        "design.json", [&](std::ostream& log) { return designStage({"soben-car", in.banded_config, r.path("gains.toml"), false, ""}, log); });
  r.run("design paper-vertex", "lpvfe design --config " + in.vertex_shown + " -o gains-paper-vertex.toml --json > design-paper-vertex.json",
        "design-paper-vertex.json",
        [&](std::ostream& log) { return designStage({"soben-car", in.vertex_config, r.path("gains-paper-vertex.toml"), false, ""}, log); });
  r.run("design bench", "lpvfe design --vehicle " + in.bench_vehicle + " --config inputs/design-bench.toml -o gains-bench.toml --json > design-bench.json",
        "design-bench.json", [&](std::ostream& log) {
          return designStage({in.bench_vehicle, r.path("inputs/design-bench.toml"), r.path("gains-bench.toml"), false, ""}, log);
        });
  const int points = quick ? kQuickPoints : lpv::kDefaultVerificationPoints;
  const std::string points_flag = quick ? " --points " + std::to_string(kQuickPoints) : "";
  r.run("analyze", "lpvfe analyze gains.toml --out analysis" + points_flag + " --json > analysis.json", "analysis.json",
        [&](std::ostream& log) { return analyzeStage(r.path("gains.toml"), {r.path("analysis"), points}, log); });
  r.run("analyze paper-vertex", "lpvfe analyze gains-paper-vertex.toml --out analysis-paper-vertex" + points_flag +
        " --json > analysis-paper-vertex.json", "analysis-paper-vertex.json",
        [&](std::ostream& log) { return analyzeStage(r.path("gains-paper-vertex.toml"), {r.path("analysis-paper-vertex"), points}, log); },
        {1});
}

// Stages 6-10: Fig 3's bench identification, and the three scenarios.
void runScenarioStages(Reproduction& r, const StageInputs& in, bool quick) {
  const auto& shown = r.paper().shown;
  r.run("simulate bench-identification", "lpvfe simulate " + shown.at("bench-identification") +
        " -o bench-identification.csv --json > bench-identification.json", "bench-identification.json",
        [&](std::ostream& log) { return simulateStage(in.scenario.at("bench-identification"), "", r.path("bench-identification.csv"), log); });
  const std::string cutoff_flag = quick ? " --derivative-cutoff " + report::formatNumber(kQuickCutoff) : "";
  r.run("identify", "lpvfe identify --data bench-identification.csv -o identified-damper.toml --fit-csv identify-fit.csv" +
        cutoff_flag + " --json > identify.json", "identify.json", [&](std::ostream& log) {
          IdentifyOptions o;
          o.data = r.path("bench-identification.csv");
          o.output = r.path("identified-damper.toml");
          o.fit_csv = r.path("identify-fit.csv");
          if (quick) o.derivative_cutoff = kQuickCutoff;
          return StageOutcome{0, summaryJson(identify(o, log), o.data)};
        });
  for (const auto& [name, gains] : {std::pair<std::string, std::string>{"paper-sim", "gains.toml"},
                                    std::pair<std::string, std::string>{"paper-appendix-a", "gains.toml"},
                                    std::pair<std::string, std::string>{"paper-bench", "gains-bench.toml"}}) {
    r.run("simulate " + name, "lpvfe simulate " + shown.at(name) + " --gains " + gains + " -o " + name + ".csv --json > " + name + ".json",
          name + ".json", [&](std::ostream& log) { return simulateStage(in.scenario.at(name), r.path(gains), r.path(name + ".csv"), log); });
  }
}

// Issue 13's experiment (docs/control.md, "The experiment"): every controller on the bench scenario (full vehicle) and ISO 8608
// class C at a full car's 30 and 60 km/h (Froude-scaled), healthy, with one damper at 50 % uncompensated, and
// fault-tolerant, written as ftc.json and shown as a table on the page. A step inside the scenario stages
// (it does not change the stage count); 6 s runs, 4.5 s with --quick (the verdict reads degraded after about
// 2.5 s: the 2 s metrics window then sees the tolerant mode at work).
void runFtcExperimentStep(Reproduction& r, const StageInputs& in, bool quick) {
  const auto step_start = std::chrono::steady_clock::now();
  std::ofstream step_log(r.path("logs/ftc-experiment.log"));
  step_log << "$ (library) control::runFtcExperiment with gains.toml\n";
  const io::GainsFile gains = loadGains(r.path("gains.toml"), false, "reproduce", step_log, nullptr);
  const std::string vehicle = io::loadScenario(in.scenario.at("paper-sim")).vehicle;  // the corner the paper simulates
  const std::string bench_vehicle = io::loadScenario(in.scenario.at("paper-bench")).vehicle;  // the bench's full vehicle
  const std::vector<control::FtcRow> rows = control::runFtcExperiment(vehicle, gains, quick ? 4.5 : 6.0, bench_vehicle);
  const io::Json table = control::ftcJson(rows);
  io::writeFileAtomically(r.path("ftc.json"), [&](std::ostream& o) { o << table.dump(2) << "\n"; });
  r.paper().summaries["ftc.json"] = table;
  step_log << rows.size() << " rows written to ftc.json\n";
  // The report's figure of the experiment (figFTC): one case's three runs over time. ISO class C at 30 km/h
  // under skyhook: the road where the fault costs road holding and the tolerant mode has something to win
  // back (docs/control.md). Every 2nd sample (500 Hz still resolves the ~15 Hz wheel hop; half the file).
  const auto roads = control::ftcRoads();
  const auto iso30 = std::find_if(roads.begin(), roads.end(), [](const control::FtcRoad& road) { return road.label == "iso-c-30kmh"; });
  if (iso30 == roads.end()) throw std::logic_error("reproduce: control::ftcRoads has no iso-c-30kmh road");
  const control::ClosedLoopSpec spec =
      control::ftcQuarterCarSpec(*iso30, control::ControlLaw::kSkyhook, vehicle, gains, quick ? 4.5 : 6.0);
  const io::TimeSeries traces =
      control::ftcTraceSeries(control::runFtcTraces(spec, gains), "ftc experiment (iso-c-30kmh, skyhook)", 2);
  io::writeTimeSeries(traces, r.path("ftc-iso-c-30.csv"));
  step_log << "iso-c-30kmh / skyhook: healthy, faulty and tolerant traces written to ftc-iso-c-30.csv ("
           << traces.rows() << " rows)\n";
  r.record("ftc experiment", "control::runFtcExperiment (gains.toml) -> ftc.json, ftc-iso-c-30.csv", since(step_start));
  r.paper().stages.back().log = "logs/ftc-experiment.log";
}

// reproduce.json: the mode, every stage and figure; what the page reads its stage times from.
io::Json reproduceJson(const report::PaperRun& paper, const std::vector<report::PaperFigure>& figures,
                       const ReproduceOptions& options, double seconds_before_report) {
  io::Json run;
  run["lpvfe"] = kVersion;
  run["mode"] = options.quick ? "quick" : "full";
  run["out"] = options.out;
  run["quick_duration"] = options.quick ? io::Json(kQuickDuration) : io::Json(nullptr);
  run["verification_points"] = options.quick ? kQuickPoints : lpv::kDefaultVerificationPoints;
  run["seconds_before_report"] = seconds_before_report;
  io::Json stage_list = io::Json::array();
  for (const report::PaperStage& s : paper.stages) {
    stage_list.push_back({{"name", s.name}, {"command", s.command}, {"seconds", s.seconds}, {"status", s.status},
                          {"log", s.log}, {"summary", s.summary_file}});
  }
  run["stages"] = stage_list;
  run["figures"] = report::figureListJson(figures);
  run["table"] = "table3.csv";
  return run;
}

void printClosingTable(const report::PaperRun& paper, std::ostream& log) {
  log << "\nreproduce: " << std::left << std::setw(32) << "stage" << std::right << std::setw(9) << "time (s)" << "  result\n";
  for (const report::PaperStage& s : paper.stages) {
    std::ostringstream t;
    t << std::fixed << std::setprecision(2) << s.seconds;
    log << "reproduce: " << std::left << std::setw(32) << s.name << std::right << std::setw(9) << t.str() << "  "
        << shortResult(paper, s) << "\n";
  }
}

}  // namespace

io::Json reproduce(const ReproduceOptions& options, std::ostream& log) {
  const auto start = std::chrono::steady_clock::now();
  const std::string gnuplot = report::findGnuplot();  // before any work: a missing gnuplot fails at once
  report::StagedDirectory directory(options.out);
  const fs::path dir = directory.staging();
  fs::create_directories(dir / "logs");
  fs::create_directories(dir / "figures");
  Reproduction r(dir, log);
  r.paper().quick = options.quick;
  log << "reproduce: " << (options.quick ? "--quick (scenarios compressed to a few seconds: a fast look)" : "full run")
      << " into " << options.out << " (staged in " << dir.string() << ")\n";
  const StageInputs inputs = writeInputs(r, options);
  runDesignStages(r, inputs, options.quick);
  runScenarioStages(r, inputs, options.quick);
  runFtcExperimentStep(r, inputs, options.quick);

  // 11: figures.
  r.progress("figures");
  const auto figures_start = std::chrono::steady_clock::now();
  const std::vector<report::PaperFigure> figures = report::drawPaperFigures(r.paper(), gnuplot);
  r.record("figures", "gnuplot figures/<fig>.gp (for each figure)", since(figures_start));
  // 12: the report. reproduce.json first (the page reads its stage times from it), index.html last.
  r.progress("report");
  const auto report_start = std::chrono::steady_clock::now();
  io::Json run = reproduceJson(r.paper(), figures, options, since(start));
  r.paper().summaries["reproduce.json"] = run;
  io::writeFileAtomically(r.path("reproduce.json"), [&](std::ostream& o) { o << run.dump(2) << "\n"; });
  report::writePaperPage(r.paper(), figures, run);
  r.record("report", "index.html from the JSON summaries", since(report_start));
  directory.commit();

  printClosingTable(r.paper(), log);
  log << "reproduce: " << figures.size() << " figures and Table 3 in " << since(start) << " s; open "
      << (fs::path(options.out) / "index.html").string() << "\n";
  run["seconds"] = since(start);
  run["index"] = (fs::path(options.out) / "index.html").string();
  return run;
}

}  // namespace lpvfe::workflow
