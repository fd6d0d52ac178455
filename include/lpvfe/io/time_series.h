#pragma once
// Time series: named columns of doubles, as read from and written to logs and runs (docs/interfaces.md:
// CSV with a header row, SI units, `t` first; MAT files hold the same names as variables).
//
// CSV conventions (read):
//   - the first line is the header: comma-separated column names (surrounding spaces and double quotes are
//     stripped, a UTF-8 byte-order mark is ignored); names must be non-empty and distinct;
//   - every other non-blank line is one row with exactly one cell per column; cells are decimal numbers
//     (parsed locale-independently, a leading '+' allowed); "nan"/"NaN" and empty cells become NaN and
//     "inf"/"-inf" infinities: the caller decides what a NaN means (a dropped sample, a missing sensor);
//   - rows are numbered like the lines of the file, the header being row 1, so a message's row is the line
//     a user sees in an editor; columns are numbered from 1 and named.
// CSV conventions (write): the shortest decimal text that reads back as exactly the same double
// (std::to_chars), so write-then-read is bit-exact (NaN is written "nan"; its sign and payload are not kept);
// '\n' line ends; names containing a comma, a quote or a line break are rejected.
// MAT (matio; v5, v7 and v7.3 files, whatever the installed matio reads): every variable must be a real,
// non-sparse double vector (1 x N or N x 1), all of the same length; the column names are the variable names,
// in file order (read through io::MatReader, which also streams a MAT log in blocks). Written as MAT v5
// (readable by MATLAB, Octave, scipy.io.loadmat), N x 1 columns, by io/mat_writer.h; names must be valid
// MATLAB identifiers.
// Every write is atomic (io/atomic_file.h). Errors in the user's data or paths throw lpvfe::InputError
// naming the file and the column / row.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace lpvfe::io {

struct TimeSeries {
  std::string source;  // where it came from (a file path, or a description), for messages
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;  // columns[i] is the column named names[i]

  std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
  bool has(const std::string& name) const;
  // InputError "<source>: no column 'name' (columns: t, z_def, ...)" if absent.
  const std::vector<double>& column(const std::string& name) const;
  // Appends a column. InputError if `name` is empty or already present, or if `values` does not have
  // rows() entries (any length is fine for the first column).
  void add(const std::string& name, std::vector<double> values);
};

// Dispatches on the extension (case-insensitive): .csv or .mat.
TimeSeries readTimeSeries(const std::string& path);
TimeSeries readTimeSeriesCsv(const std::string& path);
TimeSeries readTimeSeriesMat(const std::string& path);

// Dispatches on the extension like readTimeSeries.
void writeTimeSeries(const TimeSeries& series, const std::string& path);
void writeTimeSeriesCsv(const TimeSeries& series, const std::string& path);
void writeTimeSeriesMat(const TimeSeries& series, const std::string& path);

class RowSink;
// A series produced row by row by `produce` (io/row_sink.h), written atomically: a CSV streamed to its
// temporary file as the rows come, a MAT file through a spill file beside it (io/mat_writer.h): constant
// memory either way. An exception from `produce` leaves nothing.
void writeTimeSeriesStream(const std::string& path, const std::function<void(RowSink&)>& produce);

}  // namespace lpvfe::io
