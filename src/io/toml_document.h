#pragma once
// Internal to the io module: a thin, validating view of a parsed TOML file, so that only toml_document.cpp
// includes toml++ (a heavy header) and every config reader reports errors the same way.
//
// Conventions of every message (they end up on the user's terminal, see lpvfe/error.h):
//   "<file>: key '<dotted.path>' must be a positive number, got -2.27"
//   "<file>: missing required key '<dotted.path>'"
//   "<file>: '<dotted.path>' is 'foo'; expected one of a, b, c"
//   "<file>: unknown key '<dotted.path>'; known keys in [table]: a, b, c"
//   "<file>: TOML syntax error at line L, column C: <what toml++ says>"
// <file> is the path exactly as the caller gave it (what the user typed), not an absolute path.
// Numbers: TOML integers and floats are both accepted where a number is expected (`beta2 = 1` is fine), but
// nan and inf are rejected: no physical parameter or time in a config is meant to be non-finite.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace lpvfe::io::detail {

// Range checks applied to a number as it is read, so the message can name the key.
enum class NumberRule {
  kAny,          // any finite number
  kPositive,     // > 0
  kNonNegative,  // >= 0
  kFraction,     // in [0, 1] (duty cycles, alpha)
};

// A table inside a parsed TOML document (the root table included). Copies are cheap and share the document.
class TomlTable {
 public:
  // Reads and parses `path`. InputError if it cannot be read or is not valid TOML (with line and column).
  static TomlTable parseFile(const std::string& path);
  // Parses `text` as if read from a file named `source` (used for messages only).
  static TomlTable parseText(std::string_view text, const std::string& source);

  // A new document: this table (as a root) with `overlay`'s keys laid over it, reported as `source`
  // (relative paths in it then resolve against `source`'s directory). Tables are merged key by key,
  // except that an overlay table with a `kind` key replaces the base table whole (a road of another kind
  // must not inherit the old kind's keys); every other value replaces the base's.
  TomlTable overlaid(const TomlTable& overlay, const std::string& source) const;

  const std::string& file() const { return file_; }
  // Dotted path of this table ("" for the root) and of one of its keys ("road.amplitude").
  const std::string& path() const { return path_; }
  std::string keyPath(std::string_view key) const;

  bool contains(std::string_view key) const;

  // Numbers. The required form throws "missing required key"; the defaulted form returns `fallback`
  // (unchecked: it is the caller's already-valid default) when the key is absent.
  double number(std::string_view key, NumberRule rule = NumberRule::kAny) const;
  double number(std::string_view key, double fallback, NumberRule rule) const;
  std::optional<double> optionalNumber(std::string_view key, NumberRule rule = NumberRule::kAny) const;
  // A limit: a positive number, or the string "none" for no limit (+infinity); `fallback` when absent.
  double limitOrNone(std::string_view key, double fallback) const;

  // A non-negative TOML integer that fits in `unsigned` (seeds). Floats such as 1.0 are rejected.
  unsigned unsignedInteger(std::string_view key, unsigned fallback) const;

  bool boolean(std::string_view key, bool fallback) const;

  std::string string(std::string_view key) const;
  std::optional<std::string> optionalString(std::string_view key) const;
  // A string that must be one of `choices`; returns its index in `choices`.
  std::size_t choice(std::string_view key, const std::vector<std::string_view>& choices) const;

  // Arrays. Elements are checked for type; ranges are the caller's business (use fail()).
  std::optional<std::vector<double>> optionalNumberArray(std::string_view key) const;
  // An array of arrays of numbers, e.g. steps = [[0.0, 0.1], [20.0, 0.25]].
  std::optional<std::vector<std::vector<double>>> optionalNumberRows(std::string_view key) const;
  std::optional<std::vector<std::string>> optionalStringArray(std::string_view key) const;

  // Sub-tables (a [header] table or a dotted key / inline table, TOML does not distinguish).
  std::optional<TomlTable> optionalTable(std::string_view key) const;
  TomlTable table(std::string_view key) const;
  // An array of tables ([[key]] headers); each element's path is "key[i]". Empty when absent.
  std::vector<TomlTable> tableArray(std::string_view key) const;
  // A new document holding only `key` (and its value) of this table, reported as `source`.
  TomlTable only(std::string_view key, const std::string& source) const;

  // Rejects any key not in `known`, naming it and listing `known`: a typo must not silently fall back to
  // a default.
  void rejectUnknownKeys(const std::vector<std::string_view>& known) const;

  // "<file>: key '<path.key>' <what>"
  [[noreturn]] void fail(std::string_view key, const std::string& what) const;
  // "<file>: <message>"
  [[noreturn]] void failFile(const std::string& message) const;

 private:
  struct Document;  // owns the toml::table; defined in toml_document.cpp
  TomlTable(std::shared_ptr<const Document> document, const void* table, std::string file, std::string path);
  // The toml::node for `key`, or nullptr. Typed as void so this header does not need toml++.
  const void* find(std::string_view key) const;

  std::shared_ptr<const Document> document_;
  const void* table_;  // const toml::table* into *document_
  std::string file_;
  std::string path_;
};

// Shortest %g text that reads back as the same double ("-2.27", "0.0005", "1e-300"), for messages.
std::string formatNumber(double value);

}  // namespace lpvfe::io::detail
