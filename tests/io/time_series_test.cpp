// Time series: CSV and MAT round trips are bit-exact, and bad files are rejected naming row and column.
#include "lpvfe/io/time_series.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <matio.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <random>

#include "io/io_test_support.h"
#include "lpvfe/io/atomic_file.h"
#include "lpvfe/io/scenario_file.h"

namespace lpvfe::io {
namespace {

using ::testing::HasSubstr;
using testing::inputErrorMessage;
using testing::readText;
using testing::TemporaryDirectory;
using testing::writeText;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Columns of awkward doubles: random bit patterns (every exponent), plus the edge cases.
TimeSeries awkwardSeries() {
  const std::vector<double> special = {0.0,
                                       -0.0,
                                       1e-300,
                                       -1e-300,
                                       std::numeric_limits<double>::denorm_min(),
                                       std::numeric_limits<double>::min(),
                                       std::numeric_limits<double>::max(),
                                       std::numeric_limits<double>::lowest(),
                                       std::numeric_limits<double>::infinity(),
                                       -std::numeric_limits<double>::infinity(),
                                       kNaN,
                                       0.1,
                                       1.0 / 3.0,
                                       59.97,
                                       12269.81,
                                       std::nextafter(1.0, 2.0)};
  std::mt19937_64 random(20240607);
  TimeSeries series;
  std::vector<double> time;
  for (std::size_t i = 0; i < 400; ++i) time.push_back(static_cast<double>(i) * 0.001);
  series.add("t", time);
  for (const char* name : {"z_def", "zs_ddot", "alpha_hat_lpv"}) {
    std::vector<double> values = special;
    while (values.size() < time.size()) {
      const double value = std::bit_cast<double>(random());
      values.push_back(std::isnan(value) ? 1.5 : value);
    }
    std::shuffle(values.begin(), values.end(), random);
    series.add(name, values);
  }
  return series;
}

// Bit-for-bit equality; NaN only needs to stay NaN where `nan_bits_exact` is false (CSV text has no payload).
void expectSameSeries(const TimeSeries& expected, const TimeSeries& actual, bool nan_bits_exact) {
  ASSERT_EQ(expected.names, actual.names);
  ASSERT_EQ(expected.rows(), actual.rows());
  for (std::size_t c = 0; c < expected.columns.size(); ++c) {
    for (std::size_t r = 0; r < expected.rows(); ++r) {
      const double a = expected.columns[c][r];
      const double b = actual.columns[c][r];
      if (std::isnan(a) && !nan_bits_exact) {
        EXPECT_TRUE(std::isnan(b)) << expected.names[c] << " row " << r;
      } else {
        EXPECT_EQ(std::bit_cast<std::uint64_t>(a), std::bit_cast<std::uint64_t>(b))
            << expected.names[c] << " row " << r << ": " << a << " became " << b;
      }
    }
  }
}

TEST(TimeSeries, ColumnAccessAndAdd) {
  TimeSeries series;
  series.source = "run.csv";
  series.add("t", {0.0, 0.1});
  series.add("z_def", {1.0, 2.0});
  EXPECT_EQ(series.rows(), 2u);
  EXPECT_TRUE(series.has("z_def"));
  EXPECT_FALSE(series.has("alpha"));
  EXPECT_EQ(series.column("z_def"), (std::vector<double>{1.0, 2.0}));
  EXPECT_EQ(inputErrorMessage([&] { series.column("alpha"); }), "run.csv: no column 'alpha' (columns: t, z_def)");
  EXPECT_EQ(inputErrorMessage([&] { series.add("alpha", {1.0}); }),
            "run.csv: column 'alpha' has 1 rows, the others have 2");
  EXPECT_EQ(inputErrorMessage([&] { series.add("t", {1.0, 2.0}); }), "run.csv: column 't' already exists");
}

TEST(TimeSeries, CsvRoundTripIsBitExact) {
  TemporaryDirectory directory;
  const TimeSeries series = awkwardSeries();
  const std::string path = directory.file("run.csv");
  writeTimeSeriesCsv(series, path);
  const TimeSeries back = readTimeSeries(path);
  EXPECT_EQ(back.source, path);
  expectSameSeries(series, back, /*nan_bits_exact=*/false);
  EXPECT_EQ(directory.entryCount(), 1u);  // no temporary left next to it
}

TEST(TimeSeries, CsvWriterUsesShortestText) {
  TemporaryDirectory directory;
  TimeSeries series;
  series.add("t", {0.0, 0.001});
  series.add("x", {-0.0, kNaN});
  const std::string path = directory.file("short.csv");
  writeTimeSeries(series, path);
  EXPECT_EQ(readText(path), "t,x\n0,-0\n0.001,nan\n");
}

TEST(TimeSeries, CsvReaderAcceptsCommonVariations) {
  TemporaryDirectory directory;
  const std::string path = writeText(directory.file("log.csv"),
                                     "\xEF\xBB\xBF\"t\", z_def ,zs_ddot,d_c\r\n"
                                     "0, 1e-3 ,+2.5,NaN\r\n"
                                     "0.001,,-inf,nan\r\n"
                                     "\r\n");
  const TimeSeries series = readTimeSeries(path);
  EXPECT_EQ(series.names, (std::vector<std::string>{"t", "z_def", "zs_ddot", "d_c"}));
  ASSERT_EQ(series.rows(), 2u);
  EXPECT_EQ(series.column("z_def")[0], 1e-3);
  EXPECT_TRUE(std::isnan(series.column("z_def")[1]));  // empty cell
  EXPECT_EQ(series.column("zs_ddot")[0], 2.5);
  EXPECT_EQ(series.column("zs_ddot")[1], -std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(series.column("d_c")[0]));
  EXPECT_TRUE(std::isnan(series.column("d_c")[1]));
}

TEST(TimeSeries, CsvWithOnlyAHeaderHasNoRows) {
  TemporaryDirectory directory;
  const TimeSeries series = readTimeSeries(writeText(directory.file("empty.csv"), "t,z_def\n"));
  EXPECT_EQ(series.names.size(), 2u);
  EXPECT_EQ(series.rows(), 0u);
}

struct BadCsv {
  const char* what;
  std::string text;
  std::string expected;  // the message without "<file>: "
};

class CsvErrors : public ::testing::TestWithParam<BadCsv> {};

TEST_P(CsvErrors, NameTheRowAndTheColumn) {
  TemporaryDirectory directory;
  const std::string path = writeText(directory.file("log.csv"), GetParam().text);
  EXPECT_EQ(inputErrorMessage([&] { readTimeSeries(path); }), path + ": " + GetParam().expected);
}

INSTANTIATE_TEST_SUITE_P(
    TimeSeries, CsvErrors,
    ::testing::Values(
        BadCsv{"NotANumber", "t,z_def,zs_ddot\n0,0,0\n0.001,abc,0\n", "row 3, column 2 ('z_def'): 'abc' is not a number"},
        BadCsv{"TrailingGarbage", "t,z_def\n0,1.5x\n", "row 2, column 2 ('z_def'): '1.5x' is not a number"},
        BadCsv{"TwoSigns", "t,z_def\n0,+-1\n", "row 2, column 2 ('z_def'): '+-1' is not a number"},
        BadCsv{"DecimalComma", "t,z_def\n0,\"1\n", "row 2, column 2 ('z_def'): '\"1' is not a number"},
        BadCsv{"OutOfRange", "t,z_def\n0,1e999\n", "row 2, column 2 ('z_def'): '1e999' is out of the range of a double"},
        BadCsv{"TooFewCells", "t,z_def,zs_ddot\n0,0,0\n\n0.002,0\n", "row 4 has 2 cells, but the header has 3 columns"},
        BadCsv{"DuplicateName", "t,z_def,z_def\n", "row 1 (the header): column name 'z_def' appears twice"},
        BadCsv{"EmptyName", "t,,zs_ddot\n", "row 1 (the header): column 2 has an empty name"},
        BadCsv{"EmptyHeader", "\n0,1\n", "row 1 must be the header (column names), but it is empty"},
        BadCsv{"EmptyFile", "", "the file is empty; expected a header row of column names"},
        BadCsv{"SemicolonSeparated", "t;z_def;zs_ddot\n0;0,5;0\n",
               "row 1 (the header) is one column 't;z_def;zs_ddot' with ';' in it: lpvfe reads comma-separated CSV with "
               "'.' as the decimal point (save the log as comma-separated)"},
        BadCsv{"TabSeparated", "t\tz_def\n0\t0.5\n",
               "row 1 (the header) is one column 't\tz_def' with tabs in it: lpvfe reads comma-separated CSV with "
               "'.' as the decimal point (save the log as comma-separated)"}),
    [](const ::testing::TestParamInfo<BadCsv>& param_info) { return std::string(param_info.param.what); });

TEST(TimeSeries, MissingFileAndUnknownExtension) {
  EXPECT_EQ(inputErrorMessage([] { readTimeSeries("/nonexistent/log.csv"); }),
            "/nonexistent/log.csv: cannot open the file for reading");
  EXPECT_EQ(inputErrorMessage([] { readTimeSeries("/nonexistent/log.mat"); }),
            "/nonexistent/log.mat: cannot open the file for reading");
  EXPECT_EQ(inputErrorMessage([] { readTimeSeries("log.txt"); }),
            "log.txt: unsupported time-series file extension '.txt'; expected .csv or .mat");
}

TEST(TimeSeries, WritersRejectNamesTheFormatCannotHold) {
  TemporaryDirectory directory;
  TimeSeries series;
  series.add("a,b", {1.0});
  EXPECT_THAT(inputErrorMessage([&] { writeTimeSeriesCsv(series, directory.file("x.csv")); }),
              HasSubstr("column name 'a,b' is empty or contains a comma"));
  TimeSeries dashed;
  dashed.add("alpha-hat", {1.0});
  EXPECT_THAT(inputErrorMessage([&] { writeTimeSeriesMat(dashed, directory.file("x.mat")); }),
              HasSubstr("column name 'alpha-hat' is not a valid MATLAB variable name"));
  EXPECT_EQ(directory.entryCount(), 0u);
}

TEST(TimeSeries, WriteIntoMissingDirectoryIsAnInputError) {
  TemporaryDirectory directory;
  const std::string path = directory.file("no/such/dir/run.csv");
  EXPECT_THAT(inputErrorMessage([&] { writeTimeSeries(awkwardSeries(), path); }),
              HasSubstr("directory '" + directory.file("no/such/dir") + "' does not exist"));
}

TEST(TimeSeries, MatRoundTripIsBitExact) {
  TemporaryDirectory directory;
  const TimeSeries series = awkwardSeries();
  const std::string path = directory.file("run.mat");
  writeTimeSeries(series, path);
  EXPECT_EQ(directory.entryCount(), 1u);
  const TimeSeries back = readTimeSeries(path);
  EXPECT_EQ(back.source, path);
  expectSameSeries(series, back, /*nan_bits_exact=*/true);
}

TEST(TimeSeries, MatRoundTripWithNoRows) {
  TemporaryDirectory directory;
  TimeSeries series;
  series.add("t", {});
  series.add("z_def", {});
  const std::string path = directory.file("empty.mat");
  writeTimeSeriesMat(series, path);
  const TimeSeries back = readTimeSeriesMat(path);
  EXPECT_EQ(back.names, series.names);
  EXPECT_EQ(back.rows(), 0u);
}

// Writes a MAT file with matio directly, one variable per (name, class, dims, data).
struct RawVariable {
  std::string name;
  matio_classes class_type;
  matio_types data_type;
  std::vector<std::size_t> dims;
  std::vector<double> doubles;
  std::string text;
};

bool writeRawMat(const std::string& path, const std::vector<RawVariable>& variables, mat_ft version = MAT_FT_MAT5) {
  mat_t* file = Mat_CreateVer(path.c_str(), nullptr, version);
  if (file == nullptr) return false;
  for (const auto& raw : variables) {
    std::vector<std::size_t> dims = raw.dims;
    void* data = raw.class_type == MAT_C_CHAR ? static_cast<void*>(const_cast<char*>(raw.text.data()))
                                              : static_cast<void*>(const_cast<double*>(raw.doubles.data()));
    matvar_t* variable = Mat_VarCreate(raw.name.c_str(), raw.class_type, raw.data_type, static_cast<int>(dims.size()),
                                       dims.data(), data, MAT_F_DONT_COPY_DATA);
    EXPECT_NE(variable, nullptr);
    if (variable == nullptr) continue;
    EXPECT_EQ(Mat_VarWrite(file, variable, MAT_COMPRESSION_NONE), 0);
    Mat_VarFree(variable);
  }
  Mat_Close(file);
  return true;
}

TEST(TimeSeries, MatReaderAcceptsRowVectors) {
  TemporaryDirectory directory;
  const std::string path = directory.file("row.mat");
  ASSERT_TRUE(writeRawMat(path, {{"t", MAT_C_DOUBLE, MAT_T_DOUBLE, {1, 3}, {0.0, 0.1, 0.2}, ""},
                                 {"z_def", MAT_C_DOUBLE, MAT_T_DOUBLE, {3, 1}, {1.0, 2.0, 3.0}, ""}}));
  const TimeSeries series = readTimeSeries(path);
  EXPECT_EQ(series.names, (std::vector<std::string>{"t", "z_def"}));
  EXPECT_EQ(series.column("t"), (std::vector<double>{0.0, 0.1, 0.2}));
  EXPECT_EQ(series.column("z_def"), (std::vector<double>{1.0, 2.0, 3.0}));
}

TEST(TimeSeries, MatReaderReadsVersion73WhenMatioCan) {
  TemporaryDirectory directory;
  const std::string path = directory.file("v73.mat");
  if (!writeRawMat(path, {{"t", MAT_C_DOUBLE, MAT_T_DOUBLE, {2, 1}, {0.0, 0.5}, ""}}, MAT_FT_MAT73)) {
    GTEST_SKIP() << "this matio was built without HDF5 (no MAT v7.3)";
  }
  EXPECT_EQ(readTimeSeries(path).column("t"), (std::vector<double>{0.0, 0.5}));
}

TEST(TimeSeries, MatReaderRejectsWhatIsNotADoubleVector) {
  TemporaryDirectory directory;
  const std::string text_path = directory.file("text.mat");
  ASSERT_TRUE(writeRawMat(text_path, {{"t", MAT_C_DOUBLE, MAT_T_DOUBLE, {2, 1}, {0.0, 0.5}, ""},
                                      {"note", MAT_C_CHAR, MAT_T_UINT8, {1, 5}, {}, "hello"}}));
  EXPECT_EQ(inputErrorMessage([&] { readTimeSeries(text_path); }),
            text_path + ": variable 'note' is a char array; expected a real double vector");

  const std::string matrix_path = directory.file("matrix.mat");
  ASSERT_TRUE(writeRawMat(matrix_path, {{"m", MAT_C_DOUBLE, MAT_T_DOUBLE, {2, 3}, {1, 2, 3, 4, 5, 6}, ""}}));
  EXPECT_EQ(inputErrorMessage([&] { readTimeSeries(matrix_path); }),
            matrix_path + ": variable 'm' is a 2 x 3 array; expected a vector (1 x N or N x 1)");

  const std::string ragged_path = directory.file("ragged.mat");
  ASSERT_TRUE(writeRawMat(ragged_path, {{"t", MAT_C_DOUBLE, MAT_T_DOUBLE, {3, 1}, {0, 1, 2}, ""},
                                        {"z_def", MAT_C_DOUBLE, MAT_T_DOUBLE, {2, 1}, {0, 1}, ""}}));
  EXPECT_EQ(inputErrorMessage([&] { readTimeSeries(ragged_path); }),
            ragged_path + ": variable 'z_def' has 2 elements, but 't' has 3");

  const std::string garbage_path = writeText(directory.file("garbage.mat"), "t,z_def\n0,1\n");
  EXPECT_THAT(inputErrorMessage([&] { readTimeSeries(garbage_path); }),
              ::testing::StartsWith(garbage_path + ": not a MAT file that matio can read"));
}

}  // namespace
}  // namespace lpvfe::io

namespace lpvfe::io {
namespace {

// A full disk in the middle of a CSV or MAT write (the seam of atomic_file.h): an error naming the path
// and the OS's reason, the old file intact, no temporary left. matio does not report its short writes, so
// this is what proves the MAT file is read back before it is trusted.
TEST(TimeSeries, AFullDiskDuringAWriteLeavesNothingNewForCsvAndMat) {
  TimeSeries series;
  std::vector<double> t(5000), x(5000);
  for (std::size_t k = 0; k < t.size(); ++k) {
    t[k] = 0.001 * static_cast<double>(k);
    x[k] = std::sin(t[k]) * 1e-3;
  }
  series.add("t", t);
  series.add("z_def", x);
  for (const char* name : {"run.csv", "run.mat"}) {
    testing::TemporaryDirectory directory;
    const std::string path = directory.file(name);
    writeText(path, "old");
    for (const char* limit : {"0", "200", "40000"}) {
      ::setenv(kFailWritesAfterVariable, limit, 1);
      std::string message;
      try {
        writeTimeSeries(series, path);
      } catch (const InputError& error) {
        ADD_FAILURE() << "not bad input: " << error.what();
      } catch (const std::runtime_error& error) {
        message = error.what();
      }
      ::unsetenv(kFailWritesAfterVariable);
      EXPECT_THAT(message, ::testing::HasSubstr("cannot write '" + path + "'")) << name << " " << limit;
      EXPECT_THAT(message, ::testing::HasSubstr("No space left on device")) << name << " " << limit;
      EXPECT_EQ(testing::readText(path), "old") << name;
      EXPECT_EQ(directory.entryCount(), 1u) << name;
    }
    writeTimeSeries(series, path);
    EXPECT_EQ(readTimeSeries(path).column("z_def"), x) << name;
  }
}

}  // namespace
}  // namespace lpvfe::io

namespace lpvfe::io {
namespace {

// A directory given as a log or a scenario is named as one, not reported as an empty file or a missing key.
TEST(TimeSeries, ADirectoryGivenAsAnInputIsNamedAsOne) {
  testing::TemporaryDirectory directory;
  std::filesystem::create_directory(directory.file("run.csv"));
  std::filesystem::create_directory(directory.file("s.toml"));
  EXPECT_EQ(testing::inputErrorMessage([&] { readTimeSeries(directory.file("run.csv")); }),
            directory.file("run.csv") + ": is a directory, not a file");
  EXPECT_EQ(testing::inputErrorMessage([&] { loadScenario(directory.file("s.toml")); }),
            directory.file("s.toml") + ": is a directory, not a file");
}

}  // namespace
}  // namespace lpvfe::io
