#pragma once
// A time series read one row at a time, so that a long log is processed in constant memory
// (`lpvfe estimate`, docs/interfaces.md "Streaming"). Three kinds: a CSV file read in blocks
// (io/csv_reader.h), a MAT file read in blocks (io/mat_reader.h), and a TimeSeries already in memory
// (a CSV from a pipe).
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "lpvfe/io/time_series.h"

namespace lpvfe::io {

class RowSource {
 public:
  virtual ~RowSource() = default;
  virtual const std::string& source() const = 0;             // for messages: the file path
  // The columns, in order; a caller may rename them (--map) before reading rows.
  const std::vector<std::string>& names() const { return names_; }
  std::vector<std::string>& names() { return names_; }
  // Fills `values` (names().size() entries) with the next row; false after the last.
  virtual bool next(double* values) = 0;
  // The value of column `column` in the last row, when it can be known before reading the rows (a CSV
  // file read from its end, a series in memory); nullopt otherwise (a pipe) or if that cell is not a number.
  virtual std::optional<double> lastValue(std::size_t column) const = 0;

 protected:
  std::vector<std::string> names_;
};

// Rows of a TimeSeries held in memory (the series must outlive the source).
class TimeSeriesRows final : public RowSource {
 public:
  explicit TimeSeriesRows(const TimeSeries& series) : series_(series) { names_ = series.names; }
  const std::string& source() const override { return series_.source; }
  bool next(double* values) override {
    if (row_ >= series_.rows()) return false;
    for (std::size_t c = 0; c < series_.columns.size(); ++c) values[c] = series_.columns[c][row_];
    ++row_;
    return true;
  }
  std::optional<double> lastValue(std::size_t column) const override {
    if (series_.rows() == 0 || column >= series_.columns.size()) return std::nullopt;
    return series_.columns[column].back();
  }

 private:
  const TimeSeries& series_;
  std::size_t row_ = 0;
};

}  // namespace lpvfe::io
