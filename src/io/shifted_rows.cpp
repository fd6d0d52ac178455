#include "lpvfe/io/shifted_rows.h"

#include <algorithm>
#include <cmath>

#include "lpvfe/error.h"
#include "lpvfe/number_text.h"

namespace lpvfe::io {

ShiftedRows::ShiftedRows(RowSource& inner, std::vector<ColumnShift> shifts) : inner_(inner) {
  names_ = inner.names();
  for (const ColumnShift& shift : shifts) {
    const std::string option = "--shift " + shift.column;
    const auto found = std::find(names_.begin(), names_.end(), shift.column);
    if (found == names_.end()) throw InputError(inner.source() + ": " + option + ": no column '" + shift.column + "'");
    if (shift.column == "t") throw InputError(inner.source() + ": " + option + ": the time column is the reference; shift the other columns instead");
    const std::size_t index = static_cast<std::size_t>(found - names_.begin());
    for (const Shifted& earlier : shifted_) {
      if (earlier.index == index) throw InputError(inner.source() + ": " + option + ": the column is shifted twice");
    }
    if (!std::isfinite(shift.samples) || std::abs(shift.samples) > kMaxShiftSamples) {
      throw InputError(inner.source() + ": " + option + ": a shift of " + numberText(shift.samples) + " samples; at most " +
                       numberText(kMaxShiftSamples) + " either way");
    }
    const double whole = std::floor(shift.samples);
    shifted_.push_back({index, static_cast<long long>(whole), shift.samples - whole});
    // row k reads rows floor(k - s) and floor(k - s) + 1 (when the fraction is nonzero)
    lookahead_ = std::max(lookahead_, -static_cast<long long>(whole));
    history_ = std::max(history_, static_cast<long long>(whole) + 1);
  }
  capacity_ = static_cast<std::size_t>(lookahead_ + history_ + 2);
  ring_.assign(capacity_ * names_.size(), 0.0);
}

void ShiftedRows::readUpTo(long long wanted) {
  while (!ended_ && read_ <= wanted) {
    double* slot = &ring_[static_cast<std::size_t>(read_) % capacity_ * names_.size()];
    if (!inner_.next(slot)) {
      ended_ = true;
      break;
    }
    ++read_;
  }
}

double ShiftedRows::logged(std::size_t column, long long row) const {
  const long long held = std::clamp(row, 0LL, read_ - 1);
  return ring_[static_cast<std::size_t>(held) % capacity_ * names_.size() + column];
}

bool ShiftedRows::next(double* values) {
  readUpTo(row_ + lookahead_ + 1);
  if (row_ >= read_) return false;
  const double* current = &ring_[static_cast<std::size_t>(row_) % capacity_ * names_.size()];
  std::copy(current, current + names_.size(), values);
  for (const Shifted& s : shifted_) {
    // position k - s = (k - whole) - fraction: between rows k - whole - 1 and k - whole
    const long long after = row_ - s.whole;
    if (s.fraction == 0.0) {
      values[s.index] = logged(s.index, after);
    } else {
      const double later = logged(s.index, after), earlier = logged(s.index, after - 1);
      values[s.index] = later + s.fraction * (earlier - later);
    }
  }
  ++row_;
  return true;
}

std::optional<double> ShiftedRows::lastValue(std::size_t column) const {
  for (const Shifted& s : shifted_) {
    if (s.index == column) return std::nullopt;
  }
  return inner_.lastValue(column);
}

}  // namespace lpvfe::io
