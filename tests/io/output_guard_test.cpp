// An output that is one of the command's inputs is refused, whatever the spelling, unless allowed.
#include "lpvfe/io/output_guard.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "io/io_test_support.h"

namespace lpvfe::io {
namespace {

using ::testing::HasSubstr;
using testing::inputErrorMessage;
using testing::TemporaryDirectory;
using testing::writeText;

TEST(OutputGuard, AnOutputThatIsAnInputIsRefusedNamingBoth) {
  TemporaryDirectory directory;
  const std::string log = writeText(directory.file("log.csv"), "t\n0\n");
  const std::string gains = writeText(directory.file("gains.toml"), "x");
  const std::vector<NamedInput> inputs = {{"--data", log}, {"--gains", gains}, {"--unused", ""}};
  // The same file under other names: a relative spelling with "..", a symbolic and a hard link.
  std::filesystem::create_directory(directory.file("sub"));
  std::filesystem::create_symlink(log, directory.file("symlink.csv"));
  std::filesystem::create_hard_link(log, directory.file("hardlink.csv"));
  for (const std::string& output : {log, directory.file("sub/../log.csv"), directory.file("symlink.csv"), directory.file("hardlink.csv")}) {
    const std::string message = inputErrorMessage([&] { refuseOverwritingInputs(output, "-o", inputs, false); });
    EXPECT_THAT(message, HasSubstr("'" + output + "' (-o)"));
    EXPECT_THAT(message, HasSubstr("'" + log + "' (--data)"));
    EXPECT_THAT(message, HasSubstr("--overwrite-input"));
    EXPECT_NO_THROW(refuseOverwritingInputs(output, "-o", inputs, true));
  }
  EXPECT_THAT(inputErrorMessage([&] { refuseOverwritingInputs(gains, "-o", inputs, false); }), HasSubstr("(--gains)"));
  // A new file, or another existing one, is no input.
  EXPECT_NO_THROW(refuseOverwritingInputs(directory.file("new.csv"), "-o", inputs, false));
  EXPECT_NO_THROW(refuseOverwritingInputs(writeText(directory.file("other.csv"), "y"), "-o", inputs, false));
  EXPECT_NO_THROW(refuseOverwritingInputs("", "-o", inputs, false));
}

}  // namespace
}  // namespace lpvfe::io
