#pragma once
// The paper's figures and the HTML page of `lpvfe reproduce`, drawn from the outputs of a reproduction
// (workflow/design/reproduce.h runs the stages): every figure as figures/<fig>.{png,svg,csv,gp} beside the
// paper's caption, what was run to make it, its numbers and where it differs from the paper, and why;
// table3.csv; index.html, whose every number is read from the stages' JSON summaries (html.h, data-src
// cells). BSD side: it reads files and JSON only.
#include <map>
#include <string>
#include <vector>

#include "lpvfe/io/json.h"

namespace lpvfe::report {

// One stage of a reproduction: the shell command a user would type for it (relative to the report
// directory), how long it took (s), "ok" or the accepted exit code, its log and JSON summary ("" if none).
struct PaperStage {
  std::string name;
  std::string command;
  double seconds = 0.0;
  std::string status;
  std::string log;
  std::string summary_file;
};

// A reproduction's outputs. The stages are, in order: design, design paper-vertex, design bench, analyze,
// analyze paper-vertex, simulate bench-identification, identify, simulate paper-sim, simulate
// paper-appendix-a, simulate paper-bench (the figures cite them by position), then figures.
struct PaperRun {
  std::string dir;  // the directory holding the stages' outputs (paper-sim.csv, analysis/, ...)
  bool quick = false;  // scenarios compressed in time: said so under every figure
  std::map<std::string, std::string> shown;  // scenario name ("paper-sim") -> its path as the page shows it
  std::map<std::string, io::Json> summaries;  // "design.json" -> that stage's summary
  std::vector<PaperStage> stages;

  std::string path(const std::string& relative) const;  // dir / relative
  const io::Json& summary(const std::string& file) const;  // std::runtime_error if the stage wrote none
};

// One figure on the page; png is the rendered file.
struct PaperFigure {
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

// Draws every figure into dir/figures with `gnuplot` (gnuplot.h) and writes dir/table3.csv.
std::vector<PaperFigure> drawPaperFigures(const PaperRun& run, const std::string& gnuplot);

// The "figures" list of reproduce.json: id, label and the paths of each figure's files.
io::Json figureListJson(const std::vector<PaperFigure>& figures);

// dir/index.html, from the summaries and `reproduce` (the reproduce.json of the run: stage times, mode).
void writePaperPage(const PaperRun& run, const std::vector<PaperFigure>& figures, const io::Json& reproduce);

}  // namespace lpvfe::report
