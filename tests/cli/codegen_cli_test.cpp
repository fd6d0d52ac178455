// `lpvfe codegen`: writes the two C files with the gains file's provenance, they compile as strict C99, and a
// gains file with a missing field or made for another model is refused (exit 2) with the file and key
// named and nothing written.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <regex>

#include "cli_test_support.h"

namespace lpvfe::testing {
namespace {

struct GainsFixture {
  TemporaryDirectory scratch;
  std::filesystem::path gains;
  std::string text;
};

const GainsFixture& gainsFixture() {
  static GainsFixture f = [] {
    GainsFixture x;
    x.gains = x.scratch.path() / "gains.toml";
    const CommandResult r = runCli("design -o '" + x.gains.string() + "'", x.scratch);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    x.text = readWhole(x.gains);
    return x;
  }();
  return f;
}

TEST(CodegenCli, WritesCompilableC99WithTheGainsFilesProvenance) {
  const GainsFixture& f = gainsFixture();
  TemporaryDirectory scratch;
  for (const std::string precision : {"", " --float"}) {
    const auto out = scratch.path() / (precision.empty() ? "double" : "float");
    const CommandResult r = runCli("codegen --gains '" + f.gains.string() + "'" + precision + " -o '" + out.string() + "' --json", scratch);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto summary = nlohmann::json::parse(r.out);
    EXPECT_GT(summary["flops_per_step"].get<int>(), 200);
    EXPECT_EQ(summary["precision"], precision.empty() ? "double" : "float");
    const std::string header = readWhole(out / "lpvfe_observer.h");
    const std::string source = readWhole(out / "lpvfe_observer.c");
    EXPECT_NE(readWhole(out / "lpvfe_config.h").find(precision.empty() ? "#define LPVFE_FLOAT 0" : "#define LPVFE_FLOAT 1"),
              std::string::npos);
    EXPECT_TRUE(std::filesystem::exists(out / "lpvfe_kernel.c"));
    EXPECT_TRUE(std::filesystem::exists(out / "lpvfe_kernel.h"));
    for (const std::string& text : {header, source}) {
      EXPECT_NE(text.find("vehicle:   soben-car"), std::string::npos);
      EXPECT_NE(text.find(f.gains.string()), std::string::npos);
      std::smatch version;
      ASSERT_TRUE(std::regex_search(f.text, version, std::regex("software_version = \"([^\"]+)\"")));
      EXPECT_NE(text.find("written by lpvfe " + version[1].str()), std::string::npos);
    }
    const std::string compile = "gcc -std=c99 -Wall -Wextra -Werror -pedantic -O2 -c '" + (out / "lpvfe_observer.c").string() +
                                "' -o '" + (out / "o.o").string() + "' 2> '" + (out / "cc.txt").string() + "'";
    EXPECT_EQ(std::system(compile.c_str()), 0) << readWhole(out / "cc.txt");
  }
}

void expectRefused(const std::string& gains_text, const std::string& key, const std::string& name) {
  TemporaryDirectory scratch;
  const auto gains = scratch.write(name, gains_text);
  const auto out = scratch.path() / "out";
  const CommandResult r = runCli("codegen --gains '" + gains.string() + "' -o '" + out.string() + "'", scratch);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(name), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(key), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out / "lpvfe_observer.h"));
  EXPECT_FALSE(std::filesystem::exists(out / "lpvfe_observer.c"));
  EXPECT_FALSE(std::filesystem::exists(out / "lpvfe_kernel.c"));
}

TEST(CodegenCli, RefusesAGainsFileWithAMissingField) {
  const GainsFixture& f = gainsFixture();
  expectRefused(std::regex_replace(f.text, std::regex("\nrho_eps = [^\n]*"), ""), "design.rho_eps", "no-rho-eps.toml");
  expectRefused(f.text.substr(0, f.text.find("\ngamma_ramp = ")) + "\n", "discrete.gamma_ramp", "no-gamma-ramp.toml");  // the last key
  expectRefused(std::regex_replace(f.text, std::regex("\n\\[damper\\]"), "\n[damper_]"), "damper", "no-damper.toml");
}

TEST(CodegenCli, RefusesAGainsFileMadeForAnotherModel) {
  const GainsFixture& f = gainsFixture();
  expectRefused(std::regex_replace(f.text, std::regex("states = 7"), "states = 9"), "model.states", "nine-states.toml");
  expectRefused(std::regex_replace(f.text, std::regex("alpha_index = 4"), "alpha_index = 2"), "model.alpha_index",
                "alpha-elsewhere.toml");
  expectRefused(std::regex_replace(f.text, std::regex("format = \"lpvfe-gains\""), "format = \"lpvfe-design\""), "format",
                "not-gains.toml");
}

TEST(CodegenCli, RefusesAnOutputPathThatIsAFile) {
  const GainsFixture& f = gainsFixture();
  TemporaryDirectory scratch;
  const auto file = scratch.write("taken", "x");
  const CommandResult r = runCli("codegen --gains '" + f.gains.string() + "' -o '" + file.string() + "'", scratch);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("not a directory"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace lpvfe::testing
