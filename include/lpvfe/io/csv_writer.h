#pragma once
// CSV rows written one at a time to a stream (the target of io/atomic_file.h's writer): the one CSV
// formatter of the project (writeTimeSeriesCsv writes through it too). Each value is the shortest decimal
// text that reads back as exactly the same double (std::to_chars), NaN as "nan"; '\n' line ends.
#include <cstddef>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "lpvfe/io/row_sink.h"

namespace lpvfe::io {

class CsvWriter final : public RowSink {
 public:
  // `path` is only for messages.
  CsvWriter(std::ostream& out, std::string path) : out_(out), path_(std::move(path)) {}
  // Writes the header. InputError ("cannot write '<path>': column name ...") for a name that is empty or
  // contains a comma, a quote or a line break.
  void begin(const std::vector<std::string>& names) override;
  // `values` has names.size() entries.
  void row(const double* values) override;

 private:
  std::ostream& out_;
  std::string path_;
  std::size_t columns_ = 0;
  std::string line_;
};

}  // namespace lpvfe::io
