// Log sanity (sim/log_sanity.h): the sensor noise measured from a simulated log against the noise it was
// simulated with; the warning for a log noisier than the design; wrong units found by the consistency of
// the two sensors with the vehicle, not by magnitude: an acceleration in g (within the magnitude checks of
// log_checks.h) and a deflection in mm are refused naming the column.
#include <gtest/gtest.h>

#include <cstdio>

#include "lpvfe/error.h"
#include "lpvfe/io/scenario_file.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/lpv/gains_export.h"
#include "lpvfe/sim/log_sanity.h"
#include "lpvfe/sim/plant_simulation.h"
#include "sim_test_support.h"

namespace lpvfe::sim {
namespace {

Scenario shortAppendixA(double duration = 12.0) {
  io::setDataDirectory(LPVFE_SOURCE_DIR);
  Scenario s = io::loadScenario(std::string(LPVFE_SOURCE_DIR) + "/scenarios/paper-appendix-a.toml");
  s.duration = duration;
  s.pwm.steps = {{0.0, 0.1}, {4.0, 0.25}, {8.0, 0.4}};
  s.fault.kind = vehicle::FaultSpec::Kind::kNone;
  return s;
}

using testing::sobenGains;

void scaleColumn(io::TimeSeries& log, const std::string& name, double factor) {
  for (std::size_t c = 0; c < log.names.size(); ++c) {
    if (log.names[c] == name) {
      for (double& v : log.columns[c]) v *= factor;
    }
  }
}

TEST(LogSanity, FourthDifferencesRecoverWhiteNoiseUnderASmoothSignal) {
  Scenario s = shortAppendixA();
  s.sensors.z_def_noise = 2e-4;
  s.sensors.zs_ddot_noise = 0.1;
  const io::TimeSeries log = simulatePlant(s);
  const SensorNoise noise = estimateSensorNoise(log);
  std::printf("[log sanity] noise z_def %.3g m (true 2e-4), zs_ddot %.3g m/s^2 (true 0.1)\n", noise.z_def, noise.zs_ddot);
  EXPECT_NEAR(noise.z_def, 2e-4, 0.1 * 2e-4);
  EXPECT_NEAR(noise.zs_ddot, 0.1, 0.1 * 0.1);
}

TEST(LogSanity, ALogNoisierThanTheDesignByMoreThanTwiceIsWarnedAbout) {
  Scenario s = shortAppendixA();
  EXPECT_TRUE(noiseWarnings(estimateSensorNoise(simulatePlant(s)), sobenGains()).empty());
  s.sensors.zs_ddot_noise = 3.0 * sobenGains().noise_zs_ddot;
  const std::vector<std::string> warnings = noiseWarnings(estimateSensorNoise(simulatePlant(s)), sobenGains());
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("'zs_ddot'"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("lpvfe design"), std::string::npos) << warnings[0];
}

TEST(LogSanity, SensorsInSiUnitsPass) {
  const io::TimeSeries log = simulatePlant(shortAppendixA());
  const UnitCheck check = checkUnits(log, sobenGains());
  ASSERT_TRUE(check.decided);
  std::printf("[log sanity] as logged: relative residual %.3f, alpha %.3f; in g: %.3f; in mm: %.3f\n",
              check.fits[0].relative_residual, check.fits[0].alpha, check.fits[1].relative_residual,
              check.fits[2].relative_residual);
  EXPECT_LT(check.fits[0].relative_residual, 0.2);
  EXPECT_NEAR(check.fits[0].alpha, 1.0, 0.05);
}

TEST(LogSanity, AnAccelerationInGIsRefusedNamingTheColumn) {
  io::TimeSeries log = simulatePlant(shortAppendixA());
  log.source = "drive.csv";
  scaleColumn(log, "zs_ddot", 1.0 / 9.80665);
  try {
    checkUnits(log, sobenGains());
    FAIL() << "an acceleration in g was accepted";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("drive.csv"), std::string::npos) << message;
    EXPECT_NE(message.find("'zs_ddot' looks like it is in g"), std::string::npos) << message;
    EXPECT_NE(message.find("--scale zs_ddot=9.80665"), std::string::npos) << message;
  }
}

TEST(LogSanity, ADeflectionInMillimetresIsRefusedByConsistencyNamingTheColumn) {
  // checkUnits looks at no magnitude: the verdict comes from the force balance alone.
  io::TimeSeries log = simulatePlant(shortAppendixA());
  log.source = "drive.csv";
  scaleColumn(log, "z_def", 1000.0);
  try {
    checkUnits(log, sobenGains());
    FAIL() << "a deflection in mm was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'z_def' in mm"), std::string::npos) << e.what();
  }
}

// One sensor the other way round: a false alarm before (alpha_hat 0.02, exit 0). Refused, whichever of the two
// is reversed, with both fixes; both reversed is the same car upside down and passes with alpha 1.
TEST(LogSanity, ASensorLoggedWithTheOppositeSignIsRefusedAndBothReversedPass) {
  const io::TimeSeries clean = simulatePlant(shortAppendixA());
  for (const char* column : {"zs_ddot", "z_def"}) {
    SCOPED_TRACE(column);
    io::TimeSeries log = clean;
    log.source = "drive.csv";
    scaleColumn(log, column, -1.0);
    try {
      checkUnits(log, sobenGains());
      FAIL() << "a reversed " << column << " was accepted";
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("have opposite signs"), std::string::npos) << message;
      EXPECT_NE(message.find("--scale zs_ddot=-1"), std::string::npos) << message;
      EXPECT_NE(message.find("--scale z_def=-1"), std::string::npos) << message;
    }
  }
  io::TimeSeries both = clean;
  scaleColumn(both, "zs_ddot", -1.0);
  scaleColumn(both, "z_def", -1.0);
  const UnitCheck check = checkUnits(both, sobenGains());
  ASSERT_TRUE(check.decided);
  EXPECT_NEAR(check.fits[0].alpha, 1.0, 0.05);
  // A reversed acceleration in g: both named, one fix for both.
  io::TimeSeries g = clean;
  g.source = "drive.csv";
  scaleColumn(g, "zs_ddot", -1.0 / 9.80665);
  try {
    checkUnits(g, sobenGains());
    FAIL() << "a reversed acceleration in g was accepted";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("in g"), std::string::npos) << message;
    EXPECT_NE(message.find("--scale zs_ddot=-9.80665"), std::string::npos) << message;
  }
}

// A delay between the sensors (zs_ddot logged d samples late) made alpha_hat read 0.025 low per ms with no
// warning (5 ms: a false alarm). The force balance finds d; none on the clean log nor on a 10 % scale error's
// log beyond a sample.
TEST(LogSanity, ADelayBetweenTheSensorsIsMeasuredByTheForceBalance) {
  const io::TimeSeries clean = simulatePlant(shortAppendixA());
  const auto delayed = [&](int samples) {
    io::TimeSeries log = clean;
    log.source = "drive.csv";
    for (std::size_t c = 0; c < log.names.size(); ++c) {
      if (log.names[c] != "zs_ddot") continue;
      const std::vector<double> original = log.columns[c];
      for (std::size_t k = 0; k < original.size(); ++k) log.columns[c][k] = original[k >= static_cast<std::size_t>(samples) ? k - samples : 0];
    }
    return log;
  };
  const SensorLag none = estimateSensorLag(clean, sobenGains());
  ASSERT_TRUE(none.decided);
  EXPECT_LT(std::abs(none.samples), 0.5);
  EXPECT_FALSE(none.significant());
  EXPECT_TRUE(sensorLagWarning(none, "drive.csv").empty());
  for (const int d : {2, 5}) {
    SCOPED_TRACE(d);
    const SensorLag lag = estimateSensorLag(delayed(d), sobenGains());
    std::printf("[log sanity] zs_ddot %d ms late: measured %.2f ms, residual %.3f as logged, %.3f shifted (alpha %.3f -> %.3f)\n", d,
                1e3 * lag.seconds, lag.residual_as_logged, lag.residual_at_best, lag.alpha_as_logged, lag.alpha_at_best);
    EXPECT_NEAR(lag.samples, d, 0.3);
    EXPECT_TRUE(lag.significant());
    EXPECT_NEAR(lag.alpha_at_best, 1.0, 0.05);  // aligned, the healthy damper reads healthy
    const std::string warning = sensorLagWarning(lag, "drive.csv");
    EXPECT_NE(warning.find("drive.csv: column 'zs_ddot' is late against 'z_def'"), std::string::npos) << warning;
  }
  // Early (z_def logged late) reads as a negative delay.
  io::TimeSeries z_late = clean;
  for (std::size_t c = 0; c < z_late.names.size(); ++c) {
    if (z_late.names[c] != "z_def") continue;
    const std::vector<double> original = z_late.columns[c];
    for (std::size_t k = 3; k < original.size(); ++k) z_late.columns[c][k] = original[k - 3];
  }
  EXPECT_NEAR(estimateSensorLag(z_late, sobenGains()).samples, -3.0, 0.3);
}

}  // namespace
}  // namespace lpvfe::sim
