// Atomic file writes: all or nothing, no temporary left behind, bad directories reported as InputError.
#include "lpvfe/io/atomic_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <functional>

#include "io/io_test_support.h"

namespace lpvfe::io {
namespace {

using ::testing::HasSubstr;
using testing::inputErrorMessage;
using testing::readText;
using testing::TemporaryDirectory;
using testing::writeText;

TEST(AtomicFile, WritesAndReplaces) {
  TemporaryDirectory directory;
  const std::string path = directory.file("out.txt");
  writeFileAtomically(path, [](std::ostream& out) { out << "first\n"; });
  EXPECT_EQ(readText(path), "first\n");
  writeFileAtomically(path, [](std::ostream& out) { out << "second\n"; });
  EXPECT_EQ(readText(path), "second\n");
  EXPECT_EQ(directory.entryCount(), 1u);
}

TEST(AtomicFile, NewFileGetsTheUsualPermissions) {
  TemporaryDirectory directory;
  const mode_t mask = ::umask(022);
  ::umask(mask);
  const std::string path = directory.file("out.txt");
  writeFileAtomically(path, [](std::ostream& out) { out << "x"; });
  struct stat status {};
  ASSERT_EQ(::stat(path.c_str(), &status), 0);
  EXPECT_EQ(status.st_mode & 0777, 0666 & ~mask);
}

TEST(AtomicFile, ThrowingWriterLeavesNothingBehind) {
  TemporaryDirectory directory;
  const std::string path = directory.file("out.csv");
  const auto half_way = [](std::ostream& out) {
    out << "t,z_def\n0,1\n";
    throw std::runtime_error("simulated failure half-way");
  };
  EXPECT_THROW(writeFileAtomically(path, half_way), std::runtime_error);
  EXPECT_EQ(directory.entryCount(), 0u);  // neither the file nor a temporary

  // An existing file keeps its old content.
  writeText(path, "old\n");
  EXPECT_THROW(writeFileAtomically(path, half_way), std::runtime_error);
  EXPECT_EQ(readText(path), "old\n");
  EXPECT_EQ(directory.entryCount(), 1u);
}

TEST(AtomicFile, WriterExceptionsPropagateUnchanged) {
  TemporaryDirectory directory;
  const std::string message = inputErrorMessage([&] {
    writeFileAtomically(directory.file("x"), [](std::ostream&) { throw InputError("bad column"); });
  });
  EXPECT_EQ(message, "bad column");
}

TEST(AtomicFile, MissingDirectoryIsAnInputError) {
  TemporaryDirectory directory;
  const std::string path = directory.file("missing/out.csv");
  EXPECT_EQ(inputErrorMessage([&] { writeFileAtomically(path, [](std::ostream& out) { out << "x"; }); }),
            "cannot write '" + path + "': directory '" + directory.file("missing") + "' does not exist");
  const std::string file_as_directory = writeText(directory.file("plain"), "");
  EXPECT_THAT(inputErrorMessage([&] {
                writeFileAtomically(file_as_directory + "/out.csv", [](std::ostream& out) { out << "x"; });
              }),
              HasSubstr("'" + file_as_directory + "' is not a directory"));
  EXPECT_THAT(inputErrorMessage([&] { writeFileAtomically(directory.path().string(), [](std::ostream&) {}); }),
              HasSubstr("it is an existing directory"));
}

TEST(AtomicFile, UnwritableDirectoryIsAnInputError) {
  TemporaryDirectory directory;
  std::string target_directory;
  if (::geteuid() == 0) {
    target_directory = "/sys";  // root ignores permission bits; sysfs refuses new files even to root
  } else {
    target_directory = directory.file("read-only");
    std::filesystem::create_directory(target_directory);
    ::chmod(target_directory.c_str(), 0500);
  }
  const std::string path = target_directory + "/out.csv";
  const std::string message =
      inputErrorMessage([&] { writeFileAtomically(path, [](std::ostream& out) { out << "x"; }); });
  EXPECT_THAT(message, HasSubstr("cannot write '" + path + "': directory '" + target_directory + "' is not writable"));
  if (::geteuid() != 0) ::chmod(target_directory.c_str(), 0700);
}

TEST(AtomicFile, ReplaceByNameRenamesTheTemporary) {
  TemporaryDirectory directory;
  const std::string path = directory.file("data.bin");
  std::string seen_temporary;
  replaceFileAtomically(path, [&](const std::string& temporary) {
    seen_temporary = temporary;
    EXPECT_EQ(std::filesystem::path(temporary).parent_path(), directory.path());
    std::FILE* file = std::fopen(temporary.c_str(), "wb");
    ASSERT_NE(file, nullptr);
    std::fputs("payload", file);
    std::fclose(file);
  });
  EXPECT_EQ(readText(path), "payload");
  EXPECT_FALSE(std::filesystem::exists(seen_temporary));
  EXPECT_EQ(directory.entryCount(), 1u);

  EXPECT_THROW(replaceFileAtomically(directory.file("other.bin"),
                                     [](const std::string&) { throw std::runtime_error("library failed"); }),
               std::runtime_error);
  EXPECT_EQ(directory.entryCount(), 1u);
}

// Sets the write-failure seam (atomic_file.h) for one scope.
class DiskFullAfter {
 public:
  explicit DiskFullAfter(std::size_t bytes) { ::setenv(kFailWritesAfterVariable, std::to_string(bytes).c_str(), 1); }
  DiskFullAfter(const DiskFullAfter&) = delete;
  DiskFullAfter& operator=(const DiskFullAfter&) = delete;
  ~DiskFullAfter() { ::unsetenv(kFailWritesAfterVariable); }
};

std::string failureMessage(const std::function<void()>& action) {
  try {
    action();
  } catch (const InputError& error) {
    ADD_FAILURE() << "a full disk is not bad input: " << error.what();
  } catch (const std::runtime_error& error) {
    return error.what();
  }
  ADD_FAILURE() << "nothing was thrown";
  return "";
}

TEST(AtomicFile, AWriteThatFailsHalfWayLeavesTheOldFileAndNamesTheOsReason) {
  TemporaryDirectory directory;
  const std::string path = writeText(directory.file("out.csv"), "old\n");
  const std::string big(200000, 'x');  // more than the stream's buffer: both write paths are exercised
  for (const std::size_t limit : {std::size_t{0}, std::size_t{1000}, std::size_t{150000}}) {
    DiskFullAfter full(limit);
    const std::string message = failureMessage([&] { writeFileAtomically(path, [&](std::ostream& out) { out << big; }); });
    EXPECT_THAT(message, HasSubstr("cannot write '" + path + "'")) << limit;
    EXPECT_THAT(message, HasSubstr("No space left on device")) << limit;
    EXPECT_EQ(readText(path), "old\n");
    EXPECT_EQ(directory.entryCount(), 1u);  // no temporary left
  }
  {
    DiskFullAfter roomy(big.size());  // exactly enough
    writeFileAtomically(path, [&](std::ostream& out) { out << big; });
  }
  EXPECT_EQ(readText(path), big);
}

// Without the fsyncs (records a reader checks and makes again) a write is still all or nothing.
TEST(AtomicFile, AWriteWithoutFsyncIsStillAllOrNothing) {
  TemporaryDirectory directory;
  const std::string path = writeText(directory.file("case-1.json"), "old\n");
  const std::string big(200000, 'y');
  {
    DiskFullAfter full(150000);
    const std::string message = failureMessage(
        [&] { writeFileAtomically(path, [&](std::ostream& out) { out << big; }, Durability::kProcessCrash); });
    EXPECT_THAT(message, HasSubstr("No space left on device"));
    EXPECT_EQ(readText(path), "old\n");
    EXPECT_EQ(directory.entryCount(), 1u);
  }
  writeFileAtomically(path, [&](std::ostream& out) { out << big; }, Durability::kProcessCrash);
  EXPECT_EQ(readText(path), big);
  EXPECT_EQ(directory.entryCount(), 1u);
}

TEST(AtomicFile, ASeamedLibraryWriteIsCutAndTheVerificationSeesIt) {
  TemporaryDirectory directory;
  const std::string path = directory.file("data.bin");
  const auto write = [](const std::string& temporary) {
    std::FILE* file = std::fopen(temporary.c_str(), "wb");
    ASSERT_NE(file, nullptr);
    std::fputs("0123456789", file);
    std::fclose(file);
  };
  std::string seen;
  const auto verify = [&](const std::string& temporary) {
    seen = readText(temporary);
    if (seen.size() != 10) throw std::runtime_error("short file");
  };
  {
    DiskFullAfter full(4);
    EXPECT_EQ(failureMessage([&] { replaceFileAtomically(path, write, verify); }), "short file");
  }
  EXPECT_EQ(seen, "0123");
  EXPECT_EQ(directory.entryCount(), 0u);
  replaceFileAtomically(path, write, verify);
  EXPECT_EQ(readText(path), "0123456789");
}

TEST(AtomicFile, ABadSeamValueIsRefused) {
  TemporaryDirectory directory;
  ::setenv(kFailWritesAfterVariable, "ten", 1);
  EXPECT_THROW(writeFileAtomically(directory.file("x"), [](std::ostream& out) { out << "x"; }), std::invalid_argument);
  ::unsetenv(kFailWritesAfterVariable);
  EXPECT_EQ(directory.entryCount(), 0u);
}

}  // namespace
}  // namespace lpvfe::io
