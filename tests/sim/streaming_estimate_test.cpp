// Streamed estimation (sim/streaming_estimate.h) against the whole-log functions it replaces in
// `lpvfe estimate`: on the same log (a fault step, NaN and out-of-limit samples to hold) every output value,
// metric, verdict share and noise figure is the same number, and the late refusals still come.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "lpvfe/error.h"
#include "lpvfe/estimation/estimator_factory.h"
#include "lpvfe/io/csv_reader.h"
#include "lpvfe/io/mat_reader.h"
#include "lpvfe/io/row_sink.h"
#include "lpvfe/io/time_series.h"
#include "lpvfe/io/scenario_file.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/lpv/gains_export.h"
#include "lpvfe/sim/estimation_run.h"
#include "lpvfe/sim/plant_simulation.h"
#include "sim_test_support.h"
#include "lpvfe/sim/streaming_estimate.h"
#include "io/io_test_support.h"

namespace lpvfe::sim {
namespace {

using testing::sobenGains;

io::TimeSeries faultyLog() {
  io::setDataDirectory(LPVFE_SOURCE_DIR);
  Scenario s = io::loadScenario(std::string(LPVFE_SOURCE_DIR) + "/scenarios/paper-appendix-a.toml");
  s.duration = 8.0;
  s.fault.t_start = 4.0;  // within the log: detection delay and settle time are numbers
  s.sensors.z_def_noise = 1e-5;
  s.sensors.zs_ddot_noise = 0.02;
  io::TimeSeries log = simulatePlant(s);
  log.source = "faulty.csv";
  for (std::size_t c = 0; c < log.names.size(); ++c) {
    if (log.names[c] == "z_def") log.columns[c][1200] = std::numeric_limits<double>::quiet_NaN();
    if (log.names[c] == "zs_ddot") log.columns[c][3400] = 1e30;
  }
  return log;
}

StreamingEstimateSetup setupFor(const io::GainsFile& gains, const std::vector<std::string>& names) {
  StreamingEstimateSetup setup;
  setup.gains = &gains;
  setup.suffixes = {""};
  setup.estimators.push_back(estimation::makeEstimators(names, gains));
  setup.limits = plausibilityLimits(gains.vehicle);
  return setup;
}

TEST(StreamingEstimate, GivesTheWholeLogFunctionsNumbersExactly) {
  const io::GainsFile& gains = sobenGains();
  const std::vector<std::string> names = {"lpv", "smo"};
  // Whole log, the way estimate worked before it streamed.
  io::TimeSeries whole = faultyLog();
  const LogReport report = checkLog(whole, gains.sample_time, "", plausibilityLimits(gains.vehicle));
  const SensorNoise noise = estimateSensorNoise(whole);
  auto estimators = estimation::makeEstimators(names, gains);
  const StreamingEstimateSetup reference_setup = setupFor(gains, names);
  runEstimators(whole, estimators, reference_setup.verdict, gains.sample_time);
  // Streamed.
  const io::TimeSeries log = faultyLog();
  io::TimeSeriesRows rows(log);
  StreamingEstimateSetup setup = setupFor(gains, names);
  io::TimeSeriesSink sink;
  const StreamedEstimate streamed = estimateStream(rows, setup, &sink);

  EXPECT_EQ(streamed.report.rows, report.rows);
  EXPECT_EQ(streamed.report.sample_time, report.sample_time);
  ASSERT_EQ(streamed.report.filled.size(), 2u);
  EXPECT_EQ(streamed.report.filled[0].column, "z_def");
  EXPECT_EQ(streamed.report.filled[0].first_row, 1202u);
  EXPECT_EQ(streamed.report.filled[1].outside, 1u);
  ASSERT_EQ(streamed.corners.size(), 1u);
  EXPECT_EQ(streamed.corners[0].noise.z_def, noise.z_def);
  EXPECT_EQ(streamed.corners[0].noise.zs_ddot, noise.zs_ddot);
  ASSERT_EQ(sink.series.names, whole.names);
  for (std::size_t c = 0; c < whole.names.size(); ++c) {
    for (std::size_t k = 0; k < whole.rows(); ++k) {
      const double a = whole.columns[c][k], b = sink.series.columns[c][k];
      ASSERT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << whole.names[c] << " row " << k;
    }
  }
  const auto& t = whole.column("t");
  const FaultTiming timing = faultTiming(t, whole.column("alpha"));
  ASSERT_TRUE(std::isfinite(timing.onset));  // the scenario has a fault: delay and settle time are numbers
  ASSERT_EQ(streamed.estimators.size(), names.size());
  for (const auto& e : streamed.estimators) {
    const EstimatorMetrics m = computeMetrics(whole, e.name, t.front() + 0.0625 * (t.back() - t.front()), t.back(),
                                              timing.onset, timing.last_change);
    ASSERT_TRUE(e.metrics.has_value());
    EXPECT_EQ(e.metrics->rmse, m.rmse) << e.label;
    EXPECT_EQ(e.metrics->bias_end, m.bias_end) << e.label;
    EXPECT_TRUE(e.metrics->settle_time == m.settle_time || (std::isnan(m.settle_time) && std::isnan(e.metrics->settle_time)));
    EXPECT_TRUE(e.metrics->detect_delay == m.detect_delay || (std::isnan(m.detect_delay) && std::isnan(e.metrics->detect_delay)));
    EXPECT_EQ(e.metrics->false_alarms, m.false_alarms) << e.label;
    const VerdictSummary v = summarizeVerdicts(whole, e.name, gains.rho_max);
    EXPECT_EQ(e.verdicts.fraction, v.fraction) << e.label;
    EXPECT_EQ(e.verdicts.excitation, v.excitation) << e.label;
    EXPECT_EQ(e.verdicts.final_verdict, v.final_verdict) << e.label;
    EXPECT_EQ(e.alpha_hat_end, whole.column("alpha_hat_" + e.name).back());
  }
}

// The same log as a CSV file and as a MAT file, each read from disk as `estimate` reads it (in blocks):
// every output value and summary figure is the same.
TEST(StreamingEstimate, AMatLogGivesWhatTheSameLogAsCsvGives) {
  const io::GainsFile& gains = sobenGains();
  const std::vector<std::string> names = {"lpv"};
  io::testing::TemporaryDirectory dir;
  const io::TimeSeries log = faultyLog();
  io::writeTimeSeriesCsv(log, dir.file("log.csv"));
  io::writeTimeSeriesMat(log, dir.file("log.mat"));
  io::CsvReader csv(dir.file("log.csv"));
  io::MatReader mat(dir.file("log.mat"));
  StreamingEstimateSetup csv_setup = setupFor(gains, names), mat_setup = setupFor(gains, names);
  io::TimeSeriesSink csv_out, mat_out;
  const StreamedEstimate from_csv = estimateStream(csv, csv_setup, &csv_out);
  const StreamedEstimate from_mat = estimateStream(mat, mat_setup, &mat_out);
  ASSERT_EQ(mat_out.series.names, csv_out.series.names);
  for (std::size_t c = 0; c < csv_out.series.names.size(); ++c) {
    for (std::size_t k = 0; k < csv_out.series.rows(); ++k) {
      const double a = csv_out.series.columns[c][k], b = mat_out.series.columns[c][k];
      ASSERT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << csv_out.series.names[c] << " row " << k;
    }
  }
  ASSERT_EQ(from_mat.estimators.size(), 1u);
  ASSERT_TRUE(from_csv.estimators[0].metrics.has_value() && from_mat.estimators[0].metrics.has_value());
  EXPECT_EQ(from_mat.estimators[0].metrics->rmse, from_csv.estimators[0].metrics->rmse);
  EXPECT_EQ(from_mat.estimators[0].verdicts.fraction, from_csv.estimators[0].verdicts.fraction);
  EXPECT_EQ(from_mat.report.filled.size(), from_csv.report.filled.size());
}

// An accelerometer logged 3 samples late, realigned by --shift zs_ddot=-3 samples: every output row the
// aligned log can give (all but the last 3, where the last logged value is held) is the clean log's, bit
// for bit, and the sensor-lag check finds no delay left. Unaligned, alpha_hat reads low.
TEST(StreamingEstimate, AShiftedColumnGivesTheAlignedLogsEstimate) {
  const io::GainsFile& gains = sobenGains();
  const std::vector<std::string> names = {"lpv"};
  const io::TimeSeries clean = faultyLog();
  io::TimeSeries late = clean;
  for (std::size_t c = 0; c < late.names.size(); ++c) {
    if (late.names[c] != "zs_ddot") continue;
    for (std::size_t k = 0; k < late.rows(); ++k) late.columns[c][k] = clean.columns[c][k >= 3 ? k - 3 : 0];
  }
  io::TimeSeriesRows clean_rows(clean), late_rows(late), aligned_rows(late);
  StreamingEstimateSetup clean_setup = setupFor(gains, names), late_setup = setupFor(gains, names),
                         aligned_setup = setupFor(gains, names);
  aligned_setup.shifts = {{"zs_ddot", -3.0}};
  io::TimeSeriesSink clean_out, late_out, aligned_out;
  const StreamedEstimate from_clean = estimateStream(clean_rows, clean_setup, &clean_out);
  const StreamedEstimate from_late = estimateStream(late_rows, late_setup, &late_out);
  const StreamedEstimate from_aligned = estimateStream(aligned_rows, aligned_setup, &aligned_out);
  const std::vector<double>& reference = clean_out.series.column("alpha_hat_lpv");
  const std::vector<double>& aligned = aligned_out.series.column("alpha_hat_lpv");
  ASSERT_EQ(aligned.size(), reference.size());
  for (std::size_t k = 0; k + 3 < reference.size(); ++k) ASSERT_EQ(aligned[k], reference[k]) << "row " << k;
  ASSERT_TRUE(from_late.corners[0].sensor_lag.decided && from_aligned.corners[0].sensor_lag.decided);
  EXPECT_TRUE(from_late.corners[0].sensor_lag.significant());
  EXPECT_FALSE(from_aligned.corners[0].sensor_lag.significant());
  EXPECT_EQ(from_aligned.corners[0].sensor_lag.seconds, from_clean.corners[0].sensor_lag.seconds);
  // the bias the shift removes: the late log's mean estimate over the run's second half is lower
  double late_mean = 0.0, clean_mean = 0.0;
  const std::vector<double>& late_alpha = late_out.series.column("alpha_hat_lpv");
  for (std::size_t k = reference.size() / 2; k < reference.size(); ++k) late_mean += late_alpha[k], clean_mean += reference[k];
  EXPECT_LT(late_mean, clean_mean);
}

TEST(StreamingEstimate, ARefusalThatNeedsTheWholeLogComesAfterTheLastRow) {
  const io::GainsFile& gains = sobenGains();
  io::TimeSeries log = faultyLog();
  for (std::size_t c = 0; c < log.names.size(); ++c) {
    if (log.names[c] != "z_def") continue;
    for (std::size_t k = 4000; k < 4400; ++k) log.columns[c][k] = 5.0;  // 400 samples beyond the travel: a unit
  }
  io::TimeSeriesRows rows(log);
  StreamingEstimateSetup setup = setupFor(gains, {"lpv"});
  try {
    estimateStream(rows, setup, nullptr);
    FAIL() << "accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("column 'z_def', row 4002: 400 of 8001 samples are beyond"), std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace lpvfe::sim
