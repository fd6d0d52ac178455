// The only translation unit of lpvfe that includes toml++: see toml_document.h for the message conventions.
#include "io/toml_document.h"

#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <toml++/toml.h>

#include "lpvfe/error.h"

namespace lpvfe::io::detail {

struct TomlTable::Document {
  toml::table root;
};

namespace {

const toml::table& asTable(const void* table) { return *static_cast<const toml::table*>(table); }
const toml::node* asNode(const void* node) { return static_cast<const toml::node*>(node); }

// "a string", "an array": the noun phrase used after "got".
std::string typeName(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a floating-point number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    case toml::node_type::none: break;
  }
  return "nothing";
}

std::string ruleText(NumberRule rule) {
  switch (rule) {
    case NumberRule::kAny: return "a finite number";
    case NumberRule::kPositive: return "a positive number";
    case NumberRule::kNonNegative: return "a non-negative number";
    case NumberRule::kFraction: return "a number in [0, 1]";
  }
  return "a number";
}

bool satisfies(double value, NumberRule rule) {
  if (!std::isfinite(value)) return false;
  switch (rule) {
    case NumberRule::kAny: return true;
    case NumberRule::kPositive: return value > 0.0;
    case NumberRule::kNonNegative: return value >= 0.0;
    case NumberRule::kFraction: return value >= 0.0 && value <= 1.0;
  }
  return false;
}

// The node as a double if it is a TOML integer or float.
std::optional<double> numericValue(const toml::node& node) {
  if (const auto* integer = node.as_integer()) return static_cast<double>(integer->get());
  if (const auto* floating = node.as_floating_point()) return floating->get();
  return std::nullopt;
}

std::string joined(const std::vector<std::string_view>& words) {
  std::string text;
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (i > 0) text += ", ";
    text += words[i];
  }
  return text;
}

}  // namespace

std::string formatNumber(double value) {
  // Shortest round trip in %g style: "0.0005" and "30" rather than the plain overload's "5e-04" / "3e+01"
  // (which are shorter but read oddly in a message).
  std::array<char, 64> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value, std::chars_format::general);
  return std::string(buffer.data(), result.ptr);
}

TomlTable::TomlTable(std::shared_ptr<const Document> document, const void* table, std::string file,
                     std::string path)
    : document_(std::move(document)), table_(table), file_(std::move(file)), path_(std::move(path)) {}

TomlTable TomlTable::parseFile(const std::string& path) {
  // An ifstream opens a directory and reads it as empty: the message would be a missing key.
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) throw InputError(path + ": is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the file for reading");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path + ": cannot read the file");
  return parseText(text.str(), path);
}

TomlTable TomlTable::parseText(std::string_view text, const std::string& source) {
  auto document = std::make_shared<Document>();
  try {
    document->root = toml::parse(text, std::string_view(source));
  } catch (const toml::parse_error& error) {
    const auto& where = error.source().begin;
    throw InputError(source + ": TOML syntax error at line " + std::to_string(where.line) + ", column " +
                     std::to_string(where.column) + ": " + std::string(error.description()));
  }
  const void* root = &document->root;
  return TomlTable(std::move(document), root, source, "");
}

namespace {

void overlayInto(toml::table& base, const toml::table& overlay) {
  for (const auto& [key, node] : overlay) {
    const toml::table* overlay_table = node.as_table();
    toml::table* base_table = base.get_as<toml::table>(key);
    if (overlay_table != nullptr && base_table != nullptr && !overlay_table->contains("kind")) {
      overlayInto(*base_table, *overlay_table);
    } else {
      base.insert_or_assign(key, node);
    }
  }
}

}  // namespace

std::vector<TomlTable> TomlTable::tableArray(std::string_view key) const {
  std::vector<TomlTable> tables;
  const toml::node* node = asNode(find(key));
  if (node == nullptr) return tables;
  const toml::array* array = node->as_array();
  if (array == nullptr) fail(key, "must be an array of tables ([[" + keyPath(key) + "]]), got " + typeName(*node));
  for (std::size_t i = 0; i < array->size(); ++i) {
    const toml::table* element = (*array)[i].as_table();
    if (element == nullptr) fail(key, "must hold tables only; element " + std::to_string(i) + " is " + typeName((*array)[i]));
    tables.push_back(TomlTable(document_, element, file_, keyPath(key) + "[" + std::to_string(i) + "]"));
  }
  return tables;
}

TomlTable TomlTable::only(std::string_view key, const std::string& source) const {
  auto document = std::make_shared<Document>();
  if (const toml::node* node = asNode(find(key))) document->root.insert_or_assign(key, *node);
  const void* root = &document->root;
  return TomlTable(std::move(document), root, source, "");
}

TomlTable TomlTable::overlaid(const TomlTable& overlay, const std::string& source) const {
  auto document = std::make_shared<Document>();
  document->root = asTable(table_);
  overlayInto(document->root, asTable(overlay.table_));
  const void* root = &document->root;
  return TomlTable(std::move(document), root, source, "");
}

std::string TomlTable::keyPath(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

const void* TomlTable::find(std::string_view key) const { return asTable(table_).get(key); }

bool TomlTable::contains(std::string_view key) const { return find(key) != nullptr; }

void TomlTable::fail(std::string_view key, const std::string& what) const {
  throw InputError(file_ + ": key '" + keyPath(key) + "' " + what);
}

void TomlTable::failFile(const std::string& message) const { throw InputError(file_ + ": " + message); }

std::optional<double> TomlTable::optionalNumber(std::string_view key, NumberRule rule) const {
  const toml::node* node = asNode(find(key));
  if (node == nullptr) return std::nullopt;
  const std::optional<double> value = numericValue(*node);
  if (!value) fail(key, "must be " + ruleText(rule) + ", got " + typeName(*node));
  if (!satisfies(*value, rule)) fail(key, "must be " + ruleText(rule) + ", got " + formatNumber(*value));
  return value;
}

double TomlTable::limitOrNone(std::string_view key, double fallback) const {
  const toml::node* node = asNode(find(key));
  if (node == nullptr) return fallback;
  if (const auto* text = node->as_string()) {
    if (text->get() == "none") return std::numeric_limits<double>::infinity();
    fail(key, "must be a positive number or \"none\" (no limit), got \"" + text->get() + "\"");
  }
  const std::optional<double> value = numericValue(*node);
  if (!value || !satisfies(*value, NumberRule::kPositive)) {
    fail(key, "must be a positive number or \"none\" (no limit), got " + (value ? formatNumber(*value) : typeName(*node)));
  }
  return *value;
}

double TomlTable::number(std::string_view key, NumberRule rule) const {
  const std::optional<double> value = optionalNumber(key, rule);
  if (!value) failFile("missing required key '" + keyPath(key) + "'");
  return *value;
}

double TomlTable::number(std::string_view key, double fallback, NumberRule rule) const {
  return optionalNumber(key, rule).value_or(fallback);
}

unsigned TomlTable::unsignedInteger(std::string_view key, unsigned fallback) const {
  const toml::node* node = asNode(find(key));
  if (node == nullptr) return fallback;
  const auto* integer = node->as_integer();
  constexpr auto kMax = static_cast<std::int64_t>(std::numeric_limits<unsigned>::max());
  if (integer == nullptr) {
    const std::optional<double> value = numericValue(*node);
    fail(key, "must be a non-negative integer, got " + (value ? formatNumber(*value) : typeName(*node)));
  }
  const std::int64_t value = integer->get();
  if (value < 0 || value > kMax) {
    fail(key, "must be an integer in [0, " + std::to_string(kMax) + "], got " + std::to_string(value));
  }
  return static_cast<unsigned>(value);
}

bool TomlTable::boolean(std::string_view key, bool fallback) const {
  const toml::node* node = asNode(find(key));
  if (node == nullptr) return fallback;
  const auto* value = node->as_boolean();
  if (value == nullptr) fail(key, "must be true or false, got " + typeName(*node));
  return value->get();
}

std::optional<std::string> TomlTable::optionalString(std::string_view key) const {
  const toml::node* node = asNode(find(key));
  if (node == nullptr) return std::nullopt;
  const auto* value = node->as_string();
  if (value == nullptr) fail(key, "must be a string, got " + typeName(*node));
  return value->get();
}

std::string TomlTable::string(std::string_view key) const {
  std::optional<std::string> value = optionalString(key);
  if (!value) failFile("missing required key '" + keyPath(key) + "'");
  return *value;
}

std::size_t TomlTable::choice(std::string_view key, const std::vector<std::string_view>& choices) const {
  const std::string value = string(key);
  for (std::size_t i = 0; i < choices.size(); ++i) {
    if (choices[i] == value) return i;
  }
  const std::string where = keyPath(key);  // not "'" + keyPath(key): GCC 12 warns falsely (-Wrestrict)
  failFile("'" + where + "' is '" + value + "'; expected one of " + joined(choices));
}

std::optional<std::vector<double>> TomlTable::optionalNumberArray(std::string_view key) const {
  const toml::node* node = asNode(find(key));
  if (node == nullptr) return std::nullopt;
  const auto* array = node->as_array();
  if (array == nullptr) fail(key, "must be an array of numbers, got " + typeName(*node));
  std::vector<double> values;
  values.reserve(array->size());
  for (std::size_t i = 0; i < array->size(); ++i) {
    const std::optional<double> value = numericValue(*array->get(i));
    if (!value || !std::isfinite(*value)) {
      fail(key, "must be an array of finite numbers, but element " + std::to_string(i + 1) + " is " +
                    (value ? formatNumber(*value) : typeName(*array->get(i))));
    }
    values.push_back(*value);
  }
  return values;
}

std::optional<std::vector<std::vector<double>>> TomlTable::optionalNumberRows(std::string_view key) const {
  const toml::node* node = asNode(find(key));
  if (node == nullptr) return std::nullopt;
  const auto* array = node->as_array();
  if (array == nullptr) fail(key, "must be an array of arrays of numbers, got " + typeName(*node));
  std::vector<std::vector<double>> rows;
  rows.reserve(array->size());
  for (std::size_t i = 0; i < array->size(); ++i) {
    const auto* row = array->get(i)->as_array();
    if (row == nullptr) {
      fail(key, "must be an array of arrays of numbers, but element " + std::to_string(i + 1) + " is " +
                    typeName(*array->get(i)));
    }
    std::vector<double>& values = rows.emplace_back();
    for (std::size_t j = 0; j < row->size(); ++j) {
      const std::optional<double> value = numericValue(*row->get(j));
      if (!value || !std::isfinite(*value)) {
        fail(key, "must hold finite numbers, but element " + std::to_string(j + 1) + " of entry " +
                      std::to_string(i + 1) + " is " + (value ? formatNumber(*value) : typeName(*row->get(j))));
      }
      values.push_back(*value);
    }
  }
  return rows;
}

std::optional<std::vector<std::string>> TomlTable::optionalStringArray(std::string_view key) const {
  const toml::node* node = asNode(find(key));
  if (node == nullptr) return std::nullopt;
  const auto* array = node->as_array();
  if (array == nullptr) fail(key, "must be an array of strings, got " + typeName(*node));
  std::vector<std::string> values;
  for (std::size_t i = 0; i < array->size(); ++i) {
    const auto* value = array->get(i)->as_string();
    if (value == nullptr) {
      fail(key, "must be an array of strings, but element " + std::to_string(i + 1) + " is " +
                    typeName(*array->get(i)));
    }
    values.push_back(value->get());
  }
  return values;
}

std::optional<TomlTable> TomlTable::optionalTable(std::string_view key) const {
  const toml::node* node = asNode(find(key));
  if (node == nullptr) return std::nullopt;
  const auto* table = node->as_table();
  if (table == nullptr) fail(key, "must be a table, got " + typeName(*node));
  return TomlTable(document_, table, file_, keyPath(key));
}

TomlTable TomlTable::table(std::string_view key) const {
  std::optional<TomlTable> table = optionalTable(key);
  if (!table) failFile("missing required table [" + keyPath(key) + "]");
  return *table;
}

void TomlTable::rejectUnknownKeys(const std::vector<std::string_view>& known) const {
  for (const auto& entry : asTable(table_)) {
    const std::string_view name = entry.first.str();
    bool is_known = false;
    for (const std::string_view candidate : known) is_known = is_known || candidate == name;
    if (!is_known) {
      const std::string where = path_.empty() ? "at the top level" : "in [" + path_ + "]";
      failFile("unknown key '" + keyPath(name) + "'; known keys " + where + ": " + joined(known));
    }
  }
}

}  // namespace lpvfe::io::detail
