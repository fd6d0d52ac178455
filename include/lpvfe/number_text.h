#pragma once
// Numbers in messages: `value` with up to `significant_digits` significant digits, shortest form
// (0.3, not 0.300000 as std::to_string writes; 1e-06, not 0.000001).
#include <sstream>
#include <string>

namespace lpvfe {

inline std::string numberText(double value, int significant_digits = 12) {
  std::ostringstream text;
  text.precision(significant_digits);
  text << value;
  return text.str();
}

}  // namespace lpvfe
