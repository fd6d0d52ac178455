// CSV rows read in blocks. See csv_reader.h; the conventions are those of io/time_series.h.
#include "lpvfe/io/csv_reader.h"

#include <sys/stat.h>

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <system_error>

#include "lpvfe/error.h"
#include "quoted_text.h"

namespace lpvfe::io {
namespace {

std::string_view trim(std::string_view text) {
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!text.empty() && is_space(text.front())) text.remove_prefix(1);
  while (!text.empty() && is_space(text.back())) text.remove_suffix(1);
  return text;
}

// The next comma-separated cell of `line` (trimmed); `line` keeps what follows the comma. `more` is false
// after the last cell.
std::string_view nextCell(std::string_view& line, bool& more) {
  const std::size_t comma = line.find(',');
  const std::string_view cell = trim(line.substr(0, comma));
  more = comma != std::string_view::npos;
  line.remove_prefix(more ? comma + 1 : line.size());
  return cell;
}

std::size_t countCells(std::string_view line) { return static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1; }

// A cell as a double: empty is NaN, a leading '+' allowed; what is wrong with it in `error`.
enum class CellError { kNone, kNotANumber, kOutOfRange };
double parseCell(std::string_view cell, CellError& error) {
  error = CellError::kNone;
  double value = std::numeric_limits<double>::quiet_NaN();
  if (cell.empty()) return value;
  std::string_view number = cell;
  if (number.front() == '+') number.remove_prefix(1);  // from_chars refuses a leading '+'
  const auto result = std::from_chars(number.data(), number.data() + number.size(), value);
  const bool whole = !number.empty() && result.ptr == number.data() + number.size();
  const bool two_signs = number.size() != cell.size() && (number.starts_with('-') || number.starts_with('+'));
  if (result.ec == std::errc::result_out_of_range && whole) error = CellError::kOutOfRange;
  else if (result.ec != std::errc() || !whole || two_signs) error = CellError::kNotANumber;
  return value;
}

// The first buffer: a file smaller than a block gets one of its own size (a small log, or the fuzzer's
// thousands of inputs a second, need not clear a MiB each); a pipe, or a file whose size is unknown, a block.
std::size_t firstBufferBytes(const std::string& path) {
  std::error_code error;
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  if (error) return CsvReader::kBlockBytes;
  return static_cast<std::size_t>(std::clamp<std::uintmax_t>(size + 1, 4096, CsvReader::kBlockBytes));
}

}  // namespace

CsvReader::CsvReader(const std::string& path) : path_(path) {
  // fopen opens a directory and reads it as empty: the message would be "the file is empty".
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) throw InputError(path + ": is a directory, not a file");
  file_.reset(std::fopen(path.c_str(), "rb"));
  if (file_ == nullptr) throw InputError(path + ": cannot open the file for reading");
  buffer_.resize(firstBufferBytes(path));
  std::string_view line;
  if (!nextLine(line)) throw InputError(path + ": the file is empty; expected a header row of column names");
  if (line.starts_with("\xEF\xBB\xBF")) line.remove_prefix(3);  // UTF-8 byte-order mark (Excel)
  if (trim(line).empty()) throw InputError(path + ": row 1 must be the header (column names), but it is empty");
  for (bool more = true; more;) {
    std::string_view name = nextCell(line, more);
    if (name.size() >= 2 && name.front() == '"' && name.back() == '"') name = trim(name.substr(1, name.size() - 2));
    if (name.empty()) {
      throw InputError(path + ": row 1 (the header): column " + std::to_string(names_.size() + 1) + " has an empty name");
    }
    if (std::find(names_.begin(), names_.end(), name) != names_.end()) {
      throw InputError(path + ": row 1 (the header): column name " + inQuotes(name) + " appears twice");
    }
    names_.emplace_back(name);
  }
  // A spreadsheet in a locale with decimal commas exports ';'-separated (and tab-separated) files: name the
  // separator instead of reporting a missing column later.
  if (names_.size() == 1) {
    for (const char separator : {';', '\t'}) {
      if (names_.front().find(separator) == std::string::npos) continue;
      throw InputError(path + ": row 1 (the header) is one column " + inQuotes(names_.front()) + " with " +
                       (separator == ';' ? "';'" : "tabs") +
                       " in it: lpvfe reads comma-separated CSV with '.' as the decimal point (save the log as "
                       "comma-separated)");
    }
  }
}

CsvReader::~CsvReader() = default;

// The next line without its '\n'; the buffer grows only for a line longer than a block.
bool CsvReader::nextLine(std::string_view& line) {
  while (true) {
    const char* start = buffer_.data() + begin_;
    const void* newline = std::memchr(start, '\n', end_ - begin_);
    if (newline != nullptr) {
      const auto length = static_cast<std::size_t>(static_cast<const char*>(newline) - start);
      line = std::string_view(start, length);
      begin_ += length + 1;
      ++line_;
      return true;
    }
    if (eof_) {
      if (begin_ == end_) return false;
      line = std::string_view(start, end_ - begin_);  // the last line has no '\n'
      begin_ = end_;
      ++line_;
      return true;
    }
    // Move the partial line to the front and read the next block behind it.
    std::memmove(buffer_.data(), start, end_ - begin_);
    end_ -= begin_;
    begin_ = 0;
    // Grow when less than half a step is free (a line longer than the free space): doubling up to a block,
    // then a block at a time. (A file appended to after it was opened is not followed: stdio keeps its
    // end-of-file flag once a read has reached the end.)
    const std::size_t step = std::min(buffer_.size(), kBlockBytes);
    if (buffer_.size() - end_ < step / 2) buffer_.resize(buffer_.size() + step);
    const std::size_t got = std::fread(buffer_.data() + end_, 1, buffer_.size() - end_, file_.get());
    if (got == 0) {
      if (std::ferror(file_.get()) != 0) throw InputError(path_ + ": cannot read the file");
      eof_ = true;
    }
    end_ += got;
  }
}

bool CsvReader::next(double* values) {
  std::string_view line;
  do {
    if (!nextLine(line)) return false;
  } while (trim(line).empty());  // a trailing blank line is common and harmless
  const std::string_view whole_line = line;
  const auto wrong_count = [&](std::size_t cells) {
    return InputError(path_ + ": row " + std::to_string(line_) + " has " + std::to_string(cells) + " cells, but the header has " +
                      std::to_string(names_.size()) + " columns");
  };
  std::size_t cells = 0;
  for (bool more = true; more;) {
    const std::string_view cell = nextCell(line, more);
    const std::size_t c = cells++;
    if (c >= names_.size()) continue;
    CellError error = CellError::kNone;
    values[c] = parseCell(cell, error);
    if (error == CellError::kNone) continue;
    if (countCells(whole_line) != names_.size()) throw wrong_count(countCells(whole_line));  // the clearer message
    // Built only on failure: this loop runs for every cell of a long log.
    throw InputError(path_ + ": row " + std::to_string(line_) + ", column " + std::to_string(c + 1) + " (" +
                     inQuotes(names_[c]) + "): " + inQuotes(cell) +
                     (error == CellError::kOutOfRange ? " is out of the range of a double" : " is not a number"));
  }
  if (cells != names_.size()) throw wrong_count(cells);
  return true;
}

std::optional<double> CsvReader::lastValue(std::size_t column) const {
  struct stat status {};
  if (::fstat(::fileno(file_.get()), &status) != 0 || !S_ISREG(status.st_mode) || column >= names_.size()) return std::nullopt;
  std::FILE* tail = std::fopen(path_.c_str(), "rb");
  if (tail == nullptr) return std::nullopt;
  // The last non-blank line lies in the file's last bytes (a line is far shorter than a block).
  const auto size = static_cast<long>(status.st_size);
  const long from = std::max(0L, size - static_cast<long>(kBlockBytes));
  std::string text(static_cast<std::size_t>(size - from), '\0');
  const bool read = std::fseek(tail, from, SEEK_SET) == 0 && std::fread(text.data(), 1, text.size(), tail) == text.size();
  std::fclose(tail);
  if (!read) return std::nullopt;
  std::string_view rest(text), line;
  while (true) {  // the last non-blank line
    const std::size_t newline = rest.find_last_of('\n');
    line = newline == std::string_view::npos ? rest : rest.substr(newline + 1);
    if (!trim(line).empty()) {
      if (newline == std::string_view::npos && from == 0) return std::nullopt;  // only the header
      break;
    }
    if (newline == std::string_view::npos) return std::nullopt;
    rest = rest.substr(0, newline);
  }
  std::string_view cell;
  bool more = true;
  for (std::size_t c = 0; c <= column; ++c) {
    if (!more) return std::nullopt;
    cell = nextCell(line, more);
  }
  CellError error = CellError::kNone;
  const double value = parseCell(cell, error);
  if (error != CellError::kNone) return std::nullopt;
  return value;
}

}  // namespace lpvfe::io
