// The paper's figures and page drawn from a reproduction's outputs. See paper_report.h.
#include "lpvfe/report/paper_report.h"

#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "lpvfe/io/atomic_file.h"
#include "lpvfe/report/gnuplot.h"
#include "lpvfe/report/html.h"
#include "lpvfe/report/run_figures.h"
#include "lpvfe/version.h"

namespace lpvfe::report {
namespace {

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

// A figure to draw and its entry on the page.
using FigureJob = std::pair<PlotJob, PaperFigure>;

// The three runs the figures draw, read once.
struct PaperSeries {
  io::TimeSeries sim, appendix, bench;
};

std::string quickNote(const PaperRun& run) {
  return run.quick ? " (--quick: compressed in time; a fast look, not the paper's run)" : "";
}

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

PlotJob sigmaFigure(const io::TimeSeries& table, const std::string& id, const std::string& title,
                            const std::string& label, double bound, const std::string& bound_title) {
  PlotJob job;
  job.figure.name = id;
  job.figure.title = title;
  job.figure.x_column = "omega_rad_s";
  job.figure.x_label = "frequency omega (rad/s)";
  job.figure.log_x = true;
  job.data = table;
  for (const auto& [prefix, design] : {std::pair<std::string, std::string>{"banded_", "banded design (default)"},
                                       std::pair<std::string, std::string>{"vertex_", "paper-vertex design"}}) {
    Panel panel;
    panel.y_label = label;
    panel.title = design;
    for (const std::string& column : table.names) {
      if (column.rfind(prefix, 0) != 0) continue;
      std::string rho = column.substr(prefix.size() + 4);  // after "rho_"
      rho = rho.substr(0, rho.size() - 3);                   // before "_dB"
      panel.curves.push_back({column, "rho = " + rho + " N", Curve::Style::kSignal});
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

std::string paperCaption(const std::string& text) { return "<p class=\"paper\">Paper: “" + escapeHtml(text) + "”</p>"; }

// Fig 3: the identified damper model against the (simulated) bench force.
void fig03(const PaperRun& run, std::vector<FigureJob>& plots) {
  const std::string quick_note = quickNote(run);
  const io::TimeSeries fit = io::readTimeSeries(run.path("identify-fit.csv"));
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
  PlotJob job;
  job.figure = {"fig03", "Fig. 3: ER damper force, model vs (simulated) bench data", "t", "time t (s)", false, std::nullopt,
                {makePanel("damper force (N)", {{"F_measured", "force sensor (simulated bench)", Curve::Style::kThin},
                                                    {"F_model", "identified model, eqs (12)-(16)", Curve::Style::kSignal}})},
                1100, 360};
  job.data = window;
  const io::Json& id = run.summary("identify.json");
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
                         {run.stages[5].command, run.stages[6].command}, m.str(),
                         "The paper's bench data are not public (docs/paper-notes.md 4.7): the “measured” force here is the simulated "
                         "Soben-car corner on a simulated road rig (" + run.shown.at("bench-identification") +
                         ") with force-sensor noise, and the model is the one <code>lpvfe identify</code> fits to it. The "
                         "comparison shows the identification, not the paper's experiment.", ""}});
}

// Figs 6-7: the frozen-rho frequency curves of both designs.
void figs06to07(const PaperRun& run, std::vector<FigureJob>& plots) {
  const io::Json& design = run.summary("design.json");
  const io::TimeSeries road_b = io::readTimeSeries(run.path("analysis/sigma_road_error.csv"));
  const io::TimeSeries road_v = io::readTimeSeries(run.path("analysis-paper-vertex/sigma_road_error.csv"));
  const io::TimeSeries noise_b = io::readTimeSeries(run.path("analysis/sigma_noise.csv"));
  const io::TimeSeries noise_v = io::readTimeSeries(run.path("analysis-paper-vertex/sigma_noise.csv"));
  const double gamma_inf = design.value("gamma_inf", std::nan(""));
  PlotJob f6 = sigmaFigure(sigmaTable(road_b, road_v), "fig06", "Fig. 6: e_alpha from the road error dw, frozen rho",
                                   "sigma_max of T_e_alpha,dw (dB re 1/m)", gamma_inf, "gamma_inf bound (banded)");
  PlotJob f7 = sigmaFigure(sigmaTable(noise_b, noise_v), "fig07", "Fig. 7: e_alpha from the noise nu, frozen rho",
                                   "sigma_max of T_e_alpha,nu (dB)", std::nan(""), "");
  const io::Json& a = run.summary("analysis.json");
  const io::Json& av = run.summary("analysis-paper-vertex.json");
  const std::vector<std::string> cmds = {run.stages[0].command, run.stages[1].command, run.stages[3].command, run.stages[4].command};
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

// Figs 8-11: the simulation scenario.
void figs08to11(const PaperRun& run, const PaperSeries& series, std::vector<FigureJob>& plots) {
  const io::TimeSeries& sim = series.sim;
  const std::string quick_note = quickNote(run);
  const std::vector<std::string> sim_cmd = {run.stages[0].command, run.stages[7].command};
  PlotJob f8;
  f8.figure.name = "fig08";
  f8.figure.title = "Fig. 8: simulation scenario, PWM duty and road profile";
  f8.data = pickColumns(sim, {{"d_c", "d_c_percent", 100.0}, {"z_r", "z_r_mm", 1e3}}, kMaxPlotRows);
  f8.figure.panels = {makePanel("PWM duty d_c (%)", {{"d_c_percent", "d_c", Curve::Style::kSteps}}),
                      makePanel("road height w = z_r (mm)", {{"z_r_mm", "z_r", Curve::Style::kThin}})};
  const std::string scen = "From <code>" + escapeHtml(run.shown.at("paper-sim")) + "</code>" + quick_note + ".";
  const io::Json& s = run.summary("paper-sim.json");
  const std::string sim_differs =
      "The paper's vehicle model, road amplitude and frequency are not given. This is the nonlinear Soben-car corner "
      "(docs/paper-notes.md 1) on the sine road the scenario file documents (chosen so that the damper does not stick: "
      "docs/paper-notes.md 4.4); the fault is the paper's ramp and the observer's road model is 15 % off, as in Sec 5.1.";
  plots.push_back({f8, {"fig08", "Fig. 8", "Simulation Scenario: PWM signal and Road Profile Disturbance", "Section 5.1",
                        "The duty cycle d_c (steps of a control law) and the road profile w. " + scen, sim_cmd,
                        runFacts(s, "paper-sim.json"), sim_differs, ""}});
  plots.push_back({forceFigure(sim, "", "fig09", "Fig. 9: faulty and fault-free damper force", false),
                   {"fig09", "Fig. 9", "Faulty and Fault-Free (ideal) ER Damper Force", "Section 5.1",
                    "F_ER of a fault-free damper (the model's state) and the delivered u_f = alpha F_ER. " + scen, sim_cmd,
                    runFacts(s, "paper-sim.json"), sim_differs, ""}});
  plots.push_back({outputsFigure(sim, "", "fig10", "Fig. 10: measured outputs and deflection velocity"),
                   {"fig10", "Fig. 10", "Measured Outputs and Deflection Velocity", "Section 5.1",
                    "The noisy measurements z_def and z_s'' and the deflection rate. " + scen, sim_cmd,
                    runFacts(s, "paper-sim.json"),
                    sim_differs + " The rate drawn is the simulation's true z_def_dot; the estimators derive their own "
                                  "from z_def online.", ""}});
  plots.push_back({alphaFigure(sim, "", "fig11", "Fig. 11: fault estimation, alpha and alpha_hat"),
                   {"fig11", "Fig. 11", "Simulation of Fault Estimation", "Section 5.1",
                    "alpha and the estimates of the LPV observer and of the baselines the scenario names. " + scen, sim_cmd,
                    estimatorTable(s, "paper-sim.json"),
                    sim_differs + " The paper shows only its observer; the baselines the scenario names (sliding mode, "
                                  "EKF) are added for comparison.", ""}});
}

// Figs 12-15: the full-vehicle bench scenario, front-left corner.
void figs12to15(const PaperRun& run, const PaperSeries& series, std::vector<FigureJob>& plots) {
  const io::TimeSeries& bench_run = series.bench;
  const std::string quick_note = quickNote(run);
  const std::vector<std::string> bench_cmd = {run.stages[2].command, run.stages[9].command};
  const io::Json& b = run.summary("paper-bench.json");
  const std::string scen = "From <code>" + escapeHtml(run.shown.at("paper-bench")) + "</code>, front-left corner" + quick_note + ".";
  const std::string bench_differs =
      "The paper's experiment is on a real 1/5 car test bench whose data are not public (docs/paper-notes.md 4.7). This is a "
      "simulation of the full vehicle (four corners, pitch and roll), scaled from the paper's 120 km/h and 20 mm "
      "bumps as the scenario file explains, with one quarter-car observer per corner (Remark 4). It shows what the "
      "method does on such a vehicle, not the paper's measurements.";
  PlotJob f12;
  f12.figure.name = "fig12";
  f12.figure.title = "Fig. 12: road profile at the front-left corner";
  f12.data = pickColumns(bench_run, {{"z_r_fl", "z_r_fl_mm", 1e3}}, kMaxPlotRows);
  f12.figure.panels = {makePanel("road height z_r (mm)", {{"z_r_fl_mm", "z_r front-left", Curve::Style::kThin}})};
  plots.push_back({f12, {"fig12", "Fig. 12", "Experimental Validation Scenario: Road Profile", "Section 5.2",
                         "The road height under the front-left wheel. " + scen, bench_cmd, runFacts(b, "paper-bench.json"),
                         bench_differs, ""}});
  plots.push_back({forceFigure(bench_run, "_fl", "fig13", "Fig. 13: PWM duty and damper force", true),
                   {"fig13", "Fig. 13", "Experimental Validation Scenario: PWM Signal", "Section 5.2",
                    "The expected (fault-free) and the delivered damper force, and the duty cycle (fixed, as in the "
                    "paper). " + scen, bench_cmd, runFacts(b, "paper-bench.json"),
                    bench_differs + " The paper mimics the fault with the PWM signal (eq 19, <code>lpvfe mimic</code>); "
                                    "here the fault acts on the simulated damper directly, through its first-order response.", ""}});
  plots.push_back({outputsFigure(bench_run, "_fl", "fig14", "Fig. 14: measured outputs"),
                   {"fig14", "Fig. 14", "Experimental Validation Scenario: Measured Outputs", "Section 5.2",
                    "z_def and z_s'' with sensor noise, and the deflection rate (simulation truth). " + scen, bench_cmd,
                    runFacts(b, "paper-bench.json"), bench_differs, ""}});
  PlotJob f15 = alphaFigure(bench_run, "_fl", "fig15", "Fig. 15: fault estimation");
  {
    std::vector<Pick> picks{{"alpha_fl", "alpha", 1.0}};
    Panel others;
    others.y_label = "alpha_hat lpv, healthy corners (-)";
    for (const char* corner : {"fl", "fr", "rl", "rr"}) {
      const std::string column = std::string("alpha_hat_lpv_") + corner;
      picks.push_back({column, column, 1.0});
      if (std::string(corner) != "fl" && bench_run.has(column)) others.curves.push_back({column, std::string("alpha_hat ") + corner, Curve::Style::kThin});
    }
    for (const std::string& e : runEstimators(bench_run, "_fl")) {
      if (e != "lpv") picks.push_back({"alpha_hat_" + e + "_fl", "alpha_hat_" + e, 1.0});
    }
    f15.data = pickColumns(bench_run, picks, kMaxPlotRows);
    for (Curve& c : f15.figure.panels.front().curves) {
      if (c.column == "alpha_hat_lpv") c.column = "alpha_hat_lpv_fl";
    }
    if (!others.curves.empty()) f15.figure.panels.push_back(others);
  }
  plots.push_back({f15, {"fig15", "Fig. 15", "Experimental Validation: ER Damper Fault Estimation", "Section 5.2",
                         "Top: alpha of the faulty front-left damper and its estimate. Bottom: the estimates of the three "
                         "healthy corners, which show the pitch and roll coupling of Remark 4. " + scen, bench_cmd,
                         estimatorTable(b, "paper-bench.json"), bench_differs, ""}});
}

// Not in the paper: issue 13's experiment over time, one case (ftc-iso-c-30.csv, written by reproduce's ftc
// step beside ftc.json): healthy, faulty and fault-tolerant runs overlaid. Absent when the run has no such file.
void figFtc(const PaperRun& run, std::vector<FigureJob>& plots) {
  if (!run.summaries.count("ftc.json")) return;
  const io::TimeSeries traces = io::readTimeSeries(run.path("ftc-iso-c-30.csv"));
  PlotJob job;
  job.figure.name = "figFTC";
  job.figure.title = "Fault-tolerant control: ISO 8608 class C at 30 km/h (Froude-scaled), skyhook, damper at 50 %";
  job.data = pickColumns(traces,
                         {{"tyre_force_h", "tyre_force_h", 1.0}, {"tyre_force_f", "tyre_force_f", 1.0}, {"tyre_force_t", "tyre_force_t", 1.0},
                          {"zs_ddot_h", "zs_ddot_h", 1.0}, {"zs_ddot_f", "zs_ddot_f", 1.0}, {"zs_ddot_t", "zs_ddot_t", 1.0},
                          {"alpha", "alpha", 1.0}, {"alpha_hat_t", "alpha_hat_t", 1.0}, {"alpha_used_t", "alpha_used_t", 1.0}},
                         kMaxPlotRows);
  // Faulty and tolerant first (they differ), healthy thin on top as the reference.
  job.figure.panels = {
      makePanel("dynamic tyre force (N)", {{"tyre_force_f", "faulty", Curve::Style::kSignal},
                                           {"tyre_force_t", "tolerant", Curve::Style::kSignal},
                                           {"tyre_force_h", "healthy", Curve::Style::kThin}}),
      makePanel("body acceleration z_s'' (m/s^2)", {{"zs_ddot_f", "faulty", Curve::Style::kSignal},
                                                     {"zs_ddot_t", "tolerant", Curve::Style::kSignal},
                                                     {"zs_ddot_h", "healthy", Curve::Style::kThin}}),
      makePanel("alpha, tolerant run (-)", {{"alpha", "alpha (true)", Curve::Style::kTruth},
                                            {"alpha_hat_t", "alpha_hat", Curve::Style::kSignal},
                                            {"alpha_used_t", "alpha_used", Curve::Style::kSteps}})};
  job.figure.panels.back().y_range = std::pair<double, double>{0.0, 1.2};
  const io::Json& rows = run.summary("ftc.json");
  std::string metrics = "<p>The table of the experiment, this case's row included: <a href=\"#ftc\">above</a>.</p>\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].value("road", "") != "iso-c-30kmh" || rows[i].value("controller", "") != "skyhook") continue;
    std::ostringstream m;
    const std::string row = "/" + std::to_string(i);
    m << "<table><tr><th>metric (last 2 s)</th><th>healthy</th><th>faulty</th><th>tolerant</th></tr>\n";
    for (const char* metric : {"wk_rms", "tyre_load_ratio", "travel_used"}) {
      m << "<tr><td>" << metric << "</td>";
      for (const char* which : {"healthy", "faulty", "tolerant"}) m << jsonCell(rows, "ftc.json", row + "/" + which + "/" + metric);
      m << "</tr>\n";
    }
    m << "<tr><td>won back W_k / tyre</td><td></td>" << jsonCell(rows, "ftc.json", row + "/recovered_wk")
      << jsonCell(rows, "ftc.json", row + "/recovered_tyre") << "</tr>\n</table>\n";
    metrics = m.str();
  }
  plots.push_back(
      {job,
       {"figFTC", "Fig. FTC", "(not in the paper: issue 13's fault-tolerant control experiment)", "Issue 13",
        "One case of the experiment's table (ISO 8608 class C at a full car's 30 km/h Froude-scaled, skyhook, the "
        "damper at 50 % from t = 0): the healthy run, the faulty run uncompensated and the fault-tolerant run overlaid. "
        "Top: the corner's dynamic tyre force; middle: the body's acceleration; bottom: the true alpha, the "
        "controller's estimate alpha_hat and the alpha its duty mapping divides by (1 until the verdict reads "
        "degraded). The metrics are taken over the last 2 s" + quickNote(run) + ".",
        {run.stages[0].command, "(library) control::runFtcExperiment with gains.toml -> ftc.json, ftc-iso-c-30.csv"},
        metrics,
        "Not in the paper: fault-tolerant control is its future work. The closed loop, the laws and the roads are "
        "lpvfe's (docs/control.md, \"The experiment\").",
        ""}});
}

// Figs A.16-A.18: the comparison with the sliding-mode reconstruction.
void figsA16toA18(const PaperRun& run, const PaperSeries& series, std::vector<FigureJob>& plots) {
  const io::TimeSeries& appendix = series.appendix;
  const std::string quick_note = quickNote(run);
  const std::vector<std::string> app_cmd = {run.stages[0].command, run.stages[8].command};
  const io::Json& s = run.summary("paper-appendix-a.json");
  const std::string scen = "From <code>" + escapeHtml(run.shown.at("paper-appendix-a")) + "</code>" + quick_note + ".";
  const std::string differs =
      "Same vehicle, road and duty steps as Figs 8-11 (see there), with the paper's single step fault. The "
      "sliding-mode baseline is lpvfe's implementation of the reconstruction the paper cites (Alwi, Edwards and "
      "Marcos 2012), tuned for this corner; the paper gives no tuning.";
  plots.push_back({forceFigure(appendix, "", "figA16", "Fig. A.16: faulty and fault-free damper force", false),
                   {"figA16", "Fig. A.16", "Simulation Comparison: Faulty and Fault-Free (ideal) ER Damper Force", "Appendix A",
                    "F_ER of a fault-free damper and the delivered u_f = alpha F_ER. " + scen, app_cmd,
                    runFacts(s, "paper-appendix-a.json"), differs, ""}});
  plots.push_back({outputsFigure(appendix, "", "figA17", "Fig. A.17: measured outputs and deflection velocity"),
                   {"figA17", "Fig. A.17", "Simulation Comparison: Measured Outputs and Deflection Velocity", "Appendix A",
                    "z_def, z_s'' and the deflection rate (simulation truth). " + scen, app_cmd,
                    runFacts(s, "paper-appendix-a.json"), differs, ""}});
  plots.push_back({alphaFigure(appendix, "", "figA18", "Fig. A.18: LPV observer vs sliding-mode reconstruction"),
                   {"figA18", "Fig. A.18", "Simulation of Fault Estimation Comparison to Sliding-Mode Approach", "Appendix A",
                    "alpha, the LPV observer's alpha_hat and the sliding-mode estimate. " + scen, app_cmd,
                    estimatorTable(s, "paper-appendix-a.json"), differs, ""}});
}

// The title, what was run (every stage with its time, status and log) and the mode.
std::string introSection(const PaperRun& paper, const io::Json& run) {
  std::ostringstream body;
  body << "<h1>lpvfe reproduce: the paper's figures and tables</h1>\n"
       << "<p>“Fault Estimation for Automotive Electro-Rheological Dampers: LPV-based Observer Approach”, every "
          "figure and table reproduced by <code>lpvfe reproduce" << (paper.quick ? " --quick" : "") << "</code> (lpvfe "
       << escapeHtml(kVersion) << "). Each figure is shown beside the paper's caption, with what was run to make it, "
          "its numbers (read from the JSON summaries in this directory: each number's cell names its source) and where "
          "it differs from the paper, and why.</p>\n";
  if (paper.quick) {
    body << "<p class=\"note\"><b>--quick</b>: every scenario compressed in time (its length is in the table "
            "below; inputs/ holds the files run) and the designs verified on a coarse grid: a fast look, not the "
            "paper's runs. Run <code>lpvfe reproduce</code> for the real thing.</p>\n";
  }
  body << "<h2>What was run</h2>\n<table><tr><th>stage</th><th>equivalent command (in this directory)</th><th>time (s)</th>"
          "<th>status</th><th>log</th></tr>\n";
  for (std::size_t i = 0; i < paper.stages.size(); ++i) {
    const std::string base = "/stages/" + std::to_string(i);
    const PaperStage& s = paper.stages[i];
    body << "<tr><td>" << escapeHtml(s.name) << "</td><td><code>" << escapeHtml(s.command) << "</code></td>"
         << jsonCell(run, "reproduce.json", base + "/seconds", 3) << jsonCell(run, "reproduce.json", base + "/status") << "<td>"
         << (s.log.empty() ? std::string("-") : "<a href=\"" + escapeHtml(s.log) + "\">" + escapeHtml(s.log) + "</a>") << "</td></tr>\n";
  }
  body << "</table>\n<table><tr><th>mode</th><th>verification points</th><th>" << (paper.quick ? "scenario length (s)</th><th>" : "")
       << "wall time before this page (s)</th></tr><tr>" << jsonCell(run, "reproduce.json", "/mode")
       << jsonCell(run, "reproduce.json", "/verification_points")
       << (paper.quick ? jsonCell(run, "reproduce.json", "/quick_duration") : std::string())
       << jsonCell(run, "reproduce.json", "/seconds_before_report", 3) << "</tr></table>\n";
  return body.str();
}

// Each design's guarantee and its independent verification.
std::string guaranteesSection(const PaperRun& paper) {
  std::ostringstream body;
  body << "<h2>The design's guarantees</h2>\n";
  for (const auto& [file, title] : {std::pair<std::string, std::string>{"design.json", "Banded design (default, used by Figs 8-11 and A.16-A.18)"},
                                    std::pair<std::string, std::string>{"design-paper-vertex.json", "Paper-vertex design (the paper's)"},
                                    std::pair<std::string, std::string>{"design-bench.json", "Banded design for the bench's road model (Figs 12-15)"}}) {
    const io::Json& d = paper.summary(file);
    body << "<h3>" << escapeHtml(title) << "</h3>\n<table><tr><th>guarantee</th>" << jsonCell(d, file, "/guarantee")
         << "</tr></table>\n<table><tr><th>scheduling</th><th>rho_max (N)</th><th>rho_eps (N)</th><th>decay rate beta (1/s)</th>"
            "<th>trace(N)</th><th>gamma_inf (1/m)</th><th>solver</th></tr><tr>"
         << jsonCell(d, file, "/scheduling") << jsonCell(d, file, "/rho_max") << jsonCell(d, file, "/rho_eps")
         << jsonCell(d, file, "/decay_rate") << jsonCell(d, file, "/trace_n") << jsonCell(d, file, "/gamma_inf")
         << jsonCell(d, file, "/solver/status") << "</tr></table>\n";
    const std::string analysis_file = file == "design.json" ? "analysis.json" : file == "design-paper-vertex.json" ? "analysis-paper-vertex.json" : "";
    const std::string& source = analysis_file.empty() ? file : analysis_file;
    body << "<p>Independent verification on frozen rho (<code>" << escapeHtml(source) << "</code>):</p>\n"
         << verificationTable(paper.summary(source), source);
  }
  body << "<p>What each design guarantees and why the paper's vertex design does not guarantee what the paper claims: "
          "docs/synthesis.md. A failure outside the design's scope is not a broken guarantee.</p>\n";
  return body.str();
}

// Table 3's rows: the paper's two numbers, then what lpvfe certifies and what the independent check measures
// (docs/synthesis.md, "Table 3"), each read from a summary by JSON pointer. `paper` is "-" where the paper
// has no number.
struct Table3Row {
  const char* quantity;  // the CSV's name for it
  const char* label;     // the HTML's, with its unit
  const char* paper;
  bool from_analysis;  // in the analyze summary (else the design summary)
  const char* pointer;
};
constexpr Table3Row kTable3Rows[] = {
    {"gamma_h2 (trace N)", "gamma_H2 = trace(N): the synthesis's H2 bound, squared", "0.0659", false, "/trace_n"},
    {"gamma_inf (1/m)", "gamma_inf (1/m): the synthesis's H-inf level", "0.2532", false, "/gamma_inf"},
    {"certified_h2", "certified H2 bound of the delivered gains (a norm)", "-", false, "/certified_h2"},
    {"worst_frozen_h2", "worst frozen H2 norm in scope (SLICOT)", "-", true, "/verification/worst_h2_in_scope"},
    {"certified_hinf (1/m)", "certified H-inf bound, any rate of rho (1/m)", "-", false, "/certified_hinf"},
    {"rate_bounded_hinf (1/m)", "rate-bounded H-inf bound, one sign of rho, |rho'| <= the damper's rate (1/m)", "-", true,
     "/rate_bounded_hinf/bound"},
    {"worst_frozen_hinf (1/m)", "worst frozen H-inf norm in scope (SLICOT, 1/m)", "-", true, "/verification/worst_hinf_in_scope"},
    {"solver_iterations", "solver iterations (the final solve)", "-", false, "/solver/iterations"},
};

// Table 3's columns after the paper's: each design's summaries (design, analysis).
struct Table3Column {
  const char* design_file;
  const char* analysis_file;
  const char* file(const Table3Row& row) const { return row.from_analysis ? analysis_file : design_file; }
};
constexpr Table3Column kTable3Columns[] = {{"design.json", "analysis.json"}, {"design-paper-vertex.json", "analysis-paper-vertex.json"}};

// Table 3: the LMI solutions beside the paper's, and what each bound certifies against the measured norms.
std::string table3Section(const PaperRun& paper) {
  std::ostringstream body;
  body << "<h2 id=\"table3\">Table 3: LMI solutions</h2>\n" << paperCaption("LMI Solutions")
       << "<table><tr><th>quantity</th><th>paper (MATLAB, YALMIP, SDPT3)</th><th>banded design</th><th>paper-vertex design</th></tr>\n";
  for (const Table3Row& row : kTable3Rows) {
    body << "<tr><td>" << escapeHtml(row.label) << "</td><td class=\"paper\">" << row.paper << "</td>";
    for (const Table3Column& column : kTable3Columns) {
      const std::string file = column.file(row);
      if (!paper.summaries.count(file)) {
        body << "<td class=\"missing\">n/a</td>";
        continue;
      }
      // A bound the analysis reports as null as a whole (the paper vertex's rate-bounded one) shows that null.
      const io::Json& summary = paper.summary(file);
      const io::Json::json_pointer where(row.pointer);
      const bool null_parent = !summary.contains(where) && summary.contains(where.parent_pointer()) &&
                               summary.at(where.parent_pointer()).is_null();
      body << jsonCell(summary, file, null_parent ? where.parent_pointer().to_string() : std::string(row.pointer));
    }
    body << "</tr>\n";
  }
  body << "</table>\n"
       << "<p class=\"files\">Data: <a href=\"table3.csv\">table3.csv</a>. Made by:</p>" << commandList({paper.stages[0].command, paper.stages[1].command})
       << "<p>What each row certifies (docs/synthesis.md): trace(N) and gamma_inf are what the one Lyapunov matrix shared "
          "with the decay LMI certifies while L is chosen; the certified bounds are the delivered gains' own, each with "
          "its own Lyapunov matrix (banded: for every rho in [rho_eps, rho_max] of either sign, frozen or varying at any "
          "rate; paper vertex: at its two vertices, frozen); the rate-bounded bound uses P(rho) = P0 + theta P1 and "
          "covers rho of one sign varying no faster than the damper's force can (null for the paper-vertex design, "
          "which has no guarantee between its vertices). Every bound is at least the worst frozen norm the "
          "independent check measures in its scope.</p>\n"
       << "<p class=\"diff\"><b>Differs from the paper:</b> the digits are not expected to match (docs/paper-notes.md 3). The paper "
          "does not state its noise weights B_nu and D_nu, its road model, decay rate, the unit of dw or any margin; "
          "trace(N) scales with the square of the noise weights, gamma_inf with the unit of dw, and the fixed gamma_inf "
          "level is a free choice (every level > 0 is reachable; lpvfe picks the smallest whose trace(N) is at most twice its minimum, docs/synthesis.md). The paper-vertex column "
          "is the paper's formulation; the banded column is the design lpvfe uses.</p>\n";
  return body.str();
}

// Issue 13's table (ftc.json, docs/control.md "The experiment"): per road and controller, the metrics of the
// healthy, faulty (one damper at 50 %, uncompensated) and fault-tolerant runs and the share won back.
// Not in the paper (its future work); absent when the run has no ftc.json.
std::string ftcSection(const PaperRun& paper) {
  if (!paper.summaries.count("ftc.json")) return "";
  const io::Json& rows = paper.summary("ftc.json");
  std::ostringstream body;
  body << "<h2 id=\"ftc\">Fault-tolerant control: what a damper at 50 % costs and what alpha_hat wins back</h2>\n"
       << "<p>Not in the paper (its future work; issue 13). The Soben-car in closed loop with the LPV estimator "
          "(gains.toml) and each semi-active law, on the paper's bench scenario (the full vehicle, front-left damper; "
          "W_k of the body's heave, tyre load and travel of the front-left corner) and ISO 8608 class C at a "
          "full car's 30 and 60 km/h Froude-scaled to the 1/5 car (3.73 and 7.45 m/s, the road scaled too): healthy (h), "
          "one damper at 50 % from t = 0 uncompensated (f), and fault-tolerant (t: the duty mapped through alpha_hat). "
          "Metrics over the last 2 s" << quickNote(paper) << ". Won back = (f - t) / (f - h); n/a when the fault "
          "degrades the metric by less than 2 %. Target of the issue: at least 0.5 on both, travel_used below 1.</p>\n"
       << "<table><tr><th>road</th><th>controller</th><th>W_k rms h / f / t (m/s^2)</th><th>tyre load ratio h / f / t</th>"
          "<th>travel used h / f / t</th><th>won back W_k</th><th>won back tyre</th></tr>\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string row = "/" + std::to_string(i);
    body << "<tr><td>" << escapeHtml(rows[i].value("road", "")) << "</td><td>" << escapeHtml(rows[i].value("controller", "")) << "</td>";
    for (const char* metric : {"wk_rms", "tyre_load_ratio", "travel_used"}) {
      body << "<td><table class=\"inner\"><tr>";
      for (const char* run : {"healthy", "faulty", "tolerant"}) {
        body << jsonCell(rows, "ftc.json", row + "/" + run + "/" + metric);
      }
      body << "</tr></table></td>";
    }
    body << jsonCell(rows, "ftc.json", row + "/recovered_wk") << jsonCell(rows, "ftc.json", row + "/recovered_tyre") << "</tr>\n";
  }
  body << "</table>\n<p class=\"files\">Data: <a href=\"ftc.json\">ftc.json</a>; what the numbers mean and why the "
          "targets are or are not met: docs/control.md.</p>\n";
  return body.str();
}

// Each figure beside its caption, with what made it, its numbers and where it differs from the paper.
std::string figureSections(const std::vector<PaperFigure>& figures) {
  std::ostringstream body;
  for (const PaperFigure& entry : figures) {
    body << "<h2 id=\"" << entry.id << "\">" << escapeHtml(entry.label) << " <small>(" << escapeHtml(entry.section) << ")</small></h2>\n"
         << figureBlock(entry.png, "figures/" + entry.id, entry.label,
                                paperCaption(entry.caption) + "<p>" + entry.what + "</p>")
         << "<h3>What was run</h3>\n" << commandList(entry.stages) << "<h3>Numbers</h3>\n" << entry.metrics
         << "<p class=\"diff\"><b>Differs from the paper:</b> " << entry.differs << "</p>\n";
  }
  return body.str();
}

}  // namespace

std::string PaperRun::path(const std::string& relative) const { return dir + "/" + relative; }

const io::Json& PaperRun::summary(const std::string& file) const {
  const auto it = summaries.find(file);
  if (it == summaries.end()) throw std::runtime_error("reproduce: no summary " + file);
  return it->second;
}

std::vector<PaperFigure> drawPaperFigures(const PaperRun& run, const std::string& gnuplot) {
  const PaperSeries series{io::readTimeSeries(run.path("paper-sim.csv")), io::readTimeSeries(run.path("paper-appendix-a.csv")),
                           io::readTimeSeries(run.path("paper-bench.csv"))};
  std::vector<FigureJob> plots;
  fig03(run, plots);
  figs06to07(run, plots);
  figs08to11(run, series, plots);
  figs12to15(run, series, plots);
  figsA16toA18(run, series, plots);
  figFtc(run, plots);
  std::vector<PaperFigure> figures;
  for (auto& [job, entry] : plots) {
    if (job.figure.panels.empty()) throw std::runtime_error(entry.label + ": the run has none of the columns it draws");
    const RenderedFigure files = renderFigure(job.figure, job.data, run.path("figures"), gnuplot);
    entry.png = files.png;
    figures.push_back(entry);
  }
  // Table 3 as data: the same rows; nan where a summary has no number (a null bound, a missing file).
  const auto number = [&](const std::string& file, const char* pointer) {
    if (!run.summaries.count(file)) return std::nan("");
    const io::Json& summary = run.summary(file);
    const io::Json::json_pointer where(pointer);
    return summary.contains(where) && summary.at(where).is_number() ? summary.at(where).get<double>() : std::nan("");
  };
  std::ostringstream t;
  t << std::setprecision(17) << "quantity,paper,banded,paper_vertex\n";
  for (const Table3Row& row : kTable3Rows) {
    t << row.quantity << "," << (std::string(row.paper) == "-" ? "nan" : row.paper);
    for (const Table3Column& column : kTable3Columns) t << "," << number(column.file(row), row.pointer);
    t << "\n";
  }
  const std::string table3 = t.str();
  io::writeFileAtomically(run.path("table3.csv"), [&](std::ostream& o) { o << table3; });
  return figures;
}

io::Json figureListJson(const std::vector<PaperFigure>& figures) {
  io::Json list = io::Json::array();
  for (const PaperFigure& entry : figures) {
    list.push_back({{"id", entry.id}, {"label", entry.label}, {"png", "figures/" + entry.id + ".png"},
                    {"svg", "figures/" + entry.id + ".svg"}, {"csv", "figures/" + entry.id + ".csv"},
                    {"script", "figures/" + entry.id + ".gp"}});
  }
  return list;
}

void writePaperPage(const PaperRun& paper, const std::vector<PaperFigure>& figures, const io::Json& run) {
  const std::string body = introSection(paper, run) + guaranteesSection(paper) + table3Section(paper) + ftcSection(paper) + figureSections(figures);
  const std::string page = htmlPage("lpvfe reproduce", body);
  io::writeFileAtomically(paper.path("index.html"), [&](std::ostream& o) { o << page; });
}

}  // namespace lpvfe::report
