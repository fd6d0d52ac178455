// Time series: the TimeSeries container, CSV and MAT reading and writing. See time_series.h.
#include "lpvfe/io/time_series.h"

#include <matio.h>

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
#include "matio_support.h"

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

bool isMatlabIdentifier(const std::string& name) {
  if (name.empty() || name.size() > 63 || !std::isalpha(static_cast<unsigned char>(name[0]))) return false;
  for (const char c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return false;
  }
  return true;
}

// Why `path` does not hold exactly `series` as written by writeTimeSeriesMat ("" if it does).
std::string matFileDiffers(const TimeSeries& series, const std::string& path) {
  detail::installMatioLog();
  mat_t* file = Mat_Open(path.c_str(), MAT_ACC_RDONLY);
  if (file == nullptr) return "matio cannot open it" + detail::matioDetail();
  const auto close_file = [](mat_t* handle) { Mat_Close(handle); };
  const std::unique_ptr<mat_t, decltype(close_file)> file_guard(file, close_file);
  const auto free_variable = [](matvar_t* variable) { Mat_VarFree(variable); };
  for (std::size_t c = 0; c < series.columns.size(); ++c) {
    const std::unique_ptr<matvar_t, decltype(free_variable)> variable(Mat_VarReadNext(file), free_variable);
    const std::string label = "variable '" + series.names[c] + "'";
    if (!variable) return label + " is missing";
    if (variable->name == nullptr || series.names[c] != variable->name) return label + " has another name";
    const std::size_t length = variable->rank == 2 ? variable->dims[0] * variable->dims[1] : 0;
    if (variable->class_type != MAT_C_DOUBLE || length != series.rows()) return label + " has another type or length";
    if (length > 0 && (variable->data == nullptr ||
                       std::memcmp(variable->data, series.columns[c].data(), length * sizeof(double)) != 0)) {
      return label + " holds other values";
    }
  }
  return "";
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
    TimeSeriesSink sink;
    produce(sink);
    sink.series.source = path;
    return writeTimeSeriesMat(sink.series, path);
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
  for (const auto& name : series.names) {
    if (!isMatlabIdentifier(name)) {
      throw InputError("cannot write '" + path + "': column name " + inQuotes(name) +
                       " is not a valid MATLAB variable name (a letter, then letters, digits or '_', at most 63)");
    }
  }
  const auto write = [&](const std::string& temporary_path) {
    detail::installMatioLog();
    mat_t* file = Mat_CreateVer(temporary_path.c_str(), nullptr, MAT_FT_MAT5);
    if (file == nullptr) throw std::runtime_error("cannot write '" + path + "': creating the MAT file failed" + detail::matioDetail());
    std::string failure;
    for (std::size_t c = 0; c < series.columns.size() && failure.empty(); ++c) {
      std::size_t dims[2] = {series.rows(), 1};
      // MAT_F_DONT_COPY_DATA: matio only reads the buffer during Mat_VarWrite and Mat_VarFree leaves it alone,
      // so handing it our (const) data is safe.
      matvar_t* variable = Mat_VarCreate(series.names[c].c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims,
                                         const_cast<double*>(series.columns[c].data()), MAT_F_DONT_COPY_DATA);
      if (variable == nullptr) {
        failure = "creating variable '" + series.names[c] + "' failed";
        continue;
      }
      if (Mat_VarWrite(file, variable, MAT_COMPRESSION_NONE) != 0) failure = "writing variable '" + series.names[c] + "' failed";
      Mat_VarFree(variable);
    }
    errno = 0;
    const bool closed = Mat_Close(file) == 0;
    const int close_errno = errno;
    if (!failure.empty()) throw std::runtime_error("cannot write '" + path + "': " + failure + detail::matioDetail());
    if (!closed) {
      throw std::runtime_error("cannot write '" + path + "': closing the MAT file failed" +
                               (close_errno != 0 ? ": " + std::error_code(close_errno, std::generic_category()).message() : "") +
                               detail::matioDetail());
    }
  };
  // matio 1.5 does not check its fwrite calls: on a full disk Mat_VarWrite and Mat_Close succeed over a
  // truncated file. So the file is read back and compared, variable by variable and bit for bit, before it
  // may replace the target; the page cache makes that a memory copy.
  const auto verify = [&](const std::string& temporary_path) {
    const std::string reason = matFileDiffers(series, temporary_path);
    if (!reason.empty()) {
      throw std::runtime_error("cannot write '" + path + "': the MAT file read back is not what was written (" + reason +
                               "): " + std::error_code(ENOSPC, std::generic_category()).message() +
                               " or another write error that matio did not report");
    }
  };
  replaceFileAtomically(path, write, verify);
}

}  // namespace lpvfe::io
