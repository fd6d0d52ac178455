// Log checks (sim/log_checks.h) and plausibility limits (sim/log_limits.h): a wild sample is held like a
// dropped one and counted per column, a column beyond its limit throughout is a unit error, a truth alpha
// outside [0, 1] is refused naming the column; the limits follow from the vehicle as documented.
#include "lpvfe/sim/log_checks.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "lpvfe/error.h"
#include "lpvfe/sim/log_limits.h"
#include "lpvfe/vehicle/corner_forces.h"
#include "lpvfe/vehicle/quarter_car.h"

namespace lpvfe::sim {
namespace {

constexpr double kDt = 0.001;

io::TimeSeries smoothLog(std::size_t rows, bool with_rate, bool with_alpha) {
  io::TimeSeries log;
  log.source = "log.csv";
  std::vector<double> t(rows), z(rows), a(rows), d(rows, 0.3), v(rows), alpha(rows, 0.9);
  for (std::size_t k = 0; k < rows; ++k) {
    t[k] = static_cast<double>(k) * kDt;
    z[k] = 0.004 * std::sin(2 * M_PI * 6.0 * t[k]);
    v[k] = 0.004 * 2 * M_PI * 6.0 * std::cos(2 * M_PI * 6.0 * t[k]);
    a[k] = 3.0 * std::sin(2 * M_PI * 6.0 * t[k] + 0.3);
  }
  log.add("t", t);
  log.add("z_def", z);
  log.add("zs_ddot", a);
  log.add("d_c", d);
  if (with_rate) log.add("z_def_dot", v);
  if (with_alpha) log.add("alpha", alpha);
  return log;
}

std::vector<double>& columnOf(io::TimeSeries& log, const std::string& name) {
  for (std::size_t i = 0; i < log.names.size(); ++i) {
    if (log.names[i] == name) return log.columns[i];
  }
  throw std::logic_error("no column " + name);
}

std::string refusal(io::TimeSeries log, const LogLimits& limits) {
  try {
    checkLog(log, kDt, "", limits);
  } catch (const InputError& error) {
    return error.what();
  }
  ADD_FAILURE() << "the log was accepted";
  return "";
}

TEST(LogLimits, FollowFromTheVehicleAsDocumented) {
  const vehicle::VehicleParameters car;  // the Soben-car
  const LogLimits limits = plausibilityLimits(car);
  // The travel bound: where the spring alone carries m_s 20 g plus the largest damper force.
  const double force = car.corner.m_s * kMaxBodyAcceleration + car.damper.force_max;
  EXPECT_NEAR(vehicle::springForce(car, limits.z_def), force, 1e-6 * force);
  EXPECT_GT(limits.z_def, 0.2);  // a 1/5-scale car: 0.33 m, far beyond any real drive's few centimetres
  EXPECT_LT(limits.z_def, kMaxDeflection);
  EXPECT_DOUBLE_EQ(limits.z_def_dot, 2.0 * limits.z_def * vehicle::quarterCarModes(car.corner).wheel_hop);
  EXPECT_EQ(limits.zs_ddot, kMaxBodyAcceleration);

  // A bump stop shortens the travel; a soft heavy car hits the 0.5 m cap of a log in metres.
  vehicle::VehicleParameters stopped = car;
  stopped.spring.bump_stop_gap = 0.02;
  stopped.spring.bump_stop_k = 1e5;
  EXPECT_LT(plausibilityLimits(stopped).z_def, 0.1 * limits.z_def);
  vehicle::VehicleParameters heavy = car;
  heavy.corner.m_s = 300.0;
  heavy.corner.k_s = 2e4;
  EXPECT_EQ(plausibilityLimits(heavy).z_def, kMaxDeflection);
}

TEST(LogChecks, AWildSampleIsHeldAndCountedPerColumn) {
  io::TimeSeries log = smoothLog(2000, true, true);
  const LogLimits limits = plausibilityLimits(vehicle::VehicleParameters{});
  const io::TimeSeries clean = log;
  columnOf(log, "zs_ddot")[700] = 1e308;
  columnOf(log, "zs_ddot")[701] = -std::numeric_limits<double>::infinity();
  columnOf(log, "z_def_dot")[900] = 1e308;
  columnOf(log, "z_def")[1200] = std::numeric_limits<double>::quiet_NaN();
  columnOf(log, "z_def")[1300] = -0.9 * kMaxDeflection - limits.z_def;  // finite, beyond the travel
  const LogReport report = checkLog(log, kDt, "", limits);
  ASSERT_EQ(report.filled.size(), 3u);
  for (const LogReport::Filled& f : report.filled) {
    EXPECT_EQ(f.count, f.non_finite + f.outside) << f.column;
    if (f.column == "zs_ddot") {
      EXPECT_EQ(f.outside, 1u);
      EXPECT_EQ(f.non_finite, 1u);  // -Inf is held like NaN
      EXPECT_EQ(f.first_row, 702u);  // data row 700 is CSV line 702
      EXPECT_EQ(f.limit, limits.zs_ddot);
    } else if (f.column == "z_def_dot") {
      EXPECT_EQ(f.outside, 1u);
      EXPECT_EQ(f.non_finite, 0u);
    } else {
      EXPECT_EQ(f.column, "z_def");
      EXPECT_EQ(f.outside, 1u);
      EXPECT_EQ(f.non_finite, 1u);
    }
  }
  // Held: each bad sample takes the last good value; every other sample is untouched.
  EXPECT_EQ(columnOf(log, "zs_ddot")[700], clean.column("zs_ddot")[699]);
  EXPECT_EQ(columnOf(log, "zs_ddot")[701], clean.column("zs_ddot")[699]);
  EXPECT_EQ(columnOf(log, "z_def_dot")[900], clean.column("z_def_dot")[899]);
  EXPECT_EQ(columnOf(log, "z_def")[1300], clean.column("z_def")[1299]);
  EXPECT_EQ(columnOf(log, "zs_ddot")[702], clean.column("zs_ddot")[702]);
}

TEST(LogChecks, AColumnBeyondItsLimitThroughoutIsAUnitError) {
  const LogLimits limits = plausibilityLimits(vehicle::VehicleParameters{});
  io::TimeSeries log = smoothLog(2000, false, false);
  for (double& z : columnOf(log, "z_def")) z *= 1000.0;  // millimetres
  const std::string message = refusal(log, limits);
  EXPECT_NE(message.find("column 'z_def'"), std::string::npos) << message;
  EXPECT_NE(message.find("millimetres"), std::string::npos) << message;

  // A few spikes (up to kMaxOutsideSamples) are held, however short the log.
  io::TimeSeries spiky = smoothLog(200, false, false);
  for (std::size_t k = 10; k < 10 + kMaxOutsideSamples; ++k) columnOf(spiky, "zs_ddot")[k] = 1e6;
  io::TimeSeries held = spiky;  // checkLog holds in place
  EXPECT_EQ(checkLog(held, kDt, "", limits).filled.at(0).outside, kMaxOutsideSamples);
  columnOf(spiky, "zs_ddot")[150] = 1e6;  // one more: 11 of 200 is beyond 1 %
  EXPECT_NE(refusal(spiky, limits).find("m/s^2"), std::string::npos);

  io::TimeSeries first = smoothLog(100, false, false);
  columnOf(first, "zs_ddot")[0] = 1e308;
  const std::string nothing_to_hold = refusal(first, limits);
  EXPECT_NE(nothing_to_hold.find("row 2"), std::string::npos) << nothing_to_hold;
  EXPECT_NE(nothing_to_hold.find("no earlier value"), std::string::npos) << nothing_to_hold;
}

TEST(LogChecks, ATruthAlphaOutsideZeroToOneIsRefusedNamingTheColumn) {
  for (const double bad : {7.0, -0.01, std::numeric_limits<double>::quiet_NaN()}) {
    io::TimeSeries log = smoothLog(100, false, true);
    columnOf(log, "alpha")[40] = bad;
    const std::string message = refusal(log, LogLimits{});
    EXPECT_NE(message.find("column 'alpha', row 42"), std::string::npos) << message;
    EXPECT_NE(message.find("[0, 1]"), std::string::npos) << message;
  }
  io::TimeSeries edges = smoothLog(100, false, true);
  columnOf(edges, "alpha")[10] = 0.0;
  columnOf(edges, "alpha")[11] = 1.0;
  EXPECT_NO_THROW(checkLog(edges, kDt, "", LogLimits{}));
}

// Time stamps jittered around a regular grid (a logger stamping in software) are accepted and reported; a
// log at another rate within the jitter band, a gap and a single stamp off by more than half a sample are
// refused; a rate within 1 % is regular, as before.
TEST(LogChecks, JitteredTimeStampsAreReportedAndAnotherRateIsStillRefused) {
  const std::size_t rows = 5000;
  io::TimeSeries jittered = smoothLog(rows, false, false);
  std::vector<double>& t = columnOf(jittered, "t");
  double largest = 0.0;
  for (std::size_t k = 1; k < rows; ++k) {
    t[k] += 0.2 * kDt * std::sin(1.7 * static_cast<double>(k) * static_cast<double>(k));  // +-0.2 ms, no drift
  }
  for (std::size_t k = 1; k < rows; ++k) largest = std::max(largest, std::abs(t[k] - t[k - 1] - kDt));
  ASSERT_GT(largest, 0.3 * kDt);
  const LogReport report = checkLog(jittered, kDt, "", LogLimits{});
  EXPECT_GT(report.jitter.count, rows / 2);
  EXPECT_EQ(report.jitter.max_deviation, largest);
  EXPECT_GE(report.jitter.first_row, 3u);
  EXPECT_NEAR(report.sample_time, kDt, 1e-6);

  const auto stretched = [&](double factor) {
    io::TimeSeries log = smoothLog(rows, false, false);
    for (double& stamp : columnOf(log, "t")) stamp *= factor;
    return log;
  };
  io::TimeSeries slightly_slow = stretched(1.005);
  const LogReport regular = checkLog(slightly_slow, kDt, "", LogLimits{});
  EXPECT_EQ(regular.jitter.count, 0u);  // 0.5 %: regular, as it always was
  for (const double factor : {1.111, 0.9, 1.03}) {  // 900 Hz, 1.11 kHz, 971 Hz: inside the jitter band, not jitter
    const std::string message = refusal(stretched(factor), LogLimits{});
    EXPECT_NE(message.find("column 't', row "), std::string::npos) << factor << ": " << message;
    EXPECT_NE(message.find("the sample intervals average"), std::string::npos) << factor << ": " << message;
  }
  io::TimeSeries gap = smoothLog(rows, false, false);
  for (std::size_t k = 2000; k < rows; ++k) columnOf(gap, "t")[k] += kDt;  // one sample missing
  EXPECT_NE(refusal(gap, LogLimits{}).find("column 't', row 2002: sample interval 0.002 s differs"), std::string::npos);
  io::TimeSeries late = smoothLog(rows, false, false);
  columnOf(late, "t")[3000] += 0.6 * kDt;  // row 3002 of the CSV (the header is row 1)
  EXPECT_NE(refusal(late, LogLimits{}).find("row 3002: sample interval"), std::string::npos);
}

}  // namespace
}  // namespace lpvfe::sim
