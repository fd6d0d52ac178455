#pragma once
// A MAT file's time series read one row at a time (`lpvfe estimate` on a MAT log, docs/interfaces.md
// "Streaming"), and the one MAT parser of the project (readTimeSeriesMat reads through it too), so a
// streamed log and a loaded one give the same messages. Conventions: io/time_series.h (every variable a real
// double vector, 1 x N or N x 1, all of one length; the names are the columns, in file order).
//
// Memory: the variables' headers are read and checked when the file is opened; the data come in blocks of
// kBlockRows rows per column (matio's Mat_VarReadData on a slab), so a long log is read in constant memory
// when the format allows a slab to be read where it lies:
//   - MAT v5/v7 uncompressed (`save -v6` in MATLAB, and what lpvfe writes) and MAT v7.3 (HDF5): in blocks;
//   - MAT v7 compressed (MATLAB's default `save`): matio inflates a compressed variable from its start for
//     every slab, so such a file is read whole, each column once (streamed() is false).
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lpvfe/io/row_source.h"

namespace lpvfe::io {

class MatReader final : public RowSource {
 public:
  static constexpr std::size_t kBlockRows = std::size_t{1} << 16;

  // Opens `path` and checks every variable's header. InputError: not a regular file, not a MAT file matio
  // reads, no variables, a variable that is not a real double vector, lengths that differ, a declared size
  // the file cannot hold (a corrupt header: the data are never allocated for it).
  explicit MatReader(const std::string& path);
  ~MatReader() override;
  MatReader(const MatReader&) = delete;
  MatReader& operator=(const MatReader&) = delete;

  const std::string& source() const override { return path_; }
  bool next(double* values) override;
  std::optional<double> lastValue(std::size_t column) const override;

  std::size_t rows() const { return rows_; }
  bool streamed() const { return block_rows_ < rows_; }
  // Values held per column now (bounded by kBlockRows when streamed(): tested).
  std::size_t bufferedRows() const { return block_.empty() ? 0 : block_.front().capacity(); }
  // Rows [first, first + count) of column `column` into `out` (count entries). InputError if matio fails.
  void readRange(std::size_t column, std::size_t first, std::size_t count, double* out) const;

 private:
  void fillBlock();
  struct Matio;
  std::unique_ptr<Matio> matio_;
  std::string path_;
  std::size_t rows_ = 0;
  std::size_t block_rows_ = kBlockRows;
  std::vector<std::vector<double>> block_;  // block_[column]: rows [block_first_, block_first_ + block_size_)
  std::size_t block_first_ = 0, block_size_ = 0, next_row_ = 0;
  std::vector<double> last_;  // the last row, read when the file is opened
};

}  // namespace lpvfe::io
