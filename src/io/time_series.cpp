// Time series: the TimeSeries container, CSV and MAT reading and writing. See time_series.h.
#include "lpvfe/io/time_series.h"


#include <array>
#include <cerrno>
#include <cstring>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include "lpvfe/error.h"
#include "quoted_text.h"
#include "lpvfe/io/atomic_file.h"
#include "lpvfe/io/csv_reader.h"
#include "lpvfe/io/csv_writer.h"
#include "lpvfe/io/mat_reader.h"
#include "lpvfe/io/mat_writer.h"

namespace lpvfe::io {
namespace {

namespace fs = std::filesystem;

std::string listOfNames(const std::vector<std::string>& names) {
  std::string text;
  for (const auto& name : names) text += (text.empty() ? "" : ", ") + name;
  return text.empty() ? "none" : text;
}

std::string lowercaseExtension(const std::string& path) {
  std::string extension = fs::path(path).extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return extension;
}


// A series handed to a writer must be well formed; a malformed one is a bug in the caller, not bad input.
void checkShape(const TimeSeries& series, const std::string& path) {
  if (series.names.size() != series.columns.size()) {
    throw std::invalid_argument("writing '" + path + "': " + std::to_string(series.names.size()) + " names but " +
                                std::to_string(series.columns.size()) + " columns");
  }
  for (std::size_t i = 0; i < series.columns.size(); ++i) {
    if (series.columns[i].size() != series.rows()) {
      throw std::invalid_argument("writing '" + path + "': column '" + series.names[i] + "' has " +
                                  std::to_string(series.columns[i].size()) + " rows, column '" + series.names[0] +
                                  "' has " + std::to_string(series.rows()));
    }
  }
}

}  // namespace

bool TimeSeries::has(const std::string& name) const {
  for (const auto& existing : names) {
    if (existing == name) return true;
  }
  return false;
}

const std::vector<double>& TimeSeries::column(const std::string& name) const {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return columns[i];
  }
  throw InputError((source.empty() ? std::string("time series") : source) + ": no column '" + name +
                   "' (columns: " + listOfNames(names) + ")");
}

void TimeSeries::add(const std::string& name, std::vector<double> values) {
  const std::string where = source.empty() ? std::string("time series") : source;
  if (name.empty()) throw InputError(where + ": a column name must not be empty");
  if (has(name)) throw InputError(where + ": column '" + name + "' already exists");
  if (!columns.empty() && values.size() != rows()) {
    throw InputError(where + ": column '" + name + "' has " + std::to_string(values.size()) +
                     " rows, the others have " + std::to_string(rows()));
  }
  names.push_back(name);
  columns.push_back(std::move(values));
}

TimeSeries readTimeSeries(const std::string& path) {
  const std::string extension = lowercaseExtension(path);
  if (extension == ".csv") return readTimeSeriesCsv(path);
  if (extension == ".mat") return readTimeSeriesMat(path);
  throw InputError(path + ": unsupported time-series file extension '" + extension + "'; expected .csv or .mat");
}

void writeTimeSeries(const TimeSeries& series, const std::string& path) {
  const std::string extension = lowercaseExtension(path);
  if (extension == ".csv") return writeTimeSeriesCsv(series, path);
  if (extension == ".mat") return writeTimeSeriesMat(series, path);
  throw InputError(path + ": unsupported time-series file extension '" + extension + "'; expected .csv or .mat");
}

TimeSeries readTimeSeriesCsv(const std::string& path) {
  CsvReader reader(path);
  TimeSeries series;
  series.source = path;
  series.names = reader.names();
  series.columns.resize(series.names.size());
  std::vector<double> row(series.names.size());
  while (reader.next(row.data())) {
    for (std::size_t c = 0; c < row.size(); ++c) series.columns[c].push_back(row[c]);
  }
  return series;
}

void writeTimeSeriesCsv(const TimeSeries& series, const std::string& path) {
  checkShape(series, path);
  // A bad column name throws from the writer's constructor, before any row; the temporary is removed.
  writeFileAtomically(path, [&](std::ostream& out) {
    CsvWriter writer(out, path);
    writer.begin(series.names);
    std::vector<double> row(series.columns.size());
    for (std::size_t r = 0; r < series.rows(); ++r) {
      for (std::size_t c = 0; c < row.size(); ++c) row[c] = series.columns[c][r];
      writer.row(row.data());
    }
  });
}

void writeTimeSeriesStream(const std::string& path, const std::function<void(RowSink&)>& produce) {
  const std::string extension = lowercaseExtension(path);
  if (extension == ".csv") {
    writeFileAtomically(path, [&](std::ostream& out) {
      CsvWriter writer(out, path);
      produce(writer);
    });
    return;
  }
  if (extension == ".mat") {
    MatFileWriter writer(path);  // rows spilled to disk until each variable's length is known
    produce(writer);
    writer.finish();
    return;
  }
  throw InputError(path + ": unsupported time-series file extension '" + extension + "'; expected .csv or .mat");
}

TimeSeries readTimeSeriesMat(const std::string& path) {
  MatReader reader(path);
  TimeSeries series;
  series.source = path;
  for (std::size_t c = 0; c < reader.names().size(); ++c) {
    std::vector<double> values(reader.rows());
    reader.readRange(c, 0, values.size(), values.data());
    series.add(reader.names()[c], std::move(values));
  }
  return series;
}

void writeTimeSeriesMat(const TimeSeries& series, const std::string& path) {
  checkShape(series, path);
  checkMatVariableNames(series.names, path);
  writeFileAtomically(path, [&](std::ostream& out) {
    writeMatColumns(out, path, series.names, series.rows(), [&](std::size_t c, std::ostream& column_out) {
      column_out.write(reinterpret_cast<const char*>(series.columns[c].data()),
                       static_cast<std::streamsize>(series.rows() * sizeof(double)));
    });
  });
}

}  // namespace lpvfe::io
