#pragma once
// Plots through gnuplot (Debian gnuplot-nox): one figure = one data CSV, one gnuplot script and the PNG
// (pngcairo) and SVG renderings of it, all side by side in one directory and named after the figure:
//   <dir>/<name>.csv   exactly the data drawn (the columns the panels name, in plot units)
//   <dir>/<name>.gp    the script; `cd <dir> && gnuplot <name>.gp` redraws both images
//   <dir>/<name>.png, <dir>/<name>.svg
// Style (one for every figure): white background, a grid, a colour-blind-safe palette (Okabe-Ito) in the
// order the curves are listed, the truth / reference drawn black and dashed, axis labels with units, the
// legend right of the plots, panels stacked above one shared x axis (a panel with its own x range, a zoom,
// gets its own x tick labels, as does the panel above it).
//
// Errors: a column a panel names that the data lacks is a std::invalid_argument (a bug of the caller);
// gnuplot missing, exiting non-zero, writing anything on stderr (gnuplot's warnings mean a broken plot:
// an empty data set, a bad range) or not producing both images is a std::runtime_error that quotes
// gnuplot's message and names the script.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "lpvfe/io/time_series.h"

namespace lpvfe::report {

struct Curve {
  std::string column;  // the data column drawn against the figure's x column
  std::string title;   // legend entry (gnuplot enhanced text is off: the text is shown as it is)
  enum class Style { kSignal, kTruth, kThin, kSteps, kPoints } style = Style::kSignal;  // kPoints: lines through marked points
};

struct HorizontalLine {
  double y = 0.0;
  std::string title;  // empty: no legend entry
};

// A shaded range of y across the whole panel, drawn translucent over the curves (so that a dense curve does not
// hide it) with a legend entry: the frozen band, the region outside a design range. An infinite bound
// reaches the panel's edge. Bands do not widen the y range: set Panel::y_range to show a band the data do not
// reach.
struct Band {
  double low = 0.0, high = 0.0;  // in the panel's y units; low < high
  std::string title;             // empty: no legend entry
  std::string colour = "#7f7f7f";  // '#rrggbb'
};

struct Panel {
  std::string y_label;  // with its unit, e.g. "z_def (mm)"
  std::vector<Curve> curves;
  std::vector<HorizontalLine> lines;  // drawn grey and dashed (bounds, thresholds)
  std::optional<std::pair<double, double>> y_range;
  std::string title;  // above this panel (empty: none)
  std::optional<std::pair<double, double>> x_range;  // a zoom: overrides the figure's x range for this panel
  std::vector<Band> bands;
};

inline Panel makePanel(std::string y_label, std::vector<Curve> curves) {
  Panel panel;
  panel.y_label = std::move(y_label);
  panel.curves = std::move(curves);
  return panel;
}

struct Figure {
  std::string name;   // file stem: letters, digits, '-', '_' only
  std::string title;  // drawn above the panels
  std::string x_column = "t";
  std::string x_label = "time t (s)";
  bool log_x = false;
  std::optional<std::pair<double, double>> x_range;
  std::vector<Panel> panels;
  int width = 1100;        // pixels (PNG) and SVG user units
  int panel_height = 280;  // per panel
};

struct RenderedFigure {
  std::string csv, script, png, svg;  // paths
};

// The gnuplot executable: $LPVFE_GNUPLOT if set, else `gnuplot` searched on $PATH; checked by running it
// with --version. std::runtime_error with what to install if there is none that runs.
std::string findGnuplot();

// The script text for `figure` reading `csv_file` (a name relative to the script's directory).
std::string gnuplotScript(const Figure& figure, const io::TimeSeries& data, const std::string& csv_file);

// Writes the four files of `figure` into `directory` (which must exist) and runs `gnuplot` there.
RenderedFigure renderFigure(const Figure& figure, const io::TimeSeries& data, const std::string& directory,
                            const std::string& gnuplot);

// Every k-th row so that at most `max_rows` remain (first and last rows kept); the series itself if it is
// short enough. Columns and names are kept.
io::TimeSeries decimate(const io::TimeSeries& series, std::size_t max_rows);

}  // namespace lpvfe::report
