#pragma once
// 'text' in single quotes, as the io messages name a column, a cell or a variable. Built piece by piece:
// GCC 12 gives a false -Wrestrict on "'" + std::string(text) at -O2.
#include <string>
#include <string_view>

namespace lpvfe::io {

inline std::string inQuotes(std::string_view text) {
  std::string quoted_text = "'";
  quoted_text += text;
  quoted_text += '\'';
  return quoted_text;
}

}  // namespace lpvfe::io
