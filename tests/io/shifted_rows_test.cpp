// io::ShiftedRows (shifted_rows.h): an integer shift moves a column by whole rows exactly (either sign), a
// fractional one interpolates linearly between the two logged neighbours, the ends hold the first or last
// logged value, the other columns and the log's length are untouched, and a bad shift names its column.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "io_test_support.h"
#include "lpvfe/io/shifted_rows.h"
#include "lpvfe/io/time_series.h"

namespace lpvfe::io {
namespace {

using testing::inputErrorMessage;
using testing::readAllRows;

// t = k / 1000, a = k^2 (not linear: interpolation between neighbours is visible), b = -k.
TimeSeries rampLog(std::size_t rows) {
  TimeSeries log;
  log.source = "ramp.csv";
  std::vector<double> t(rows), a(rows), b(rows);
  for (std::size_t k = 0; k < rows; ++k) {
    t[k] = static_cast<double>(k) / 1000.0;
    a[k] = static_cast<double>(k * k);
    b[k] = -static_cast<double>(k);
  }
  log.add("t", t);
  log.add("a", a);
  log.add("b", b);
  return log;
}

double logged(const TimeSeries& log, const char* column, long long k) {
  const auto& values = log.column(column);
  const long long last = static_cast<long long>(values.size()) - 1;
  return values[static_cast<std::size_t>(k < 0 ? 0 : (k > last ? last : k))];
}

TEST(ShiftedRows, WholeRowShiftsCopyTheLoggedValuesAndHoldTheEnds) {
  const TimeSeries log = rampLog(50);
  for (const double shift : {-3.0, 4.0}) {
    SCOPED_TRACE(shift);
    TimeSeriesRows inner(log);
    ShiftedRows shifted(inner, {{"a", shift}});
    const auto rows = readAllRows(shifted);
    ASSERT_EQ(rows.size(), log.rows());
    for (long long k = 0; k < 50; ++k) {
      const auto& row = rows[static_cast<std::size_t>(k)];
      EXPECT_EQ(row[0], log.column("t")[static_cast<std::size_t>(k)]);  // time untouched
      EXPECT_EQ(row[2], log.column("b")[static_cast<std::size_t>(k)]);  // an unshifted column untouched
      EXPECT_EQ(row[1], logged(log, "a", k - static_cast<long long>(shift))) << "row " << k;
    }
    EXPECT_EQ(shifted.lastValue(0), log.column("t").back());
    EXPECT_FALSE(shifted.lastValue(1).has_value());
  }
}

TEST(ShiftedRows, AFractionalShiftInterpolatesBetweenTheTwoLoggedNeighbours) {
  const TimeSeries log = rampLog(40);
  TimeSeriesRows inner(log);
  ShiftedRows shifted(inner, {{"a", -2.25}, {"b", 0.5}});
  const auto rows = readAllRows(shifted);
  ASSERT_EQ(rows.size(), log.rows());
  for (long long k = 1; k + 3 < 40; ++k) {
    // a at position k + 2.25: between k + 2 and k + 3; b at k - 0.5: between k - 1 and k
    const double a = 0.75 * logged(log, "a", k + 2) + 0.25 * logged(log, "a", k + 3);
    const double b = 0.5 * logged(log, "b", k - 1) + 0.5 * logged(log, "b", k);
    EXPECT_NEAR(rows[static_cast<std::size_t>(k)][1], a, 1e-12 * std::abs(a)) << "row " << k;
    EXPECT_DOUBLE_EQ(rows[static_cast<std::size_t>(k)][2], b) << "row " << k;
  }
  EXPECT_EQ(rows.back()[1], log.column("a").back());  // past the end: the last logged value
  EXPECT_EQ(rows.front()[2], log.column("b").front());  // before the start: the first
}

TEST(ShiftedRows, ALongLogIsShiftedThroughARingOfAFewRows) {
  const TimeSeries log = rampLog(200000);
  TimeSeriesRows inner(log);
  ShiftedRows shifted(inner, {{"b", -7.0}});
  std::vector<double> row(3);
  std::size_t k = 0;
  while (shifted.next(row.data())) {
    ASSERT_EQ(row[2], logged(log, "b", static_cast<long long>(k) + 7)) << "row " << k;
    ++k;
  }
  EXPECT_EQ(k, log.rows());
}

TEST(ShiftedRows, ABadShiftNamesItsColumnAndTheOption) {
  const TimeSeries log = rampLog(10);
  TimeSeriesRows inner(log);
  EXPECT_EQ(inputErrorMessage([&] { ShiftedRows(inner, {{"c", 1.0}}); }), "ramp.csv: --shift c: no column 'c'");
  EXPECT_THAT(inputErrorMessage([&] { ShiftedRows(inner, {{"t", 1.0}}); }), ::testing::HasSubstr("--shift t: the time column"));
  EXPECT_THAT(inputErrorMessage([&] { ShiftedRows(inner, {{"a", 1.0}, {"a", 2.0}}); }), ::testing::HasSubstr("shifted twice"));
  EXPECT_THAT(inputErrorMessage([&] { ShiftedRows(inner, {{"a", 1e9}}); }), ::testing::HasSubstr("at most 100000"));
  EXPECT_THAT(inputErrorMessage([&] { ShiftedRows(inner, {{"a", std::nan("")}}); }), ::testing::HasSubstr("--shift a"));
}

}  // namespace
}  // namespace lpvfe::io
