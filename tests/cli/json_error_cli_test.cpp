// With --json every command's failure prints exactly one object on stdout,
// {"error": {"message": ..., "file": ..., "key": ...}} (docs/interfaces.md), file and key null when the
// message names none, and still exits 2 for bad input (1 for other failures).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_test_support.h"

namespace lpvfe::testing {
namespace {

struct Case {
  std::string what, arguments;
  int exit_code;
  bool file_known, key_known;
  std::string message_fragment;
};

TEST(JsonErrorCli, EveryCommandsFailurePrintsOneErrorObject) {
  TemporaryDirectory scratch;
  const std::string dir = scratch.path().string();
  const std::string config = scratch.write("bad-config.toml", "[synthesis]\ndecay_rate = -3\n").string();
  const std::string log = scratch.write("log.csv", "t,z_def,zs_ddot\n0,0,0\n0.001,0,0\n").string();
  const std::string campaign = scratch.write("campaign.toml", "[campaign]\nname = 1\n").string();
  const std::vector<Case> cases = {
      {"design, a bad config key", "design --config '" + config + "' -o '" + dir + "/g.toml'", 2, true, true, "decay_rate"},
      {"analyze, no such gains file", "analyze '" + dir + "/none.toml' --out '" + dir + "/a'", 2, false, false, "none.toml"},
      {"identify, a log without the duty", "identify --data '" + log + "' -o '" + dir + "/d.toml'", 2, true, true, "d_c"},
      {"calibrate, a log without d_c", "calibrate --vehicle soben-car --data '" + log + "' -o '" + dir + "/v.toml'", 2, true, true, "d_c"},
      {"mimic, an alpha outside (0, 1]", "mimic --dc-bar 0.3 --alpha 7 --data '" + log + "'", 2, false, false, "alpha"},
      {"stress, a bad campaign file", "stress '" + campaign + "' --out '" + dir + "/s'", 2, true, true, "unknown key"},
      {"reproduce, an output under a file", "reproduce --quick --out '" + log + "/out'", 2, false, false, "Not a directory"},
      {"an unknown option", "estimate --gains x --data y --frobnicate", 2, false, false, "frobnicate"},
  };
  for (const Case& c : cases) {
    const CommandResult r = runCli(c.arguments + " --json", scratch);
    EXPECT_EQ(r.exit_code, c.exit_code) << c.what << "\n" << r.err;
    nlohmann::json object;
    ASSERT_NO_THROW(object = nlohmann::json::parse(r.out)) << c.what << ": stdout is not one JSON object: " << r.out;
    ASSERT_TRUE(object.contains("error")) << c.what << ": " << r.out;
    const auto& error = object["error"];
    ASSERT_TRUE(error["message"].is_string()) << c.what;
    EXPECT_NE(error["message"].get<std::string>().find(c.message_fragment), std::string::npos) << c.what << ": " << r.out;
    ASSERT_TRUE(error.contains("file") && error.contains("key")) << c.what;
    EXPECT_EQ(error["file"].is_string(), c.file_known) << c.what << ": " << r.out;
    EXPECT_EQ(error["key"].is_string(), c.key_known) << c.what << ": " << r.out;
  }
}

}  // namespace
}  // namespace lpvfe::testing
