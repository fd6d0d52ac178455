#pragma once
// MAT v5 output in constant memory: `lpvfe estimate -o x.mat` on a log of any length, and every other MAT
// file lpvfe writes (io/time_series.h writeTimeSeriesMat).
//
// Why not matio: MAT v5 stores each variable whole, its length in its header, and matio 1.5 writes a
// variable from one buffer holding all of it (its slab writer, Mat_VarWriteData, answers "operation not
// supported" for v5), so a streamed output had to be collected in memory: 8 bytes per row and column, 10 GB
// for a day's log at 1 kHz. The format itself allows more: a variable can be written once its length is known. So the rows go
// to an unnamed spill file beside the output (a block of kBlockRows rows per column at a time, the only
// memory held), and finish() writes the MAT file from it, column after column, through
// io/atomic_file.h (every write checked, then renamed into place). matio stays the reader: the tests read
// every file written here back through io::MatReader, and the fuzzed reader does not depend on this writer.
//
// Format (MathWorks, "MAT-File Format", level 5): the 128-byte header (text, subsystem offset 0, version
// 0x0100, the endian indicator 'IM' in this machine's byte order), then per column one miMATRIX element:
// array flags (mxDOUBLE_CLASS, real, not sparse), dimensions N x 1 (int32), the name (miINT8, in the small
// element format when it has at most 4 characters), the real part as miDOUBLE, every element 8-byte aligned.
// The same as matio's own v5 output, readable by MATLAB, Octave and scipy.io.loadmat. Limits of v5: a
// variable's size is a uint32, so at most kMaxRows rows (InputError naming the output beyond: write a .csv).
//
// The spill file is created in the output's directory and unlinked at once: it takes disk space there (as
// much as the output) but never a name, so a crash, a kill or SIGKILL leaves nothing behind.
#include <cstddef>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "lpvfe/io/row_sink.h"

namespace lpvfe::io {

class MatFileWriter final : public RowSink {
 public:
  static constexpr std::size_t kBlockRows = std::size_t{1} << 16;
  // (2^32 - 1 - the element's 56 bytes of tags, flags, dimensions and a 63-character name) / 8
  static constexpr std::size_t kMaxRows = 536870895;

  explicit MatFileWriter(std::string path);  // the MAT file finish() writes; nothing is created before begin()
  ~MatFileWriter() override;
  MatFileWriter(const MatFileWriter&) = delete;
  MatFileWriter& operator=(const MatFileWriter&) = delete;

  // InputError naming the output for a name that is not a MATLAB identifier (a letter, then letters, digits
  // or '_', at most 63) or a repeated one; std::runtime_error if the spill file cannot be created.
  void begin(const std::vector<std::string>& names) override;
  // InputError past kMaxRows; std::runtime_error (with the OS's reason) if the spill file cannot be written.
  void row(const double* values) override;
  // Writes the MAT file atomically (the rows given so far; begin() must have been called).
  void finish();

  std::size_t rows() const { return rows_; }
  // Values held in memory (bounded by kBlockRows per column whatever the number of rows: tested).
  std::size_t bufferedValues() const { return block_.capacity(); }

 private:
  void spillBlock();
  std::string path_;
  std::vector<std::string> names_;
  std::vector<double> block_;  // column-major: block_[c * kBlockRows + r]
  std::size_t block_rows_ = 0, rows_ = 0, blocks_spilled_ = 0;
  int spill_ = -1;  // file descriptor of the unlinked spill file
};

// The MAT v5 bytes of N x 1 real double columns `names` with `rows` rows to `out`; column_data(c, out) must
// write column c's rows x 8 bytes (native doubles). InputError naming `path` for a bad name or too many rows.
void writeMatColumns(std::ostream& out, const std::string& path, const std::vector<std::string>& names, std::size_t rows,
                     const std::function<void(std::size_t column, std::ostream& out)>& column_data);

// InputError naming `path` unless every name is a MATLAB identifier, once.
void checkMatVariableNames(const std::vector<std::string>& names, const std::string& path);

}  // namespace lpvfe::io
