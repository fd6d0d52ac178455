// io::MatReader (mat_reader.h): a MAT log read in blocks holds at most kBlockRows values per column and
// gives back every value bit for bit, for each layout matio writes (v5 N x 1 and 1 x N, v7.3); a compressed
// v5 file, whose slabs matio would inflate from the start each time, is read whole and equally exactly; the
// last row is known before the rows.
#include <gtest/gtest.h>
#include <matio.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "io_test_support.h"
#include "lpvfe/io/mat_reader.h"
#include "lpvfe/io/time_series.h"

namespace lpvfe::io {
namespace {

using testing::TemporaryDirectory;

// Columns that no block boundary can fake: t = k / 1000, and random bit patterns (every exponent, NaNs
// with payloads excepted: matio copies them, but == cannot compare them).
std::vector<std::vector<double>> columnsOf(std::size_t rows) {
  std::mt19937_64 random(7);
  std::vector<std::vector<double>> columns(3, std::vector<double>(rows));
  for (std::size_t k = 0; k < rows; ++k) {
    columns[0][k] = static_cast<double>(k) / 1000.0;
    do {
      columns[1][k] = std::bit_cast<double>(random());
    } while (columns[1][k] != columns[1][k]);
    columns[2][k] = -static_cast<double>(k);
  }
  return columns;
}

// A file of three variables written by matio itself, in the given version, compression and orientation.
bool writeWithMatio(const std::string& path, const std::vector<std::vector<double>>& columns, mat_ft version,
                    matio_compression compression, bool row_vectors) {
  mat_t* file = Mat_CreateVer(path.c_str(), nullptr, version);
  if (file == nullptr) return false;
  const char* names[] = {"t", "z_def", "d_c"};
  bool written = true;
  for (std::size_t c = 0; c < columns.size(); ++c) {
    std::size_t dims[2] = {columns[c].size(), 1};
    if (row_vectors) std::swap(dims[0], dims[1]);
    matvar_t* variable = Mat_VarCreate(names[c], MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims,
                                       const_cast<double*>(columns[c].data()), MAT_F_DONT_COPY_DATA);
    written = written && variable != nullptr && Mat_VarWrite(file, variable, compression) == 0;
    Mat_VarFree(variable);
  }
  return Mat_Close(file) == 0 && written;
}

// Reads every row through next() and checks it against `columns` (named t, z_def, d_c: a v7.3 file lists
// its variables in the order HDF5 keeps them, by name), and the buffer's bound.
void expectRowsEqual(MatReader& reader, const std::vector<std::vector<double>>& columns, std::size_t bound) {
  const std::vector<std::string> written = {"t", "z_def", "d_c"};
  std::vector<std::string> names = reader.names();
  std::sort(names.begin(), names.end());
  ASSERT_EQ(names, (std::vector<std::string>{"d_c", "t", "z_def"}));
  std::vector<std::size_t> source(3);  // the written column of each column read
  for (std::size_t c = 0; c < 3; ++c) {
    source[c] = static_cast<std::size_t>(std::find(written.begin(), written.end(), reader.names()[c]) - written.begin());
  }
  ASSERT_EQ(reader.rows(), columns[0].size());
  for (std::size_t c = 0; c < 3; ++c) EXPECT_EQ(reader.lastValue(c), columns[source[c]].back());
  double row[3];
  std::size_t k = 0, largest = 0;
  while (reader.next(row)) {
    for (std::size_t c = 0; c < 3; ++c) {
      ASSERT_EQ(std::bit_cast<std::uint64_t>(row[c]), std::bit_cast<std::uint64_t>(columns[source[c]][k]))
          << "row " << k << " column " << reader.names()[c];
    }
    largest = std::max(largest, reader.bufferedRows());
    ++k;
  }
  EXPECT_EQ(k, columns[0].size());
  EXPECT_LE(largest, bound);
}

// 2.5 blocks: the last block is partial, and a block boundary falls inside the file.
const std::size_t kRows = MatReader::kBlockRows * 5 / 2;

TEST(MatReader, AnUncompressedV5LogIsReadInBlocksBitForBit) {
  TemporaryDirectory dir;
  const auto columns = columnsOf(kRows);
  for (const bool row_vectors : {false, true}) {
    const std::string path = dir.file(row_vectors ? "rows.mat" : "columns.mat");
    ASSERT_TRUE(writeWithMatio(path, columns, MAT_FT_MAT5, MAT_COMPRESSION_NONE, row_vectors));
    MatReader reader(path);
    EXPECT_TRUE(reader.streamed());
    expectRowsEqual(reader, columns, MatReader::kBlockRows);
  }
}

TEST(MatReader, WhatLpvfeWritesIsStreamedAndReadsBackAsTheSeries) {
  TemporaryDirectory dir;
  TimeSeries series;
  const auto columns = columnsOf(kRows);
  series.add("t", columns[0]);
  series.add("z_def", columns[1]);
  series.add("d_c", columns[2]);
  const std::string path = dir.file("run.mat");
  writeTimeSeriesMat(series, path);
  MatReader reader(path);
  EXPECT_TRUE(reader.streamed());
  expectRowsEqual(reader, columns, MatReader::kBlockRows);
}

TEST(MatReader, AVersion73LogIsReadInBlocksBitForBit) {
  TemporaryDirectory dir;
  const auto columns = columnsOf(kRows);
  const std::string path = dir.file("v73.mat");
  if (!writeWithMatio(path, columns, MAT_FT_MAT73, MAT_COMPRESSION_NONE, false)) {
    GTEST_SKIP() << "this matio was built without HDF5 (no MAT v7.3)";
  }
  MatReader reader(path);
  EXPECT_TRUE(reader.streamed());
  expectRowsEqual(reader, columns, MatReader::kBlockRows);
}

TEST(MatReader, ACompressedV5LogIsReadWholeOnceAndEquallyExactly) {
  TemporaryDirectory dir;
  const auto columns = columnsOf(kRows);
  const std::string path = dir.file("zlib.mat");
  ASSERT_TRUE(writeWithMatio(path, columns, MAT_FT_MAT5, MAT_COMPRESSION_ZLIB, false));
  MatReader reader(path);
  EXPECT_FALSE(reader.streamed());
  expectRowsEqual(reader, columns, kRows);
  // and readTimeSeriesMat, which reads through the same reader, gives the same columns
  const TimeSeries whole = readTimeSeriesMat(path);
  for (std::size_t c = 0; c < columns.size(); ++c) {
    for (std::size_t k = 0; k < kRows; ++k) ASSERT_EQ(std::bit_cast<std::uint64_t>(whole.columns[c][k]), std::bit_cast<std::uint64_t>(columns[c][k]));
  }
}

}  // namespace
}  // namespace lpvfe::io
