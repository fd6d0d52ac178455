#pragma once
// A log's dropped samples put back, row by row (`lpvfe estimate --fill-gaps N`): a logger on a busy bus
// loses frames, and an estimator that runs at a fixed rate cannot step over the hole, so without this a
// single missing sample refuses the whole log (sim/log_checks.h).
//
// Convention: an interval between two rows of round(interval / dt) = m + 1 >= 2 sample times, with
// m <= max_missing, is m missing samples. They are inserted at t_before + j dt (j = 1..m), every other column
// held at the row before the gap (a zero-order hold, as a dropped sensor sample is held, docs/estimation.md).
// A longer gap is passed through unchanged, for the log checks to refuse with its row. The time column is
// read in the file's unit: `t_to_seconds` is the factor that turns it into seconds (--scale t=...).
// Memory: two rows, and one entry per gap filled (the map from checked rows back to the file's rows).
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "lpvfe/io/row_source.h"

namespace lpvfe::io {

class GapFilledRows final : public RowSource {
 public:
  static constexpr std::size_t kMaxMissing = 1000;

  // InputError (naming --fill-gaps) for max_missing outside [1, kMaxMissing] or a sample time that is not
  // positive. `inner` must outlive this.
  GapFilledRows(RowSource& inner, std::size_t t_column, double sample_time, std::size_t max_missing, double t_to_seconds = 1.0);

  const std::string& source() const override { return inner_.source(); }
  bool next(double* values) override;
  // The last row is always one of the file's: the inner source's answer.
  std::optional<double> lastValue(std::size_t column) const override { return inner_.lastValue(column); }

  // The 1-based data row of the file (the CSV line less the header's) that row k (0-based) of this source
  // is, or, for an inserted row, copies.
  std::size_t fileRow(std::size_t k) const;

  std::size_t gaps() const { return gaps_.size(); }
  std::size_t inserted() const { return inserted_; }
  std::size_t largest() const { return largest_; }  // samples missing in the longest gap filled
  std::size_t firstGapFileRow() const;              // the file row after the first gap filled, 0 if none

 private:
  struct Gap {
    std::size_t first;  // this source's row index of the first inserted row
    std::size_t count;  // rows inserted
  };
  RowSource& inner_;
  std::size_t t_;
  double dt_in_file_units_;
  std::size_t max_missing_;
  std::vector<double> held_;     // the last row returned from the file
  std::vector<double> pending_;  // the file's row after a gap, returned once the gap is filled
  bool have_held_ = false, have_pending_ = false;
  std::size_t to_insert_ = 0, inserted_in_gap_ = 0;
  std::size_t rows_ = 0;  // rows returned
  std::size_t inserted_ = 0, largest_ = 0;
  std::vector<Gap> gaps_;
};

}  // namespace lpvfe::io
