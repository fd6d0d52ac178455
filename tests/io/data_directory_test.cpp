// The data directories (io/data_directory.h): built-in names of every kind resolve over LPVFE_DATA_DIR and the
// default, unknown names say where they were looked for, outputs label built-in files by name, and the
// executable's own share/lpvfe is found from /proc/self/exe.
#include "lpvfe/io/data_directory.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <optional>

#include "io/io_test_support.h"

namespace lpvfe::io {
namespace {

using ::testing::HasSubstr;
using testing::inputErrorMessage;
using testing::TemporaryDirectory;
using testing::writeText;

// Every test starts with LPVFE_DATA_DIR unset and no default directory, and restores both.
class DataDirectoryLookup : public ::testing::Test {
 protected:
  testing::ScopedDataDirectories directories_{""};
};

TEST_F(DataDirectoryLookup, NamesOfEveryKindResolveInTheFirstDirectoryThatHasThem) {
  TemporaryDirectory first;
  TemporaryDirectory second;
  writeText(first.file("scenarios/drive.toml"), "duration = 1.0\n");
  writeText(second.file("scenarios/drive.toml"), "duration = 2.0\n");
  writeText(second.file("designs/coarse.toml"), "[verification]\npoints = 11\n");
  writeText(second.file("campaigns/night.toml"), "seed = 1\n");
  ::setenv("LPVFE_DATA_DIR", (first.path().string() + ":" + second.path().string()).c_str(), 1);
  EXPECT_EQ(resolveDataFile("scenarios", "drive", "scenario"), first.file("scenarios/drive.toml"));
  EXPECT_EQ(resolveDataFile("designs", "coarse", "design configuration"), second.file("designs/coarse.toml"));
  EXPECT_EQ(resolveDataFile("campaigns", "night", "campaign"), second.file("campaigns/night.toml"));
  // The default directory comes after the environment's.
  TemporaryDirectory fallback;
  writeText(fallback.file("scenarios/only-here.toml"), "duration = 3.0\n");
  setDataDirectory(fallback.path().string());
  EXPECT_EQ(resolveDataFile("scenarios", "only-here", "scenario"), fallback.file("scenarios/only-here.toml"));
}

TEST_F(DataDirectoryLookup, PathsArePassedThroughUnresolved) {
  EXPECT_EQ(resolveDataFile("scenarios", "my/drive.toml", "scenario"), "my/drive.toml");
  EXPECT_EQ(resolveDataFile("scenarios", "drive.toml", "scenario"), "drive.toml");
}

TEST_F(DataDirectoryLookup, UnknownNameSaysWhereItLookedAndWhatExists) {
  TemporaryDirectory data;
  writeText(data.file("scenarios/b-drive.toml"), "duration = 1.0\n");
  writeText(data.file("scenarios/a-drive.toml"), "duration = 1.0\n");
  setDataDirectory(data.path().string());
  const std::string message = inputErrorMessage([] { resolveDataFile("scenarios", "c-drive", "scenario"); });
  EXPECT_THAT(message, HasSubstr("unknown scenario 'c-drive'"));
  EXPECT_THAT(message, HasSubstr("no scenarios/c-drive.toml in " + data.path().string() + " (LPVFE_DATA_DIR puts"));
  EXPECT_THAT(message, HasSubstr("built-in: a-drive, b-drive"));
}

TEST_F(DataDirectoryLookup, NoDataDirectoryAtAllPointsAtLpvfeDataDir) {
  const std::string message = inputErrorMessage([] { resolveDataFile("designs", "default", "design configuration"); });
  EXPECT_THAT(message, HasSubstr("no data directory was found"));
  EXPECT_THAT(message, HasSubstr("LPVFE_DATA_DIR is unset"));
  EXPECT_THAT(message, HasSubstr("share/lpvfe"));
  EXPECT_THAT(message, HasSubstr("set LPVFE_DATA_DIR"));
}

TEST_F(DataDirectoryLookup, BuiltInFilesAreLabelledByNameAndOtherPathsAsGiven) {
  TemporaryDirectory data;
  setDataDirectory(data.path().string());
  EXPECT_EQ(dataFileLabel(data.file("vehicles/soben-car.toml")), "soben-car");
  EXPECT_EQ(dataFileLabel(data.file("scenarios/paper-sim.toml")), "paper-sim");
  EXPECT_EQ(dataFileLabel(data.file("scenarios/stress/stress.toml")), "scenarios/stress/stress.toml");
  EXPECT_EQ(dataFileLabel(data.file("vehicles/../scenarios/x.toml")), "x");  // normalised first
  EXPECT_EQ(dataFileLabel("/elsewhere/vehicles/soben-car.toml"), "/elsewhere/vehicles/soben-car.toml");
  EXPECT_EQ(dataFileLabel(data.file("other/soben-car.toml")), data.file("other/soben-car.toml"));
  EXPECT_EQ(dataFileLabel("relative/car.toml"), "relative/car.toml");
}

TEST_F(DataDirectoryLookup, TheExecutablesShareDirectoryIsFoundBesideIt) {
  // This test binary lives in <build>/tests/: its data directory is <build>/share/lpvfe (the build tree's
  // links), by the install rule <exe dir>/../share/lpvfe.
  const std::filesystem::path executable = std::filesystem::read_symlink("/proc/self/exe");
  const std::filesystem::path expected = (executable.parent_path() / ".." / "share" / "lpvfe").lexically_normal();
  ASSERT_TRUE(std::filesystem::is_directory(expected / "vehicles")) << expected;
  EXPECT_EQ(executableDataDirectory(), expected.string());
  EXPECT_TRUE(std::filesystem::is_regular_file(std::filesystem::path(executableDataDirectory()) / "vehicles/soben-car.toml"));
}

}  // namespace
}  // namespace lpvfe::io
