#pragma once
// Small helpers that put numbers and matrix sizes into error messages (internal to the lti module).
// std::to_string(double) prints fixed six decimals, which turns 1e-9 into "0.000000"; these use %g style.
#include <Eigen/Core>
#include <sstream>
#include <string>

namespace lpvfe::lti::detail {

inline std::string number(double value) {
  std::ostringstream text;
  text.precision(9);
  text << value;
  return text.str();
}

template <typename Derived>
std::string sizeOf(const Eigen::EigenBase<Derived>& matrix) {
  return std::to_string(matrix.rows()) + "x" + std::to_string(matrix.cols());
}

}  // namespace lpvfe::lti::detail
