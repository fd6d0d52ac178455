// report/staged_directory.h: the output appears complete or not at all, never half-written.
#include "lpvfe/report/staged_directory.h"

#include <gtest/gtest.h>

#include <set>

#include <sys/wait.h>
#include <unistd.h>

#include "lpvfe/error.h"
#include "report/report_test_support.h"

namespace lpvfe::testing {
namespace {

namespace fs = std::filesystem;

std::set<std::string> entries(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

TEST(StagedDirectory, CommitMovesTheCompleteOutputIntoPlace) {
  ScratchDirectory scratch;
  const fs::path target = scratch.path() / "a" / "out";
  {
    report::StagedDirectory dir(target);
    EXPECT_FALSE(fs::exists(target));
    spit(dir.staging() / "index.html", "new");
    EXPECT_FALSE(fs::exists(target)) << "nothing appears under the target name before commit";
    dir.commit();
  }
  EXPECT_EQ(slurp(target / "index.html"), "new");
  EXPECT_TRUE(fs::exists(target / report::StagedDirectory::kMarker));
  EXPECT_EQ(entries(target.parent_path()), (std::set<std::string>{"out"})) << "no staging directory left behind";
}

// What a killed run (`reproduce` under SIGKILL) left beside the target is removed by the next run into it;
// a live process's staging directory and another output's are not touched.
TEST(StagedDirectory, ARerunRemovesTheStagingDirectoriesOfDeadRuns) {
  ScratchDirectory scratch;
  const pid_t dead = ::fork();
  if (dead == 0) ::_exit(0);
  ::waitpid(dead, nullptr, 0);
  const fs::path stale = scratch.path() / (".out.partial-" + std::to_string(dead) + "-3");
  const fs::path live = scratch.path() / (".out.partial-" + std::to_string(::getpid()) + "-99");
  const fs::path other = scratch.path() / (".other.partial-" + std::to_string(dead) + "-0");
  for (const fs::path& p : {stale, live, other}) {
    fs::create_directories(p / "figures");
    spit(p / "figures" / "big.png", "partial");
  }
  {
    report::StagedDirectory dir(scratch.path() / "out");
    dir.commit();
  }
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(live / "figures" / "big.png"));
  EXPECT_TRUE(fs::exists(other / "figures" / "big.png"));
}

TEST(StagedDirectory, AFailureLeavesThePreviousOutputUntouched) {
  ScratchDirectory scratch;
  const fs::path target = scratch.path() / "out";
  {
    report::StagedDirectory first(target);
    spit(first.staging() / "index.html", "old");
    first.commit();
  }
  try {
    report::StagedDirectory second(target);
    spit(second.staging() / "index.html", "half");
    throw std::runtime_error("stage failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(slurp(target / "index.html"), "old");
  EXPECT_EQ(entries(scratch.path()), (std::set<std::string>{"out"}));
  {
    report::StagedDirectory third(target);
    spit(third.staging() / "other.txt", "x");
    third.commit();
  }
  EXPECT_FALSE(fs::exists(target / "index.html")) << "the old output is replaced as a whole";
  EXPECT_EQ(slurp(target / "other.txt"), "x");
  EXPECT_EQ(entries(scratch.path()), (std::set<std::string>{"out"}));
}

TEST(StagedDirectory, RefusesToReplaceADirectoryItDidNotWrite) {
  ScratchDirectory scratch;
  const fs::path target = scratch.path() / "home";
  fs::create_directories(target);
  spit(target / "thesis.tex", "precious");
  try {
    report::StagedDirectory dir(target);
    FAIL();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("home"), std::string::npos) << error.what();
  }
  EXPECT_EQ(slurp(target / "thesis.tex"), "precious");
  EXPECT_EQ(entries(scratch.path()), (std::set<std::string>{"home"}));
  fs::create_directories(scratch.path() / "empty");
  EXPECT_NO_THROW(report::StagedDirectory{scratch.path() / "empty"});
}

TEST(StagedDirectory, AnUnwritableLocationIsBadInputNamingTheDirectory) {
  ScratchDirectory scratch;
  spit(scratch.path() / "file", "not a directory");
  for (const fs::path& target : {scratch.path() / "file" / "out", scratch.path() / "file"}) {
    try {
      report::StagedDirectory dir(target);
      FAIL() << target;
    } catch (const InputError& error) {
      EXPECT_NE(std::string(error.what()).find(target.string()), std::string::npos) << error.what();
    }
  }
  EXPECT_EQ(entries(scratch.path()), (std::set<std::string>{"file"}));
}

}  // namespace
}  // namespace lpvfe::testing
