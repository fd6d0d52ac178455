// lpvfe reproduce [--out DIR] [--quick] [--json]: every figure and table of the paper from one command.
// Runs, in-process (command_api.h), the same stages a user would type:
//   design (banded, the default), design (paper-vertex), design (bench road model), analyze x2,
//   simulate bench-identification + identify (Fig 3), simulate paper-sim (Figs 8-11),
//   simulate paper-appendix-a (Figs A.16-A.18), simulate paper-bench (Figs 12-15), figures, report
// and writes each stage's JSON summary (design.json, analysis.json, paper-sim.json, ...), its log
// (logs/<stage>.log), each figure as figures/<fig>.{png,svg,csv,gp}, table3.csv, reproduce.json and last
// index.html, whose every number is read from those JSON summaries (report/html.h, data-src cells).
// Paths inside the summaries are relative to DIR. DIR appears complete or not at all
// (report/staged_directory.h). --quick compresses every scenario to kQuickDuration seconds, verifies on
// kQuickPoints frozen rho values and fixes identify's derivative filter: a fast look, said so on the page.
#include <toml++/toml.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include "command_api.h"
#include "commands.h"
#include "lpvfe/error.h"
#include "lpvfe/io/atomic_file.h"
#include "lpvfe/io/json.h"
#include "lpvfe/io/time_series.h"
#include "lpvfe/report/gnuplot.h"
#include "lpvfe/report/html.h"
#include "lpvfe/report/run_figures.h"
#include "lpvfe/report/staged_directory.h"
#include "lpvfe/version.h"

namespace lpvfe::cli {
namespace {

namespace fs = std::filesystem;
using report::escapeHtml;
using report::jsonCell;

constexpr double kQuickDuration = 5.0;  // s, every scenario in --quick
constexpr int kQuickPoints = 21;        // frozen rho values of the verification in --quick
constexpr double kQuickCutoff = 100.0;  // Hz: identify's z_def_dot filter in --quick (no search over cutoffs)
constexpr int kStageCount = 12;

struct ReproduceOptions {
  std::string out = "out/paper";
  bool quick = false;
  bool json = false;
};

double since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string sourcePath(const std::string& relative) { return (fs::path(LPVFE_SOURCE_DIR) / relative).string(); }

// JSON pointer token escaping (RFC 6901).
std::string token(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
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

// Redirects std::cout and std::cerr for the lifetime of the object.
class StreamCapture {
 public:
  StreamCapture(std::ostream& out_target, std::ostream& err_target)
      : out_(std::cout.rdbuf(out_target.rdbuf())), err_(std::cerr.rdbuf(err_target.rdbuf())) {}
  ~StreamCapture() {
    std::cout.rdbuf(out_);
    std::cerr.rdbuf(err_);
  }
  StreamCapture(const StreamCapture&) = delete;
  StreamCapture& operator=(const StreamCapture&) = delete;

 private:
  std::streambuf* out_;
  std::streambuf* err_;
};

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
  text << "# Quick variant of " << path << " written by lpvfe reproduce --quick: every time scaled by " << k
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
  text << "# Written by lpvfe reproduce: " << why << (base.empty() ? std::string() : " (from " + base + ")") << ".\n" << root << "\n";
  return text.str();
}

struct Stage {
  std::string name;
  std::string command;  // the equivalent shell command, relative to the report directory
  double seconds = 0.0;
  std::string status;
  std::string log;
  std::string summary_file;  // "" if none
};

class Reproduction {
 public:
  Reproduction(const ReproduceOptions& options, const fs::path& staging)
      : options_(options), dir_(staging), prefix_(staging.string() + "/"), start_(std::chrono::steady_clock::now()) {}

  std::string path(const std::string& relative) const { return (dir_ / relative).string(); }
  const io::Json& summary(const std::string& file) const { return summaries_.at(file); }
  bool hasSummary(const std::string& file) const { return summaries_.count(file) != 0; }
  const std::vector<Stage>& stages() const { return stages_; }
  double elapsed() const { return since(start_); }

  // Runs one stage with stdout captured (its JSON summary) and stderr into logs/<name>.log.
  // `accepted` lists the non-zero exit codes that are a finding, not a failure.
  void run(const std::string& name, const std::string& command, const std::string& summary_file,
           const std::function<int()>& body, std::vector<int> accepted = {}) {
    progress(name);
    Stage stage{name, command, 0.0, "ok", "logs/" + fileName(name) + ".log", summary_file};
    const auto stage_start = std::chrono::steady_clock::now();
    std::ostringstream out;
    std::ofstream log(path(stage.log));
    log << "$ " << command << "\n";
    int code = 0;
    try {
      StreamCapture capture(out, log);
      code = body();
    } catch (const std::exception& error) {
      log << "error: " << error.what() << "\n";
      log.close();
      std::cerr << "reproduce: stage '" << name << "' failed; its log ends:\n" << tail(path(stage.log), 12);
      throw;
    }
    log.close();
    stage.seconds = since(stage_start);
    if (code != 0) {
      const bool finding = std::find(accepted.begin(), accepted.end(), code) != accepted.end();
      if (!finding) {
        std::cerr << "reproduce: stage '" << name << "' exited with " << code << "; its log ends:\n" << tail(path(stage.log), 12);
        throw std::runtime_error("stage '" + name + "' failed (exit code " + std::to_string(code) + "; see " + stage.log + ")");
      }
      stage.status = "exit " + std::to_string(code) + " (expected: see the log)";
    }
    if (!summary_file.empty()) {
      io::Json json;
      try {
        json = io::Json::parse(out.str());
      } catch (const std::exception& error) {
        throw std::runtime_error("stage '" + name + "' did not print one JSON object: " + error.what());
      }
      relativize(json, prefix_);
      io::writeFileAtomically(path(summary_file), [&](std::ostream& o) { o << json.dump(2) << "\n"; });
      summaries_[summary_file] = json;
    }
    stages_.push_back(stage);
  }

  void progress(const std::string& name) {
    ++index_;
    std::cerr << "reproduce: [" << index_ << "/" << kStageCount << "] " << name << " (" << std::fixed << std::setprecision(1)
              << elapsed() << " s elapsed)\n"
              << std::defaultfloat << std::setprecision(6);
  }
  // A stage done outside run() (figures, report).
  void record(const std::string& name, const std::string& command, double seconds) {
    stages_.push_back({name, command, seconds, "ok", "", ""});
  }
  void addSummary(const std::string& file, const io::Json& json) { summaries_[file] = json; }

  static std::string fileName(std::string name) {
    for (char& c : name) {
      if (c == ' ') c = '-';
    }
    return name;
  }

 private:
  ReproduceOptions options_;
  fs::path dir_;
  std::string prefix_;
  std::chrono::steady_clock::time_point start_;
  std::vector<Stage> stages_;
  std::map<std::string, io::Json> summaries_;
  int index_ = 0;
};

// ---- figures ------------------------------------------------------------------------------------------

struct FigureEntry {
  std::string id;       // file stem: fig03 ...
  std::string label;    // "Fig. 3"
  std::string caption;  // the paper's caption
  std::string section;  // where in the paper
  std::string what;     // what is drawn (HTML)
  std::vector<std::string> stages;  // commands that made it
  std::string metrics;  // HTML tables
  std::string differs;  // HTML: where it differs from the paper, and why
  std::string png;      // path of the rendered PNG
};

io::TimeSeries sigmaTable(const io::TimeSeries& banded, const io::TimeSeries& vertex) {
  io::TimeSeries table;
  table.source = "sigma";
  table.add("omega_rad_s", banded.column("omega"));
  auto addDb = [&table](const io::TimeSeries& from, const std::string& prefix) {
    for (std::size_t c = 0; c < from.names.size(); ++c) {
      if (from.names[c] == "omega") continue;
      std::vector<double> db = from.columns[c];
      for (double& v : db) v = v > 0.0 ? 20.0 * std::log10(v) : std::nan("");
      table.add(prefix + from.names[c] + "_dB", db);
    }
  };
  addDb(banded, "banded_");
  if (vertex.column("omega") == banded.column("omega")) addDb(vertex, "vertex_");
  return table;
}

report::PlotJob sigmaFigure(const io::TimeSeries& table, const std::string& id, const std::string& title,
                            const std::string& label, double bound, const std::string& bound_title) {
  report::PlotJob job;
  job.figure.name = id;
  job.figure.title = title;
  job.figure.x_column = "omega_rad_s";
  job.figure.x_label = "frequency omega (rad/s)";
  job.figure.log_x = true;
  job.data = table;
  for (const auto& [prefix, design] : {std::pair<std::string, std::string>{"banded_", "banded design (default)"},
                                       std::pair<std::string, std::string>{"vertex_", "paper-vertex design"}}) {
    report::Panel panel;
    panel.y_label = label;
    panel.title = design;
    for (const std::string& column : table.names) {
      if (column.rfind(prefix, 0) != 0) continue;
      std::string rho = column.substr(prefix.size() + 4);  // after "rho_"
      rho = rho.substr(0, rho.size() - 3);                   // before "_dB"
      panel.curves.push_back({column, "rho = " + rho + " N", report::Curve::Style::kSignal});
    }
    if (std::isfinite(bound) && bound > 0.0) panel.lines.push_back({20.0 * std::log10(bound), bound_title});
    if (!panel.curves.empty()) job.figure.panels.push_back(panel);
  }
  return job;
}

std::string estimatorTable(const io::Json& summary, const std::string& file) {
  std::ostringstream t;
  t << "<table><tr><th>estimator</th><th>rmse</th><th>bias_end</th><th>settle_time (s)</th><th>detect_delay (s)</th>"
       "<th>false_alarms</th></tr>\n";
  if (summary.contains("estimators")) {
    for (const auto& [name, metrics] : summary["estimators"].items()) {
      t << "<tr><td>" << escapeHtml(name) << "</td>";
      for (const char* key : {"rmse", "bias_end", "settle_time", "detect_delay", "false_alarms"}) {
        t << jsonCell(summary, file, "/estimators/" + token(name) + "/" + key);
      }
      t << "</tr>\n";
    }
  }
  t << "</table>\n<p class=\"files\">From <code>" << escapeHtml(file)
    << "</code>. rmse over the metrics window; bias_end = mean(alpha_hat - alpha) over its last fifth; settle_time "
       "from the last fault change until |alpha_hat - alpha| stays within 0.05; detect_delay from the fault onset to "
       "the first alarm; false_alarms before the onset (docs/interfaces.md). \"-\": not reached.</p>\n";
  return t.str();
}

std::string runFacts(const io::Json& summary, const std::string& file) {
  std::ostringstream t;
  t << "<table><tr><th>duration (s)</th><th>dt (s)</th><th>samples</th><th>wall time (s)</th></tr><tr>"
    << jsonCell(summary, file, "/duration") << jsonCell(summary, file, "/dt") << jsonCell(summary, file, "/samples")
    << jsonCell(summary, file, "/wall_time") << "</tr></table>\n";
  return t.str();
}

std::string sigmaPeaks(const io::Json& analysis, const std::string& file, const std::string& key) {
  std::ostringstream t;
  t << "<table><tr><th>rho (N)</th><th>status</th><th>peak sigma_max</th></tr>\n";
  if (analysis.contains(key)) {
    for (std::size_t i = 0; i < analysis[key].size(); ++i) {
      const std::string base = "/" + key + "/" + std::to_string(i);
      t << "<tr>" << jsonCell(analysis, file, base + "/rho") << jsonCell(analysis, file, base + "/status")
        << (analysis[key][i].contains("peak") ? jsonCell(analysis, file, base + "/peak") : std::string("<td>no curve</td>"))
        << "</tr>\n";
    }
  }
  t << "</table>\n";
  return t.str();
}

std::string verificationTable(const io::Json& analysis, const std::string& file) {
  const std::pair<const char*, const char*> columns[] = {
      {"points", "frozen rho checked"}, {"failures_in_scope", "failures where guaranteed"},
      {"failures_out_of_scope", "failures elsewhere"}, {"guarantee_holds", "guarantee holds"},
      {"worst_abscissa_in_scope", "worst max Re(eig) in scope (1/s)"}, {"worst_h2_in_scope", "worst ||T_nu||_2 in scope"},
      {"worst_hinf_in_scope", "worst ||T_dw||_inf in scope (1/m)"}};
  std::ostringstream head, row;
  for (const auto& [key, title] : columns) {
    const std::string pointer = std::string("/verification/") + key;
    if (!analysis.contains(io::Json::json_pointer(pointer))) continue;  // design.json has no guarantee_holds
    head << "<th>" << title << "</th>";
    row << jsonCell(analysis, file, pointer);
  }
  std::ostringstream t;
  t << "<table><tr>" << head.str() << "</tr><tr>" << row.str() << "</tr></table>\n";
  return t.str();
}

std::string commandList(const std::vector<std::string>& commands) {
  std::string text = "<pre>";
  for (const std::string& c : commands) text += escapeHtml(c) + "\n";
  return text + "</pre>\n";
}

std::string shortResult(const Reproduction& r, const Stage& stage) {
  if (stage.summary_file.empty() || !r.hasSummary(stage.summary_file)) return stage.status;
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

std::string paperCaption(const std::string& text) { return "<p class=\"paper\">Paper: “" + escapeHtml(text) + "”</p>"; }

int runReproduce(const ReproduceOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const std::string gnuplot = report::findGnuplot();  // before any work: a missing gnuplot fails at once
  report::StagedDirectory directory(options.out);
  const fs::path dir = directory.staging();
  fs::create_directories(dir / "logs");
  fs::create_directories(dir / "figures");
  Reproduction r(options, dir);
  const bool quick = options.quick;
  std::cerr << "reproduce: " << (quick ? "--quick (scenarios compressed to a few seconds: a fast look)" : "full run")
            << " into " << options.out << " (staged in " << dir.string() << ")\n";

  // Inputs: the shipped files, or their quick variants written into inputs/.
  std::map<std::string, std::string> scenario;  // name -> path given to simulate
  std::map<std::string, std::string> shown;     // name -> path shown in the report
  for (const char* name : {"bench-identification", "paper-sim", "paper-appendix-a", "paper-bench"}) {
    const std::string shipped = sourcePath(std::string("scenarios/") + name + ".toml");
    if (quick) {
      fs::create_directories(dir / "inputs");
      const std::string text = quickScenario(shipped);
      const std::string relative = std::string("inputs/") + name + ".toml";
      io::writeFileAtomically(r.path(relative), [&](std::ostream& o) { o << text; });
      scenario[name] = r.path(relative);
      shown[name] = relative;
    } else {
      scenario[name] = shipped;
      shown[name] = std::string("scenarios/") + name + ".toml";
    }
  }
  const int points = quick ? kQuickPoints : 0;
  fs::create_directories(dir / "inputs");
  std::string banded_config, vertex_config = sourcePath("designs/paper-vertex.toml"), vertex_shown = "designs/paper-vertex.toml";
  if (quick) {
    const std::string a = designConfig(sourcePath("designs/default.toml"), points, 0.0, "the default design, coarse verification grid (--quick)");
    const std::string b = designConfig(vertex_config, points, 0.0, "the paper's vertex design, coarse verification grid (--quick)");
    io::writeFileAtomically(r.path("inputs/design-default.toml"), [&](std::ostream& o) { o << a; });
    io::writeFileAtomically(r.path("inputs/design-paper-vertex.toml"), [&](std::ostream& o) { o << b; });
    banded_config = r.path("inputs/design-default.toml");
    vertex_config = r.path("inputs/design-paper-vertex.toml");
    vertex_shown = "inputs/design-paper-vertex.toml";
  }
  // The bench's observer road model: the scenario's sine, off by its observer.road_frequency_error.
  const toml::table bench = toml::parse_file(scenario["paper-bench"]);
  const double bench_model_hz = bench["road"]["frequency"].value<double>().value_or(0.0) *
                                (1.0 + bench["observer"]["road_frequency_error"].value<double>().value_or(0.0));
  const std::string bench_vehicle = bench["vehicle"].value<std::string>().value_or("soben-car");
  const std::string bench_text = designConfig(sourcePath("designs/default.toml"), points, bench_model_hz,
                                              "the default design with the road model of " + shown["paper-bench"]);
  io::writeFileAtomically(r.path("inputs/design-bench.toml"), [&](std::ostream& o) { o << bench_text; });

  // 1-3: designs.
  r.run("design", std::string("lpvfe design") + (quick ? " --config inputs/design-default.toml" : "") + " -o gains.toml --json > design.json",
        "design.json", [&] { return runDesign({"soben-car", banded_config, r.path("gains.toml"), true}); });
  r.run("design paper-vertex", "lpvfe design --config " + vertex_shown + " -o gains-paper-vertex.toml --json > design-paper-vertex.json",
        "design-paper-vertex.json", [&] { return runDesign({"soben-car", vertex_config, r.path("gains-paper-vertex.toml"), true}); });
  r.run("design bench", "lpvfe design --vehicle " + bench_vehicle + " --config inputs/design-bench.toml -o gains-bench.toml --json > design-bench.json",
        "design-bench.json", [&] { return runDesign({bench_vehicle, r.path("inputs/design-bench.toml"), r.path("gains-bench.toml"), true}); });
  // 4-5: analyses (Figs 6-7, the verification).
  const int analyze_points = quick ? kQuickPoints : 1001;
  const std::string points_flag = quick ? " --points " + std::to_string(kQuickPoints) : "";
  r.run("analyze", "lpvfe analyze gains.toml --out analysis" + points_flag + " --json > analysis.json", "analysis.json",
        [&] { return runAnalyze({r.path("gains.toml"), r.path("analysis"), analyze_points, true}); });
  r.run("analyze paper-vertex", "lpvfe analyze gains-paper-vertex.toml --out analysis-paper-vertex" + points_flag +
        " --json > analysis-paper-vertex.json", "analysis-paper-vertex.json",
        [&] { return runAnalyze({r.path("gains-paper-vertex.toml"), r.path("analysis-paper-vertex"), analyze_points, true}); },
        {1});
  // 6-7: Fig 3.
  r.run("simulate bench-identification", "lpvfe simulate " + shown["bench-identification"] +
        " -o bench-identification.csv --json > bench-identification.json", "bench-identification.json",
        [&] { return runSimulate({scenario["bench-identification"], "", r.path("bench-identification.csv"), true}); });
  const std::string cutoff_flag = quick ? " --derivative-cutoff " + report::formatNumber(kQuickCutoff) : "";
  r.run("identify", "lpvfe identify --data bench-identification.csv -o identified-damper.toml --fit-csv identify-fit.csv" +
        cutoff_flag + " --json > identify.json", "identify.json", [&] {
          IdentifyOptions o;
          o.data = r.path("bench-identification.csv");
          o.output = r.path("identified-damper.toml");
          o.fit_csv = r.path("identify-fit.csv");
          if (quick) o.derivative_cutoff = kQuickCutoff;
          o.json = true;
          return runIdentify(o);
        });
  // 8-10: the scenarios.
  r.run("simulate paper-sim", "lpvfe simulate " + shown["paper-sim"] + " --gains gains.toml -o paper-sim.csv --json > paper-sim.json",
        "paper-sim.json", [&] { return runSimulate({scenario["paper-sim"], r.path("gains.toml"), r.path("paper-sim.csv"), true}); });
  r.run("simulate paper-appendix-a", "lpvfe simulate " + shown["paper-appendix-a"] +
        " --gains gains.toml -o paper-appendix-a.csv --json > paper-appendix-a.json", "paper-appendix-a.json",
        [&] { return runSimulate({scenario["paper-appendix-a"], r.path("gains.toml"), r.path("paper-appendix-a.csv"), true}); });
  r.run("simulate paper-bench", "lpvfe simulate " + shown["paper-bench"] + " --gains gains-bench.toml -o paper-bench.csv --json > paper-bench.json",
        "paper-bench.json", [&] { return runSimulate({scenario["paper-bench"], r.path("gains-bench.toml"), r.path("paper-bench.csv"), true}); });

  // 11: figures.
  r.progress("figures");
  const auto figures_start = std::chrono::steady_clock::now();
  const io::Json& design = r.summary("design.json");
  const io::Json& vertex = r.summary("design-paper-vertex.json");
  const io::TimeSeries sim = io::readTimeSeries(r.path("paper-sim.csv"));
  const io::TimeSeries appendix = io::readTimeSeries(r.path("paper-appendix-a.csv"));
  const io::TimeSeries bench_run = io::readTimeSeries(r.path("paper-bench.csv"));
  std::vector<std::pair<report::PlotJob, FigureEntry>> plots;
  const std::string quick_note = quick ? " (--quick: compressed in time; a fast look, not the paper's run)" : "";
  const std::vector<std::string> sim_cmd = {r.stages()[0].command, r.stages()[7].command};
  const std::vector<std::string> app_cmd = {r.stages()[0].command, r.stages()[8].command};
  const std::vector<std::string> bench_cmd = {r.stages()[2].command, r.stages()[9].command};
  {  // Fig 3: a window of two seconds in the middle of the record, across a duty change.
    const io::TimeSeries fit = io::readTimeSeries(r.path("identify-fit.csv"));
    const auto& t = fit.column("t");
    const double mid = 0.5 * (t.front() + t.back()), half = std::min(1.0, 0.5 * (t.back() - t.front()));
    io::TimeSeries window;
    window.source = fit.source;
    for (const char* name : {"t", "F_measured", "F_model"}) {
      std::vector<double> values;
      const auto& column = fit.column(name);
      for (std::size_t i = 0; i < t.size(); ++i) {
        if (t[i] >= mid - half && t[i] <= mid + half) values.push_back(column[i]);
      }
      window.add(name, values);
    }
    report::PlotJob job;
    job.figure = {"fig03", "Fig. 3: ER damper force, model vs (simulated) bench data", "t", "time t (s)", false, std::nullopt,
                  {report::makePanel("damper force (N)", {{"F_measured", "force sensor (simulated bench)", report::Curve::Style::kThin},
                                                      {"F_model", "identified model, eqs (12)-(16)", report::Curve::Style::kSignal}})},
                  1100, 360};
    job.data = window;
    const io::Json& id = r.summary("identify.json");
    std::ostringstream m;
    m << "<table><tr><th>fit (%)</th><th>nrmse</th><th>rmse (N)</th><th>samples</th><th>iterations</th></tr><tr>"
      << jsonCell(id, "identify.json", "/fit_percent") << jsonCell(id, "identify.json", "/nrmse")
      << jsonCell(id, "identify.json", "/rmse") << jsonCell(id, "identify.json", "/samples")
      << jsonCell(id, "identify.json", "/iterations") << "</tr></table>\n"
      << "<table><tr><th>parameter</th><th>identified</th><th>unit</th><th>true (prior, Table 2)</th><th>std error</th><th>identifiable</th></tr>\n";
    if (id.contains("parameters")) {
      for (const auto& [name, p] : id["parameters"].items()) {
        const std::string base = "/parameters/" + token(name);
        m << "<tr><td>" << escapeHtml(name) << "</td>" << jsonCell(id, "identify.json", base + "/estimate")
          << jsonCell(id, "identify.json", base + "/unit") << jsonCell(id, "identify.json", base + "/prior")
          << jsonCell(id, "identify.json", base + "/standard_error") << jsonCell(id, "identify.json", base + "/identifiable") << "</tr>\n";
      }
    }
    m << "</table>\n";
    plots.push_back({job, {"fig03", "Fig. 3", "Electro Rheological Damper Force: Model vs. Real Data", "Section 2.7",
                           "The force a (simulated) force sensor measures on the bench and the force of the damper model "
                           "identified from that log, over a two-second window in the middle of the record" + quick_note + ".",
                           {r.stages()[5].command, r.stages()[6].command}, m.str(),
                           "The paper's bench data are not public (docs/paper-notes.md 4.7): the “measured” force here is the simulated "
                           "Soben-car corner on a simulated road rig (" + shown["bench-identification"] +
                           ") with force-sensor noise, and the model is the one <code>lpvfe identify</code> fits to it. The "
                           "comparison shows the identification, not the paper's experiment.", ""}});
  }
  {  // Figs 6-7.
    const io::TimeSeries road_b = io::readTimeSeries(r.path("analysis/sigma_road_error.csv"));
    const io::TimeSeries road_v = io::readTimeSeries(r.path("analysis-paper-vertex/sigma_road_error.csv"));
    const io::TimeSeries noise_b = io::readTimeSeries(r.path("analysis/sigma_noise.csv"));
    const io::TimeSeries noise_v = io::readTimeSeries(r.path("analysis-paper-vertex/sigma_noise.csv"));
    const double gamma_inf = design.value("gamma_inf", std::nan(""));
    report::PlotJob f6 = sigmaFigure(sigmaTable(road_b, road_v), "fig06", "Fig. 6: e_alpha from the road error dw, frozen rho",
                                     "sigma_max of T_e_alpha,dw (dB re 1/m)", gamma_inf, "gamma_inf bound (banded)");
    report::PlotJob f7 = sigmaFigure(sigmaTable(noise_b, noise_v), "fig07", "Fig. 7: e_alpha from the noise nu, frozen rho",
                                     "sigma_max of T_e_alpha,nu (dB)", std::nan(""), "");
    const io::Json& a = r.summary("analysis.json");
    const io::Json& av = r.summary("analysis-paper-vertex.json");
    const std::vector<std::string> cmds = {r.stages()[0].command, r.stages()[1].command, r.stages()[3].command, r.stages()[4].command};
    const std::string differs_common =
        "The paper plots its vertex design at rho = {rho_min, -10, 0, 10, rho_max}. Here both designs are shown: the "
        "default banded design holds alpha for |rho| &lt; rho_eps (the curve there has no meaning and is left out, "
        "see the status column) and the paper's vertex design, whose alpha mode is unobservable at rho = 0 (an "
        "eigenvalue at exactly 0, docs/paper-notes.md 4.1: no finite curve). The levels depend on noise weights and units the "
        "paper does not state (docs/paper-notes.md 3), so the dB values are not expected to match the paper's.";
    plots.push_back({f6, {"fig06", "Fig. 6", "Estimation Error Frequency Plot - H_inf Bounds on Disturbance", "Section 4",
                          "sigma_max of the frozen transfer from the road-model error dw to e_alpha, in dB, for the "
                          "figure's rho values; the dashed line is the banded design's gamma_inf.",
                          cmds, "<h3>Banded design</h3>" + sigmaPeaks(a, "analysis.json", "figure_6") +
                                    "<h3>Paper-vertex design</h3>" + sigmaPeaks(av, "analysis-paper-vertex.json", "figure_6"),
                          differs_common, ""}});
    plots.push_back({f7, {"fig07", "Fig. 7", "Estimation Error Frequency Plot - H_2 Bounds on Noise", "Section 4",
                          "sigma_max of the frozen transfer from the measurement and road-model noise nu to e_alpha, in dB.",
                          cmds, "<h3>Banded design</h3>" + sigmaPeaks(a, "analysis.json", "figure_7") +
                                    "<h3>Paper-vertex design</h3>" + sigmaPeaks(av, "analysis-paper-vertex.json", "figure_7"),
                          differs_common, ""}});
  }
  {  // Figs 8-11.
    report::PlotJob f8;
    f8.figure.name = "fig08";
    f8.figure.title = "Fig. 8: simulation scenario, PWM duty and road profile";
    f8.data = report::pickColumns(sim, {{"d_c", "d_c_percent", 100.0}, {"z_r", "z_r_mm", 1e3}}, report::kMaxPlotRows);
    f8.figure.panels = {report::makePanel("PWM duty d_c (%)", {{"d_c_percent", "d_c", report::Curve::Style::kSteps}}),
                        report::makePanel("road height w = z_r (mm)", {{"z_r_mm", "z_r", report::Curve::Style::kThin}})};
    const std::string scen = "From <code>" + escapeHtml(shown["paper-sim"]) + "</code>" + quick_note + ".";
    const io::Json& s = r.summary("paper-sim.json");
    const std::string sim_differs =
        "The paper's vehicle model, road amplitude and frequency are not given. This is the nonlinear Soben-car corner "
        "(docs/paper-notes.md 1) on the sine road the scenario file documents (chosen so that the damper does not stick: "
        "docs/paper-notes.md 4.4); the fault is the paper's ramp and the observer's road model is 15 % off, as in Sec 5.1.";
    plots.push_back({f8, {"fig08", "Fig. 8", "Simulation Scenario: PWM signal and Road Profile Disturbance", "Section 5.1",
                          "The duty cycle d_c (steps of a control law) and the road profile w. " + scen, sim_cmd,
                          runFacts(s, "paper-sim.json"), sim_differs, ""}});
    plots.push_back({report::forceFigure(sim, "", "fig09", "Fig. 9: faulty and fault-free damper force", false),
                     {"fig09", "Fig. 9", "Faulty and Fault-Free (ideal) ER Damper Force", "Section 5.1",
                      "F_ER of a fault-free damper (the model's state) and the delivered u_f = alpha F_ER. " + scen, sim_cmd,
                      runFacts(s, "paper-sim.json"), sim_differs, ""}});
    plots.push_back({report::outputsFigure(sim, "", "fig10", "Fig. 10: measured outputs and deflection velocity"),
                     {"fig10", "Fig. 10", "Measured Outputs and Deflection Velocity", "Section 5.1",
                      "The noisy measurements z_def and z_s'' and the deflection rate. " + scen, sim_cmd,
                      runFacts(s, "paper-sim.json"),
                      sim_differs + " The rate drawn is the simulation's true z_def_dot; the estimators derive their own "
                                    "from z_def online.", ""}});
    plots.push_back({report::alphaFigure(sim, "", "fig11", "Fig. 11: fault estimation, alpha and alpha_hat"),
                     {"fig11", "Fig. 11", "Simulation of Fault Estimation", "Section 5.1",
                      "alpha and the estimates of the LPV observer and of the baselines the scenario names. " + scen, sim_cmd,
                      estimatorTable(s, "paper-sim.json"),
                      sim_differs + " The paper shows only its observer; the baselines the scenario names (sliding mode, "
                                    "EKF) are added for comparison.", ""}});
  }
  {  // Figs 12-15.
    const io::Json& b = r.summary("paper-bench.json");
    const std::string scen = "From <code>" + escapeHtml(shown["paper-bench"]) + "</code>, front-left corner" + quick_note + ".";
    const std::string bench_differs =
        "The paper's experiment is on a real 1/5 car test bench whose data are not public (docs/paper-notes.md 4.7). This is a "
        "simulation of the full vehicle (four corners, pitch and roll), scaled from the paper's 120 km/h and 20 mm "
        "bumps as the scenario file explains, with one quarter-car observer per corner (Remark 4). It shows what the "
        "method does on such a vehicle, not the paper's measurements.";
    report::PlotJob f12;
    f12.figure.name = "fig12";
    f12.figure.title = "Fig. 12: road profile at the front-left corner";
    f12.data = report::pickColumns(bench_run, {{"z_r_fl", "z_r_fl_mm", 1e3}}, report::kMaxPlotRows);
    f12.figure.panels = {report::makePanel("road height z_r (mm)", {{"z_r_fl_mm", "z_r front-left", report::Curve::Style::kThin}})};
    plots.push_back({f12, {"fig12", "Fig. 12", "Experimental Validation Scenario: Road Profile", "Section 5.2",
                           "The road height under the front-left wheel. " + scen, bench_cmd, runFacts(b, "paper-bench.json"),
                           bench_differs, ""}});
    plots.push_back({report::forceFigure(bench_run, "_fl", "fig13", "Fig. 13: PWM duty and damper force", true),
                     {"fig13", "Fig. 13", "Experimental Validation Scenario: PWM Signal", "Section 5.2",
                      "The expected (fault-free) and the delivered damper force, and the duty cycle (fixed, as in the "
                      "paper). " + scen, bench_cmd, runFacts(b, "paper-bench.json"),
                      bench_differs + " The paper mimics the fault with the PWM signal (eq 19, <code>lpvfe mimic</code>); "
                                      "here the fault acts on the simulated damper directly, through its first-order response.", ""}});
    plots.push_back({report::outputsFigure(bench_run, "_fl", "fig14", "Fig. 14: measured outputs"),
                     {"fig14", "Fig. 14", "Experimental Validation Scenario: Measured Outputs", "Section 5.2",
                      "z_def and z_s'' with sensor noise, and the deflection rate (simulation truth). " + scen, bench_cmd,
                      runFacts(b, "paper-bench.json"), bench_differs, ""}});
    report::PlotJob f15 = report::alphaFigure(bench_run, "_fl", "fig15", "Fig. 15: fault estimation");
    {
      std::vector<report::Pick> picks{{"alpha_fl", "alpha", 1.0}};
      report::Panel others;
      others.y_label = "alpha_hat lpv, healthy corners (-)";
      for (const char* corner : {"fl", "fr", "rl", "rr"}) {
        const std::string column = std::string("alpha_hat_lpv_") + corner;
        picks.push_back({column, column, 1.0});
        if (std::string(corner) != "fl" && bench_run.has(column)) others.curves.push_back({column, std::string("alpha_hat ") + corner, report::Curve::Style::kThin});
      }
      for (const std::string& e : report::runEstimators(bench_run, "_fl")) {
        if (e != "lpv") picks.push_back({"alpha_hat_" + e + "_fl", "alpha_hat_" + e, 1.0});
      }
      f15.data = report::pickColumns(bench_run, picks, report::kMaxPlotRows);
      for (report::Curve& c : f15.figure.panels.front().curves) {
        if (c.column == "alpha_hat_lpv") c.column = "alpha_hat_lpv_fl";
      }
      if (!others.curves.empty()) f15.figure.panels.push_back(others);
    }
    plots.push_back({f15, {"fig15", "Fig. 15", "Experimental Validation: ER Damper Fault Estimation", "Section 5.2",
                           "Top: alpha of the faulty front-left damper and its estimate. Bottom: the estimates of the three "
                           "healthy corners, which show the pitch and roll coupling of Remark 4. " + scen, bench_cmd,
                           estimatorTable(b, "paper-bench.json"), bench_differs, ""}});
  }
  {  // Figs A.16-A.18.
    const io::Json& s = r.summary("paper-appendix-a.json");
    const std::string scen = "From <code>" + escapeHtml(shown["paper-appendix-a"]) + "</code>" + quick_note + ".";
    const std::string differs =
        "Same vehicle, road and duty steps as Figs 8-11 (see there), with the paper's single step fault. The "
        "sliding-mode baseline is lpvfe's implementation of the reconstruction the paper cites (Alwi, Edwards and "
        "Marcos 2012), tuned for this corner; the paper gives no tuning.";
    plots.push_back({report::forceFigure(appendix, "", "figA16", "Fig. A.16: faulty and fault-free damper force", false),
                     {"figA16", "Fig. A.16", "Simulation Comparison: Faulty and Fault-Free (ideal) ER Damper Force", "Appendix A",
                      "F_ER of a fault-free damper and the delivered u_f = alpha F_ER. " + scen, app_cmd,
                      runFacts(s, "paper-appendix-a.json"), differs, ""}});
    plots.push_back({report::outputsFigure(appendix, "", "figA17", "Fig. A.17: measured outputs and deflection velocity"),
                     {"figA17", "Fig. A.17", "Simulation Comparison: Measured Outputs and Deflection Velocity", "Appendix A",
                      "z_def, z_s'' and the deflection rate (simulation truth). " + scen, app_cmd,
                      runFacts(s, "paper-appendix-a.json"), differs, ""}});
    plots.push_back({report::alphaFigure(appendix, "", "figA18", "Fig. A.18: LPV observer vs sliding-mode reconstruction"),
                     {"figA18", "Fig. A.18", "Simulation of Fault Estimation Comparison to Sliding-Mode Approach", "Appendix A",
                      "alpha, the LPV observer's alpha_hat and the sliding-mode estimate. " + scen, app_cmd,
                      estimatorTable(s, "paper-appendix-a.json"), differs, ""}});
  }
  io::Json figure_list = io::Json::array();
  for (auto& [job, entry] : plots) {
    if (job.figure.panels.empty()) throw std::runtime_error(entry.label + ": the run has none of the columns it draws");
    const report::RenderedFigure files = report::renderFigure(job.figure, job.data, r.path("figures"), gnuplot);
    entry.png = files.png;
    figure_list.push_back({{"id", entry.id}, {"label", entry.label}, {"png", "figures/" + entry.id + ".png"},
                           {"svg", "figures/" + entry.id + ".svg"}, {"csv", "figures/" + entry.id + ".csv"},
                           {"script", "figures/" + entry.id + ".gp"}});
  }
  // Table 3.
  const std::string table3 = [&] {
    std::ostringstream t;
    t << "quantity,paper,banded,paper_vertex\n"
      << "gamma_h2 (trace N),0.0659," << design.value("trace_n", std::nan("")) << "," << vertex.value("trace_n", std::nan("")) << "\n"
      << "gamma_inf (1/m),0.2532," << design.value("gamma_inf", std::nan("")) << "," << vertex.value("gamma_inf", std::nan("")) << "\n";
    return t.str();
  }();
  io::writeFileAtomically(r.path("table3.csv"), [&](std::ostream& o) { o << std::setprecision(17) << table3; });
  r.record("figures", "gnuplot figures/<fig>.gp (for each figure)", since(figures_start));

  // 12: the report. reproduce.json first (the page reads its stage times from it), index.html last.
  r.progress("report");
  const auto report_start = std::chrono::steady_clock::now();
  io::Json run;
  run["lpvfe"] = kVersion;
  run["mode"] = quick ? "quick" : "full";
  run["out"] = options.out;
  run["quick_duration"] = quick ? io::Json(kQuickDuration) : io::Json(nullptr);
  run["verification_points"] = analyze_points;
  run["seconds_before_report"] = since(start);
  io::Json stage_list = io::Json::array();
  for (const Stage& s : r.stages()) {
    stage_list.push_back({{"name", s.name}, {"command", s.command}, {"seconds", s.seconds}, {"status", s.status},
                          {"log", s.log}, {"summary", s.summary_file}});
  }
  run["stages"] = stage_list;
  run["figures"] = figure_list;
  run["table"] = "table3.csv";
  r.addSummary("reproduce.json", run);
  io::writeFileAtomically(r.path("reproduce.json"), [&](std::ostream& o) { o << run.dump(2) << "\n"; });

  std::ostringstream body;
  body << "<h1>lpvfe reproduce: the paper's figures and tables</h1>\n"
       << "<p>“Fault Estimation for Automotive Electro-Rheological Dampers: LPV-based Observer Approach”, every "
          "figure and table reproduced by <code>lpvfe reproduce" << (quick ? " --quick" : "") << "</code> (lpvfe "
       << escapeHtml(kVersion) << "). Each figure is shown beside the paper's caption, with what was run to make it, "
          "its numbers (read from the JSON summaries in this directory: each number's cell names its source) and where "
          "it differs from the paper, and why.</p>\n";
  if (quick) {
    body << "<p class=\"note\"><b>--quick</b>: every scenario compressed in time (its length is in the table "
            "below; inputs/ holds the files run) and the designs verified on a coarse grid: a fast look, not the "
            "paper's runs. Run <code>lpvfe reproduce</code> for the real thing.</p>\n";
  }
  body << "<h2>What was run</h2>\n<table><tr><th>stage</th><th>equivalent command (in this directory)</th><th>time (s)</th>"
          "<th>status</th><th>log</th></tr>\n";
  for (std::size_t i = 0; i < stage_list.size(); ++i) {
    const std::string base = "/stages/" + std::to_string(i);
    const Stage& s = r.stages()[i];
    body << "<tr><td>" << escapeHtml(s.name) << "</td><td><code>" << escapeHtml(s.command) << "</code></td>"
         << jsonCell(run, "reproduce.json", base + "/seconds", 3) << jsonCell(run, "reproduce.json", base + "/status") << "<td>"
         << (s.log.empty() ? std::string("-") : "<a href=\"" + escapeHtml(s.log) + "\">" + escapeHtml(s.log) + "</a>") << "</td></tr>\n";
  }
  body << "</table>\n<table><tr><th>mode</th><th>verification points</th><th>" << (quick ? "scenario length (s)</th><th>" : "")
       << "wall time before this page (s)</th></tr><tr>" << jsonCell(run, "reproduce.json", "/mode")
       << jsonCell(run, "reproduce.json", "/verification_points")
       << (quick ? jsonCell(run, "reproduce.json", "/quick_duration") : std::string())
       << jsonCell(run, "reproduce.json", "/seconds_before_report", 3) << "</tr></table>\n";

  body << "<h2>The design's guarantees</h2>\n";
  for (const auto& [file, title] : {std::pair<std::string, std::string>{"design.json", "Banded design (default, used by Figs 8-11 and A.16-A.18)"},
                                    std::pair<std::string, std::string>{"design-paper-vertex.json", "Paper-vertex design (the paper's)"},
                                    std::pair<std::string, std::string>{"design-bench.json", "Banded design for the bench's road model (Figs 12-15)"}}) {
    const io::Json& d = r.summary(file);
    body << "<h3>" << escapeHtml(title) << "</h3>\n<table><tr><th>guarantee</th>" << jsonCell(d, file, "/guarantee")
         << "</tr></table>\n<table><tr><th>scheduling</th><th>rho_max (N)</th><th>rho_eps (N)</th><th>decay rate beta (1/s)</th>"
            "<th>trace(N)</th><th>gamma_inf (1/m)</th><th>solver</th></tr><tr>"
         << jsonCell(d, file, "/scheduling") << jsonCell(d, file, "/rho_max") << jsonCell(d, file, "/rho_eps")
         << jsonCell(d, file, "/decay_rate") << jsonCell(d, file, "/trace_n") << jsonCell(d, file, "/gamma_inf")
         << jsonCell(d, file, "/solver/status") << "</tr></table>\n";
    const std::string analysis_file = file == "design.json" ? "analysis.json" : file == "design-paper-vertex.json" ? "analysis-paper-vertex.json" : "";
    const std::string& source = analysis_file.empty() ? file : analysis_file;
    body << "<p>Independent verification on frozen rho (<code>" << escapeHtml(source) << "</code>):</p>\n"
         << verificationTable(r.summary(source), source);
  }
  body << "<p>What each design guarantees and why the paper's vertex design does not guarantee what the paper claims: "
          "docs/synthesis.md. A failure outside the design's scope is not a broken guarantee.</p>\n";

  body << "<h2 id=\"table3\">Table 3: LMI solutions</h2>\n" << paperCaption("LMI Solutions")
       << "<table><tr><th>quantity</th><th>paper (MATLAB, YALMIP, SDPT3)</th><th>banded design</th><th>paper-vertex design</th></tr>\n"
       << "<tr><td>gamma_H2 = trace(N)</td><td class=\"paper\">0.0659</td>" << jsonCell(design, "design.json", "/trace_n")
       << jsonCell(vertex, "design-paper-vertex.json", "/trace_n") << "</tr>\n<tr><td>gamma_inf (1/m)</td><td class=\"paper\">0.2532</td>"
       << jsonCell(design, "design.json", "/gamma_inf") << jsonCell(vertex, "design-paper-vertex.json", "/gamma_inf")
       << "</tr>\n<tr><td>solver iterations</td><td class=\"paper\">-</td>" << jsonCell(design, "design.json", "/solver/iterations")
       << jsonCell(vertex, "design-paper-vertex.json", "/solver/iterations") << "</tr>\n</table>\n"
       << "<p class=\"files\">Data: <a href=\"table3.csv\">table3.csv</a>. Made by:</p>" << commandList({r.stages()[0].command, r.stages()[1].command})
       << "<p class=\"diff\"><b>Differs from the paper:</b> the digits are not expected to match (docs/paper-notes.md 3). The paper "
          "does not state its noise weights B_nu and D_nu, its road model, decay rate, the unit of dw or any margin; "
          "trace(N) scales with the square of the noise weights, gamma_inf with the unit of dw, and the fixed gamma_inf "
          "level is a free choice (every level > 0 is reachable; lpvfe picks the smallest whose trace(N) is at most twice its minimum, docs/synthesis.md). The paper-vertex column "
          "is the paper's formulation; the banded column is the design lpvfe uses.</p>\n";

  for (const auto& [job, entry] : plots) {
    body << "<h2 id=\"" << entry.id << "\">" << escapeHtml(entry.label) << " <small>(" << escapeHtml(entry.section) << ")</small></h2>\n"
         << report::figureBlock(entry.png, "figures/" + entry.id, entry.label,
                                paperCaption(entry.caption) + "<p>" + entry.what + "</p>")
         << "<h3>What was run</h3>\n" << commandList(entry.stages) << "<h3>Numbers</h3>\n" << entry.metrics
         << "<p class=\"diff\"><b>Differs from the paper:</b> " << entry.differs << "</p>\n";
  }
  const std::string page = report::htmlPage("lpvfe reproduce", body.str());
  io::writeFileAtomically(r.path("index.html"), [&](std::ostream& o) { o << page; });
  r.record("report", "index.html from the JSON summaries", since(report_start));
  directory.commit();

  // Closing summary.
  std::cerr << "\nreproduce: " << std::left << std::setw(32) << "stage" << std::right << std::setw(9) << "time (s)" << "  result\n";
  for (const Stage& s : r.stages()) {
    std::ostringstream t;
    t << std::fixed << std::setprecision(2) << s.seconds;
    std::cerr << "reproduce: " << std::left << std::setw(32) << s.name << std::right << std::setw(9) << t.str() << "  "
              << shortResult(r, s) << "\n";
  }
  std::cerr << "reproduce: " << plots.size() << " figures and Table 3 in " << since(start) << " s; open "
            << (fs::path(options.out) / "index.html").string() << "\n";
  if (options.json) {
    run["seconds"] = since(start);
    run["index"] = (fs::path(options.out) / "index.html").string();
    std::cout << io::toJsonLine(run) << "\n";
  }
  return 0;
}

}  // namespace

void registerReproduce(CLI::App& app) {
  static ReproduceOptions options;
  auto* sub = app.add_subcommand("reproduce", "Every figure and table of the paper: plots, data and an HTML report");
  sub->add_option("--out", options.out, "output directory (replaced as a whole at the end)")->capture_default_str();
  sub->add_flag("--quick", options.quick, "shortened scenarios and a coarse verification grid: a fast look");
  sub->add_flag("--json", options.json, "print a one-line JSON summary on stdout");
  addCommand(sub, [] { return guarded("reproduce", &options.json, [] { return runReproduce(options); }); });
}

}  // namespace lpvfe::cli
