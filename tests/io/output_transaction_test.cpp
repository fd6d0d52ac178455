// io::OutputTransaction (output_transaction.h): atomic writes made while it is alive appear only at
// commit(), all of them; without commit the temporaries and the directories it created are gone and an
// earlier file is as it was.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "io_test_support.h"
#include "lpvfe/error.h"
#include "lpvfe/io/atomic_file.h"
#include "lpvfe/io/output_transaction.h"

namespace lpvfe::io {
namespace {

using testing::TemporaryDirectory;
namespace fs = std::filesystem;

std::string contents(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void write(const fs::path& path, const std::string& text) {
  writeFileAtomically(path.string(), [&](std::ostream& out) { out << text; });
}

TEST(OutputTransaction, FilesAppearOnlyAtCommitAndAllTogether) {
  TemporaryDirectory dir;
  const fs::path out = dir.path() / "a" / "b";
  {
    OutputTransaction outputs;
    outputs.createDirectories(out);
    write(out / "one.csv", "1");
    write(out / "two.csv", "2");
    EXPECT_FALSE(fs::exists(out / "one.csv"));
    outputs.commit();
  }
  EXPECT_EQ(contents(out / "one.csv"), "1");
  EXPECT_EQ(contents(out / "two.csv"), "2");
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(out)) ++entries;
  EXPECT_EQ(entries, 2u);
}

TEST(OutputTransaction, WithoutCommitNothingNewRemains) {
  TemporaryDirectory dir;
  write(dir.path() / "old.csv", "old");
  try {
    OutputTransaction outputs;
    outputs.createDirectories(dir.path() / "new" / "deeper");
    write(dir.path() / "old.csv", "replaced");
    write(dir.path() / "new" / "deeper" / "x.csv", "x");
    throw std::runtime_error("a later output failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(contents(dir.path() / "old.csv"), "old");
  EXPECT_FALSE(fs::exists(dir.path() / "new"));
  EXPECT_EQ(dir.entryCount(), 1u);  // old.csv, no temporary
}

TEST(OutputTransaction, ADirectoryUnderARegularFileIsBadInputNamingIt) {
  TemporaryDirectory dir;
  write(dir.path() / "afile", "x");
  OutputTransaction outputs;
  try {
    outputs.createDirectories(dir.path() / "afile" / "sub");
    FAIL() << "accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("afile' is not a directory"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace lpvfe::io
