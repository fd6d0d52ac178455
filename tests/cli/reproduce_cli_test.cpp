// `lpvfe reproduce`: every listed file, PNGs that show a plot, CSVs with the columns drawn, numbers in
// index.html equal to the JSON summaries they came from, and an output that is complete or absent.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <nlohmann/json.hpp>
#include <cmath>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "cli_test_support.h"
#include "lpvfe/io/time_series.h"
#include "report/png_check.h"

namespace lpvfe::testing {
namespace {

namespace fs = std::filesystem;

// What each figure's CSV must hold to be drawn (the columns its plot needs).
const std::vector<std::pair<std::string, std::vector<std::string>>> kFigures = {
    {"fig03", {"t", "F_measured", "F_model"}},
    {"fig06", {"omega_rad_s", "banded_rho_21_dB", "vertex_rho_21_dB"}},
    {"fig07", {"omega_rad_s", "banded_rho_21_dB", "vertex_rho_21_dB"}},
    {"fig08", {"t", "d_c_percent", "z_r_mm"}},
    {"fig09", {"t", "F_ER_healthy", "F_ER"}},
    {"fig10", {"t", "z_def_mm", "zs_ddot", "z_def_dot_mm_s"}},
    {"fig11", {"t", "alpha", "alpha_hat_lpv"}},
    {"fig12", {"t", "z_r_fl_mm"}},
    {"fig13", {"t", "F_ER_healthy", "F_ER", "d_c_percent"}},
    {"fig14", {"t", "z_def_mm", "zs_ddot", "z_def_dot_mm_s"}},
    {"fig15", {"t", "alpha", "alpha_hat_lpv_fl", "alpha_hat_lpv_fr"}},
    {"figA16", {"t", "F_ER_healthy", "F_ER"}},
    {"figA17", {"t", "z_def_mm", "zs_ddot", "z_def_dot_mm_s"}},
    {"figA18", {"t", "alpha", "alpha_hat_lpv", "alpha_hat_smo"}},
    // Not in the paper: issue 13's experiment, one case healthy / faulty / tolerant (ftc-iso-c-30.csv).
    {"figFTC", {"t", "tyre_force_h", "tyre_force_f", "tyre_force_t", "zs_ddot_h", "zs_ddot_f", "zs_ddot_t", "alpha",
                "alpha_hat_t", "alpha_used_t"}},
};

const std::vector<std::string> kTopFiles = {
    "index.html",      "reproduce.json",         "table3.csv",           "design.json",        "design-paper-vertex.json",
    "design-bench.json", "analysis.json",        "analysis-paper-vertex.json", "bench-identification.json", "identify.json",
    "paper-sim.json",  "paper-appendix-a.json",  "paper-bench.json",     "gains.toml",         "gains-paper-vertex.toml",
    "gains-bench.toml", "paper-sim.csv",         "paper-bench.csv",      "paper-appendix-a.csv", "identify-fit.csv",
    "analysis/sigma_road_error.csv", "analysis/sigma_noise.csv", "logs/design.log", "ftc.json",
    "ftc-iso-c-30.csv"};

CommandResult runShell(const std::string& command, const TemporaryDirectory& scratch) {
  const auto out = scratch.path() / "stdout.txt";
  const auto err = scratch.path() / "stderr.txt";
  const int status = std::system((command + " > '" + out.string() + "' 2> '" + err.string() + "'").c_str());
  CommandResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = readWhole(out);
  result.err = readWhole(err);
  return result;
}

std::set<std::string> entries(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

std::string unescape(std::string text) {
  const std::pair<const char*, const char*> entities[] = {{"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&#39;", "'"}, {"&amp;", "&"}};
  for (const auto& [from, to] : entities) {
    for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + 1)) text.replace(at, std::strlen(from), to);
  }
  return text;
}

// The checks of one quick run (one TEST: ctest runs each TEST in its own process, and the run is the
// expensive part).
struct QuickRun {
  TemporaryDirectory scratch;
  fs::path out = scratch.path() / "nested" / "paper";
  CommandResult result = runCli("reproduce --quick --out '" + out.string() + "' --json", scratch);
};

void checkWritesEveryListedFile(const QuickRun& run) {
  ASSERT_EQ(run.result.exit_code, 0) << run.result.err;
  for (const std::string& file : kTopFiles) EXPECT_TRUE(fs::is_regular_file(run.out / file)) << file;
  for (const auto& [id, columns] : kFigures) {
    for (const char* ext : {".png", ".svg", ".csv", ".gp"}) {
      const fs::path file = run.out / "figures" / (id + ext);
      EXPECT_TRUE(fs::is_regular_file(file) && fs::file_size(file) > 0) << file;
    }
  }
  EXPECT_EQ(entries(run.out.parent_path()), (std::set<std::string>{"paper"})) << "no staging directory left";
}

void checkEveryPngDecodesAndShowsAPlot(const QuickRun& run) {
  ASSERT_EQ(run.result.exit_code, 0) << run.result.err;
  for (const auto& [id, columns] : kFigures) {
    const PngStats png = pngStats((run.out / "figures" / (id + ".png")).string());
    ASSERT_TRUE(png.decoded) << id << ": " << png.error;
    EXPECT_TRUE(looksLikeAPlot(png)) << id << ": " << png.distinct_colours << " colours, "
                                     << png.non_background_fraction << " non-background";
  }
}

void checkEveryCsvHasTheColumnsItsPlotNeeds(const QuickRun& run) {
  ASSERT_EQ(run.result.exit_code, 0) << run.result.err;
  const std::regex using_re("using (\\d+):(\\d+)");
  for (const auto& [id, columns] : kFigures) {
    const io::TimeSeries csv = io::readTimeSeries((run.out / "figures" / (id + ".csv")).string());
    for (const std::string& column : columns) EXPECT_TRUE(csv.has(column)) << id << ": " << column;
    EXPECT_GT(csv.rows(), 10u) << id;
    // Every column the script draws exists and has finite values.
    const std::string script = readWhole(run.out / "figures" / (id + ".gp"));
    std::size_t curves = 0;
    for (auto it = std::sregex_iterator(script.begin(), script.end(), using_re); it != std::sregex_iterator(); ++it, ++curves) {
      const std::size_t y = std::stoul((*it)[2]);
      ASSERT_LE(y, csv.names.size()) << id;
      const auto& values = csv.columns[y - 1];
      EXPECT_TRUE(std::any_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); })) << id << " " << csv.names[y - 1];
    }
    EXPECT_GT(curves, 0u) << id;
  }
  // Table 3 as data: every bound at least the worst frozen norm the independent check measured in its scope.
  std::map<std::string, std::pair<double, double>> rows;  // quantity -> (banded, paper vertex)
  std::istringstream lines(readWhole(run.out / "table3.csv"));
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "quantity,paper,banded,paper_vertex");
  while (std::getline(lines, line)) {
    std::vector<std::string> cells;
    std::istringstream fields(line);
    for (std::string cell; std::getline(fields, cell, ',');) cells.push_back(cell);
    ASSERT_EQ(cells.size(), 4u) << line;
    rows[cells[0]] = {std::stod(cells[2]), std::stod(cells[3])};
  }
  ASSERT_TRUE(rows.count("gamma_h2 (trace N)") && rows.count("gamma_inf (1/m)"));
  const auto& certified_h2 = rows.at("certified_h2");
  const auto& frozen_h2 = rows.at("worst_frozen_h2");
  EXPECT_GE(certified_h2.first, frozen_h2.first * (1.0 - 1e-6));    // banded
  EXPECT_GE(certified_h2.second, frozen_h2.second * (1.0 - 1e-6));  // paper vertex
  EXPECT_GE(rows.at("certified_hinf (1/m)").first, rows.at("worst_frozen_hinf (1/m)").first * (1.0 - 1e-6));
  EXPECT_GE(rows.at("rate_bounded_hinf (1/m)").first, rows.at("worst_frozen_hinf (1/m)").first * (1.0 - 1e-6));
  EXPECT_LE(rows.at("rate_bounded_hinf (1/m)").first, rows.at("certified_hinf (1/m)").first);
  EXPECT_TRUE(std::isnan(rows.at("rate_bounded_hinf (1/m)").second));  // no guarantee between the vertices
}

void checkNumbersInTheReportEqualTheirJsonSources(const QuickRun& run) {
  ASSERT_EQ(run.result.exit_code, 0) << run.result.err;
  std::string html = readWhole(run.out / "index.html");
  for (std::size_t at = html.find("data:image/png;base64,"); at != std::string::npos; at = html.find("data:image/png;base64,", at + 1)) {
    html.erase(at, html.find('"', at) - at);  // the images: no regex over megabytes of base64
  }
  const std::regex cell_re("<td class=\"(num|txt)\" data-src=\"([^\"#]+)#([^\"]*)\">([^<]*)</td>");
  std::map<std::string, nlohmann::json> sources;
  std::size_t numbers = 0, texts = 0;
  std::set<std::string> files;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), cell_re); it != std::sregex_iterator(); ++it) {
    const std::string file = unescape((*it)[2]), pointer = unescape((*it)[3]), shown = unescape((*it)[4]);
    files.insert(file);
    if (!sources.count(file)) sources[file] = nlohmann::json::parse(readWhole(run.out / file));
    const nlohmann::json& root = sources[file];
    const nlohmann::json::json_pointer where(pointer);
    ASSERT_TRUE(root.contains(where)) << file << "#" << pointer;
    const nlohmann::json& value = root.at(where);
    if (value.is_null()) {
      EXPECT_EQ(shown, "-") << file << "#" << pointer;
    } else if (value.is_number()) {
      const double expected = value.get<double>(), got = std::stod(shown);
      EXPECT_LE(std::abs(got - expected), 5e-3 * std::abs(expected) + 1e-12) << file << "#" << pointer << ": shown " << shown
                                                                            << ", JSON " << expected;
      ++numbers;
    } else if (value.is_boolean()) {
      EXPECT_EQ(shown, value.get<bool>() ? "yes" : "no") << file << "#" << pointer;
    } else {
      EXPECT_EQ(shown, value.get<std::string>()) << file << "#" << pointer;
      ++texts;
    }
  }
  EXPECT_GT(numbers, 100u);
  EXPECT_GT(texts, 3u);
  for (const char* f : {"design.json", "analysis.json", "identify.json", "paper-sim.json", "paper-bench.json",
                        "paper-appendix-a.json", "reproduce.json", "design-paper-vertex.json"}) {
    EXPECT_TRUE(files.count(f)) << "the report shows numbers from " << f;
  }
  // No number cell without a source, no missing value.
  EXPECT_EQ(html.find("<td class=\"num\">"), std::string::npos);
  EXPECT_EQ(html.find("class=\"missing\""), std::string::npos);
}

void checkTheReportIsSelfContainedAndShowsEveryFigureWithItsCaption(const QuickRun& run) {
  ASSERT_EQ(run.result.exit_code, 0) << run.result.err;
  const std::string html = readWhole(run.out / "index.html");
  // (std::regex recurses per character: no regex over megabytes of base64.)
  std::size_t images = 0;
  for (std::size_t at = html.find("<img src=\""); at != std::string::npos; at = html.find("<img src=\"", at + 1), ++images) {
    EXPECT_EQ(html.compare(at + 10, 22, "data:image/png;base64,"), 0) << html.substr(at, 60);
  }
  EXPECT_EQ(html.find("src=\"figures/"), std::string::npos);
  EXPECT_EQ(images, kFigures.size());
  for (const auto& [id, columns] : kFigures) EXPECT_NE(html.find("id=\"" + id + "\""), std::string::npos) << id;
  for (const char* caption : {"Simulation of Fault Estimation", "Model vs. Real Data", "H_inf Bounds on Disturbance",
                              "Comparison to Sliding-Mode Approach", "LMI Solutions"}) {
    EXPECT_NE(html.find(caption), std::string::npos) << caption;
  }
  EXPECT_NE(html.find("--quick"), std::string::npos) << "the quick report says it is a fast look";
  EXPECT_NE(html.find("simulated"), std::string::npos) << "Fig 3 says its bench data are simulated";
}

void checkPrintsOneJsonObjectProgressAndASummary(const QuickRun& run) {
  ASSERT_EQ(run.result.exit_code, 0) << run.result.err;
  const nlohmann::json summary = nlohmann::json::parse(run.result.out);  // exactly one object, nothing else
  EXPECT_EQ(summary["mode"], "quick");
  EXPECT_EQ(summary["figures"].size(), kFigures.size());
  EXPECT_EQ(fs::path(summary["index"].get<std::string>()), run.out / "index.html");
  for (int i = 1; i <= 12; ++i) EXPECT_NE(run.result.err.find("reproduce: [" + std::to_string(i) + "/12] "), std::string::npos) << i;
  EXPECT_NE(run.result.err.find("s elapsed)"), std::string::npos);
  EXPECT_NE(run.result.err.find("time (s)"), std::string::npos) << "closing summary table";
  // Summaries name files relative to the report directory, never the staging directory.
  EXPECT_EQ(readWhole(run.out / "paper-sim.json").find(".partial-"), std::string::npos);
  const nlohmann::json sim = nlohmann::json::parse(readWhole(run.out / "paper-sim.json"));
  EXPECT_EQ(sim["output"], "paper-sim.csv");
}

TEST(ReproduceCli, QuickWritesEveryFigureAndAReportThatMatchesItsSources) {
  const QuickRun run;
  ASSERT_EQ(run.result.exit_code, 0) << run.result.err;
  {
    SCOPED_TRACE("WritesEveryListedFile");
    checkWritesEveryListedFile(run);
  }
  {
    SCOPED_TRACE("EveryPngDecodesAndShowsAPlot");
    checkEveryPngDecodesAndShowsAPlot(run);
  }
  {
    SCOPED_TRACE("EveryCsvHasTheColumnsItsPlotNeeds");
    checkEveryCsvHasTheColumnsItsPlotNeeds(run);
  }
  {
    SCOPED_TRACE("NumbersInTheReportEqualTheirJsonSources");
    checkNumbersInTheReportEqualTheirJsonSources(run);
  }
  {
    SCOPED_TRACE("TheReportIsSelfContainedAndShowsEveryFigureWithItsCaption");
    checkTheReportIsSelfContainedAndShowsEveryFigureWithItsCaption(run);
  }
  {
    SCOPED_TRACE("PrintsOneJsonObjectProgressAndASummary");
    checkPrintsOneJsonObjectProgressAndASummary(run);
  }
}

TEST(ReproduceCli, AnUnwritableOutputIsBadInputAndWritesNothing) {
  TemporaryDirectory scratch;
  const auto file = scratch.write("plain-file", "x");
  const fs::path out = file / "paper";
  const CommandResult result = runCli("reproduce --quick --out '" + out.string() + "'", scratch);
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_NE(result.err.find(out.string()), std::string::npos) << result.err;
  EXPECT_EQ(result.err.find("reproduce: [1/12]"), std::string::npos) << "fails before any stage runs";
  EXPECT_EQ(entries(scratch.path()), (std::set<std::string>{"plain-file", "stdout.txt", "stderr.txt"}));
}

TEST(ReproduceCli, ADirectoryLpvfeDidNotWriteIsNotReplaced) {
  TemporaryDirectory scratch;
  fs::create_directories(scratch.path() / "mine");
  scratch.write("mine/notes.txt", "keep");
  const CommandResult result = runCli("reproduce --quick --out '" + (scratch.path() / "mine").string() + "'", scratch);
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_NE(result.err.find("was not written by lpvfe"), std::string::npos) << result.err;
  EXPECT_EQ(entries(scratch.path() / "mine"), (std::set<std::string>{"notes.txt"}));
}

TEST(ReproduceCli, AMissingGnuplotIsAClearErrorBeforeAnyWork) {
  TemporaryDirectory scratch;
  const fs::path out = scratch.path() / "paper";
  const CommandResult result =
      runShell("LPVFE_GNUPLOT=/nonexistent/gnuplot " + std::string(LPVFE_CLI) + " reproduce --quick --out '" + out.string() + "'", scratch);
  EXPECT_EQ(result.exit_code, 1) << result.err;
  EXPECT_NE(result.err.find("gnuplot-nox"), std::string::npos) << result.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(ReproduceCli, AFailureMidRunLeavesThePreviousOutputExactlyAsItWas) {
  TemporaryDirectory scratch;
  // A previous output (it carries lpvfe's marker, so reproduce may replace it) ...
  const fs::path out = scratch.path() / "paper";
  fs::create_directories(out);
  scratch.write("paper/.lpvfe-output", "");
  scratch.write("paper/index.html", "previous report");
  // ... and a gnuplot that passes the start-up check but fails on the first figure.
  const auto fake = scratch.write("gnuplot", "#!/bin/sh\n[ \"$1\" = --version ] && exit 0\necho 'fake gnuplot: cannot draw' >&2\nexit 1\n");
  ::chmod(fake.c_str(), 0755);
  const CommandResult result =
      runShell("LPVFE_GNUPLOT='" + fake.string() + "' " + std::string(LPVFE_CLI) + " reproduce --quick --out '" + out.string() + "'", scratch);
  EXPECT_EQ(result.exit_code, 1) << result.err;
  EXPECT_NE(result.err.find("fake gnuplot: cannot draw"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("reproduce: [11/12] figures"), std::string::npos) << "the failure came after the stages ran";
  EXPECT_EQ(entries(out), (std::set<std::string>{".lpvfe-output", "index.html"}));
  EXPECT_EQ(readWhole(out / "index.html"), "previous report");
  EXPECT_EQ(entries(scratch.path()), (std::set<std::string>{"gnuplot", "paper", "stdout.txt", "stderr.txt"}))
      << "no staging directory left behind";
}

}  // namespace
}  // namespace lpvfe::testing
