#pragma once
// A CSV time series read in blocks of kBlockBytes, one row at a time: the one CSV parser of the project
// (readTimeSeriesCsv reads through it too), so a streamed log and a loaded one follow the same conventions
// (io/time_series.h) and give the same messages. Memory: one block plus the longest line, whatever the
// file's length (a file smaller than a block: a buffer of its size). Cells are parsed with std::from_chars (locale-independent, exact).
#include <cstddef>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "lpvfe/io/row_source.h"

namespace lpvfe::io {

class CsvReader final : public RowSource {
 public:
  static constexpr std::size_t kBlockBytes = std::size_t{1} << 20;

  // Opens `path` and reads the header. InputError: a directory, cannot open, empty, a bad header.
  explicit CsvReader(const std::string& path);
  ~CsvReader() override;
  CsvReader(const CsvReader&) = delete;
  CsvReader& operator=(const CsvReader&) = delete;

  const std::string& source() const override { return path_; }
  // InputError naming the row (the file's line) and the column for a cell that is not a number or a row
  // with another number of cells than the header.
  bool next(double* values) override;
  // Read from the file's end, so only for a regular file (a pipe: nullopt).
  std::optional<double> lastValue(std::size_t column) const override;
  std::size_t bufferCapacity() const { return buffer_.capacity(); }  // bounded: tested

 private:
  bool nextLine(std::string_view& line);
  std::string path_;
  struct CloseFile {
    void operator()(std::FILE* file) const { std::fclose(file); }
  };
  // Owned, so that a header the constructor refuses does not leak the descriptor (a destructor does not run
  // for a constructor that throws; the members' do).
  std::unique_ptr<std::FILE, CloseFile> file_;
  std::vector<char> buffer_;
  std::size_t begin_ = 0, end_ = 0;  // unread bytes: buffer_[begin_, end_)
  bool eof_ = false;
  std::size_t line_ = 0;  // 1-based line number of the last line returned
};

}  // namespace lpvfe::io
