// io::MatFileWriter and io::writeMatColumns (io/mat_writer.h): the MAT v5 files written by hand read back
// through matio (io::MatReader, and matio's own whole-variable read) bit for bit, NaN, infinities and -0
// included; rows streamed over 2.5 spill blocks hold at most one block per column in memory; the streamed and
// the in-memory writer give the same bytes; bad names and too many rows are refused naming the file; a
// failure or a finished write leaves nothing but the output in the directory.
#include <gtest/gtest.h>
#include <matio.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "io_test_support.h"
#include "lpvfe/io/atomic_file.h"
#include "lpvfe/io/mat_reader.h"
#include "lpvfe/io/mat_writer.h"
#include "lpvfe/io/row_sink.h"
#include "lpvfe/io/time_series.h"

namespace lpvfe::io::testing {
namespace {

// Every value a sensor log or an estimate can hold, the awkward ones among them.
double value(std::size_t row, std::size_t column) {
  switch ((row * 7 + column) % 97) {
    case 0: return std::numeric_limits<double>::quiet_NaN();
    case 1: return std::numeric_limits<double>::infinity();
    case 2: return -std::numeric_limits<double>::infinity();
    case 3: return -0.0;
    case 4: return std::numeric_limits<double>::denorm_min();
    default: return std::sin(0.001 * static_cast<double>(row) + static_cast<double>(column)) * std::pow(10.0, static_cast<double>(column));
  }
}

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Names of 1, 4 (the small element format's limit), 5 and 13 characters.
const std::vector<std::string> kNames = {"t", "z_de", "alpha", "alpha_hat_lpv"};

TEST(MatFileWriter, RowsOverTwoAndAHalfSpillBlocksReadBackThroughMatioBitForBit) {
  TemporaryDirectory dir;
  const std::string path = dir.file("streamed.mat");
  const std::size_t rows = 2 * MatFileWriter::kBlockRows + MatFileWriter::kBlockRows / 2;
  MatFileWriter writer(path);
  writer.begin(kNames);
  std::vector<double> row(kNames.size());
  std::size_t most_buffered = 0;
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < row.size(); ++c) row[c] = value(r, c);
    writer.row(row.data());
    most_buffered = std::max(most_buffered, writer.bufferedValues());
  }
  writer.finish();
  EXPECT_EQ(writer.rows(), rows);
  EXPECT_LE(most_buffered, kNames.size() * MatFileWriter::kBlockRows);  // constant in the number of rows
  EXPECT_EQ(dir.entryCount(), 1u);  // the output only: the spill file never had a name

  MatReader reader(path);
  ASSERT_EQ(reader.names(), kNames);
  ASSERT_EQ(reader.rows(), rows);
  std::size_t mismatches = 0;
  for (std::size_t r = 0; reader.next(row.data()); ++r) {
    for (std::size_t c = 0; c < row.size(); ++c) mismatches += sameBits(row[c], value(r, c)) ? 0 : 1;
  }
  EXPECT_EQ(mismatches, 0u);

  // matio's own whole-variable read agrees on the shape (N x 1 real double) and the data
  mat_t* file = Mat_Open(path.c_str(), MAT_ACC_RDONLY);
  ASSERT_NE(file, nullptr);
  for (std::size_t c = 0; c < kNames.size(); ++c) {
    matvar_t* variable = Mat_VarReadNext(file);
    ASSERT_NE(variable, nullptr);
    EXPECT_STREQ(variable->name, kNames[c].c_str());
    EXPECT_EQ(variable->class_type, MAT_C_DOUBLE);
    EXPECT_EQ(variable->isComplex, 0);
    ASSERT_EQ(variable->rank, 2);
    EXPECT_EQ(variable->dims[0], rows);
    EXPECT_EQ(variable->dims[1], 1u);
    const double* data = static_cast<const double*>(variable->data);
    EXPECT_TRUE(sameBits(data[rows - 1], value(rows - 1, c)));
    EXPECT_TRUE(sameBits(data[MatFileWriter::kBlockRows], value(MatFileWriter::kBlockRows, c)));
    Mat_VarFree(variable);
  }
  EXPECT_EQ(Mat_VarReadNext(file), nullptr);
  Mat_Close(file);
}

TEST(MatFileWriter, StreamedAndInMemoryWritersGiveTheSameBytes) {
  TemporaryDirectory dir;
  TimeSeries series;
  series.source = "test";
  const std::size_t rows = MatFileWriter::kBlockRows + 3;
  for (std::size_t c = 0; c < kNames.size(); ++c) {
    std::vector<double> column(rows);
    for (std::size_t r = 0; r < rows; ++r) column[r] = value(r, c);
    series.add(kNames[c], std::move(column));
  }
  writeTimeSeriesMat(series, dir.file("whole.mat"));
  writeTimeSeriesStream(dir.file("streamed.mat"), [&](RowSink& sink) {
    TimeSeriesRows source(series);
    sink.begin(series.names);
    std::vector<double> row(series.names.size());
    while (source.next(row.data())) sink.row(row.data());
  });
  const std::string whole = readBytes(dir.file("whole.mat"));
  // header; per variable its tag, flags, dimensions, the real part's tag and data; the names: two in the
  // small element format (8 bytes), 5 and 13 characters as tag + 8 and tag + 16
  EXPECT_EQ(whole.size(), 128u + kNames.size() * (8u + 16u + 16u + 8u + rows * 8u) + (8u + 8u + 16u + 24u));
  EXPECT_EQ(whole, readBytes(dir.file("streamed.mat")));
  EXPECT_EQ(readTimeSeriesMat(dir.file("whole.mat")).columns.size(), kNames.size());
}

TEST(MatFileWriter, BadNamesAndTooManyRowsAreRefusedNamingTheFile) {
  TemporaryDirectory dir;
  const std::string path = dir.file("out.mat");
  for (const std::vector<std::string>& names :
       {std::vector<std::string>{"t", "1st"}, std::vector<std::string>{"t", "z def"}, std::vector<std::string>{"t", "t"},
        std::vector<std::string>{std::string(64, 'a')}}) {
    MatFileWriter writer(path);
    const std::string message = inputErrorMessage([&] { writer.begin(names); });
    EXPECT_NE(message.find(path), std::string::npos) << message;
  }
  std::ostringstream out;
  bool wrote_data = false;
  const std::string message = inputErrorMessage([&] {
    writeMatColumns(out, path, {"t"}, MatFileWriter::kMaxRows + 1, [&](std::size_t, std::ostream&) { wrote_data = true; });
  });
  EXPECT_NE(message.find("write a .csv"), std::string::npos) << message;
  EXPECT_FALSE(wrote_data);
  EXPECT_EQ(dir.entryCount(), 0u);
}

TEST(MatFileWriter, AFailureLeavesNothingBehind) {
  TemporaryDirectory dir;
  const std::string path = dir.file("out.mat");
  // the rows' producer fails half-way: no output, no spill file
  EXPECT_THROW(writeTimeSeriesStream(path,
                                     [&](RowSink& sink) {
                                       sink.begin({"t", "x"});
                                       const double row[2] = {0.0, 1.0};
                                       for (std::size_t r = 0; r < MatFileWriter::kBlockRows + 10; ++r) sink.row(row);
                                       throw std::runtime_error("the estimate failed");
                                     }),
               std::runtime_error);
  EXPECT_EQ(dir.entryCount(), 0u);
  // a disk that fills up while the MAT file is written (the atomic writer's seam): an error with the OS's
  // reason, and still nothing
  ::setenv(kFailWritesAfterVariable, "5000", 1);
  std::string reason;
  try {
    writeTimeSeriesStream(path, [&](RowSink& sink) {
      sink.begin({"t", "x"});
      const double row[2] = {0.0, 1.0};
      for (int r = 0; r < 2000; ++r) sink.row(row);
    });
  } catch (const std::runtime_error& error) {
    reason = error.what();
  }
  ::unsetenv(kFailWritesAfterVariable);
  EXPECT_NE(reason.find("No space left on device"), std::string::npos) << reason;
  EXPECT_EQ(dir.entryCount(), 0u);
}

}  // namespace
}  // namespace lpvfe::io::testing
