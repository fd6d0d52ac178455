// Dropped samples put back by holding the row before the gap. See gap_filled_rows.h.
#include "lpvfe/io/gap_filled_rows.h"

#include <algorithm>
#include <cmath>

#include "lpvfe/error.h"
#include "lpvfe/number_text.h"

namespace lpvfe::io {

GapFilledRows::GapFilledRows(RowSource& inner, std::size_t t_column, double sample_time, std::size_t max_missing, double t_to_seconds)
    : inner_(inner), t_(t_column), dt_in_file_units_(sample_time / t_to_seconds), max_missing_(max_missing) {
  names_ = inner.names();
  if (max_missing < 1 || max_missing > kMaxMissing) {
    throw InputError(inner.source() + ": --fill-gaps " + std::to_string(max_missing) + ": the most samples a gap may miss must be 1 to " +
                     std::to_string(kMaxMissing));
  }
  if (!(dt_in_file_units_ > 0.0) || !std::isfinite(dt_in_file_units_)) {
    throw InputError(inner.source() + ": --fill-gaps: the sample time " + numberText(sample_time) + " s (time scale " +
                     numberText(t_to_seconds) + ") must be a positive number");
  }
  if (t_column >= names_.size()) throw InputError(inner.source() + ": --fill-gaps: no time column");
}

bool GapFilledRows::next(double* values) {
  const std::size_t n = names_.size();
  if (to_insert_ > 0) {
    --to_insert_;
    ++inserted_in_gap_;
    std::copy(held_.begin(), held_.end(), values);
    values[t_] = held_[t_] + static_cast<double>(inserted_in_gap_) * dt_in_file_units_;
    ++rows_;
    return true;
  }
  if (have_pending_) {
    have_pending_ = false;
    std::copy(pending_.begin(), pending_.end(), values);
    held_.swap(pending_);
    ++rows_;
    return true;
  }
  if (!inner_.next(values)) return false;
  if (have_held_) {
    // round(interval / dt) - 1 samples are missing; NaN or a backwards step is left to the log checks.
    const double steps = (values[t_] - held_[t_]) / dt_in_file_units_;
    if (std::isfinite(steps) && steps >= 1.5 && std::round(steps) - 1.0 <= static_cast<double>(max_missing_)) {
      const auto missing = static_cast<std::size_t>(std::round(steps) - 1.0);
      pending_.assign(values, values + n);
      have_pending_ = true;
      gaps_.push_back({rows_, missing});
      inserted_ += missing;
      largest_ = std::max(largest_, missing);
      to_insert_ = missing;
      inserted_in_gap_ = 0;
      return next(values);  // the gap's first inserted row
    }
  }
  held_.assign(values, values + n);
  have_held_ = true;
  ++rows_;
  return true;
}

std::size_t GapFilledRows::fileRow(std::size_t k) const {
  // The last gap that starts at or before row k, and the rows inserted before it.
  const auto after = std::upper_bound(gaps_.begin(), gaps_.end(), k, [](std::size_t row, const Gap& g) { return row < g.first; });
  if (after == gaps_.begin()) return k + 1;
  std::size_t inserted_before = 0;
  for (auto g = gaps_.begin(); g != after - 1; ++g) inserted_before += g->count;
  const Gap& gap = *(after - 1);
  if (k < gap.first + gap.count) return gap.first - inserted_before;  // an inserted row: the row before the gap
  return k - inserted_before - gap.count + 1;
}

std::size_t GapFilledRows::firstGapFileRow() const {
  return gaps_.empty() ? 0 : fileRow(gaps_.front().first + gaps_.front().count);
}

}  // namespace lpvfe::io
