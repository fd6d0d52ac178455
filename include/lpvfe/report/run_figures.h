#pragma once
// The standard figures of a run (a `simulate` or `estimate` output, docs/interfaces.md): what
// `lpvfe report` draws and what `lpvfe reproduce` builds the paper's simulation figures from.
//
// Each figure comes with its data in plot units (mm, mm/s, N, m/s^2): the CSV written beside the image.
// Columns the run lacks are left out of a figure; a figure with nothing to draw is not made, and
// `skipped` says why. Full-vehicle runs (columns with a corner suffix _fl, _fr, _rl, _rr) get one set per
// corner.
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "lpvfe/io/time_series.h"
#include "lpvfe/report/gnuplot.h"

namespace lpvfe::report {

struct PlotJob {
  Figure figure;
  io::TimeSeries data;
  std::string description;  // one sentence: what is drawn
};

// "" for a quarter-car run, else the corner suffixes present ("_fl", ...). InputError naming the run's
// source if it has neither z_def nor any z_def_<corner>.
std::vector<std::string> runCorners(const io::TimeSeries& run);

// The estimator names of a corner: every alpha_hat_<name><suffix> column, in column order.
std::vector<std::string> runEstimators(const io::TimeSeries& run, const std::string& suffix);

// Data for a figure: `t` (or x) plus each source column multiplied by its scale, under a new name; at most
// `max_rows` rows (decimate). Columns the run lacks are skipped.
struct Pick {
  std::string source;
  std::string name;
  double scale = 1.0;
};
io::TimeSeries pickColumns(const io::TimeSeries& run, const std::vector<Pick>& picks, std::size_t max_rows,
                           const std::string& x = "t");

inline constexpr std::size_t kMaxPlotRows = 20000;
// The range of alpha_hat a report draws without a warning: alpha is in [0, 1], the LPV observer projects its
// estimate onto [0, 1.2] (estimation/lpv_observer.h); an estimate outside is flagged in the description.
inline constexpr std::pair<double, double> kPlausibleAlpha{0.0, 1.2};

// alpha (truth, black dashed) and alpha_hat per estimator, the LPV observer's drawn last (on top); the
// description gives each estimator's rmse (second half of the run, with a true alpha) and end value, and
// flags an alpha_hat outside kPlausibleAlpha. Empty figure.panels if no alpha_hat column.
PlotJob alphaFigure(const io::TimeSeries& run, const std::string& suffix, const std::string& name, const std::string& title);
// Healthy (expected) and delivered (faulty) damper force; the duty cycle below when `with_duty`.
PlotJob forceFigure(const io::TimeSeries& run, const std::string& suffix, const std::string& name, const std::string& title,
                    bool with_duty);
// Measured z_def and z_s'', and the deflection velocity (the simulation's true z_def_dot when present).
PlotJob outputsFigure(const io::TimeSeries& run, const std::string& suffix, const std::string& name, const std::string& title);
// What the gains file's guarantee covers in rho (estimation/lpv_observer.h), for the rho figure:
//  - the frozen band |rho| < rho_eps, where alpha is held (no information on alpha there);
//  - the design range |rho| <= rho_max; beyond it the observer runs the edge's gain on a scaled state, which
//    keeps the decay rate for a frozen force, but a force that varies while beyond it has no certificate.
struct RhoScope {
  double rho_eps = std::nan("");  // N; NaN: no band drawn
  bool rho_eps_from_gains = false;  // else read off the run (inferredRhoEps)
  double rho_max = std::nan("");  // N, from the gains file; NaN: unknown (the run does not record it)
};

// rho_<estimator> (identical columns drawn once) with the frozen band and the region beyond the design range
// shaded (the y range then shows +-rho_max even when the run stays inside), the same over half a second of a
// run longer than 4 s, and the share of samples alpha was updated per 0.5 s. The description gives the
// band's and the range's values and sources and the share of the LPV's rho inside the band and beyond the
// range.
PlotJob rhoFigure(const io::TimeSeries& run, const std::string& suffix, const std::string& name, const std::string& title,
                  const RhoScope& scope);
// alarm_<estimator>, one panel each.
PlotJob alarmFigure(const io::TimeSeries& run, const std::string& suffix, const std::string& name, const std::string& title);

// The frozen band of the LPV observer as the run shows it: the smallest |rho_lpv| at which updating_lpv is
// 1. NaN if the run has no rho_lpv / updating_lpv or never updates.
double inferredRhoEps(const io::TimeSeries& run, const std::string& suffix);

struct RunFigureSet {
  std::vector<PlotJob> jobs;
  std::vector<std::string> skipped;  // "alarms (corner fl): no alarm_* column", ...
};
// alpha, forces, outputs, rho, alarms for every corner. `rho_eps` NaN: inferred from the run; `rho_max` NaN:
// the design range is not drawn (both come from the gains file when the user gives one).
RunFigureSet standardRunFigures(const io::TimeSeries& run, double rho_eps = std::nan(""), double rho_max = std::nan(""));

}  // namespace lpvfe::report
