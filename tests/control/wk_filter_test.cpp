// The ISO 2631-1 W_k weighting: the standard's tabulated gains against an independent evaluation of its
// analytic definition, and the discrete filter against both through sine sweeps; RMS and VDV on sines.
#include "lpvfe/control/wk_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "lpvfe/control/ride_metrics.h"

namespace lpvfe::control {
namespace {

// ISO 2631-1:1997 Table 3, W_k column (the gain x 1000) at the one-third-octave band centres, Hz.
struct Tabulated {
  double f_hz;
  double gain;
};
const std::vector<Tabulated> kIsoWk = {
    {0.1, 0.0312}, {0.125, 0.0486}, {0.16, 0.0790}, {0.2, 0.121}, {0.25, 0.182}, {0.315, 0.263}, {0.4, 0.352},
    {0.5, 0.418},  {0.63, 0.459},   {0.8, 0.477},   {1.0, 0.482}, {1.25, 0.484}, {1.6, 0.494},   {2.0, 0.531},
    {2.5, 0.631},  {3.15, 0.804},   {4.0, 0.967},   {5.0, 1.039}, {6.3, 1.054},  {8.0, 1.036},   {10.0, 0.988},
    {12.5, 0.902}, {16.0, 0.768},   {20.0, 0.636},  {25.0, 0.513}, {31.5, 0.405}, {40.0, 0.314}, {50.0, 0.246},
    {63.0, 0.186}, {80.0, 0.132},   {100.0, 0.0887}, {125.0, 0.0540}, {160.0, 0.0285}};
// (The table goes on to 400 Hz; above 160 Hz, far beyond W_k's nominal range 0.5-80 Hz and the Soben-car's
// wheel hop at 37 Hz, the values are not reproduced here.)

// |H| of the standard's four factors, written out as real magnitudes in Hz (independent of the library's
// complex evaluation): |s^2 + w s / Q + w^2| = sqrt((f0^2 - f^2)^2 + (f f0 / Q)^2) in units of (2 pi)^2.
double quadratic(double f, double f0, double q) { return std::hypot(f0 * f0 - f * f, f * f0 / q); }
double isoMagnitude(double f) {
  const double q1 = 1.0 / std::sqrt(2.0);
  const double high_pass = f * f / quadratic(f, 0.4, q1);
  const double low_pass = 100.0 * 100.0 / quadratic(f, 100.0, q1);
  const double transition = std::hypot(1.0, f / 12.5) * 12.5 * 12.5 / quadratic(f, 12.5, 0.63);
  const double step = quadratic(f, 2.37, 0.91) / quadratic(f, 3.35, 0.91);
  return high_pass * low_pass * transition * step;
}

// The gain of the discrete filter measured with a sine: after `settle` s, the amplitude of the output's
// component at f (projection on sin and cos over whole periods).
double measuredGain(double f, double dt) {
  WkFilter filter(dt);
  const double period = 1.0 / f;
  const double settle = std::max(3.0, 4.0 * period);
  const int periods = f < 1.0 ? 2 : 10;
  const auto n_settle = static_cast<long>(std::llround(settle / dt));
  const auto n_measure = static_cast<long>(std::llround(periods * period / dt));
  for (long k = 0; k < n_settle; ++k) filter.step(std::sin(2 * M_PI * f * static_cast<double>(k) * dt));
  double s = 0.0, c = 0.0;
  for (long k = n_settle; k < n_settle + n_measure; ++k) {
    const double phase = 2 * M_PI * f * static_cast<double>(k) * dt;
    const double y = filter.step(std::sin(phase));
    s += y * std::sin(phase);
    c += y * std::cos(phase);
  }
  return 2.0 * std::hypot(s, c) / static_cast<double>(n_measure);
}

TEST(WkFilter, TheAnalyticDefinitionGivesTheStandardsTable) {
  // The table is the analytic weighting rounded to three significant figures: 0.5 % (plus the table's own
  // rounding of the band centres' nominal frequencies, e.g. 3.15 Hz for 10^0.5).
  for (const Tabulated& row : kIsoWk) {
    EXPECT_NEAR(isoMagnitude(row.f_hz) / row.gain, 1.0, 0.01) << row.f_hz << " Hz";
    EXPECT_NEAR(std::abs(wkAnalyticResponse(row.f_hz)) / isoMagnitude(row.f_hz), 1.0, 1e-12) << row.f_hz << " Hz";
  }
}

TEST(WkFilter, ASineSweepThroughTheDiscreteFilterMatchesTheStandard) {
  // At 1 kHz, for every band up to 63 Hz: within 1 % of the analytic gain and 2 % of the table. At 80 and
  // 100 Hz the bilinear map's compression of frequencies towards Nyquist (500 Hz) shows in the factors
  // prewarped at lower frequencies: -1.4 % and -3.3 % (measured), still within 1 dB (the usual class-1
  // instrument tolerance, ISO 8041). Above, printed only.
  const double dt = 1e-3;
  for (const Tabulated& row : kIsoWk) {
    if (row.f_hz > 100.0) continue;
    const double gain = measuredGain(row.f_hz, dt);
    const double tolerance = row.f_hz <= 63.0 ? 0.01 : 0.04;
    EXPECT_NEAR(gain / isoMagnitude(row.f_hz), 1.0, tolerance) << row.f_hz << " Hz";
    EXPECT_NEAR(gain / row.gain, 1.0, tolerance + 0.01) << row.f_hz << " Hz";
    // The measured sine gain is the discrete response's magnitude (a check of response()).
    EXPECT_NEAR(gain / std::abs(WkFilter(dt).response(row.f_hz)), 1.0, 2e-3) << row.f_hz << " Hz";
  }
  for (const Tabulated& row : kIsoWk) {
    if (row.f_hz <= 100.0) continue;
    const double ratio = std::abs(WkFilter(dt).response(row.f_hz)) / isoMagnitude(row.f_hz);
    ::testing::Test::RecordProperty("ratio_at_" + std::to_string(static_cast<int>(row.f_hz)) + "_hz",
                                    std::to_string(ratio));
  }
}

TEST(WkFilter, PrewarpingMakesEachFactorExactAtItsCornerAndDcIsBlocked) {
  // A constant acceleration (gravity, a sensor offset) is removed by the band-limiting high-pass.
  WkFilter filter(1e-3);
  double y = 0.0;
  for (int k = 0; k < 20000; ++k) y = filter.step(1.0);
  EXPECT_NEAR(y, 0.0, 1e-3);
  // At 10 kHz the discrete response is the analytic one to 0.1 % up to 100 Hz.
  for (const Tabulated& row : kIsoWk) {
    if (row.f_hz > 100.0) continue;
    EXPECT_NEAR(std::abs(WkFilter(1e-4).response(row.f_hz)) / isoMagnitude(row.f_hz), 1.0, 1e-3) << row.f_hz;
  }
  EXPECT_THROW(WkFilter(0.005), std::invalid_argument);
  EXPECT_THROW(WkFilter(0.0), std::invalid_argument);
}

TEST(RideMetrics, RmsAndVdvOfASineOverWholePeriods) {
  const double amplitude = 1.7, f = 5.0, dt = 1e-4;
  const double duration = 2.0;  // ten periods
  std::vector<double> x;
  for (long k = 0; k < std::lround(duration / dt); ++k) x.push_back(amplitude * std::sin(2 * M_PI * f * static_cast<double>(k) * dt));
  EXPECT_NEAR(rms(x), amplitude / std::sqrt(2.0), 1e-9);
  // integral of sin^4 over whole periods = 3 T / 8: VDV = (3 T / 8)^(1/4) A.
  EXPECT_NEAR(vibrationDoseValue(x, dt), std::pow(3.0 * duration / 8.0, 0.25) * amplitude, 1e-9);
}

TEST(RideMetrics, TheAccumulatorWeightsAndWindows) {
  // A 6.3 Hz sine body acceleration of amplitude A: a_w is A |W_k(6.3 Hz)| in steady state. Window after
  // the start-up: wk_rms = A |H| / sqrt(2) and vdv = (3 T / 8)^(1/4) A |H| (T the window, whole periods).
  const double amplitude = 2.0, f = 6.3, dt = 1e-3;
  RideMetricsOptions options;
  options.sample_time = dt;
  options.static_tyre_load = 10.0;
  options.travel_limit = 0.02;
  options.window_start = 2.0;
  options.window_end = 2.0 + 63.0 / f - dt / 2;  // 63 whole periods (10 s), the end sample excluded
  RideMetricsAccumulator accumulator(options);
  const double z = 0.01, tyre = 3.0;
  for (long k = 0; k <= 12000; ++k) {
    const double t = static_cast<double>(k) * dt, phase = 2 * M_PI * f * t;
    // u_f = c z_def_dot with c = 50: the damper takes c <v^2> T.
    accumulator.add({t, amplitude * std::sin(phase), tyre * std::sin(phase), z * std::sin(phase),
                     z * 2 * M_PI * f * std::cos(phase), 50.0 * z * 2 * M_PI * f * std::cos(phase)});
  }
  const RideMetrics m = accumulator.finish();
  const double gain = std::abs(WkFilter(dt).response(f));
  EXPECT_NEAR(m.duration, 10.0, 1.5 * dt);
  EXPECT_NEAR(m.wk_rms / (amplitude * gain / std::sqrt(2.0)), 1.0, 2e-3);
  EXPECT_NEAR(m.vdv / (std::pow(3.0 * m.duration / 8.0, 0.25) * amplitude * gain), 1.0, 2e-3);
  EXPECT_NEAR(m.body_rms, amplitude / std::sqrt(2.0), 2e-3);
  EXPECT_NEAR(m.tyre_load_ratio, tyre / std::sqrt(2.0) / 10.0, 1e-4);
  EXPECT_NEAR(m.travel_used, 0.5, 1e-4);
  const double v = z * 2 * M_PI * f;
  EXPECT_NEAR(m.damper_energy, 50.0 * v * v / 2.0 * m.duration, 1e-3 * 50.0 * v * v * m.duration);
  EXPECT_DOUBLE_EQ(m.damper_energy_returned, 0.0);
}

}  // namespace
}  // namespace lpvfe::control
