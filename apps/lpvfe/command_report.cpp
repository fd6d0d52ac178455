// lpvfe report RUN [--out DIR] [--gains G] [--json]: the standard plots of any `simulate` or `estimate`
// output (report/run_figures.h): alpha and alpha_hat per estimator, damper forces, measured outputs, rho with
// the frozen band, alarms; per corner for a full-vehicle run. Writes DIR/<figure>.{png,svg,csv,gp} and a
// self-contained DIR/index.html (images embedded). DIR appears complete or not at all
// (report/staged_directory.h). The frozen band is the gains file's rho_eps with --gains, else read off the
// run (the smallest |rho_lpv| at which the LPV observer updated alpha).
// lpvfe report DIR on a campaign's output directory draws its page instead (report/campaign_page.h).
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "commands.h"
#include "lpvfe/workflow/gains_loading.h"
#include "lpvfe/error.h"
#include "lpvfe/io/atomic_file.h"
#include "lpvfe/io/gains_file.h"
#include "lpvfe/io/json.h"
#include "lpvfe/io/time_series.h"
#include "lpvfe/report/gnuplot.h"
#include "lpvfe/report/campaign_page.h"
#include "lpvfe/report/html.h"
#include "lpvfe/report/run_figures.h"
#include "lpvfe/report/staged_directory.h"
#include "lpvfe/version.h"

namespace lpvfe::cli {
namespace {

struct ReportOptions {
  std::string run;
  std::string out;
  std::string gains;
  bool allow_edited_gains = false;
  bool json = false;
};

int runReport(const ReportOptions& options) {
  if (report::isCampaignDirectory(options.run)) {
    if (!options.out.empty() || !options.gains.empty()) throw InputError(options.run + ": a campaign's page is written into its directory; --out and --gains do not apply");
    const report::CampaignPage page = report::writeCampaignPage(options.run, report::findGnuplot());
    std::cerr << "report: wrote " << page.figures.size() << " figures and " << page.index << "\n";
    if (options.json) std::cout << io::toJsonLine(io::Json{{"run", options.run}, {"index", page.index}, {"figures", page.figures}}) << "\n";
    return 0;
  }
  const io::TimeSeries run = io::readTimeSeries(options.run);
  if (!run.has("t")) throw InputError(options.run + ": no column 't'");
  double rho_eps = std::nan(""), rho_max = std::nan("");
  std::string band_source = "read off the run (smallest |rho_lpv| at which alpha was updated)";
  if (!options.gains.empty()) {
    const io::GainsFile gains = workflow::loadGains(options.gains, options.allow_edited_gains, "report", std::cerr);
    rho_eps = gains.rho_eps;
    rho_max = gains.rho_max;
    band_source = "rho_eps of " + options.gains;
  }
  const report::RunFigureSet set = report::standardRunFigures(run, rho_eps, rho_max);  // NaN: read off the run per corner
  const double shown_eps = std::isfinite(rho_eps) ? rho_eps : report::inferredRhoEps(run, report::runCorners(run).front());
  if (set.jobs.empty()) throw InputError(options.run + ": nothing to plot (no z_def, alpha_hat_*, F_ER ... columns)");
  const std::string gnuplot = report::findGnuplot();
  const std::string out = options.out.empty()
                              ? (std::filesystem::path("out") / (std::filesystem::path(options.run).stem().string() + "-report")).string()
                              : options.out;
  report::StagedDirectory directory(out);
  std::ostringstream body;
  body << "<h1>lpvfe report: " << report::escapeHtml(options.run) << "</h1>\n<p>" << run.rows() << " samples, "
       << run.names.size() << " columns; drawn by lpvfe " << kVersion << ". Frozen band rho_eps = "
       << report::formatNumber(shown_eps) << " N, " << report::escapeHtml(band_source) << ".</p>\n";
  io::Json figures = io::Json::array();
  for (const report::PlotJob& job : set.jobs) {
    std::cerr << "report: drawing " << job.figure.name << "\n";
    const report::RenderedFigure files =
        report::renderFigure(job.figure, job.data, directory.staging().string(), gnuplot);
    body << "<h2>" << report::escapeHtml(job.figure.title) << "</h2>\n"
         << report::figureBlock(files.png, job.figure.name, job.figure.title, report::escapeHtml(job.description));
    figures.push_back(job.figure.name);
  }
  if (!set.skipped.empty()) {
    body << "<h2>Not drawn</h2>\n<ul>\n";
    for (const std::string& s : set.skipped) body << "<li>" << report::escapeHtml(s) << "</li>\n";
    body << "</ul>\n";
  }
  const std::string page = report::htmlPage("lpvfe report: " + options.run, body.str());
  io::writeFileAtomically((directory.staging() / "index.html").string(), [&](std::ostream& o) { o << page; });
  directory.commit();
  std::cerr << "report: wrote " << set.jobs.size() << " figures and " << out << "/index.html\n";
  if (options.json) {
    io::Json summary;
    summary["run"] = options.run;
    summary["out"] = out;
    summary["index"] = (std::filesystem::path(out) / "index.html").string();
    summary["figures"] = figures;
    summary["skipped"] = set.skipped;
    summary["rho_eps"] = shown_eps;  // of the first corner when read off a full-vehicle run
    std::cout << io::toJsonLine(summary) << "\n";
  }
  return 0;
}

}  // namespace

void registerReport(CLI::App& app) {
  static ReportOptions options;
  auto* sub = app.add_subcommand("report", "Plot a simulate or estimate run (PNG, SVG, CSV) with an HTML page");
  sub->add_option("RUN", options.run, "time series written by lpvfe simulate or lpvfe estimate (.csv or .mat), or a campaign's output directory")->required();
  sub->add_option("--out", options.out, "output directory (default out/<run>-report)");
  sub->add_option("--gains", options.gains, "gains file: draw its frozen band rho_eps (default: read off the run)");
  addAllowEditedGainsFlag(sub, options.allow_edited_gains);
  sub->add_flag("--json", options.json, "print a one-line JSON summary on stdout");
  addCommand(sub, [] { return guarded("report", &options.json, [] { return runReport(options); }); });
}

}  // namespace lpvfe::cli
