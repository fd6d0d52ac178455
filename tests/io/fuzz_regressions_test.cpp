// Every input the fuzzers found (fuzz/regressions/<reader>/, docs/fuzzing.md) stays a test: each reader
// either reads it or refuses it with an InputError (the CLI's exit 2), under this build's sanitizers too.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <map>

#include "lpvfe/error.h"
#include "lpvfe/io/design_config.h"
#include "lpvfe/io/gains_file.h"
#include "lpvfe/io/scenario_file.h"
#include "lpvfe/io/stress_campaign_file.h"
#include "lpvfe/io/time_series.h"
#include "lpvfe/io/vehicle_file.h"

namespace lpvfe::io {
namespace {

namespace fs = std::filesystem;

TEST(FuzzRegressions, EveryFoundInputIsReadOrRefusedWithAnInputError) {
  setDataDirectory(LPVFE_SOURCE_DIR);
  const std::map<std::string, std::function<void(const std::string&)>> readers = {
      {"csv", [](const std::string& p) { (void)readTimeSeriesCsv(p); }},
      {"mat", [](const std::string& p) { (void)readTimeSeriesMat(p); }},
      {"scenario", [](const std::string& p) { (void)loadScenario(p); }},
      {"vehicle", [](const std::string& p) { (void)loadVehicle(p); }},
      {"design_config", [](const std::string& p) { (void)loadDesignConfig(p); }},
      {"gains", [](const std::string& p) { (void)readGainsFile(p, GainsReadOptions{.allow_edited = true}); }},
      {"stress_campaign", [](const std::string& p) { (void)loadStressCampaign(p); }},
  };
  const fs::path root = fs::path(LPVFE_SOURCE_DIR) / "fuzz" / "regressions";
  int inputs = 0;
  for (const auto& [reader, read] : readers) {
    if (!fs::is_directory(root / reader)) continue;
    for (const auto& entry : fs::directory_iterator(root / reader)) {
      ++inputs;
      try {
        read(entry.path().string());
      } catch (const InputError&) {
      } catch (const std::exception& e) {
        ADD_FAILURE() << entry.path() << ": " << reader << " reader threw something other than InputError: " << e.what();
      }
    }
  }
  EXPECT_GT(inputs, 0) << "no regression inputs found under " << root;
}

// The gains fuzzer's finding: a banded grid without its repeated band edge (-2.1 changed to -1.1) passed the
// reader's checks, and the run-time observer then refused it with an internal error (exit 1). The reader now
// refuses it, naming the key.
TEST(FuzzRegressions, ABandedGridWithoutItsFrozenBandIsRefusedOnReading) {
  const std::string path = std::string(LPVFE_SOURCE_DIR) + "/fuzz/regressions/gains/banded-grid-without-frozen-band.toml";
  try {
    (void)readGainsFile(path, GainsReadOptions{.allow_edited = true});
    ADD_FAILURE() << path << " was accepted";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find("discrete.rho_grid"), std::string::npos) << message;
    EXPECT_NE(message.find("only +rho_eps"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace lpvfe::io
