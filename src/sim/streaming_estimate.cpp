// Estimation over a streamed log in constant memory. See streaming_estimate.h.
#include "lpvfe/sim/streaming_estimate.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "lpvfe/error.h"
#include "lpvfe/estimation/coupled_corner_observers.h"
#include "lpvfe/io/gap_filled_rows.h"
#include "lpvfe/number_text.h"

namespace lpvfe::sim {
namespace {

constexpr std::array<const char*, 5> kOutputPrefixes = {"alpha_hat_", "alarm_", "rho_", "updating_", "verdict_"};

std::ptrdiff_t indexOf(const std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : it - names.begin();
}

// One corner's columns and the checks and prefixes kept for it.
struct CornerState {
  CornerState(const io::RowSource& source, const std::string& corner_suffix, const StreamingEstimateSetup& setup)
      : suffix(corner_suffix),
        checker(source.source(), source.names(), setup.gains->sample_time, corner_suffix, setup.limits),
        z_def(static_cast<std::size_t>(indexOf(source.names(), "z_def" + corner_suffix))),
        zs_ddot(static_cast<std::size_t>(indexOf(source.names(), "zs_ddot" + corner_suffix))),
        d_c(static_cast<std::size_t>(indexOf(source.names(), "d_c" + corner_suffix))),
        rate(indexOf(source.names(), "z_def_dot" + corner_suffix)),
        alpha(indexOf(source.names(), "alpha" + corner_suffix)) {
    units.source = source.source();
    for (const std::string& name : {std::string("t"), "z_def" + suffix, "zs_ddot" + suffix, "d_c" + suffix}) units.add(name, {});
    if (rate >= 0) units.add("z_def_dot" + suffix, {});
  }
  estimation::SensorSample sample(const double* row) const {
    estimation::SensorSample s;
    s.z_def = row[z_def];
    s.zs_ddot = row[zs_ddot];
    s.d_c = row[d_c];
    if (rate >= 0) s.z_def_dot = row[rate];
    return s;
  }
  // The first kUnitCheckSpan seconds, then checkUnits once (InputError for a wrong unit).
  void keepPrefixes(const double* row, double t, double t_first, const io::GainsFile& gains) {
    if (!units_checked && t - t_first > kUnitCheckSpan) checkUnitsNow(gains);
    if (!units_checked) {
      units.columns[0].push_back(t);
      units.columns[1].push_back(row[z_def]);
      units.columns[2].push_back(row[zs_ddot]);
      units.columns[3].push_back(row[d_c]);
      if (rate >= 0) units.columns[4].push_back(row[rate]);
    }
    if (noise_z_def.size() < kNoiseWindowSamples) {
      noise_z_def.push_back(row[z_def]);
      noise_zs_ddot.push_back(row[zs_ddot]);
    }
  }
  void checkUnitsNow(const io::GainsFile& gains) {
    units_decided = checkUnits(units, gains, suffix).decided;
    if (units_decided) sensor_lag = estimateSensorLag(units, gains, suffix);
    units_checked = true;
    units = io::TimeSeries{};  // its memory back
  }

  std::string suffix;
  LogChecker checker;
  std::size_t z_def, zs_ddot, d_c;
  std::ptrdiff_t rate, alpha;
  io::TimeSeries units;
  bool units_checked = false, units_decided = false;
  SensorLag sensor_lag;
  std::vector<double> noise_z_def, noise_zs_ddot;
  FaultTimingAccumulator timing;
};

// One estimator's alarm and verdict, its output columns' place in the output row and its running figures.
struct EstimatorState {
  EstimatorState(std::string estimator_name, std::size_t corner_index, estimation::FaultEstimator* run,
                 const StreamingEstimateSetup& setup)
      : name(std::move(estimator_name)),
        corner(corner_index),
        estimator(run),
        verdict(setup.verdict, setup.gains->sample_time),
        verdicts(setup.gains->rho_max) {}
  void record(const estimation::EstimatorOutput& out, double* columns) {
    const estimation::VerdictState state = verdict.step(out.alpha_hat, out.alpha_updating);
    columns[0] = out.alpha_hat;
    columns[1] = state.alarm.active ? 1.0 : 0.0;
    columns[2] = out.rho;
    columns[3] = out.alpha_updating ? 1.0 : 0.0;
    columns[4] = static_cast<double>(static_cast<int>(state.verdict));
    verdicts.add(columns[4], out.alpha_updating, out.rho);
    alpha_hat_end = out.alpha_hat;
  }
  std::string name;
  std::size_t corner;
  estimation::FaultEstimator* estimator;  // null for a coupled corner
  estimation::FaultVerdict verdict;
  VerdictAccumulator verdicts;
  std::optional<MetricsAccumulator> metrics;
  double alpha_hat_end = 1.0;
  std::size_t column = 0;  // its first output column
};

}  // namespace

StreamedEstimate estimateStream(io::RowSource& log, StreamingEstimateSetup& setup, io::RowSink* out) {
  // --fill-gaps: dropped samples put back first, so that the shift and the checks see a regular grid.
  std::optional<io::GapFilledRows> filled;
  if (setup.fill_gaps > 0) {
    if (const std::ptrdiff_t t_column = indexOf(log.names(), "t"); t_column >= 0) {
      double t_to_seconds = 1.0;
      for (const auto& [column, factor] : setup.scales) {
        if (column == "t") t_to_seconds *= factor;
      }
      filled.emplace(log, static_cast<std::size_t>(t_column), setup.gains->sample_time, setup.fill_gaps, t_to_seconds);
    }
  }
  io::RowSource& unshifted = filled ? static_cast<io::RowSource&>(*filled) : log;
  // --shift: the columns realigned before anything reads them (the checks, the sensor-lag check included,
  // see the aligned log)
  std::optional<io::ShiftedRows> shifted;
  if (!setup.shifts.empty()) shifted.emplace(unshifted, setup.shifts);
  io::RowSource& source = shifted ? static_cast<io::RowSource&>(*shifted) : unshifted;
  const io::GainsFile& gains = *setup.gains;
  const std::vector<std::string>& names = source.names();
  std::vector<CornerState> corners;
  for (const std::string& suffix : setup.suffixes) corners.emplace_back(source, suffix, setup);
  if (filled) {
    for (CornerState& corner : corners) corner.checker.setFileRows([&filled](std::size_t k) { return filled->fileRow(k); });
  }
  // --scale factors by column index.
  std::vector<std::pair<std::size_t, double>> scales;
  for (const auto& [column, factor] : setup.scales) {
    const std::ptrdiff_t index = indexOf(names, column);
    if (index < 0) throw InputError(source.source() + ": --scale " + column + "=" + numberText(factor) + ": no column '" + column + "'");
    scales.emplace_back(static_cast<std::size_t>(index), factor);
  }

  std::vector<EstimatorState> estimators;
  std::unique_ptr<estimation::CoupledCornerObservers> coupled;
  if (setup.coupled_body) {
    coupled = std::make_unique<estimation::CoupledCornerObservers>(gains, *setup.coupled_body);
    for (std::size_t c = 0; c < corners.size(); ++c) estimators.emplace_back("lpv", c, nullptr, setup);
  }
  for (std::size_t c = 0; c < corners.size(); ++c) {
    for (auto& estimator : setup.estimators.at(c)) {
      estimator->reset();
      estimators.emplace_back(estimator->name(), c, estimator.get(), setup);
    }
  }
  // The output's columns: the log's, less an earlier run's outputs of these estimators, then this run's.
  StreamedEstimate result;
  std::vector<std::string> output_names;
  std::vector<std::size_t> kept;
  for (std::size_t i = 0; i < names.size(); ++i) {
    bool replaced = false;
    for (const EstimatorState& e : estimators) {
      for (const char* prefix : kOutputPrefixes) replaced = replaced || names[i] == prefix + e.name + corners[e.corner].suffix;
    }
    if (replaced) {
      result.replaced.push_back(names[i]);
      continue;
    }
    kept.push_back(i);
    output_names.push_back(names[i]);
  }
  for (EstimatorState& e : estimators) {
    e.column = output_names.size();
    for (const char* prefix : kOutputPrefixes) output_names.push_back(prefix + e.name + corners[e.corner].suffix);
  }
  if (out != nullptr) out->begin(output_names);

  // The metrics window ends at the log's last time stamp, known before the first row.
  const std::size_t t_index = static_cast<std::size_t>(indexOf(names, "t"));  // LogChecker: present
  std::optional<double> t_last_expected = source.lastValue(t_index);
  for (const auto& [index, factor] : scales) {
    if (index == t_index && t_last_expected) *t_last_expected *= factor;
  }

  std::vector<double> row(names.size()), output(output_names.size());
  std::array<estimation::SensorSample, estimation::CoupledCornerObservers::kCorners> samples{};
  double t_first = 0.0, t = 0.0;
  std::size_t rows = 0;
  while (source.next(row.data())) {
    for (const auto& [index, factor] : scales) row[index] *= factor;
    for (CornerState& corner : corners) corner.checker.row(row.data());
    t = row[t_index];
    if (rows++ == 0) {
      t_first = t;
      const double t_end = t_last_expected.value_or(std::numeric_limits<double>::quiet_NaN());
      for (EstimatorState& e : estimators) {
        if (corners[e.corner].alpha >= 0) e.metrics.emplace(t_first + 0.0625 * (t_end - t_first), t_end);
      }
    }
    for (CornerState& corner : corners) {
      corner.keepPrefixes(row.data(), t, t_first, gains);
      if (corner.alpha >= 0) corner.timing.add(t, row[static_cast<std::size_t>(corner.alpha)]);
    }
    if (coupled) {
      for (std::size_t c = 0; c < corners.size(); ++c) samples[c] = corners[c].sample(row.data());
      const auto outputs = coupled->step(samples);
      for (std::size_t c = 0; c < corners.size(); ++c) estimators[c].record(outputs[c], output.data() + estimators[c].column);
    }
    for (EstimatorState& e : estimators) {
      if (e.estimator != nullptr) e.record(e.estimator->step(corners[e.corner].sample(row.data())), output.data() + e.column);
      if (e.metrics) {
        const CornerState& corner = corners[e.corner];
        e.metrics->add(t, row[static_cast<std::size_t>(corner.alpha)], output[e.column], output[e.column + 1] > 0.5,
                       corner.timing.onsetSoFar());
      }
    }
    if (out != nullptr) {
      for (std::size_t i = 0; i < kept.size(); ++i) output[i] = row[kept[i]];
      out->row(output.data());
    }
  }

  for (CornerState& corner : corners) {
    const LogReport report = corner.checker.finish();
    result.report.rows = report.rows;
    result.report.sample_time = report.sample_time;
    result.report.jitter = report.jitter;  // the corners share the time column
    result.report.filled.insert(result.report.filled.end(), report.filled.begin(), report.filled.end());
  }
  if (filled) {
    const std::size_t first = filled->firstGapFileRow();
    result.filled_gaps = {filled->gaps(), filled->inserted(), filled->largest(), first == 0 ? 0 : first + 1};
  }
  if (!t_last_expected || *t_last_expected != t) {
    throw std::runtime_error(source.source() + ": the last time stamp read (" + numberText(t) +
                             " s) is not the one read from the end of the file first: did the file change while it was read?");
  }
  for (CornerState& corner : corners) {
    if (!corner.units_checked) corner.checkUnitsNow(gains);
    result.corners.push_back({corner.suffix,
                              {whiteNoiseFromFourthDifferences(corner.noise_z_def), whiteNoiseFromFourthDifferences(corner.noise_zs_ddot)},
                              corner.units_decided, corner.sensor_lag});
  }
  for (EstimatorState& e : estimators) {
    StreamedEstimate::Estimator entry;
    entry.name = e.name;
    entry.suffix = corners[e.corner].suffix;
    entry.label = e.name + entry.suffix;
    entry.alpha_hat_end = e.alpha_hat_end;
    entry.verdicts = e.verdicts.finish();
    if (e.metrics) entry.metrics = e.metrics->finish(corners[e.corner].timing.finish().last_change);
    result.estimators.push_back(std::move(entry));
  }
  return result;
}

}  // namespace lpvfe::sim
