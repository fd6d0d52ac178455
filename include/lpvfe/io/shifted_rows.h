#pragma once
// A log's columns moved in time against the others, row by row (`lpvfe estimate --shift COLUMN=SECONDS`):
// the fix for a sensor whose samples arrive late (another ECU, a bus, an anti-alias filter on the
// accelerometer), which the estimate's sensor-lag check measures (sim/log_sanity.h) and which biases alpha_hat
// by about -0.025 per ms of zs_ddot's delay (docs/estimation.md).
//
// Convention: a shift of s samples (s may be fractional, of either sign) gives the column at row k the
// value logged at position k - s: s > 0 delays the column, s < 0 brings it earlier (a zs_ddot that is late
// by 3 ms at 1 kHz is aligned by s = -3). Between samples the value is interpolated linearly; an integer
// shift copies the logged values exactly. Where k - s falls before the first row or after the last, the
// first or last logged value is held (the log keeps its length; a held stretch is at most |s| rows at an
// end). The time column is never shifted. Memory: |s| + 2 rows, whatever the log's length.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "lpvfe/io/row_source.h"

namespace lpvfe::io {

struct ColumnShift {
  std::string column;
  double samples = 0.0;  // > 0 delays the column, < 0 brings it earlier
};

class ShiftedRows final : public RowSource {
 public:
  static constexpr double kMaxShiftSamples = 100000.0;

  // InputError (naming the column and --shift) for an unknown column, the time column 't', a column named
  // twice, or a shift that is not finite or longer than kMaxShiftSamples. `inner` must outlive this.
  ShiftedRows(RowSource& inner, std::vector<ColumnShift> shifts);

  const std::string& source() const override { return inner_.source(); }
  bool next(double* values) override;
  // The inner source's last value for a column that is not shifted; nullopt for a shifted one (its last
  // row holds an earlier logged value, or an interpolated one).
  std::optional<double> lastValue(std::size_t column) const override;

 private:
  struct Shifted {
    std::size_t index;  // column index
    long long whole;    // floor(samples)
    double fraction;    // samples - whole, in [0, 1)
  };
  // Reads inner rows until row `wanted` is held or the inner source ends.
  void readUpTo(long long wanted);
  double logged(std::size_t column, long long row) const;  // the edge value outside [0, read_ - 1]

  RowSource& inner_;
  std::vector<Shifted> shifted_;
  long long lookahead_ = 0, history_ = 0;  // rows needed after and before the output row
  std::size_t capacity_ = 0;                // ring slots
  std::vector<double> ring_;                // row r at slot r % capacity_
  long long read_ = 0;                      // inner rows read
  bool ended_ = false;
  long long row_ = 0;                       // the next output row
};

}  // namespace lpvfe::io
