// CSV rows to a stream. See csv_writer.h.
#include "lpvfe/io/csv_writer.h"

#include <array>
#include <charconv>
#include <cmath>

#include "lpvfe/error.h"
#include "quoted_text.h"

namespace lpvfe::io {

void CsvWriter::begin(const std::vector<std::string>& names) {
  columns_ = names.size();
  for (const auto& name : names) {
    if (name.empty() || name.find_first_of(",\"\r\n") != std::string::npos) {
      throw InputError("cannot write '" + path_ + "': column name " + inQuotes(name) +
                       " is empty or contains a comma, a quote or a line break");
    }
  }
  for (std::size_t c = 0; c < names.size(); ++c) {
    if (c > 0) line_ += ',';
    line_ += names[c];
  }
  line_ += '\n';
  out_ << line_;
}

void CsvWriter::row(const double* values) {
  std::array<char, 32> buffer{};
  line_.clear();
  for (std::size_t c = 0; c < columns_; ++c) {
    if (c > 0) line_ += ',';
    if (std::isnan(values[c])) {
      line_ += "nan";  // canonical: to_chars would write "-nan" for a negative NaN
      continue;
    }
    // Shortest round-trip representation: reading it back gives exactly the value.
    const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), values[c]);
    line_.append(buffer.data(), result.ptr);
  }
  line_ += '\n';
  out_.write(line_.data(), static_cast<std::streamsize>(line_.size()));
}

}  // namespace lpvfe::io
