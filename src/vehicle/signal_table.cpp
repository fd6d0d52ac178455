#include "vehicle/signal_table.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string_view>

#include "lpvfe/error.h"

namespace lpvfe::vehicle::detail {
namespace {

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

std::vector<std::string_view> splitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    fields.push_back(trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

std::string unquote(std::string_view s) {
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = s.substr(1, s.size() - 2);
  return std::string(trim(s));
}

std::string where(const std::string& what, const std::string& path, std::size_t line) {
  return what + " '" + path + "', line " + std::to_string(line) + ": ";
}

// Parses one field as a finite double. std::from_chars accepts "nan" and "inf", which are rejected here: a
// non-finite sample would silently poison every interpolated value around it.
double parseFinite(std::string_view field, const std::string& column, const std::string& context) {
  double value = 0.0;
  const char* begin = field.data();
  const char* end = field.data() + field.size();
  if (!field.empty() && *begin == '+') ++begin;  // from_chars rejects a leading '+', which CSV writers emit
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (field.empty() || ec != std::errc() || ptr != end) {
    throw InputError(context + "column '" + column + "' holds '" + std::string(field) + "', which is not a number.");
  }
  if (!std::isfinite(value)) {
    throw InputError(context + "column '" + column + "' holds '" + std::string(field) +
                     "', which is not a finite number.");
  }
  return value;
}

}  // namespace

SignalTable readSignalTable(const std::string& path, const std::string& value_column, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw InputError("Cannot open " + what + " '" + path + "'.");

  SignalTable table;
  table.source = path;
  table.column = value_column;
  std::string raw;
  std::size_t line_number = 0;
  std::size_t header_fields = 0;
  std::size_t t_index = 0;
  std::size_t v_index = 0;
  bool have_header = false;
  while (std::getline(in, raw)) {
    ++line_number;
    const std::string_view line = trim(raw);
    if (line.empty() || line.front() == '#') continue;
    const auto fields = splitFields(line);
    const std::string context = where(what, path, line_number);
    if (!have_header) {
      std::vector<std::string> names;
      for (const auto f : fields) names.push_back(unquote(f));
      const auto find = [&](const std::string& name) { return std::find(names.begin(), names.end(), name); };
      std::string listed;
      for (const auto& n : names) listed += (listed.empty() ? "" : ", ") + n;
      for (const std::string& wanted : {std::string("t"), value_column}) {
        if (find(wanted) == names.end()) {
          throw InputError(context + "the header row has no column '" + wanted + "' (it has: " + listed +
                           "); the file needs a header row with columns t and " + value_column + ".");
        }
      }
      t_index = static_cast<std::size_t>(find("t") - names.begin());
      v_index = static_cast<std::size_t>(find(value_column) - names.begin());
      header_fields = names.size();
      have_header = true;
      continue;
    }
    if (fields.size() != header_fields) {
      throw InputError(context + "the row has " + std::to_string(fields.size()) + " fields but the header has " +
                       std::to_string(header_fields) + ".");
    }
    const double time = parseFinite(fields[t_index], "t", context);
    const double value = parseFinite(fields[v_index], value_column, context);
    if (!table.t.empty() && !(time > table.t.back())) {
      std::ostringstream msg;
      msg.precision(17);
      msg << context << "t = " << time << " does not increase (the previous row has t = " << table.t.back()
          << "); t must increase strictly.";
      throw InputError(msg.str());
    }
    table.t.push_back(time);
    table.value.push_back(value);
    table.line.push_back(line_number);
  }
  if (!have_header) throw InputError(what + " '" + path + "' is empty; it needs a header row t," + value_column + ".");
  if (table.t.empty()) throw InputError(what + " '" + path + "' has a header but no data rows.");
  return table;
}

std::size_t SignalTable::segment(double time) const {
  // upper_bound gives the first sample strictly after `time`, so a breakpoint belongs to the segment it starts.
  const auto it = std::upper_bound(t.begin(), t.end(), time);
  return static_cast<std::size_t>(it - t.begin()) - 1;
}

double SignalTable::linear(double time) const {
  if (time <= t.front()) return value.front();
  if (time >= t.back()) return value.back();
  const std::size_t i = segment(time);
  const double w = (time - t[i]) / (t[i + 1] - t[i]);
  return value[i] + w * (value[i + 1] - value[i]);
}

double SignalTable::slope(double time) const {
  if (time < t.front() || time >= t.back()) return 0.0;
  const std::size_t i = segment(time);
  return (value[i + 1] - value[i]) / (t[i + 1] - t[i]);
}

double SignalTable::held(double time) const {
  if (time <= t.front()) return value.front();
  if (time >= t.back()) return value.back();
  return value[segment(time)];
}

}  // namespace lpvfe::vehicle::detail
