#include "lpvfe/report/run_figures.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "lpvfe/error.h"

namespace lpvfe::report {
namespace {

std::string cornerName(const std::string& suffix) { return suffix.empty() ? std::string() : suffix.substr(1); }

std::string cornerTitle(const std::string& title, const std::string& suffix) {
  return suffix.empty() ? title : title + " (corner " + cornerName(suffix) + ")";
}

bool endsWith(const std::string& text, const std::string& end) {
  return text.size() >= end.size() && text.compare(text.size() - end.size(), end.size(), end) == 0;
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
  if (run.has("alpha" + suffix)) panel.curves.push_back({"alpha", "alpha (true)", Curve::Style::kTruth});
  const std::vector<std::string> estimators = runEstimators(run, suffix);
  for (const std::string& e : estimators) {
    picks.push_back({"alpha_hat_" + e + suffix, "alpha_hat_" + e, 1.0});
    panel.curves.push_back({"alpha_hat_" + e, "alpha_hat " + e, Curve::Style::kSignal});
  }
  job.data = pickColumns(run, picks, kMaxPlotRows);
  if (!estimators.empty()) job.figure.panels.push_back(panel);
  job.description = "The true alpha and each estimator's alpha_hat.";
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
  // A long run's force is a solid band at this size: add half a second where the fault has reached its final
  // value (or the middle of a fault-free run), where the two forces differ most.
  const auto& t = run.column("t");
  if (!forces.curves.empty() && t.size() > 1 && t.back() - t.front() > 4.0) {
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
    Panel zoom = forces;
    zoom.title = "zoom";
    zoom.x_range = std::make_pair(std::max(t.front(), centre - 0.25), std::min(t.back(), centre + 0.25));
    zoom_panel = zoom;
  }
  if (with_duty && job.data.has("d_c_percent")) {
    Panel duty;
    duty.y_label = "PWM duty d_c (%)";
    duty.curves.push_back({"d_c_percent", "d_c", Curve::Style::kSteps});
    job.figure.panels.push_back(duty);
  }
  if (zoom_panel) job.figure.panels.push_back(*zoom_panel);
  job.description = "The damper force a fault-free damper would deliver and the delivered (faulty) force.";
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
                  double rho_eps) {
  PlotJob job;
  job.figure.name = name;
  job.figure.title = cornerTitle(title, suffix);
  std::vector<Pick> picks;
  Panel rho, updating;
  rho.y_label = "scheduling rho (N)";
  updating.y_label = "alpha updated (1) / held (0)";
  updating.y_range = std::make_pair(-0.1, 1.1);
  for (const std::string& e : runEstimators(run, suffix)) {
    if (run.has("rho_" + e + suffix)) {
      picks.push_back({"rho_" + e + suffix, "rho_" + e, 1.0});
      rho.curves.push_back({"rho_" + e, "rho " + e + " (online damper model)", Curve::Style::kThin});
    }
    if (run.has("updating_" + e + suffix)) {
      picks.push_back({"updating_" + e + suffix, "updating_" + e, 1.0});
      updating.curves.push_back({"updating_" + e, "updating " + e, Curve::Style::kSteps});
    }
  }
  if (std::isfinite(rho_eps) && !rho.curves.empty()) {
    rho.lines.push_back({rho_eps, "frozen band +-rho_eps"});
    rho.lines.push_back({-rho_eps, ""});
  }
  job.data = pickColumns(run, picks, kMaxPlotRows);
  if (!rho.curves.empty()) job.figure.panels.push_back(rho);
  if (!updating.curves.empty()) job.figure.panels.push_back(updating);
  job.description = "The scheduling variable rho (the online damper model's force) with the frozen band, and "
                    "whether alpha is updated or held.";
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

RunFigureSet standardRunFigures(const io::TimeSeries& run, double rho_eps) {
  RunFigureSet set;
  for (const std::string& suffix : runCorners(run)) {
    std::string tag;  // (built with +=: GCC 12 warns falsely about "-" + string here, -Wrestrict)
    if (!suffix.empty()) {
      tag = "-";
      tag += cornerName(suffix);
    }
    const double eps = std::isfinite(rho_eps) ? rho_eps : inferredRhoEps(run, suffix);
    PlotJob jobs[] = {alphaFigure(run, suffix, "alpha" + tag, "Fault estimate: alpha and alpha_hat"),
                      forceFigure(run, suffix, "forces" + tag, "Damper force: expected and delivered", true),
                      outputsFigure(run, suffix, "outputs" + tag, "Measured outputs"),
                      rhoFigure(run, suffix, "rho" + tag, "Scheduling variable rho and the frozen band", eps),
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
