// Running a campaign (campaign/campaign_runner.h) on the tiny campaign of tests/campaign/data: the
// results are bit-identical with 1 and 2 threads, after an interrupted run is resumed, and under
// `mpirun -n 2`; the ROC from the stored per-threshold statistics equals a direct rerun at that threshold;
// a failing case is recorded with its error and the others complete; the HTML page draws every figure from
// the tables.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <sys/wait.h>

#include "lpvfe/campaign/campaign_file.h"
#include "lpvfe/campaign/campaign_runner.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/report/campaign_page.h"
#include "lpvfe/report/gnuplot.h"
#include "lpvfe/report/html.h"

namespace lpvfe::campaign {
namespace {

namespace fs = std::filesystem;

const std::string kTiny = std::string(LPVFE_SOURCE_DIR) + "/tests/campaign/data/tiny.toml";

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("lpvfe-campaign-run-test-" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir.parent_path());
  return dir;
}

std::string text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

// The per-case records without their wall time (the one field that differs between runs).
std::vector<std::string> records(const fs::path& out) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(out / "cases")) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  std::vector<std::string> result;
  for (const fs::path& f : files) {
    io::Json j = io::Json::parse(text(f));
    j.erase("wall_seconds");
    result.push_back(f.filename().string() + ":" + j.dump());
  }
  return result;
}

// One design cache for every in-process run: under the sanitizers a design takes many seconds.
DesignCache& sharedDesigns() {
  static DesignCache designs;
  return designs;
}

// A quiet run into `out` on `jobs` threads with the shared design cache (or `designs`).
RunOptions quietRun(const fs::path& out, int jobs, DesignCache& designs = sharedDesigns()) {
  RunOptions options;
  options.out = out.string();
  options.jobs = jobs;
  options.progress = false;
  options.designs = &designs;
  return options;
}

const Campaign& tiny() {
  static const Campaign c = [] {
    io::setDataDirectory(LPVFE_SOURCE_DIR);
    return loadCampaign(kTiny);
  }();
  return c;
}

// One reference run on 1 thread, shared by the tests.
const fs::path& reference() {
  static const fs::path out = [] {
    const fs::path dir = scratch("jobs1");
    RunOptions options = quietRun(dir, 1);
    runCampaign(tiny(), options);
    return dir;
  }();
  return out;
}

TEST(CampaignRun, IdenticalWithOneAndTwoThreadsAndAfterResume) {
  const Campaign& c = tiny();
  ASSERT_EQ(c.cases.size(), 6u);
  const fs::path one = reference();
  const std::string csv = text(one / "cases.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 7) << csv;  // header + 6 cases x 1 estimator

  const fs::path two = scratch("jobs2");
  RunOptions options = quietRun(two, 2);
  runCampaign(c, options);
  EXPECT_EQ(text(two / "cases.csv"), csv);
  EXPECT_EQ(text(two / "roc.csv"), text(one / "roc.csv"));
  EXPECT_EQ(records(two), records(one));

  // Interrupted after 2 cases, then resumed on 2 threads: the same results, only the rest run again.
  const fs::path resumed = scratch("resumed");
  options.out = resumed.string();
  options.limit = 2;
  const io::Json partial = runCampaign(c, options);
  EXPECT_EQ(partial["completed"], 2);
  options.limit.reset();
  options.resume = true;
  const io::Json rest = runCampaign(c, options);
  EXPECT_EQ(rest["resumed"], 2);
  EXPECT_EQ(rest["ran"], 4);
  EXPECT_EQ(text(resumed / "cases.csv"), csv);
  EXPECT_EQ(text(resumed / "roc.csv"), text(one / "roc.csv"));
  EXPECT_EQ(records(resumed), records(one));
}

// A case's record is written without fsync (io::Durability::kProcessCrash): a power cut may leave it empty
// or short. `--resume` must then run that case again, not trust or choke on the remains.
TEST(CampaignRun, AResumeRunsAgainTheCasesWhoseRecordsAPowerCutLeftShort) {
  const Campaign& c = tiny();
  const fs::path out = scratch("power-cut");
  RunOptions options = quietRun(out, 1);
  options.limit = 3;
  runCampaign(c, options);
  std::vector<fs::path> written;
  for (const auto& entry : fs::directory_iterator(out / "cases")) written.push_back(entry.path());
  std::sort(written.begin(), written.end());
  ASSERT_EQ(written.size(), 3u);
  const std::string whole = text(written[1]);
  fs::resize_file(written[0], 0);               // the data never reached the disk
  fs::resize_file(written[1], whole.size() / 2);  // part of it did
  options.limit.reset();
  options.resume = true;
  const io::Json rest = runCampaign(c, options);
  EXPECT_EQ(rest["resumed"], 1);
  EXPECT_EQ(rest["ran"], 5);
  EXPECT_EQ(rest["failed"], 0);
  EXPECT_EQ(text(out / "cases.csv"), text(reference() / "cases.csv"));
  EXPECT_EQ(text(out / "roc.csv"), text(reference() / "roc.csv"));
  EXPECT_EQ(records(out), records(reference()));
}

// With its own design cache, the second worker waits for the design and simulates the next cases' plants
// meanwhile (campaign/plant_prefetch.h): the results are still the reference run's, byte for byte.
TEST(CampaignRun, PlantsSimulatedWhileWaitingForTheDesignChangeNothing) {
  const fs::path out = scratch("prefetch");
  DesignCache fresh;
  RunOptions options = quietRun(out, 2, fresh);
  const io::Json summary = runCampaign(tiny(), options);
  EXPECT_GE(summary["plants_ahead"].get<std::size_t>(), 1u) << "the waiting worker simulated ahead";
  EXPECT_EQ(text(out / "cases.csv"), text(reference() / "cases.csv"));
  EXPECT_EQ(text(out / "roc.csv"), text(reference() / "roc.csv"));
  EXPECT_EQ(records(out), records(reference()));
}

TEST(CampaignRun, RocFromStoredStatisticsEqualsADirectRerun) {
  const Campaign& c = tiny();
  const fs::path out = reference();
  std::vector<std::optional<io::Json>> stored;
  for (std::size_t i = 0; i < c.cases.size(); ++i) {
    std::ostringstream name;
    name << std::setw(6) << std::setfill('0') << i << ".json";
    stored.push_back(io::Json::parse(text(out / "cases" / name.str())));
  }
  const std::vector<RocPoint> roc = computeRoc(c, stored);
  ASSERT_EQ(roc.size(), c.roc_thresholds.size());
  DesignCache& designs = sharedDesigns();
  bool some_detection = false, some_miss = false, some_false_alarm = false;
  // Two of the thresholds, rerun (a rerun per threshold is the expensive part): 0.045, where the slow
  // damper lag alarms falsely, and 0.3, where a loss of 0.2 is missed.
  for (const std::size_t t : {std::size_t{1}, std::size_t{4}}) {
    // Rerun every case with the alarm's threshold set to this one: its metrics count the alarms directly.
    estimation::VerdictOptions verdict;
    verdict.alarm.threshold = c.roc_thresholds[t];
    int detected = 0, faulty = 0, false_alarms = 0;
    double healthy_seconds = 0.0;
    for (const CampaignCase& k : c.cases) {
      const io::Json r = runCase(c, k, designs, verdict);
      ASSERT_EQ(r["error"], "") << r["error"];
      const io::Json& e = r["estimators"][0];
      const double delay = e["detect_delay"].is_null() ? NAN : e["detect_delay"].get<double>();
      // The stored statistic of this case at this threshold is the rerun's.
      const io::Json& sweep = (*stored[k.index])["estimators"][0]["sweep"];
      EXPECT_EQ(sweep["false_alarms"][t].get<int>(), e["false_alarms"].get<int>()) << k.index << " at " << c.roc_thresholds[t];
      EXPECT_EQ(sweep["detect_delay"][t].dump(), e["detect_delay"].dump()) << k.index << " at " << c.roc_thresholds[t];
      false_alarms += e["false_alarms"].get<int>();
      healthy_seconds += r["healthy_seconds"].get<double>();
      if (r["faulty"].get<bool>()) {
        ++faulty;
        if (delay <= c.detection_window) ++detected;
      }
    }
    EXPECT_EQ(roc[t].threshold, c.roc_thresholds[t]);
    EXPECT_EQ(roc[t].faulty_cases, faulty);
    EXPECT_DOUBLE_EQ(roc[t].detection_probability, static_cast<double>(detected) / faulty);
    EXPECT_DOUBLE_EQ(roc[t].false_alarms_per_hour, false_alarms / (healthy_seconds / 3600.0));
    some_detection |= detected > 0;
    some_miss |= detected < faulty;
    some_false_alarm |= false_alarms > 0;
  }
  // The thresholds span the curve (the tiny campaign's slow damper lag makes the low thresholds alarm
  // falsely): something is detected, something missed and something falsely alarmed.
  EXPECT_TRUE(some_detection);
  EXPECT_TRUE(some_miss);
  EXPECT_TRUE(some_false_alarm);
  EXPECT_EQ(designs.designs(), 1u);  // every case, run and threshold shares the one design
  // A ROC curve: a higher threshold never detects more nor alarms falsely more (an alarm raised falsely
  // before the onset and still up at it counts as the detection, sim/metrics.h).
  for (std::size_t t = 1; t < roc.size(); ++t) {
    EXPECT_LE(roc[t].detection_probability, roc[t - 1].detection_probability) << "threshold " << roc[t].threshold;
    EXPECT_LE(roc[t].false_alarms_per_hour, roc[t - 1].false_alarms_per_hour) << "threshold " << roc[t].threshold;
  }
}

TEST(CampaignRun, AFailingCaseIsRecordedAndTheOthersComplete) {
  Campaign c = tiny();
  c.cases[1].spec.drive.plant_damper.c_nom_scale = -1.0;  // the plant refuses it when the case runs
  const fs::path out = scratch("failing");
  RunOptions options = quietRun(out, 2);
  const io::Json summary = runCampaign(c, options);
  EXPECT_EQ(summary["completed"], 6);
  EXPECT_EQ(summary["failed"], 1);
  const io::Json record = io::Json::parse(text(out / "cases" / "000001.json"));
  EXPECT_NE(record["error"].get<std::string>().find("c_nom"), std::string::npos) << record["error"];
  const std::string csv = text(out / "cases.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 7);
  // The other cases are the reference run's, row for row.
  std::istringstream mine(csv), theirs(text(reference() / "cases.csv"));
  std::string a, b;
  for (int row = 0; std::getline(mine, a) && std::getline(theirs, b); ++row) {
    if (row != 2) EXPECT_EQ(a, b) << "row " << row;
    else EXPECT_NE(a.find("c_nom"), std::string::npos) << a;
  }
}

// `lpvfe campaign FILE ARGS` under `mpirun -n RANKS`, its stdout to OUT.json (and stderr to OUT.err).
// --allow-run-as-root: Open MPI refuses root without it (CI containers run as root); --oversubscribe: the
// ranks even where fewer slots are free. LeakSanitizer is off for the ranks: Open MPI keeps memory to exit.
// LPVFE_DATA_DIR: the ranks find the shipped scenarios where the in-process runs do, so both record them by
// the same built-in names.
int runUnderMpi(int ranks, const std::string& file, const std::string& args, const fs::path& out) {
  const std::string command = "ASAN_OPTIONS=detect_leaks=0 LPVFE_DATA_DIR=" + std::string(LPVFE_SOURCE_DIR) + " " +
                              std::string(LPVFE_MPIRUN) + " --allow-run-as-root --oversubscribe -x ASAN_OPTIONS -x LPVFE_DATA_DIR -n " +
                              std::to_string(ranks) + " " + LPVFE_CLI + " campaign " + file + " " + args + " --out " + out.string() +
                              " > " + out.string() + ".json 2> " + out.string() + ".err";
  return std::system(command.c_str());
}

TEST(CampaignRun, MpiTwoRanksEqualTheLocalRun) {
  if (!LPVFE_WITH_MPI) GTEST_SKIP() << "built with LPVFE_MPI=OFF";
  if (std::string(LPVFE_MPIRUN).empty()) GTEST_SKIP() << "no mpirun on this machine";
  const fs::path mpi = scratch("cli-mpi");
  // Compared with the in-process run on 1 thread (the CLI calls the same runCampaign).
  ASSERT_EQ(runUnderMpi(2, kTiny, "--quiet --json", mpi), 0) << text(mpi.string() + ".err");
  const io::Json summary = io::Json::parse(text(mpi.string() + ".json"));  // exactly one object: rank 0's
  EXPECT_EQ(summary["mpi_ranks"], 2);
  // A rank that waits for a design simulates its cases' plants meanwhile (which rank waits is a race), and
  // the cases that ran on one are counted; the files below are the local run's either way.
  EXPECT_LE(summary["plants_ahead"].get<int>(), summary["cases"].get<int>()) << summary.dump();
  EXPECT_GT(summary["mpi_init_seconds"].get<double>(), 0.0) << summary.dump();
  EXPECT_LT(summary["mpi_init_seconds"].get<double>(), summary["wall_seconds"].get<double>()) << summary.dump();
  std::printf("[mpi] plants_ahead %d of %d cases, MPI_Init %.3f s of %.3f s\n", summary["plants_ahead"].get<int>(),
              summary["cases"].get<int>(), summary["mpi_init_seconds"].get<double>(), summary["wall_seconds"].get<double>());
  EXPECT_TRUE(fs::is_regular_file(mpi / "index.html")) << "the campaign command draws its page";
  EXPECT_EQ(text(mpi / "cases.csv"), text(reference() / "cases.csv"));
  EXPECT_EQ(text(mpi / "roc.csv"), text(reference() / "roc.csv"));
  EXPECT_EQ(records(mpi), records(reference()));
}

// Under MPI each design is made once in the whole run, on the rank that first needed it, and the other
// ranks use that one (docs/campaigns.md, "MPI"): a campaign of two designs (two road models) run on 2 ranks
// reports two designs made in all, and gives the tables of the in-process run on 1 thread.
TEST(CampaignRun, MpiMakesEachDesignOnceAndEveryRankUsesIt) {
  if (!LPVFE_WITH_MPI) GTEST_SKIP() << "built with LPVFE_MPI=OFF";
  if (std::string(LPVFE_MPIRUN).empty()) GTEST_SKIP() << "no mpirun on this machine";
  const std::string file = std::string(LPVFE_SOURCE_DIR) + "/tests/campaign/data/two-designs.toml";
  const fs::path local = scratch("two-designs-local"), mpi = scratch("two-designs-mpi");
  io::setDataDirectory(LPVFE_SOURCE_DIR);
  RunOptions options = quietRun(local, 1);  // the 6 Hz design is the tiny campaign's (a design is slow under the sanitizers)
  runCampaign(loadCampaign(file), options);
  ASSERT_EQ(runUnderMpi(2, file, "--quiet --json --no-page", mpi), 0) << text(mpi.string() + ".err");
  const io::Json summary = io::Json::parse(text(mpi.string() + ".json"));
  EXPECT_EQ(summary["mpi_ranks"], 2);
  EXPECT_EQ(summary["designs"], 2) << summary.dump();
  ASSERT_EQ(summary["designs_by_rank"].size(), 2u) << summary.dump();
  EXPECT_EQ(summary["designs_by_rank"][0].get<int>() + summary["designs_by_rank"][1].get<int>(), 2) << summary.dump();
  EXPECT_EQ(text(mpi / "cases.csv"), text(local / "cases.csv"));
  EXPECT_EQ(text(mpi / "roc.csv"), text(local / "roc.csv"));
  EXPECT_EQ(records(mpi), records(local));
}

// A design that fails fails every case of it, on every rank, with its error (it travels through the
// exchange like a design): 3 ranks, two failing designs, every case recorded with the synthesis's message.
TEST(CampaignRun, MpiPassesAFailedDesignsErrorToEveryRank) {
  if (!LPVFE_WITH_MPI) GTEST_SKIP() << "built with LPVFE_MPI=OFF";
  if (std::string(LPVFE_MPIRUN).empty()) GTEST_SKIP() << "no mpirun on this machine";
  const std::string file = std::string(LPVFE_SOURCE_DIR) + "/tests/campaign/data/failing-design.toml";
  const fs::path mpi = scratch("failing-design-mpi");
  ASSERT_EQ(runUnderMpi(3, file, "--quiet --json --no-page", mpi), 0) << text(mpi.string() + ".err");
  const io::Json summary = io::Json::parse(text(mpi.string() + ".json"));
  EXPECT_EQ(summary["completed"], 4);
  EXPECT_EQ(summary["failed"], 4);
  EXPECT_EQ(summary["designs"], 2) << summary.dump();
  for (int i = 0; i < 4; ++i) {
    const io::Json record = io::Json::parse(text(mpi / "cases" / ("00000" + std::to_string(i) + ".json")));
    EXPECT_NE(record["error"].get<std::string>().find("must exceed decay_rate"), std::string::npos) << i << ": " << record["error"];
  }
}

// A campaign file refused under mpirun is refused by every rank; --json still prints one object (rank 0's
// error), and the run exits 2.
TEST(CampaignRun, MpiRefusedFileGivesOneJsonError) {
  if (!LPVFE_WITH_MPI) GTEST_SKIP() << "built with LPVFE_MPI=OFF";
  if (std::string(LPVFE_MPIRUN).empty()) GTEST_SKIP() << "no mpirun on this machine";
  const fs::path dir = scratch("refused-mpi");
  fs::create_directories(dir);
  {
    std::ofstream bad(dir / "bad.toml");
    bad << "seed = 1\nscenarios = [\"" << LPVFE_SOURCE_DIR << "/scenarios/stress/step.toml\"]\nestimators = [\"lpv\"]\n"
        << "[random]\ndamper.c_nom_scale = { distribution = \"normal\", mean = 1.0, sd = -0.1 }\n";
  }
  const fs::path out = dir / "out";
  const int status = runUnderMpi(2, (dir / "bad.toml").string(), "--quiet --json", out);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2) << text(out.string() + ".err");
  std::istringstream lines(text(out.string() + ".json"));
  std::vector<std::string> objects;
  for (std::string line; std::getline(lines, line);) {
    if (!line.empty()) objects.push_back(line);
  }
  ASSERT_EQ(objects.size(), 1u) << text(out.string() + ".json");
  const io::Json error = io::Json::parse(objects[0]);
  EXPECT_NE(error["error"]["message"].get<std::string>().find("sd"), std::string::npos) << objects[0];
  EXPECT_FALSE(fs::exists(out / "cases.csv"));
}

// The page (report/campaign_page.h) of the reference run: every figure embedded, the ROC table's numbers
// those of roc.csv, the delay figure's data the delays of cases.csv, the worst cases with their rerun command.
TEST(CampaignRun, HtmlPageShowsTheTablesNumbers) {
  const fs::path dir = scratch("page");
  fs::create_directories(dir);
  for (const char* f : {"cases.csv", "roc.csv", "summary.json"}) fs::copy_file(reference() / f, dir / f);
  ASSERT_TRUE(report::isCampaignDirectory(dir.string()));
  const report::CampaignPage page = report::writeCampaignPage(dir.string(), report::findGnuplot());
  const std::string html = text(page.index);
  EXPECT_EQ(page.figures, (std::vector<std::string>{"roc-lpv", "delay-lpv", "bias-lpv"}));
  std::size_t embedded = 0;
  for (std::size_t at = 0; (at = html.find("<img src=\"data:image/png;base64,", at)) != std::string::npos; ++at) ++embedded;
  EXPECT_EQ(embedded, page.figures.size());
  EXPECT_EQ(html.find("<img src=\"report/"), std::string::npos) << "every image is embedded, none linked";

  // Every ROC cell against its row of roc.csv.
  std::vector<std::vector<std::string>> rows;
  std::istringstream roc(text(dir / "roc.csv"));
  std::string line, header;
  std::getline(roc, header);
  while (std::getline(roc, line)) {
    std::vector<std::string> cells;
    std::stringstream split(line);
    for (std::string cell; std::getline(split, cell, ',');) cells.push_back(cell);
    cells.resize(6);
    rows.push_back(cells);
  }
  const std::vector<std::string> columns = {"estimator", "threshold", "detection_probability", "false_alarms_per_hour", "faulty_cases", "healthy_hours"};
  const std::regex cell("data-roc=\"lpv@([0-9]+)\" data-col=\"([a-z_]+)\">([^<]*)<");
  std::size_t checked = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), cell); it != std::sregex_iterator(); ++it) {
    const std::size_t row = std::stoul((*it)[1]);
    const std::size_t col = static_cast<std::size_t>(std::find(columns.begin(), columns.end(), (*it)[2].str()) - columns.begin());
    ASSERT_LT(row, rows.size());
    ASSERT_LT(col, columns.size());
    const std::string& source = rows[row][col];
    EXPECT_EQ((*it)[3].str(), report::formatNumber(source.empty() ? NAN : std::stod(source))) << "row " << row << " " << columns[col];
    ++checked;
  }
  EXPECT_EQ(checked, rows.size() * 5) << "every ROC point, five numbers each";

  // The delay figure's data: per loss, the median of the detected cases' delays in cases.csv.
  std::map<long, std::vector<double>> delays;
  std::istringstream cases(text(dir / "cases.csv"));
  std::getline(cases, header);
  std::vector<std::string> names;
  std::stringstream split_header(header);
  for (std::string n; std::getline(split_header, n, ',');) names.push_back(n);
  const auto at = [&](const std::string& n) { return static_cast<std::size_t>(std::find(names.begin(), names.end(), n) - names.begin()); };
  while (std::getline(cases, line)) {
    std::vector<std::string> cells;
    std::stringstream split(line);
    for (std::string c; std::getline(split, c, ',');) cells.push_back(c);
    cells.resize(names.size());
    if (cells[at("faulty")] != "1" || cells[at("detect_delay")].empty()) continue;
    const double delay = std::stod(cells[at("detect_delay")]);
    if (delay <= 2.0) delays[std::lround(std::stod(cells[at("loss")]) * 100.0)].push_back(delay);
  }
  ASSERT_GE(delays.size(), 2u) << "the tiny campaign detects both losses";
  std::istringstream figure(text(dir / "report" / "delay-lpv.csv"));
  std::getline(figure, header);
  for (const auto& [loss, d] : delays) {
    ASSERT_TRUE(std::getline(figure, line)) << "no row for loss " << loss;
    std::vector<double> sorted = d;
    std::sort(sorted.begin(), sorted.end());
    const double median = sorted.size() % 2 ? sorted[sorted.size() / 2] : 0.5 * (sorted[sorted.size() / 2 - 1] + sorted[sorted.size() / 2]);
    std::stringstream split(line);
    std::string x, m;
    std::getline(split, x, ',');
    std::getline(split, m, ',');
    EXPECT_DOUBLE_EQ(std::stod(x), static_cast<double>(loss));
    EXPECT_NEAR(std::stod(m), median, 1e-9 * std::abs(median) + 1e-12) << "loss " << loss;
  }
  // The worst cases with the command that reruns each alone.
  EXPECT_NE(html.find("Worst cases: lpv"), std::string::npos);
  EXPECT_NE(html.find("--only "), std::string::npos);

  // `lpvfe report DIR` on a campaign directory draws the same page.
  fs::remove(dir / "index.html");
  const std::string command = std::string(LPVFE_CLI) + " report " + dir.string() + " > " + (dir.string() + ".out") + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << text(dir.string() + ".out");
  EXPECT_EQ(text(dir / "index.html"), html);
}

}  // namespace
}  // namespace lpvfe::campaign
