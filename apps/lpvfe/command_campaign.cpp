// lpvfe campaign CAMPAIGN.toml [--out DIR] [--jobs N] [--resume] [--only I,J] [--limit N] [--json]: runs a
// campaign (campaign/campaign_file.h: base scenarios, a grid and random factors, the stress cases) on
// every core, or over MPI ranks under mpirun, and writes DIR/cases.csv, DIR/roc.csv, DIR/cases/*.json and
// DIR/summary.json (campaign/campaign_runner.h; docs/campaigns.md), then the HTML page DIR/index.html
// (report/campaign_page.h; --no-page skips it, and a machine without gnuplot gets a warning instead).
#include <iostream>
#include <string>

#include "commands.h"
#include "lpvfe/campaign/campaign_file.h"
#include "lpvfe/campaign/campaign_runner.h"
#include "lpvfe/error.h"
#include "lpvfe/io/data_directory.h"
#include "lpvfe/io/json.h"
#include "lpvfe/number_text.h"
#include "lpvfe/report/campaign_page.h"
#include "lpvfe/report/gnuplot.h"

namespace lpvfe::cli {
namespace {

struct CampaignCommandOptions {
  std::string campaign;
  std::string out = "out/campaign";
  int jobs = 0;
  bool resume = false;
  std::string only;
  long long limit = -1;
  bool json = false;
  bool quiet = false;
  bool no_page = false;
};

int runCampaignCommand(const CampaignCommandOptions& options) {
  // The whole file is checked (and every case built) before any case runs: a bad file exits 2 at once.
  const campaign::Campaign c = campaign::loadCampaign(io::resolveDataFile("campaigns", options.campaign, "campaign"));
  campaign::RunOptions run;
  run.out = options.out;
  if (options.jobs < 0) throw InputError("--jobs " + std::to_string(options.jobs) + " must be >= 0 (0: the core count)");
  run.jobs = options.jobs;
  run.resume = options.resume;
  run.progress = !options.quiet;
  if (options.limit >= 0) run.limit = static_cast<std::size_t>(options.limit);
  for (const std::string& item : commaSeparated(options.only)) {
    std::size_t used = 0;
    unsigned long index = 0;
    try {
      index = std::stoul(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || item.empty() || item[0] == '-') throw InputError("--only: '" + item + "' is not a case index");
    run.only.push_back(index);
  }
  run.command = "lpvfe campaign " + options.campaign;
  const io::Json summary = campaign::runCampaign(c, run);
  if (summary.empty()) return 0;  // an MPI rank other than 0: rank 0 reports
  std::cerr << "campaign: " << summary["completed"].get<std::size_t>() << "/" << c.cases.size() << " cases done ("
            << summary["ran"].get<std::size_t>() << " run now, " << summary["resumed"].get<std::size_t>() << " resumed, "
            << summary["failed"].get<std::size_t>() << " failed, " << summary["designs"].get<std::size_t>() << " designs) in "
            << numberText(summary["wall_seconds"].get<double>(), 3) << " s; wrote " << options.out << "/{cases.csv,roc.csv,summary.json}\n";
  io::Json out = summary;
  if (!options.no_page) {
    try {
      const report::CampaignPage page = report::writeCampaignPage(options.out, report::findGnuplot());
      out["page"] = page.index;
      std::cerr << "campaign: wrote " << page.index << " (" << page.figures.size() << " figures)\n";
    } catch (const std::runtime_error& e) {  // no gnuplot, or it failed: the tables stand without the page
      std::cerr << "campaign: warning: no HTML page: " << e.what() << "\n";
    }
  }
  if (options.json) std::cout << io::toJsonLine(out) << "\n";
  return 0;
}

}  // namespace

void registerCampaign(CLI::App& app) {
  static CampaignCommandOptions options;
  auto* sub = app.add_subcommand("campaign", "Run a Monte Carlo / grid campaign of cases on every core or over MPI ranks");
  sub->add_option("CAMPAIGN", options.campaign, "campaign file (campaigns/*.toml)")->required();
  sub->add_option("--out", options.out, "output directory")->capture_default_str();
  sub->add_option("--jobs", options.jobs, "worker threads (0: the core count; under mpirun one per rank)")->capture_default_str();
  sub->add_flag("--resume", options.resume, "keep the cases already in the output directory (of the same campaign file)");
  sub->add_option("--only", options.only, "comma-separated case indices to run (e.g. to rerun a worst case alone)");
  sub->add_option("--limit", options.limit, "run at most this many new cases, then write the tables and stop");
  sub->add_flag("--quiet", options.quiet, "no progress line on stderr");
  sub->add_flag("--no-page", options.no_page, "do not draw the HTML page DIR/index.html");
  sub->add_flag("--json", options.json, "print the summary as one JSON object on stdout");
  addCommand(sub, [] {
    // Under mpirun every rank reads the campaign file, and a refused one fails on every rank: only rank 0
    // prints the JSON error (--json promises one object on stdout); the others name their rank on stderr
    // (a node that lacks a file the others have is then found).
    if (campaign::secondaryMpiRank()) {
      return guarded("campaign (MPI rank " + std::to_string(campaign::mpiRankFromLauncher()) + ")", nullptr,
                     [] { return runCampaignCommand(options); });
    }
    return guarded("campaign", &options.json, [] { return runCampaignCommand(options); });
  });
}

}  // namespace lpvfe::cli
