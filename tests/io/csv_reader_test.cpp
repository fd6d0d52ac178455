// io::CsvReader (csv_reader.h): a long log is read in constant memory (the buffer never grows past the
// block size and the longest line), its last time stamp is read from the end before the rows, lines that
// straddle block boundaries are parsed whole, a bad cell deep in the file is named by its line, and a file
// the constructor refuses leaves no descriptor open; a small file gets a buffer of its own size.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>
#include <string>
#include <sys/stat.h>

#include "io_test_support.h"
#include "lpvfe/error.h"
#include "lpvfe/io/csv_reader.h"

namespace lpvfe::io {
namespace {

using testing::TemporaryDirectory;

// 300000 rows (about 9 MiB, nine blocks): t = k / 1000, x = k, and a trailing blank line.
std::string writeLongLog(const TemporaryDirectory& dir, std::size_t rows) {
  const std::string path = dir.file("long.csv");
  std::ofstream out(path);
  out.precision(17);  // round-trip: the values read back are exact
  out << "t, x ,\"label_free\"\n";
  for (std::size_t k = 0; k < rows; ++k) out << static_cast<double>(k) / 1000.0 << "," << k << ",+" << 0.5 * static_cast<double>(k) << "\n";
  out << "\n";
  return path;
}

std::size_t openDescriptors() {
  std::size_t count = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator("/proc/self/fd")) ++count;
  return count;
}

// Found by the fuzzer: every file refused by the header checks left its descriptor open (the destructor does
// not run for a constructor that throws), so a process reading many files ran out of descriptors.
TEST(CsvReader, AFileRefusedByTheHeaderChecksLeavesNoDescriptorOpen) {
  TemporaryDirectory dir;
  const std::vector<std::string> refused = {testing::writeText(dir.file("empty.csv"), ""),
                                            testing::writeText(dir.file("blank.csv"), "\n1,2\n"),
                                            testing::writeText(dir.file("twice.csv"), "t,t\n1,2\n"),
                                            testing::writeText(dir.file("unnamed.csv"), "t,,x\n1,2,3\n")};
  const std::size_t before = openDescriptors();
  for (int round = 0; round < 50; ++round) {
    for (const std::string& path : refused) EXPECT_THROW(CsvReader reader(path), InputError) << path;
  }
  EXPECT_EQ(openDescriptors(), before);
}

TEST(CsvReader, ReadsALongLogInABoundedBufferWithItsLastTimeKnownFirst) {
  TemporaryDirectory dir;
  const std::size_t n = 300000;
  CsvReader reader(writeLongLog(dir, n));
  ASSERT_EQ(reader.names(), (std::vector<std::string>{"t", "x", "label_free"}));
  const std::optional<double> last = reader.lastValue(0);
  ASSERT_TRUE(last.has_value());
  EXPECT_EQ(*last, static_cast<double>(n - 1) / 1000.0);
  double row[3];
  std::size_t k = 0;
  std::size_t largest = 0;
  while (reader.next(row)) {
    ASSERT_EQ(row[1], static_cast<double>(k)) << "row " << k;  // every row whole, across block boundaries
    ASSERT_EQ(row[2], 0.5 * static_cast<double>(k));
    largest = std::max(largest, reader.bufferCapacity());
    ++k;
  }
  EXPECT_EQ(k, n);
  EXPECT_LE(largest, CsvReader::kBlockBytes);  // ~9 MiB read through one 1 MiB block
}

TEST(CsvReader, ASmallFileGetsABufferOfItsOwnSize) {
  TemporaryDirectory dir;
  const std::string tiny = dir.file("tiny.csv");
  std::ofstream(tiny) << "t,x\n0,0\n1,1\n";
  CsvReader small(tiny);
  EXPECT_LE(small.bufferCapacity(), 4096u);  // not a 1 MiB block for a 12-byte file
  // 2000 rows, row 1000's x written with 20,000 leading zeros: a line five times the smallest buffer.
  const std::string path = dir.file("long-line.csv");
  {
    std::ofstream out(path);
    out << "t,x\n";
    for (int k = 0; k < 2000; ++k) out << k << "," << (k == 1000 ? std::string(20000, '0') : "") << k << "\n";
  }
  CsvReader reader(path);
  double row[2];
  int k = 0;
  while (reader.next(row)) {
    ASSERT_EQ(row[0], static_cast<double>(k)) << "row " << k;
    ASSERT_EQ(row[1], static_cast<double>(k)) << "row " << k;
    ++k;
  }
  EXPECT_EQ(k, 2000);
  EXPECT_LT(reader.bufferCapacity(), CsvReader::kBlockBytes / 16);  // the file's size, about 40 kB
}

TEST(CsvReader, ABadCellDeepInTheFileNamesItsLineAndColumn) {
  TemporaryDirectory dir;
  const std::string path = dir.file("bad.csv");
  {
    std::ofstream out(path);
    out << "t,x\n";
    for (int k = 0; k < 100000; ++k) out << k << "," << (k == 76543 ? "1.2.3" : "1") << "\n";
  }
  CsvReader reader(path);
  double row[2];
  try {
    while (reader.next(row)) {
    }
    FAIL() << "accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("bad.csv: row 76545, column 2 ('x'): '1.2.3' is not a number"), std::string::npos)
        << error.what();
  }
}

TEST(CsvReader, APipeHasNoLastValueBeforeItsRows) {
  TemporaryDirectory dir;
  const std::string path = dir.file("fifo.csv");
  ASSERT_EQ(::mkfifo(path.c_str(), 0600), 0);
  std::thread writer([&] { std::ofstream(path) << "t,x\n0,1\n0.001,2\n"; });
  CsvReader reader(path);
  EXPECT_FALSE(reader.lastValue(0).has_value());
  double row[2];
  std::size_t rows = 0;
  while (reader.next(row)) ++rows;
  writer.join();
  EXPECT_EQ(rows, 2u);
  EXPECT_EQ(row[1], 2.0);
}

}  // namespace
}  // namespace lpvfe::io
