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
#include "lpvfe/io/atomic_file.h"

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

std::string_view trim(std::string_view text) {
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!text.empty() && is_space(text.front())) text.remove_prefix(1);
  while (!text.empty() && is_space(text.back())) text.remove_suffix(1);
  return text;
}

std::vector<std::string_view> splitCells(std::string_view line) {
  std::vector<std::string_view> cells;
  while (true) {
    const std::size_t comma = line.find(',');
    cells.push_back(trim(line.substr(0, comma)));
    if (comma == std::string_view::npos) return cells;
    line.remove_prefix(comma + 1);
  }
}

std::string inQuotes(std::string_view text) {
  std::string quoted_text = "'";  // not "'" + std::string(text): GCC 12 gives a false -Wrestrict on that
  quoted_text += text;
  quoted_text += '\'';
  return quoted_text;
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

// matio reports through a global log function (stderr by default). Route its messages into the exception
// text of the failing call instead; the last message of this thread is kept.
thread_local std::string matio_last_message;
void captureMatioLog(int /*level*/, char* message) { matio_last_message = message != nullptr ? message : ""; }
void installMatioLog() {
  static std::once_flag once;
  std::call_once(once, [] { Mat_LogInitFunc("lpvfe", &captureMatioLog); });
  matio_last_message.clear();
}
std::string matioDetail() { return matio_last_message.empty() ? "" : " (matio: " + matio_last_message + ")"; }

std::string matClassName(matio_classes class_type) {
  switch (class_type) {
    case MAT_C_CELL: return "a cell array";
    case MAT_C_STRUCT: return "a struct";
    case MAT_C_OBJECT: return "an object";
    case MAT_C_CHAR: return "a char array";
    case MAT_C_SPARSE: return "a sparse matrix";
    case MAT_C_SINGLE: return "single precision";
    case MAT_C_INT8: case MAT_C_UINT8: case MAT_C_INT16: case MAT_C_UINT16:
    case MAT_C_INT32: case MAT_C_UINT32: case MAT_C_INT64: case MAT_C_UINT64: return "an integer array";
    case MAT_C_FUNCTION: return "a function handle";
    case MAT_C_OPAQUE: return "an opaque object";
    default: return "not a double array";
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
  installMatioLog();
  mat_t* file = Mat_Open(path.c_str(), MAT_ACC_RDONLY);
  if (file == nullptr) return "matio cannot open it" + matioDetail();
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
  // An ifstream opens a directory and reads it as empty: the message would be "the file is empty".
  std::error_code error;
  if (fs::is_directory(path, error)) throw InputError(path + ": is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the file for reading");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw InputError(path + ": cannot read the file");
  const std::string text = buffer.str();
  std::string_view rest(text);
  if (rest.starts_with("\xEF\xBB\xBF")) rest.remove_prefix(3);  // UTF-8 byte-order mark (Excel)

  TimeSeries series;
  series.source = path;
  std::size_t row = 0;  // 1-based line number of the current line
  bool have_header = false;
  while (!rest.empty()) {
    const std::size_t newline = rest.find('\n');
    const std::string_view line = rest.substr(0, newline);
    rest.remove_prefix(newline == std::string_view::npos ? rest.size() : newline + 1);
    ++row;
    if (!have_header) {
      if (trim(line).empty()) throw InputError(path + ": row 1 must be the header (column names), but it is empty");
      for (std::string_view name : splitCells(line)) {
        if (name.size() >= 2 && name.front() == '"' && name.back() == '"') name = trim(name.substr(1, name.size() - 2));
        if (name.empty()) {
          throw InputError(path + ": row 1 (the header): column " + std::to_string(series.names.size() + 1) +
                           " has an empty name");
        }
        if (series.has(std::string(name))) {
          throw InputError(path + ": row 1 (the header): column name " + inQuotes(name) + " appears twice");
        }
        series.names.emplace_back(name);
      }
      series.columns.resize(series.names.size());
      have_header = true;
      continue;
    }
    if (trim(line).empty()) continue;  // a trailing blank line is common and harmless
    const std::vector<std::string_view> cells = splitCells(line);
    if (cells.size() != series.names.size()) {
      throw InputError(path + ": row " + std::to_string(row) + " has " + std::to_string(cells.size()) +
                       " cells, but the header has " + std::to_string(series.names.size()) + " columns");
    }
    for (std::size_t c = 0; c < cells.size(); ++c) {
      std::string_view cell = cells[c];
      double value = std::numeric_limits<double>::quiet_NaN();
      if (!cell.empty()) {
        std::string_view number = cell;
        if (number.front() == '+') number.remove_prefix(1);  // from_chars refuses a leading '+'
        // Built only on failure: this loop runs for every cell of a long log.
        const auto where = [&] {
          return path + ": row " + std::to_string(row) + ", column " + std::to_string(c + 1) + " (" +
                 inQuotes(series.names[c]) + "): ";
        };
        const auto result = std::from_chars(number.data(), number.data() + number.size(), value);
        const bool whole = !number.empty() && result.ptr == number.data() + number.size();
        const bool two_signs = number.size() != cell.size() && (number.starts_with('-') || number.starts_with('+'));
        if (result.ec == std::errc::result_out_of_range && whole) {
          throw InputError(where() + inQuotes(cell) + " is out of the range of a double");
        }
        if (result.ec != std::errc() || !whole || two_signs) {
          throw InputError(where() + inQuotes(cell) + " is not a number");
        }
      }
      series.columns[c].push_back(value);
    }
  }
  if (!have_header) throw InputError(path + ": the file is empty; expected a header row of column names");
  return series;
}

void writeTimeSeriesCsv(const TimeSeries& series, const std::string& path) {
  checkShape(series, path);
  for (const auto& name : series.names) {
    if (name.empty() || name.find_first_of(",\"\r\n") != std::string::npos) {
      throw InputError("cannot write '" + path + "': column name " + inQuotes(name) +
                       " is empty or contains a comma, a quote or a line break");
    }
  }
  writeFileAtomically(path, [&](std::ostream& out) {
    std::string line;
    for (std::size_t c = 0; c < series.names.size(); ++c) line += (c > 0 ? "," : "") + series.names[c];
    line += '\n';
    out << line;
    std::array<char, 32> buffer{};
    for (std::size_t r = 0; r < series.rows(); ++r) {
      line.clear();
      for (std::size_t c = 0; c < series.columns.size(); ++c) {
        if (c > 0) line += ',';
        const double value = series.columns[c][r];
        if (std::isnan(value)) {
          line += "nan";  // canonical: to_chars would write "-nan" for a negative NaN
          continue;
        }
        // Shortest round-trip representation: reading it back gives exactly `value`.
        const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
        line.append(buffer.data(), result.ptr);
      }
      line += '\n';
      out << line;
    }
  });
}

TimeSeries readTimeSeriesMat(const std::string& path) {
  if (!fs::is_regular_file(path)) throw InputError(path + ": cannot open the file for reading");
  installMatioLog();
  mat_t* file = Mat_Open(path.c_str(), MAT_ACC_RDONLY);
  if (file == nullptr) throw InputError(path + ": not a MAT file that matio can read" + matioDetail());
  // Own the handles so every exit path (the throws below included) closes and frees them.
  const auto close_file = [](mat_t* handle) { Mat_Close(handle); };
  const std::unique_ptr<mat_t, decltype(close_file)> file_guard(file, close_file);
  const auto free_variable = [](matvar_t* variable) { Mat_VarFree(variable); };

  // The header first, the data only once its declared size is possible for this file: a corrupt header can
  // declare terabytes, and matio would try to allocate them. zlib cannot expand more than 1032:1.
  const std::uintmax_t file_bytes = fs::file_size(path);
  TimeSeries series;
  series.source = path;
  while (true) {
    const std::unique_ptr<matvar_t, decltype(free_variable)> variable(Mat_VarReadNextInfo(file), free_variable);
    if (!variable) break;
    const std::string name = variable->name != nullptr ? variable->name : "";
    const std::string label = path + ": variable " + inQuotes(name);
    if (variable->class_type != MAT_C_DOUBLE) {
      throw InputError(label + " is " + matClassName(variable->class_type) + "; expected a real double vector");
    }
    if (variable->isComplex != 0) throw InputError(label + " is complex; expected a real double vector");
    if (variable->rank != 2 || (variable->dims[0] != 1 && variable->dims[1] != 1)) {
      std::string shape;
      for (int d = 0; d < variable->rank; ++d) shape += (d > 0 ? " x " : "") + std::to_string(variable->dims[d]);
      throw InputError(label + " is a " + shape + " array; expected a vector (1 x N or N x 1)");
    }
    const std::size_t length = variable->dims[0] * variable->dims[1];
    const std::uintmax_t expansion = variable->compression == MAT_COMPRESSION_NONE ? 1 : 1032;
    if (variable->dims[0] > static_cast<std::size_t>(std::numeric_limits<int>::max()) ||
        variable->dims[1] > static_cast<std::size_t>(std::numeric_limits<int>::max()) ||
        length / expansion > file_bytes) {  // each element takes at least one byte of the file
      throw InputError(label + " declares " + std::to_string(variable->dims[0]) + " x " +
                       std::to_string(variable->dims[1]) + " elements, more than a file of " +
                       std::to_string(file_bytes) + " bytes can hold: the file is corrupt");
    }
    if (!series.columns.empty() && length != series.rows()) {
      throw InputError(label + " has " + std::to_string(length) + " elements, but " + inQuotes(series.names[0]) +
                       " has " + std::to_string(series.rows()));
    }
    std::vector<double> values(length);
    if (length > 0) {
      int start[2] = {0, 0}, stride[2] = {1, 1};
      int edge[2] = {static_cast<int>(variable->dims[0]), static_cast<int>(variable->dims[1])};
      if (Mat_VarReadData(file, variable.get(), values.data(), start, stride, edge) != 0) {
        throw InputError(label + " could not be read as doubles" + matioDetail());
      }
    }
    series.add(name, std::move(values));
  }
  if (series.names.empty()) throw InputError(path + ": the MAT file holds no variables" + matioDetail());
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
    installMatioLog();
    mat_t* file = Mat_CreateVer(temporary_path.c_str(), nullptr, MAT_FT_MAT5);
    if (file == nullptr) throw std::runtime_error("cannot write '" + path + "': creating the MAT file failed" + matioDetail());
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
    if (!failure.empty()) throw std::runtime_error("cannot write '" + path + "': " + failure + matioDetail());
    if (!closed) {
      throw std::runtime_error("cannot write '" + path + "': closing the MAT file failed" +
                               (close_errno != 0 ? ": " + std::error_code(close_errno, std::generic_category()).message() : "") +
                               matioDetail());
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
