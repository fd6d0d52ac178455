// `lpvfe report RUN`: the standard plots of a simulate run and of an estimate run.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>
#include <cstdlib>
#include <sstream>
#include <unistd.h>

#include "cli_test_support.h"
#include "report/png_check.h"

namespace lpvfe::testing {
namespace {

namespace fs = std::filesystem;

const std::string kScenario = sineStepScenarioToml({.duration = 1.0, .duty = 0.2, .t_start = 0.5, .alpha_end = 0.7, .metrics_from = 0.0, .estimators = {"lpv", "smo"}});

// A design with a coarse verification grid (fast under the sanitizers) and a run simulated with it.
class ReportCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scratch_ = new TemporaryDirectory;
    const auto config = scratch_->write("design.toml", "[road_model]\nkind = \"sine\"\nfrequency = 6.9\n[verification]\npoints = 51\n");
    const auto scenario = scratch_->write("run.toml", kScenario);
    gains_ = scratch_->path() / "gains.toml";
    run_ = scratch_->path() / "run.csv";
    design_ = new CommandResult(runCli("design --config '" + config.string() + "' -o '" + gains_.string() + "'", *scratch_));
    simulate_ = new CommandResult(
        runCli("simulate '" + scenario.string() + "' --gains '" + gains_.string() + "' -o '" + run_.string() + "'", *scratch_));
  }
  static void TearDownTestSuite() {
    delete design_;
    delete simulate_;
    delete scratch_;
  }
  static TemporaryDirectory* scratch_;
  static fs::path gains_, run_;
  static CommandResult* design_;
  static CommandResult* simulate_;
};
TemporaryDirectory* ReportCli::scratch_ = nullptr;
fs::path ReportCli::gains_, ReportCli::run_;
CommandResult* ReportCli::design_ = nullptr;
CommandResult* ReportCli::simulate_ = nullptr;

void expectFigures(const fs::path& out, const std::vector<std::string>& names) {
  for (const std::string& name : names) {
    const PngStats png = pngStats((out / (name + ".png")).string());
    ASSERT_TRUE(png.decoded) << name << ": " << png.error;
    EXPECT_TRUE(looksLikeAPlot(png)) << name;
    for (const char* ext : {".svg", ".csv", ".gp"}) EXPECT_TRUE(fs::is_regular_file(out / (name + ext))) << name << ext;
  }
  const std::string html = readWhole(out / "index.html");
  std::size_t images = 0;
  for (std::size_t at = html.find("<img src=\"data:image/png;base64,"); at != std::string::npos;
       at = html.find("<img src=\"data:image/png;base64,", at + 1)) {
    ++images;
  }
  EXPECT_EQ(images, names.size());
}

TEST_F(ReportCli, DrawsASimulateRun) {
  ASSERT_EQ(design_->exit_code, 0) << design_->err;
  ASSERT_EQ(simulate_->exit_code, 0) << simulate_->err;
  const fs::path out = scratch_->path() / "sim-report";
  const CommandResult result = runCli("report '" + run_.string() + "' --out '" + out.string() + "' --gains '" + gains_.string() + "' --json", *scratch_);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const nlohmann::json summary = nlohmann::json::parse(result.out);
  EXPECT_EQ(summary["figures"], nlohmann::json::array({"alpha", "forces", "outputs", "rho", "alarms"}));
  EXPECT_GT(summary["rho_eps"].get<double>(), 0.0);
  expectFigures(out, {"alpha", "forces", "outputs", "rho", "alarms"});
  // The alpha figure's data: the truth and both estimators.
  const std::string header = readWhole(out / "alpha.csv").substr(0, readWhole(out / "alpha.csv").find('\n'));
  EXPECT_EQ(header, "t,alpha,alpha_hat_lpv,alpha_hat_smo");
  // The frozen band is drawn at the gains file's rho_eps.
  const std::string script = readWhole(out / "rho.gp");
  EXPECT_NE(script.find("frozen band"), std::string::npos);
}

TEST_F(ReportCli, DrawsAnEstimateRunOfALogWithoutTheSimulationTruth) {
  ASSERT_EQ(simulate_->exit_code, 0) << simulate_->err;
  // A log as a user would have it: the measured columns only, then `estimate` on it.
  const auto est = scratch_->path() / "estimate.csv";
  const CommandResult estimate = runCli("estimate --gains '" + gains_.string() + "' --data '" + run_.string() +
                                            "' --estimators lpv -o '" + est.string() + "'", *scratch_);
  ASSERT_EQ(estimate.exit_code, 0) << estimate.err;
  const fs::path out = scratch_->path() / "est-report";
  const CommandResult result = runCli("report '" + est.string() + "' --out '" + out.string() + "' --json", *scratch_);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const nlohmann::json summary = nlohmann::json::parse(result.out);
  EXPECT_GT(summary["rho_eps"].get<double>(), 0.0) << "the band read off the run";
  std::vector<std::string> names;
  for (const auto& n : summary["figures"]) names.push_back(n.get<std::string>());
  EXPECT_EQ(names, (std::vector<std::string>{"alpha", "forces", "outputs", "rho", "alarms"}));
  expectFigures(out, names);
}

// The browser: $LPVFE_CHROMIUM, else `chromium` on PATH (scripts/setup.sh installs Debian's); empty if none.
std::string findChromium() {
  if (const char* env = std::getenv("LPVFE_CHROMIUM"); env != nullptr && *env != '\0') return env;
  if (const char* path = std::getenv("PATH"); path != nullptr) {
    std::stringstream dirs(path);
    for (std::string dir; std::getline(dirs, dir, ':');) {
      const fs::path file = fs::path(dir.empty() ? "." : dir) / "chromium";
      if (access(file.c_str(), X_OK) == 0) return file.string();
    }
  }
  return "";
}

// A page that loads `page` in a frame and, once it has loaded, writes into its own DOM how many of the
// frame's images the browser decoded (naturalWidth > 0): an image whose data URI is cut or corrupt counts
// as broken, which the HTML text alone cannot show.
std::string imageCheckPage(const fs::path& page) {
  return "<!doctype html><html><body><iframe id=\"page\" src=\"file://" + page.string() +
         "\" width=\"1200\" height=\"2000\"></iframe>\n<script>\n"
         "document.getElementById('page').addEventListener('load', function () {\n"
         "  var doc = this.contentDocument, out = document.createElement('pre'), loaded = 0, broken = [];\n"
         "  out.id = 'result';\n"
         "  if (!doc) { out.textContent = 'no access to the page'; document.body.appendChild(out); return; }\n"
         "  for (var i = 0; i < doc.images.length; ++i) {\n"
         "    if (doc.images[i].complete && doc.images[i].naturalWidth > 0) ++loaded; else broken.push(doc.images[i].alt);\n"
         "  }\n"
         "  out.textContent = 'images=' + doc.images.length + ' loaded=' + loaded + ' broken=' + JSON.stringify(broken);\n"
         "  document.body.appendChild(out);\n"
         "});\n</script></body></html>\n";
}

TEST_F(ReportCli, ThePageRendersInAHeadlessBrowserWithEveryFigureLoaded) {
  ASSERT_EQ(simulate_->exit_code, 0) << simulate_->err;
  const std::string chromium = findChromium();
  if (chromium.empty()) GTEST_SKIP() << "chromium is not installed (scripts/setup.sh installs it; or set LPVFE_CHROMIUM)";
  const fs::path out = scratch_->path() / "browser-report";
  const CommandResult report = runCli("report '" + run_.string() + "' --out '" + out.string() + "' --gains '" + gains_.string() + "'", *scratch_);
  ASSERT_EQ(report.exit_code, 0) << report.err;
  // Its own profile directory (HOME may be read-only); no sandbox (CI runs as root); no GPU.
  const std::string browser = "'" + chromium + "' --headless --no-sandbox --disable-gpu --hide-scrollbars --user-data-dir='" +
                              (scratch_->path() / "chromium-profile").string() + "' ";
  const fs::path check = scratch_->write("image-check.html", imageCheckPage(fs::absolute(out / "index.html")));
  const CommandResult dom = runShellCommand(browser + "--allow-file-access-from-files --virtual-time-budget=10000 --dump-dom 'file://" +
                                                fs::absolute(check).string() + "'", *scratch_);
  ASSERT_EQ(dom.exit_code, 0) << dom.err;
  const std::size_t at = dom.out.find("<pre id=\"result\">");
  ASSERT_NE(at, std::string::npos) << "the check did not run: " << dom.out.substr(0, 2000);
  const std::string result = dom.out.substr(at + 17, dom.out.find('<', at + 17) - at - 17);
  EXPECT_EQ(result, "images=5 loaded=5 broken=[]");
  // The screenshots: the browser lays the page out at the window's size, and the figures are what it draws
  // most of: the same page with its images hidden (visibility: hidden keeps the layout; only headings, captions
  // and the figures' frames are drawn) draws less than half as much (a third, measured on this page).
  const auto screenshot = [&](const fs::path& page, const std::string& name) {
    const fs::path shot = scratch_->path() / name;
    const CommandResult run = runShellCommand(browser + "--window-size=1200,2400 --screenshot='" + shot.string() + "' 'file://" +
                                                  fs::absolute(page).string() + "'", *scratch_);
    EXPECT_EQ(run.exit_code, 0) << run.err;
    return pngStats(shot.string());
  };
  std::string text_only = readWhole(out / "index.html");
  for (std::size_t img = text_only.find("<img "); img != std::string::npos; img = text_only.find("<img ", img + 1)) {
    text_only.insert(img + 5, "style=\"visibility: hidden\" ");
  }
  const fs::path text_page = scratch_->write("text-only.html", text_only);
  const PngStats page = screenshot(out / "index.html", "page.png");
  const PngStats text = screenshot(text_page, "text-only.png");
  ASSERT_TRUE(page.decoded) << page.error;
  ASSERT_TRUE(text.decoded) << text.error;
  EXPECT_EQ(page.width, 1200u);
  EXPECT_EQ(page.height, 2400u);
  EXPECT_TRUE(looksLikeAPlot(page));
  EXPECT_GT(page.non_background_fraction, 2.0 * text.non_background_fraction)
      << page.non_background_fraction << " against " << text.non_background_fraction << " without the images";
}

TEST_F(ReportCli, BadInputIsExitTwoAndWritesNothing) {
  ASSERT_EQ(simulate_->exit_code, 0) << simulate_->err;
  const auto other = scratch_->write("other.csv", "t,x\n0,1\n1,2\n");
  const fs::path out = scratch_->path() / "other-report";
  CommandResult result = runCli("report '" + other.string() + "' --out '" + out.string() + "'", *scratch_);
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("other.csv"), std::string::npos) << result.err;
  EXPECT_FALSE(fs::exists(out));
  const auto file = scratch_->write("a-file", "x");
  result = runCli("report '" + run_.string() + "' --out '" + (file / "r").string() + "'", *scratch_);
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_NE(result.err.find((file / "r").string()), std::string::npos) << result.err;
}

}  // namespace
}  // namespace lpvfe::testing
