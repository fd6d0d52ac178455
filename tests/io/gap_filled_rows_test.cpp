// io::GapFilledRows (gap_filled_rows.h): a gap of m <= N missing samples gets m rows at the missing time
// stamps, every other column held at the row before it; a longer gap, jitter and the rows around a gap are
// passed through untouched; fileRow maps every row back to the file's; a bad N names --fill-gaps.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vector>

#include "io_test_support.h"
#include "lpvfe/io/gap_filled_rows.h"
#include "lpvfe/io/time_series.h"

namespace lpvfe::io {
namespace {

using testing::inputErrorMessage;
using testing::readAllRows;

// The rows of a 1 ms log whose time stamps (in `unit` s) skip the samples in `missing`; a = 10 k, b = -k.
TimeSeries logWithout(const std::vector<std::size_t>& missing, std::size_t rows, double unit = 1.0) {
  TimeSeries log;
  log.source = "gaps.csv";
  std::vector<double> t, a, b;
  for (std::size_t k = 0; k < rows; ++k) {
    if (std::find(missing.begin(), missing.end(), k) != missing.end()) continue;
    t.push_back(static_cast<double>(k) * 0.001 / unit);
    a.push_back(10.0 * static_cast<double>(k));
    b.push_back(-static_cast<double>(k));
  }
  log.add("t", t);
  log.add("a", a);
  log.add("b", b);
  return log;
}

TEST(GapFilledRows, MissingSamplesAreInsertedOnTheGridWithTheRowBeforeHeld) {
  const TimeSeries log = logWithout({5, 9, 10, 11}, 20);  // one sample, then three
  TimeSeriesRows file(log);
  GapFilledRows filled(file, 0, 0.001, 3);
  const auto rows = readAllRows(filled);
  ASSERT_EQ(rows.size(), 20u);
  for (std::size_t k = 0; k < 20; ++k) {
    EXPECT_NEAR(rows[k][0], static_cast<double>(k) * 0.001, 1e-15) << k;
    // held from the row before the gap where the sample is missing, the file's value elsewhere
    const std::size_t source = k == 5 ? 4 : (k >= 9 && k <= 11) ? 8 : k;
    EXPECT_EQ(rows[k][1], 10.0 * static_cast<double>(source)) << k;
    EXPECT_EQ(rows[k][2], -static_cast<double>(source)) << k;
  }
  EXPECT_EQ(filled.gaps(), 2u);
  EXPECT_EQ(filled.inserted(), 4u);
  EXPECT_EQ(filled.largest(), 3u);
  // The file holds 16 rows: 0-4, 6-8, 12-19 of the full grid, as its data rows 1-16.
  const std::vector<std::size_t> file_rows{1, 2, 3, 4, 5, 5, 6, 7, 8, 8, 8, 8, 9, 10, 11, 12, 13, 14, 15, 16};
  for (std::size_t k = 0; k < 20; ++k) EXPECT_EQ(filled.fileRow(k), file_rows[k]) << k;
  EXPECT_EQ(filled.firstGapFileRow(), 6u);
  EXPECT_EQ(filled.lastValue(1), 190.0);
}

TEST(GapFilledRows, ALongerGapAndJitterPassThroughForTheChecks) {
  const TimeSeries log = logWithout({5, 6, 7}, 12);  // three missing, two allowed
  TimeSeriesRows file(log);
  GapFilledRows filled(file, 0, 0.001, 2);
  const auto rows = readAllRows(filled);
  ASSERT_EQ(rows.size(), 9u);  // unchanged: the checks refuse it, naming the file's row
  EXPECT_EQ(filled.gaps(), 0u);
  EXPECT_EQ(filled.fileRow(5), 6u);

  TimeSeries jittered = logWithout({}, 10);
  jittered.columns[0][4] += 0.00049;  // 1.49 samples then 0.51: jitter, not a gap
  TimeSeriesRows jittered_file(jittered);
  GapFilledRows untouched(jittered_file, 0, 0.001, 5);
  EXPECT_EQ(readAllRows(untouched).size(), 10u);
  EXPECT_EQ(untouched.gaps(), 0u);
}

TEST(GapFilledRows, TheTimeColumnIsReadInTheFilesUnit) {
  const TimeSeries log = logWithout({3}, 8, 0.001);  // t in milliseconds, --scale t=0.001
  TimeSeriesRows file(log);
  GapFilledRows filled(file, 0, 0.001, 1, 0.001);
  const auto rows = readAllRows(filled);
  ASSERT_EQ(rows.size(), 8u);
  EXPECT_DOUBLE_EQ(rows[3][0], 3.0);  // ms
  EXPECT_EQ(rows[3][1], 20.0);
}

TEST(GapFilledRows, ABadLimitNamesTheOption) {
  const TimeSeries log = logWithout({}, 4);
  TimeSeriesRows file(log);
  EXPECT_THAT(inputErrorMessage([&] { GapFilledRows(file, 0, 0.001, 0); }), ::testing::HasSubstr("--fill-gaps 0"));
  EXPECT_THAT(inputErrorMessage([&] { GapFilledRows(file, 0, 0.001, GapFilledRows::kMaxMissing + 1); }),
              ::testing::HasSubstr("--fill-gaps 1001"));
}

}  // namespace
}  // namespace lpvfe::io
