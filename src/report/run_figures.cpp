#include "lpvfe/report/run_figures.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "lpvfe/error.h"
#include "lpvfe/report/html.h"

namespace lpvfe::report {
namespace {

std::string cornerName(const std::string& suffix) { return suffix.empty() ? std::string() : suffix.substr(1); }

std::string cornerTitle(const std::string& title, const std::string& suffix) {
  return suffix.empty() ? title : title + " (corner " + cornerName(suffix) + ")";
}

bool endsWith(const std::string& text, const std::string& end) {
  return text.size() >= end.size() && text.compare(text.size() - end.size(), end.size(), end) == 0;
}

// An estimator's alpha_hat over the run: its range, its end, and against a true alpha column its rmse over
// the second half of the run (after the start-up transient).
struct AlphaSummary {
  double lowest = 0.0, highest = 0.0, last = 1.0, truth_last = 1.0;
  std::optional<double> rmse;
};

std::optional<AlphaSummary> summarizeAlpha(const io::TimeSeries& run, const std::string& estimator, const std::string& suffix) {
  const auto& hat = run.column("alpha_hat_" + estimator + suffix);
  if (hat.empty()) return std::nullopt;
  AlphaSummary s;
  s.lowest = std::numeric_limits<double>::infinity();
  s.highest = -s.lowest;
  for (const double v : hat) {
    if (!std::isfinite(v)) continue;
    s.lowest = std::min(s.lowest, v);
    s.highest = std::max(s.highest, v);
  }
  if (!std::isfinite(s.lowest)) return std::nullopt;
  s.last = hat.back();
  if (run.has("alpha" + suffix)) {
    const auto& truth = run.column("alpha" + suffix);
    s.truth_last = truth.back();
    double sum = 0.0;
    std::size_t count = 0;
    for (std::size_t i = hat.size() / 2; i < hat.size(); ++i) {
      if (!std::isfinite(hat[i]) || !std::isfinite(truth[i])) continue;
      sum += (hat[i] - truth[i]) * (hat[i] - truth[i]);
      ++count;
    }
    if (count > 0) s.rmse = std::sqrt(sum / static_cast<double>(count));
  }
  return s;
}

// The share of samples of `flag` (0/1 at times t) that are 1 within the window of `width` seconds ending at
// each of `at` (ascending): two pointers over the run, O(rows).
std::vector<double> windowShare(const std::vector<double>& t, const std::vector<double>& flag, const std::vector<double>& at, double width) {
  std::vector<double> share(at.size(), 0.0);
  std::size_t begin = 0, end = 0;
  double ones = 0.0;
  for (std::size_t k = 0; k < at.size(); ++k) {
    while (end < t.size() && t[end] <= at[k]) ones += flag[end++] > 0.5 ? 1.0 : 0.0;
    while (begin < end && t[begin] <= at[k] - width) ones -= flag[begin++] > 0.5 ? 1.0 : 0.0;
    share[k] = end > begin ? ones / static_cast<double>(end - begin) : 0.0;
  }
  return share;
}

// Half a second of a run longer than 4 s, for a zoom panel (a long run's force or rho is a solid band at the
// figures' size): where the fault has reached its final value, or the middle of a fault-free run.
std::optional<std::pair<double, double>> zoomWindow(const io::TimeSeries& run, const std::string& suffix) {
  const auto& t = run.column("t");
  if (t.size() < 2 || !(t.back() - t.front() > 4.0)) return std::nullopt;
  double centre = 0.5 * (t.front() + t.back());
  if (run.has("alpha" + suffix)) {
    const auto& alpha = run.column("alpha" + suffix);
    if (alpha.back() != alpha.front()) {
      const double tolerance = 0.02 * std::abs(alpha.back() - alpha.front());
      for (std::size_t i = 1; i < alpha.size(); ++i) {
        if (std::abs(alpha[i] - alpha.back()) <= tolerance) {
          centre = std::min(t[i] + 0.5, t.back() - 0.25);
          break;
        }
      }
    }
  }
  return std::make_pair(std::max(t.front(), centre - 0.25), std::min(t.back(), centre + 0.25));
}

// The shares (0-1) of the finite samples of `values` with |v| < below and with |v| > above; NaN if none is finite.
std::pair<double, double> shareInsideAndBeyond(const std::vector<double>& values, double below, double above) {
  std::size_t inside = 0, beyond = 0, finite = 0;
  for (const double v : values) {
    if (!std::isfinite(v)) continue;
    ++finite;
    if (std::abs(v) < below) ++inside;
    if (std::abs(v) > above) ++beyond;
  }
  if (finite == 0) return {std::nan(""), std::nan("")};
  return {static_cast<double>(inside) / static_cast<double>(finite), static_cast<double>(beyond) / static_cast<double>(finite)};
}

// "12.3 %"; a share below 0.1 % (but not 0) keeps three decimals so that it does not read as 0.
std::string percentText(double share) {
  std::ostringstream text;
  text.setf(std::ios::fixed);
  text.precision(share < 0.001 && share > 0.0 ? 3 : 1);
  text << 100.0 * share << " %";
  return text.str();
}

}  // namespace

std::vector<std::string> runCorners(const io::TimeSeries& run) {
  if (run.has("z_def")) return {""};
  std::vector<std::string> corners;
  for (const char* s : {"_fl", "_fr", "_rl", "_rr"}) {
    if (run.has(std::string("z_def") + s)) corners.emplace_back(s);
  }
  if (corners.empty()) {
    throw InputError(run.source + ": no column 'z_def' (or z_def_fl ... for a full vehicle): not a simulate or estimate run");
  }
  return corners;
}

std::vector<std::string> runEstimators(const io::TimeSeries& run, const std::string& suffix) {
  static const std::string prefix = "alpha_hat_";
  std::vector<std::string> names;
  for (const std::string& column : run.names) {
    if (column.rfind(prefix, 0) != 0 || !endsWith(column, suffix)) continue;
    std::string name = column.substr(prefix.size(), column.size() - prefix.size() - suffix.size());
    if (name.empty()) continue;
    if (suffix.empty() && (endsWith(name, "_fl") || endsWith(name, "_fr") || endsWith(name, "_rl") || endsWith(name, "_rr"))) continue;
    names.push_back(name);
  }
  return names;
}

io::TimeSeries pickColumns(const io::TimeSeries& run, const std::vector<Pick>& picks, std::size_t max_rows, const std::string& x) {
  io::TimeSeries data;
  data.source = run.source;
  data.add(x, run.column(x));
  for (const Pick& pick : picks) {
    if (!run.has(pick.source) || data.has(pick.name)) continue;
    std::vector<double> values = run.column(pick.source);
    if (pick.scale != 1.0) {
      for (double& v : values) v *= pick.scale;
    }
    data.add(pick.name, std::move(values));
  }
  return decimate(data, max_rows);
}

PlotJob alphaFigure(const io::TimeSeries& run, const std::string& suffix, const std::string& name, const std::string& title) {
  PlotJob job;
  job.figure.name = name;
  job.figure.title = cornerTitle(title, suffix);
  std::vector<Pick> picks{{"alpha" + suffix, "alpha", 1.0}};
  Panel panel;
  panel.y_label = "loss of effectiveness alpha (-)";
  const bool has_truth = run.has("alpha" + suffix);
  if (has_truth) panel.curves.push_back({"alpha", "alpha (true)", Curve::Style::kTruth});
  const std::vector<std::string> estimators = runEstimators(run, suffix);
  std::string description = has_truth ? "The true alpha and each estimator's alpha_hat" : "Each estimator's alpha_hat";
  std::string notes;
  for (const std::string& e : estimators) {
    picks.push_back({"alpha_hat_" + e + suffix, "alpha_hat_" + e, 1.0});
    panel.curves.push_back({"alpha_hat_" + e, "alpha_hat " + e, Curve::Style::kSignal});
    const std::optional<AlphaSummary> summary = summarizeAlpha(run, e, suffix);
    if (!summary) continue;
    char line[200];
    if (summary->rmse) {
      std::snprintf(line, sizeof line, " %s: rmse %.4f, alpha_hat at the end %.4f (true %.4f).", e.c_str(), *summary->rmse,
                    summary->last, summary->truth_last);
    } else {
      std::snprintf(line, sizeof line, " %s: alpha_hat at the end %.4f.", e.c_str(), summary->last);
    }
    notes += line;
    if (summary->lowest < kPlausibleAlpha.first || summary->highest > kPlausibleAlpha.second) {
      std::snprintf(line, sizeof line, " WARNING: alpha_hat %s leaves [%.1f, %.1f] (from %.3g to %.3g): not a loss of "
                    "effectiveness; read it with its verdict.", e.c_str(), kPlausibleAlpha.first, kPlausibleAlpha.second,
                    summary->lowest, summary->highest);
      notes += line;
    }
  }
  // The LPV observer's curve last, so that it is drawn on top: the baselines must not hide the estimate users
  // run. (The data file keeps the run's column order.)
  std::stable_partition(panel.curves.begin(), panel.curves.end(), [](const Curve& c) { return c.column != "alpha_hat_lpv"; });
  job.data = pickColumns(run, picks, kMaxPlotRows);
  if (!estimators.empty()) job.figure.panels.push_back(panel);
  job.description = description + "." + notes;
  return job;
}

PlotJob forceFigure(const io::TimeSeries& run, const std::string& suffix, const std::string& name, const std::string& title,
                    bool with_duty) {
  PlotJob job;
  job.figure.name = name;
  job.figure.title = cornerTitle(title, suffix);
  job.data = pickColumns(run, {{"F_ER_healthy" + suffix, "F_ER_healthy", 1.0}, {"F_ER" + suffix, "F_ER", 1.0},
                               {"d_c" + suffix, "d_c_percent", 100.0}},
                         kMaxPlotRows);
  Panel forces;
  forces.y_label = "damper force (N)";
  if (job.data.has("F_ER_healthy")) forces.curves.push_back({"F_ER_healthy", "expected F_ER (fault-free)", Curve::Style::kThin});
  if (job.data.has("F_ER")) forces.curves.push_back({"F_ER", "delivered alpha F_ER", Curve::Style::kThin});
  if (!forces.curves.empty()) job.figure.panels.push_back(forces);
  std::optional<Panel> zoom_panel;
  if (const auto window = zoomWindow(run, suffix); window && !forces.curves.empty()) {
    Panel zoom = forces;
    zoom.title = "zoom";
    zoom.x_range = window;
    zoom_panel = zoom;
  }
  if (with_duty && job.data.has("d_c_percent")) {
    Panel duty;
    duty.y_label = "PWM duty d_c (%)";
    duty.curves.push_back({"d_c_percent", "d_c", Curve::Style::kSteps});
    job.figure.panels.push_back(duty);
  }
  if (zoom_panel) job.figure.panels.push_back(*zoom_panel);
  if (forces.curves.empty()) {
    // A log has no force columns: say what is drawn, not what a simulation would draw.
    job.figure.title = cornerTitle("PWM duty cycle", suffix);
    job.description = "The PWM duty cycle d_c the damper was commanded (the log has no damper force columns).";
  } else {
    job.description = "The damper force a fault-free damper would deliver and the delivered (faulty) force" +
                      std::string(with_duty && job.data.has("d_c_percent") ? ", and the PWM duty cycle d_c." : ".");
  }
  return job;
}

PlotJob outputsFigure(const io::TimeSeries& run, const std::string& suffix, const std::string& name, const std::string& title) {
  PlotJob job;
  job.figure.name = name;
  job.figure.title = cornerTitle(title, suffix);
  const std::string rate = run.has("z_def_dot" + suffix) ? "z_def_dot" : "z_def_dot_true";
  job.data = pickColumns(run, {{"z_def" + suffix, "z_def_mm", 1e3}, {"zs_ddot" + suffix, "zs_ddot", 1.0},
                               {rate + suffix, "z_def_dot_mm_s", 1e3}},
                         kMaxPlotRows);
  const std::pair<const char*, const char*> panels[] = {{"z_def_mm", "deflection z_def (mm)"},
                                                        {"zs_ddot", "chassis accel. z_s'' (m/s^2)"},
                                                        {"z_def_dot_mm_s", "deflection rate (mm/s)"}};
  for (const auto& [column, label] : panels) {
    if (!job.data.has(column)) continue;
    Panel panel;
    panel.y_label = label;
    std::string legend = std::string(column) == "z_def_dot_mm_s"
                             ? (rate == "z_def_dot" ? "z_def_dot (measured)" : "z_def_dot (simulation truth)")
                             : std::string(column) == "z_def_mm" ? "z_def (measured)" : "z_s'' (measured)";
    panel.curves.push_back({column, legend, Curve::Style::kThin});
    job.figure.panels.push_back(panel);
  }
  job.description = "The measured outputs y = (z_def, z_s'') and the deflection rate.";
  return job;
}

PlotJob rhoFigure(const io::TimeSeries& run, const std::string& suffix, const std::string& name, const std::string& title,
                  const RhoScope& scope) {
  PlotJob job;
  job.figure.name = name;
  job.figure.title = cornerTitle(title, suffix);
  std::vector<Pick> picks;
  Panel rho, updating;
  rho.y_label = "scheduling rho (N)";
  updating.y_label = "alpha updated (share per 0.5 s)";
  updating.y_range = std::make_pair(-0.05, 1.05);
  std::vector<std::string> shared_estimators;  // with an updating column, drawn as its share per window
  std::vector<std::string> drawn_rho;  // estimators whose rho is drawn; identical rho columns are drawn once
  double largest = 0.0;                // N, the largest |rho| drawn
  for (const std::string& e : runEstimators(run, suffix)) {
    if (run.has("rho_" + e + suffix)) {
      const auto& column = run.column("rho_" + e + suffix);
      const auto same = std::find_if(drawn_rho.begin(), drawn_rho.end(),
                                     [&](const std::string& other) { return run.column("rho_" + other + suffix) == column; });
      if (same == drawn_rho.end()) {
        drawn_rho.push_back(e);
        picks.push_back({"rho_" + e + suffix, "rho_" + e, 1.0});
        rho.curves.push_back({"rho_" + e, "rho " + e, Curve::Style::kThin});
        for (const double v : column) {
          if (std::isfinite(v)) largest = std::max(largest, std::abs(v));
        }
      } else {
        rho.curves[static_cast<std::size_t>(same - drawn_rho.begin())].title += " = " + e;
      }
    }
    if (run.has("updating_" + e + suffix)) {
      // As a share per 0.5 s window, not the 0/1 flag: a 0/1 step line is a solid block at this size.
      shared_estimators.push_back(e);
      updating.curves.push_back({"updated_share_" + e, "updated " + e, Curve::Style::kSteps});
    }
  }
  const bool band = std::isfinite(scope.rho_eps) && scope.rho_eps > 0.0 && !rho.curves.empty();
  const bool range = std::isfinite(scope.rho_max) && scope.rho_max > 0.0 && !rho.curves.empty();
  if (band) {
    rho.bands.push_back({-scope.rho_eps, scope.rho_eps,
                         scope.rho_eps_from_gains ? "frozen band (gains file)" : "frozen band (read off the run)",
                         "#7f7f7f"});
  }
  if (range) {
    const double inf = std::numeric_limits<double>::infinity();
    rho.bands.push_back({scope.rho_max, inf, "beyond the design range", "#D55E00"});
    rho.bands.push_back({-inf, -scope.rho_max, "", "#D55E00"});
    const double edge = 1.1 * std::max(largest, scope.rho_max);
    rho.y_range = std::make_pair(-edge, edge);
  }
  job.data = pickColumns(run, picks, kMaxPlotRows);
  for (const std::string& e : shared_estimators) {
    job.data.add("updated_share_" + e, windowShare(run.column("t"), run.column("updating_" + e + suffix), job.data.column("t"), 0.5));
  }
  if (!rho.curves.empty()) job.figure.panels.push_back(rho);
  if (!updating.curves.empty()) job.figure.panels.push_back(updating);
  if (const auto window = zoomWindow(run, suffix); window && !rho.curves.empty()) {
    Panel zoom = rho;
    zoom.title = "zoom";
    zoom.x_range = window;
    if (!range) zoom.y_range.reset();
    for (Band& b : zoom.bands) b.title.clear();  // one legend entry per band, in the panel above
    job.figure.panels.push_back(zoom);
  }
  std::ostringstream description;
  description << "The scheduling variable rho (the online damper model's force; where several estimators' rho are "
                 "identical, one curve is drawn and its legend names them all) with the guarantee's scope, and the share "
                 "of samples in which alpha was updated rather than held.";
  if (band) {
    description << " Frozen band: |rho| < " << formatNumber(scope.rho_eps) << " N ("
                << (scope.rho_eps_from_gains ? "the gains file's rho_eps" : "read off the run: pass --gains for the design's")
                << "); alpha is held there.";
  }
  if (range) {
    description << " Design range: |rho| <= " << formatNumber(scope.rho_max)
                << " N (the gains file's rho_max); beyond it the edge's gain runs on a scaled state (the decay rate "
                   "holds for a frozen force, a force that varies there has no certificate).";
  } else if (!rho.curves.empty()) {
    description << " The design range rho_max is not drawn: the run does not record it (pass --gains).";
  }
  if (!drawn_rho.empty()) {
    const std::string lpv = std::find(drawn_rho.begin(), drawn_rho.end(), "lpv") != drawn_rho.end() ? "lpv" : drawn_rho.front();
    const auto [inside, beyond] = shareInsideAndBeyond(run.column("rho_" + lpv + suffix), band ? scope.rho_eps : 0.0,
                                                       range ? scope.rho_max : std::numeric_limits<double>::infinity());
    if (band && std::isfinite(inside)) description << " rho " << lpv << " is in the frozen band in " << percentText(inside) << " of the samples";
    if (range && std::isfinite(beyond)) {
      description << (band ? " and" : " rho " + lpv + " is") << " beyond the design range in " << percentText(beyond)
                  << (beyond > 0.05 ? " (more than 5 %: outside the guarantee much of the time)" : "");
    }
    if ((band && std::isfinite(inside)) || (range && std::isfinite(beyond))) description << ".";
  }
  job.description = description.str();
  return job;
}

PlotJob alarmFigure(const io::TimeSeries& run, const std::string& suffix, const std::string& name, const std::string& title) {
  PlotJob job;
  job.figure.name = name;
  job.figure.title = cornerTitle(title, suffix);
  std::vector<Pick> picks;
  for (const std::string& e : runEstimators(run, suffix)) {
    if (!run.has("alarm_" + e + suffix)) continue;
    picks.push_back({"alarm_" + e + suffix, "alarm_" + e, 1.0});
    Panel panel;
    panel.y_label = "alarm " + e + " (0/1)";
    panel.y_range = std::make_pair(-0.1, 1.1);
    panel.curves.push_back({"alarm_" + e, "alarm " + e, Curve::Style::kSteps});
    job.figure.panels.push_back(panel);
  }
  if (!picks.empty() && run.has("alpha" + suffix)) {
    picks.push_back({"alpha" + suffix, "alpha", 1.0});
    for (Panel& panel : job.figure.panels) panel.curves.push_back({"alpha", "alpha (true)", Curve::Style::kTruth});
  }
  job.figure.panel_height = 200;
  job.data = pickColumns(run, picks, kMaxPlotRows);
  job.description = "The fault alarm of each estimator (1 raised), with the true alpha.";
  return job;
}

double inferredRhoEps(const io::TimeSeries& run, const std::string& suffix) {
  if (!run.has("rho_lpv" + suffix) || !run.has("updating_lpv" + suffix)) return std::nan("");
  const auto& rho = run.column("rho_lpv" + suffix);
  const auto& updating = run.column("updating_lpv" + suffix);
  double smallest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < rho.size(); ++i) {
    if (updating[i] > 0.5 && std::isfinite(rho[i])) smallest = std::min(smallest, std::abs(rho[i]));
  }
  return std::isfinite(smallest) ? smallest : std::nan("");
}

RunFigureSet standardRunFigures(const io::TimeSeries& run, double rho_eps, double rho_max) {
  RunFigureSet set;
  for (const std::string& suffix : runCorners(run)) {
    std::string tag;  // (built with +=: GCC 12 warns falsely about "-" + string here, -Wrestrict)
    if (!suffix.empty()) {
      tag = "-";
      tag += cornerName(suffix);
    }
    const bool from_gains = std::isfinite(rho_eps);
    const double eps = from_gains ? rho_eps : inferredRhoEps(run, suffix);
    PlotJob jobs[] = {alphaFigure(run, suffix, "alpha" + tag, "Fault estimate: alpha and alpha_hat"),
                      forceFigure(run, suffix, "forces" + tag, "Damper force: expected and delivered", true),
                      outputsFigure(run, suffix, "outputs" + tag, "Measured outputs"),
                      rhoFigure(run, suffix, "rho" + tag, "Scheduling variable rho and the guarantee's scope",
                                RhoScope{eps, from_gains, rho_max}),
                      alarmFigure(run, suffix, "alarms" + tag, "Fault alarms")};
    for (PlotJob& job : jobs) {
      if (job.figure.panels.empty()) {
        set.skipped.push_back(job.figure.name + ": the run has none of the columns it draws");
      } else {
        set.jobs.push_back(std::move(job));
      }
    }
  }
  return set;
}

}  // namespace lpvfe::report
