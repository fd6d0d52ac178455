#pragma once
// Where rows of a time series go one at a time (`lpvfe estimate`'s output, sim/streaming_estimate.h): a CSV
// stream (io/csv_writer.h), a MAT file (io/mat_writer.h), or a TimeSeries in memory.
#include <string>
#include <vector>

#include "lpvfe/io/time_series.h"

namespace lpvfe::io {

class RowSink {
 public:
  virtual ~RowSink() = default;
  virtual void begin(const std::vector<std::string>& names) = 0;  // once, before the rows
  virtual void row(const double* values) = 0;                      // names.size() values
};

class TimeSeriesSink final : public RowSink {
 public:
  void begin(const std::vector<std::string>& names) override {
    series.names = names;
    series.columns.assign(names.size(), {});
  }
  void row(const double* values) override {
    for (std::size_t c = 0; c < series.columns.size(); ++c) series.columns[c].push_back(values[c]);
  }
  TimeSeries series;
};

}  // namespace lpvfe::io
