// SIGINT and SIGTERM remove the temporaries of the output a command is writing and exit 130 / 143
// (io/temporary_registry.h); a rerun removes the temporaries an earlier run left when it was killed outright,
// and only those (a temporary of a live process stays).
#include <gtest/gtest.h>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "cli_test_support.h"

extern char** environ;

namespace lpvfe::testing {
namespace {

namespace fs = std::filesystem;

// A gains file, and a 1 kHz log long enough (2 M rows) that estimate is still writing when it is signalled.
struct Fixture {
  TemporaryDirectory scratch;
  fs::path gains, log;
};
const Fixture& fixture() {
  static Fixture f = [] {
    Fixture x;
    x.gains = x.scratch.path() / "gains.toml";
    EXPECT_EQ(runCli("design -o '" + x.gains.string() + "'", x.scratch).exit_code, 0);
    x.log = x.scratch.path() / "long.csv";
    std::ofstream out(x.log);
    out << "t,z_def,zs_ddot,d_c\n";
    char line[64];
    for (int k = 0; k < 2000000; ++k) {
      std::snprintf(line, sizeof line, "%d.%03d,0,0,0.3\n", k / 1000, k % 1000);
      out << line;
    }
    return x;
  }();
  return f;
}

std::vector<fs::path> temporariesIn(const fs::path& directory) {
  std::vector<fs::path> found;
  for (const auto& entry : fs::directory_iterator(directory)) {
    if (entry.path().filename().string().find(".tmp-") != std::string::npos) found.push_back(entry.path());
  }
  return found;
}

// Starts estimate writing `out`, waits until its temporary exists, sends `signal_number`; the exit status.
int estimateKilledBy(int signal_number, const fs::path& out) {
  const Fixture& f = fixture();
  std::vector<std::string> arguments = {LPVFE_CLI, "estimate", "--gains", f.gains.string(), "--data", f.log.string(), "-o", out.string()};
  std::vector<char*> argv;
  for (std::string& a : arguments) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  EXPECT_EQ(::posix_spawn(&pid, LPVFE_CLI, nullptr, nullptr, argv.data(), environ), 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (temporariesIn(out.parent_path()).empty() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_FALSE(temporariesIn(out.parent_path()).empty()) << "estimate wrote no temporary";
  ::kill(pid, signal_number);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

TEST(SignalsCli, SigtermAndSigintRemoveTheTemporaryAndExit143And130) {
  TemporaryDirectory scratch;
  const fs::path out = scratch.path() / "est.csv";
  EXPECT_EQ(estimateKilledBy(SIGTERM, out), 143);
  EXPECT_TRUE(temporariesIn(scratch.path()).empty());
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(estimateKilledBy(SIGINT, out), 130);
  EXPECT_TRUE(temporariesIn(scratch.path()).empty());
  EXPECT_FALSE(fs::exists(out));
}

TEST(SignalsCli, ARerunRemovesTheStaleTemporariesOfDeadRunsOnly) {
  const Fixture& f = fixture();
  TemporaryDirectory scratch;
  // A pid that has just ended: a run killed by SIGKILL, say.
  const pid_t dead = ::fork();
  if (dead == 0) ::_exit(0);
  ::waitpid(dead, nullptr, 0);
  const fs::path stale = scratch.path() / (".o.csv.tmp-" + std::to_string(dead) + "-0");
  const fs::path live = scratch.path() / (".o.csv.tmp-" + std::to_string(::getppid()) + "-0");  // a live process's
  const fs::path other = scratch.path() / (".other.csv.tmp-" + std::to_string(dead) + "-0");      // another output's
  for (const fs::path& p : {stale, live, other}) std::ofstream(p) << "partial";
  const fs::path small = scratch.path() / "small.csv";
  {
    std::ofstream log(small);
    log << "t,z_def,zs_ddot,d_c\n";
    for (int k = 0; k < 100; ++k) log << k / 1000.0 << ",0,0,0.3\n";
  }
  const CommandResult r = runCli("estimate --gains '" + f.gains.string() + "' --data '" + small.string() + "' -o '" +
                                     (scratch.path() / "o.csv").string() + "'",
                                 scratch);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(other));
}

}  // namespace
}  // namespace lpvfe::testing
