// Multi-file outputs appear together or not at all (io/output_transaction.h): analyze's three CSVs and
// identify's damper file with its fit series; a failure leaves nothing new (no file, no empty directory)
// and an earlier output exactly as it was. And analyze reads an edited gains file only with
// --allow-edited-gains, like the other readers of gains files.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "cli_test_support.h"

namespace lpvfe::testing {
namespace {

namespace fs = std::filesystem;

struct Fixture {
  TemporaryDirectory scratch;
  fs::path gains;
};
const Fixture& fixture() {
  static Fixture f = [] {
    Fixture x;
    x.gains = x.scratch.path() / "gains.toml";
    EXPECT_EQ(runCli("design -o '" + x.gains.string() + "'", x.scratch).exit_code, 0);
    return x;
  }();
  return f;
}

std::string analyze(const fs::path& out, const TemporaryDirectory& scratch, const std::string& environment = "",
                    int expected = 0) {
  const CommandResult r =
      runCli("analyze '" + fixture().gains.string() + "' --points 3 --out '" + out.string() + "'", scratch, environment);
  EXPECT_EQ(r.exit_code, expected) << r.err;
  return r.err;
}

TEST(StagedOutputsCli, AnalyzeUnderARegularFileExits2AndCreatesNothing) {
  TemporaryDirectory scratch;
  const fs::path file = scratch.write("afile", "x");
  const std::string err = analyze(file / "sub", scratch, "", 2);
  EXPECT_NE(err.find("is not a directory"), std::string::npos) << err;
  EXPECT_EQ(readWhole(file), "x");
}

TEST(StagedOutputsCli, AnalyzeOnAFullDiskLeavesNoFileAndNoNewDirectory) {
  TemporaryDirectory scratch;
  // 10 kB: verification.csv (3 points) fits, sigma_road_error.csv does not. Before staging, the first stayed.
  const fs::path fresh = scratch.path() / "new" / "analysis";
  analyze(fresh, scratch, "LPVFE_FAIL_WRITES_AFTER_BYTES=10000", 1);
  EXPECT_FALSE(fs::exists(scratch.path() / "new"));
  // An earlier complete output is kept as it was, every file of it.
  const fs::path old = scratch.path() / "old";
  analyze(old, scratch);
  const std::string verification = readWhole(old / "verification.csv");
  fs::remove(old / "sigma_noise.csv");
  const std::string err = analyze(old, scratch, "LPVFE_FAIL_WRITES_AFTER_BYTES=10000", 1);
  EXPECT_NE(err.find("No space left on device"), std::string::npos) << err;
  EXPECT_EQ(readWhole(old / "verification.csv"), verification);
  EXPECT_FALSE(fs::exists(old / "sigma_noise.csv"));
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(old)) ++entries;
  EXPECT_EQ(entries, 2u);  // verification.csv, sigma_road_error.csv: no temporary left
}

TEST(StagedOutputsCli, AnalyzeRefusesAnEditedGainsFileUnlessAllowed) {
  TemporaryDirectory scratch;
  const std::string text = readWhole(fixture().gains);
  const std::string edited_text = std::regex_replace(text, std::regex("created = \"[^\"]*\""), "created = \"2000-01-01T00:00:00Z\"",
                                                     std::regex_constants::format_first_only);
  ASSERT_NE(edited_text, text);
  const fs::path edited = scratch.write("edited.toml", edited_text);
  const fs::path out = scratch.path() / "a";
  const CommandResult refused = runCli("analyze '" + edited.string() + "' --points 3 --out '" + out.string() + "'", scratch);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("key 'digest'"), std::string::npos) << refused.err;
  EXPECT_FALSE(fs::exists(out));
  const CommandResult allowed =
      runCli("analyze '" + edited.string() + "' --points 3 --allow-edited-gains --out '" + out.string() + "'", scratch);
  EXPECT_EQ(allowed.exit_code, 0) << allowed.err;
  EXPECT_NE(allowed.err.find("analyze: warning:"), std::string::npos) << allowed.err;
  EXPECT_TRUE(fs::exists(out / "sigma_noise.csv"));
}

}  // namespace
}  // namespace lpvfe::testing
