#include "lpvfe/io/mat_reader.h"

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <limits>

#include "lpvfe/error.h"
#include "mat_precheck.h"
#include "matio_support.h"
#include "quoted_text.h"

namespace lpvfe::io {

namespace fs = std::filesystem;

// The open file and every variable's header, kept open for the slabs.
struct MatReader::Matio {
  detail::MatFile file;
  std::vector<detail::MatVariable> variables;
};

MatReader::MatReader(const std::string& path) : matio_(std::make_unique<Matio>()), path_(path) {
  std::error_code error;
  if (!fs::is_regular_file(path, error)) throw InputError(path + ": cannot open the file for reading");
  // matio parses a corrupt header unchecked (allocating what it declares): the structure is checked first.
  detail::precheckMatFile(path);
  detail::installMatioLog();
  matio_->file.reset(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  if (!matio_->file) throw InputError(path + ": not a MAT file that matio can read" + detail::matioDetail());

  // The headers first, the data only once the declared size is possible for this file: a corrupt header can
  // declare terabytes, and matio would try to allocate them. zlib cannot expand more than 1032:1.
  const std::uintmax_t file_bytes = fs::file_size(path, error);
  bool compressed = false;
  while (true) {
    detail::MatVariable variable(Mat_VarReadNextInfo(matio_->file.get()));
    if (!variable) break;
    const std::string name = variable->name != nullptr ? variable->name : "";
    const std::string label = path + ": variable " + inQuotes(name);
    if (variable->class_type != MAT_C_DOUBLE) {
      throw InputError(label + " is " + detail::matClassName(variable->class_type) + "; expected a real double vector");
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
    if (!names_.empty() && length != rows_) {
      throw InputError(label + " has " + std::to_string(length) + " elements, but " + inQuotes(names_[0]) + " has " +
                       std::to_string(rows_));
    }
    // the messages of TimeSeries::add, as when the file was read into a series column by column
    if (name.empty()) throw InputError(path + ": a column name must not be empty");
    if (std::find(names_.begin(), names_.end(), name) != names_.end()) {
      throw InputError(path + ": column " + inQuotes(name) + " already exists");
    }
    rows_ = length;
    compressed = compressed || (Mat_GetVersion(matio_->file.get()) != MAT_FT_MAT73 &&
                                variable->compression != MAT_COMPRESSION_NONE);
    names_.push_back(name);
    matio_->variables.push_back(std::move(variable));
  }
  if (names_.empty()) throw InputError(path + ": the MAT file holds no variables" + detail::matioDetail());
  // A compressed v5 variable is inflated from its start for every slab: one block holds the whole file.
  if (compressed) block_rows_ = std::max<std::size_t>(rows_, 1);
  block_.assign(names_.size(), {});
  last_.assign(names_.size(), 0.0);
  if (rows_ == 0) return;
  if (!streamed()) {
    fillBlock();
    for (std::size_t c = 0; c < names_.size(); ++c) last_[c] = block_[c].back();
  } else {
    for (std::size_t c = 0; c < names_.size(); ++c) readRange(c, rows_ - 1, 1, &last_[c]);
  }
}

MatReader::~MatReader() = default;

void MatReader::readRange(std::size_t column, std::size_t first, std::size_t count, double* out) const {
  if (count == 0) return;
  matvar_t* variable = matio_->variables.at(column).get();
  // A vector (1 x N or N x 1): its elements in linear (column-major) order are the rows.
  detail::installMatioLog();
  if (Mat_VarReadDataLinear(matio_->file.get(), variable, out, static_cast<int>(first), 1, static_cast<int>(count)) != 0) {
    throw InputError(path_ + ": variable " + inQuotes(names_[column]) + " could not be read as doubles" +
                     detail::matioDetail());
  }
}

void MatReader::fillBlock() {
  block_first_ = next_row_;
  block_size_ = std::min(block_rows_, rows_ - next_row_);
  for (std::size_t c = 0; c < names_.size(); ++c) {
    block_[c].resize(block_size_);
    readRange(c, block_first_, block_size_, block_[c].data());
  }
}

bool MatReader::next(double* values) {
  if (next_row_ >= rows_) return false;
  if (next_row_ >= block_first_ + block_size_ || block_size_ == 0) fillBlock();
  const std::size_t offset = next_row_ - block_first_;
  for (std::size_t c = 0; c < names_.size(); ++c) values[c] = block_[c][offset];
  ++next_row_;
  return true;
}

std::optional<double> MatReader::lastValue(std::size_t column) const {
  if (rows_ == 0 || column >= last_.size()) return std::nullopt;
  return last_[column];
}

}  // namespace lpvfe::io
