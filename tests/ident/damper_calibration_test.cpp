// Calibration without a force sensor (damper_calibration.h): on simulated healthy drives of the Soben-car
// corner (sim::simulatePlant, quarter-car-nonlinear, default sensor noise), the damper comes back from the
// force balance alone; a consistent scale error of m_s and k_s scales the damper's forces by the same factor
// (so alpha = F_true / F_model is unchanged); a k_s error alone goes into k_nom.
#include "lpvfe/ident/damper_calibration.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "lpvfe/error.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/sim/plant_simulation.h"

namespace lpvfe::ident {
namespace {

std::string sobenCarPath() { return std::string(LPVFE_SOURCE_DIR) + "/vehicles/soben-car.toml"; }

// A healthy drive: sine road, duty stepped every 4 s through six levels (beta2 identifiable), no fault,
// the default sensor noise (0.1 mm on z_def, 0.05 m/s^2 on zs_ddot).
io::TimeSeries healthyDrive(const std::string& vehicle, double amplitude, double duration = 24.0) {
  sim::Scenario scenario;
  scenario.source = "calibration test";
  scenario.duration = duration;
  scenario.dt = 0.001;
  scenario.vehicle = vehicle;
  scenario.plant = sim::PlantModel::kQuarterCarNonlinear;
  scenario.road.kind = vehicle::RoadSpec::Kind::kSine;
  scenario.road.amplitude = amplitude;
  scenario.road.frequency = 6.0;
  scenario.pwm.kind = vehicle::PwmSpec::Kind::kSteps;
  const std::vector<double> levels = {0.10, 0.25, 0.40, 0.15, 0.30, 0.20};
  for (std::size_t i = 0; i < levels.size(); ++i) scenario.pwm.steps.emplace_back(4.0 * static_cast<double>(i), levels[i]);
  scenario.fault.kind = vehicle::FaultSpec::Kind::kNone;
  return sim::simulatePlant(scenario);
}

// The car's own sensors only (no F_ER, no truth columns).
io::TimeSeries sensorsOnly(const io::TimeSeries& run) {
  io::TimeSeries log;
  log.source = "healthy-drive.csv";
  for (const char* name : {"t", "z_def", "zs_ddot", "d_c"}) log.add(name, run.column(name));
  return log;
}

// The physical calibration: z_def_dot derived by the identification's zero-phase filter, not the run-time
// estimator's rate (the default, which is consistent with the observer but reads the parameters through
// that rate: measured on moderateDrive, c_nom +2.6 %, beta1 +3.9 %, beta2 +5.9 %, tau -2.2 %).
CalibrationOptions fixedCutoff() {
  CalibrationOptions options;
  options.estimator_rate = false;
  options.identification = calibrationIdentificationDefaults(false);
  options.log.derivative_cutoff_hz = 100.0;  // the cutoff the bench log's search picks; saves the search
  return options;
}

std::string describe(const CalibrationResult& calibration) {
  std::ostringstream text;
  const IdentificationResult& r = calibration.identification;
  for (const ParameterEstimate& p : r.parameters) {
    text << p.name << " = " << p.value << " +- " << p.standard_error << (p.identifiable ? "" : " (held) ") << p.reason
         << "\n";
  }
  text << "force_max: " << r.force_limit.status << " " << r.force_limit.value << " +- " << r.force_limit.standard_error
       << "; " << r.force_limit.note << "\nrmse " << r.rmse << " N, fit " << r.fit_percent << " %, derived-force noise "
       << calibration.force_noise_rss << " N rss";
  return text.str();
}

std::array<double, kParameterCount> values(const vehicle::DamperParameters& d) {
  return {d.k_nom, d.c_nom, d.beta1, d.beta2, d.tau};
}

// The soben-car drive at 4 mm and its calibration, shared.
const io::TimeSeries& moderateDrive() {
  static const io::TimeSeries run = healthyDrive(sobenCarPath(), 0.004);
  return run;
}

TEST(DamperCalibration, DerivedForceIsTheForceBalanceOfTheSprungMass) {
  vehicle::VehicleParameters car;
  car.spring.k_s3 = 1e5;
  const std::vector<double> z = {0.0, 0.01, -0.02};
  const std::vector<double> a = {1.0, -2.0, 0.5};
  const std::vector<double> f = derivedDamperForce(z, a, car);
  for (std::size_t i = 0; i < z.size(); ++i) {
    EXPECT_DOUBLE_EQ(f[i], -(car.corner.m_s * a[i] + car.corner.k_s * z[i] + 1e5 * z[i] * z[i] * z[i]));
  }
}

// Every parameter the calibration calls identifiable within 3 % of the plant's; the ones it holds are held
// for the relative standard error (not for a data rule: the drive moves the damper at six duty levels).
void expectIdentifiableWithin3Percent(const CalibrationResult& calibration, const vehicle::DamperParameters& plant) {
  const IdentificationResult& result = calibration.identification;
  const auto truth = values(plant);
  for (std::size_t j = 0; j < kParameterCount; ++j) {
    const ParameterEstimate& p = result.parameters[j];
    SCOPED_TRACE(p.name);
    if (p.identifiable) {
      EXPECT_NEAR(p.value, truth[j], 0.03 * truth[j]);
    } else {
      EXPECT_NE(p.reason.find("relative standard error"), std::string::npos) << p.reason;
    }
  }
}

TEST(DamperCalibration, RecoversTheDamperOfAHealthyDriveFromTheCarsOwnSensors) {
  const vehicle::VehicleParameters car = io::loadVehicle(sobenCarPath());
  const CalibrationResult calibration = calibrateDamper(sensorsOnly(moderateDrive()), car, fixedCutoff());
  SCOPED_TRACE(describe(calibration));
  const IdentificationResult& result = calibration.identification;
  // z_def_dot derived from a 0.1 mm deflection sensor: the viscous term takes the filtered rate (the chord
  // slope would put 8.5 N of noise per sample into the static force before the clip).
  EXPECT_EQ(result.viscous_rate, "filtered rate");
  // Measured: c_nom +0.3 %, beta1 -0.3 %, beta2 -0.3 %, tau +0.1 %; k_nom z_def (0.2-0.4 N) is determined
  // only to a relative standard error of 12 % and is held at the file's value.
  expectIdentifiableWithin3Percent(calibration, car.damper);
  for (std::size_t j : {std::size_t{kCNom}, std::size_t{kBeta1}, std::size_t{kBeta2}, std::size_t{kTau}}) {
    EXPECT_TRUE(result.parameters[j].identifiable) << result.parameters[j].name << ": " << result.parameters[j].reason;
  }
  // The restarts where the rate's sign is uncertain (|z_def_dot| < 2 x its noise): a few % of the samples.
  EXPECT_GT(result.uncertain_sign_samples, result.samples / 100);
  EXPECT_LT(result.uncertain_sign_samples, result.samples / 5);
  EXPECT_GT(result.fit_percent, 95.0);
  // The derived force's noise: m_s sigma_a + k_s sigma_z = 0.11 + 0.14 N, rss 0.18 N; z_def's estimate is good.
  EXPECT_NEAR(calibration.z_def_noise, 1e-4, 0.1e-4);
  EXPECT_LT(result.rmse, 0.5);
}

TEST(DamperCalibration, RestartsWhereTheRateSignIsUncertainRemoveTheBiasOfADriveThatSticks) {
  // At 3.5 mm the damper sticks more often than at 4 mm, and the sign of a rate derived from a 0.1 mm
  // sensor is a coin toss near every reversal. Run through those samples with that sign, the model is
  // wrong there and for ~3 tau after. Measured on this 12 s drive: without the restarts c_nom +4.2 %,
  // beta1 +7.0 %, beta2 +9.4 %; restarted from the derived force there (the default) c_nom +0.1 %, beta1
  // +1.8 %, beta2 +0.8 %, tau +0.2 % (24 s at 3.5 mm: all within 2 %).
  const vehicle::VehicleParameters car = io::loadVehicle(sobenCarPath());
  const io::TimeSeries log = sensorsOnly(healthyDrive(sobenCarPath(), 0.0035, 12.0));
  {
    const CalibrationResult calibration = calibrateDamper(log, car, fixedCutoff());
    SCOPED_TRACE("filter rate, restarts\n" + describe(calibration));
    expectIdentifiableWithin3Percent(calibration, car.damper);
    EXPECT_TRUE(calibration.identification.parameter(kBeta2).identifiable);
  }
  {
    CalibrationOptions without = fixedCutoff();
    without.identification.uncertain_sign_threshold = 0.0;
    const CalibrationResult calibration = calibrateDamper(log, car, without);
    SCOPED_TRACE("filter rate, no restarts\n" + describe(calibration));
    EXPECT_EQ(calibration.identification.uncertain_sign_samples, 0u);
    const auto truth = values(car.damper);
    EXPECT_GT(calibration.identification.parameter(kBeta1).value, 1.05 * truth[kBeta1]);
    EXPECT_GT(calibration.identification.parameter(kBeta2).value, 1.05 * truth[kBeta2]);
  }
}

TEST(DamperCalibration, WithALoggedRateRecoversEveryParameterWithin3Percent) {
  // The drive at 5 mm with a z_def_dot column (the noise-free rate: this isolates the rate derivation,
  // which is what limits the previous test): all five parameters and the 21 N limit come back within 3 %
  // (measured: within 0.4 %, the limit 21.00 +- 0.007 N).
  const io::TimeSeries run = healthyDrive(sobenCarPath(), 0.005);
  io::TimeSeries log = sensorsOnly(run);
  const std::vector<double>& rate = run.column("z_def_dot_true");
  log.add("z_def_dot", rate);
  const vehicle::VehicleParameters car = io::loadVehicle(sobenCarPath());
  const CalibrationResult calibration = calibrateDamper(log, car);
  SCOPED_TRACE(describe(calibration));
  const IdentificationResult& result = calibration.identification;
  EXPECT_EQ(result.viscous_rate, "measured");
  const auto truth = values(car.damper);
  for (std::size_t j = 0; j < kParameterCount; ++j) {
    SCOPED_TRACE(result.parameters[j].name);
    EXPECT_TRUE(result.parameters[j].identifiable);
    EXPECT_NEAR(result.parameters[j].value, truth[j], 0.03 * truth[j]);
  }
  EXPECT_EQ(result.force_limit.status, "identified");
  EXPECT_NEAR(result.force_limit.value, 21.0, 0.03 * 21.0);
}

TEST(DamperCalibration, FindsTheForceLimitWhereThePlantHasOne) {
  const io::TimeSeries run = healthyDrive(sobenCarPath(), 0.005);
  // The road drives the damper into its 21 N limit: the static force is clipped around every stroke's
  // peak and the healthy force approaches 21 N through the lag (within 5 % of it, 4 tau per half period).
  const std::vector<double>& healthy = run.column("F_ER_healthy");
  std::size_t near_limit = 0;
  double largest = 0.0;
  for (double f : healthy) {
    largest = std::max(largest, std::abs(f));
    if (std::abs(f) > 19.0) ++near_limit;
  }
  ASSERT_GT(largest, 0.95 * 21.0);
  ASSERT_LE(largest, 21.0 + 1e-9);
  ASSERT_GT(static_cast<double>(near_limit), 0.05 * static_cast<double>(healthy.size()));

  const vehicle::VehicleParameters car = io::loadVehicle(sobenCarPath());
  const CalibrationResult calibration = calibrateDamper(sensorsOnly(run), car, fixedCutoff());
  SCOPED_TRACE(describe(calibration));
  const ForceLimitEstimate& limit = calibration.identification.force_limit;
  EXPECT_EQ(limit.status, "identified");
  EXPECT_TRUE(limit.identifiable);
  EXPECT_NEAR(limit.value, 21.0, 0.03 * 21.0);
  EXPECT_GT(limit.standard_error, 0.0);
  EXPECT_LT(limit.ci_low, limit.value);
  EXPECT_GT(limit.criterion, limit.penalty);
  EXPECT_GT(limit.clipped_fraction, 0.3);
  EXPECT_EQ(calibration.identification.damper.force_max, limit.value);
}

TEST(DamperCalibration, FindsNoForceLimitWhereThePlantHasNone) {
  // The soben-car without force_max: no limit. At 5 mm the unlimited force goes well above 21 N.
  const std::filesystem::path directory =
      std::filesystem::temp_directory_path() / ("lpvfe-calibration-" + std::to_string(::getpid()));
  std::filesystem::create_directories(directory);
  const std::string path = (directory / "unlimited.toml").string();
  {
    std::ifstream in(sobenCarPath());
    std::ofstream out(path);
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("force_max", 0) != 0) out << line << "\n";
    }
  }
  const vehicle::VehicleParameters car = io::loadVehicle(path);
  ASSERT_TRUE(std::isinf(car.damper.force_max));
  const io::TimeSeries run = healthyDrive(path, 0.005);
  double largest = 0.0;
  for (double f : run.column("F_ER_healthy")) largest = std::max(largest, std::abs(f));
  ASSERT_GT(largest, 25.0);

  const CalibrationResult calibration = calibrateDamper(sensorsOnly(run), car, fixedCutoff());
  std::filesystem::remove_all(directory);
  SCOPED_TRACE(describe(calibration));
  const ForceLimitEstimate& limit = calibration.identification.force_limit;
  EXPECT_EQ(limit.status, "none");
  EXPECT_FALSE(limit.identifiable);
  EXPECT_TRUE(std::isinf(limit.value));
  EXPECT_TRUE(std::isinf(calibration.identification.damper.force_max));
  EXPECT_GT(limit.excluded_below, 21.0);  // the data rule out any limit up to (at least) the soben-car's
  EXPECT_GT(limit.largest_static_force, limit.excluded_below);
}

TEST(DamperCalibration, AConsistentScaleErrorOfMsAndKsScalesTheDamperForcesAlikeSoAlphaIsUnchanged) {
  const vehicle::VehicleParameters car = io::loadVehicle(sobenCarPath());
  vehicle::VehicleParameters scaled = car;
  scaled.corner.m_s *= 1.1;
  scaled.corner.k_s *= 1.1;
  const io::TimeSeries log = sensorsOnly(moderateDrive());
  const CalibrationResult right = calibrateDamper(log, car, fixedCutoff());
  const CalibrationResult wrong = calibrateDamper(log, scaled, fixedCutoff());
  SCOPED_TRACE(describe(right));
  SCOPED_TRACE(describe(wrong));
  const auto a = values(right.identification.damper);
  const auto b = values(wrong.identification.damper);
  // The force-like parameters scale by 1.1, the shape parameters do not (the fit is scale-equivariant).
  // k_nom only where both calibrations identify it (from a 0.1 mm sensor it is held at the file's value).
  for (std::size_t j : {std::size_t{kKNom}, std::size_t{kCNom}, std::size_t{kBeta1}}) {
    if (j == kKNom && !(right.identification.parameters[j].identifiable && wrong.identification.parameters[j].identifiable)) {
      continue;
    }
    EXPECT_NEAR(b[j] / a[j], 1.1, 0.005) << right.identification.parameters[j].name;
  }
  EXPECT_NEAR(b[kBeta2] / a[kBeta2], 1.0, 0.005);
  EXPECT_NEAR(b[kTau] / a[kTau], 1.0, 0.005);
  // alpha = F_balance / F_model with each file's own m_s, k_s and damper: the same on the healthy drive.
  const DamperLog damper_log = makeDamperLog(
      [&] {
        io::TimeSeries s = log;
        s.add("F_ER", derivedDamperForce(log.column("z_def"), log.column("zs_ddot"), car));
        return s;
      }(),
      [] {
        DamperLogOptions o;
        o.derivative_cutoff_hz = 100.0;
        return o;
      }());
  const auto alpha = [&](const CalibrationResult& c, const vehicle::VehicleParameters& file) {
    const ViscousRate viscous =
        c.identification.viscous_rate == "filtered rate" ? ViscousRate::kFiltered : ViscousRate::kChord;
    const std::vector<double> model = simulateDamperForce(damper_log, c.identification.damper, {}, viscous);
    const std::vector<double> balance = derivedDamperForce(log.column("z_def"), log.column("zs_ddot"), file);
    double fm = 0.0, mm = 0.0;
    for (std::size_t i = 0; i < model.size(); ++i) {
      fm += balance[i] * model[i];
      mm += model[i] * model[i];
    }
    return fm / mm;  // least-squares alpha over the drive
  };
  const double alpha_right = alpha(right, car);
  const double alpha_wrong = alpha(wrong, scaled);
  EXPECT_NEAR(alpha_right, 1.0, 0.01);
  EXPECT_NEAR(alpha_wrong, alpha_right, 0.002);
  // Without recalibration the wrong m_s and k_s would read alpha = 1.1 on the healthy car.
  EXPECT_NEAR(alpha(right, scaled), 1.1, 0.012);
}

TEST(DamperCalibration, AKsErrorAloneIsNotAbsorbed) {
  // A 2 % low k_s adds 0.02 k_s z_def (27.9 N/m) to the derived force. That force is not lagged, while the
  // model's k_nom z_def goes through tau (37 deg at 6 Hz), so it is not a pure k_nom error: measured with a
  // logged rate, k_nom -2.7 N/m, c_nom +1.8 %, beta1 +1.7 %, tau +2.4 %, with an equally good fit.
  const vehicle::VehicleParameters car = io::loadVehicle(sobenCarPath());
  vehicle::VehicleParameters soft = car;
  soft.corner.k_s *= 0.98;
  const io::TimeSeries run = healthyDrive(sobenCarPath(), 0.005);
  io::TimeSeries log = sensorsOnly(run);
  log.add("z_def_dot", run.column("z_def_dot_true"));
  const CalibrationResult right = calibrateDamper(log, car);
  const CalibrationResult wrong = calibrateDamper(log, soft);
  SCOPED_TRACE(describe(wrong));
  SCOPED_TRACE(describe(right));
  const auto a = values(right.identification.damper);
  const auto b = values(wrong.identification.damper);
  // The fit absorbs it just as well (rmse 0.178 against 0.179 N): nothing in the residuals shows the error.
  EXPECT_LT(wrong.identification.rmse, 1.05 * right.identification.rmse);
  EXPECT_LT(std::abs(b[kKNom] - a[kKNom]), 0.5 * 0.02 * car.corner.k_s);  // far from a pure k_nom shift
  EXPECT_GT(std::abs(b[kCNom] / a[kCNom] - 1.0), 0.005);
}

// A calibration log in the wrong unit or with a reversed sensor was fitted and written (an acceleration in g:
// fit 1 %, c_nom 3.3 N.s/m against 60, beta1 "identified" at 0.48 N). Now the unit check refuses it naming the
// column, and where that check is off, the fit's share of the derived force does.
TEST(DamperCalibration, ALogThatDoesNotFitTheVehicleIsRefusedNotWritten) {
  const vehicle::VehicleParameters car = io::loadVehicle(sobenCarPath());
  const io::TimeSeries clean = sensorsOnly(healthyDrive(sobenCarPath(), 0.004, 8.0));
  const auto scaled = [&](const std::string& name, double factor) {
    io::TimeSeries log = clean;
    for (std::size_t c = 0; c < log.names.size(); ++c) {
      if (log.names[c] == name) {
        for (double& v : log.columns[c]) v *= factor;
      }
    }
    return log;
  };
  const auto message = [&](const io::TimeSeries& log, const CalibrationOptions& options) {
    try {
      calibrateDamper(log, car, options);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  CalibrationOptions options;
  options.identification.prior_source = sobenCarPath();
  const std::string in_g = message(scaled("zs_ddot", 1.0 / 9.80665), options);
  EXPECT_NE(in_g.find("healthy-drive.csv: column 'zs_ddot' looks like it is in g"), std::string::npos) << in_g;
  EXPECT_NE(in_g.find("zs_ddot x 9.80665"), std::string::npos) << in_g;
  const std::string reversed = message(scaled("z_def", -1.0), options);
  EXPECT_NE(reversed.find("have opposite signs"), std::string::npos) << reversed;
  // The fit gate on its own (the unit check off): the same log in g explains next to nothing of the force.
  CalibrationOptions unchecked = options;
  unchecked.check_units = false;
  const std::string gate = message(scaled("zs_ddot", 1.0 / 9.80665), unchecked);
  EXPECT_NE(gate.find("explains only"), std::string::npos) << gate;
  EXPECT_NE(gate.find(sobenCarPath()), std::string::npos) << gate;
  // And neither refuses the healthy drive, which fits above 90 %.
  const CalibrationResult healthy = calibrateDamper(clean, car, options);
  EXPECT_GT(healthy.identification.fit_percent, 90.0);
}

TEST(DamperCalibration, MissingColumnsAndBadValuesNameTheFileAndTheColumn) {
  const vehicle::VehicleParameters car = io::loadVehicle(sobenCarPath());
  io::TimeSeries log;
  log.source = "drive.csv";
  std::vector<double> t(100), z(100), d(100, 0.2);
  for (std::size_t i = 0; i < t.size(); ++i) {
    t[i] = 1e-3 * static_cast<double>(i);
    z[i] = 0.005 * std::sin(30.0 * t[i]);
  }
  log.add("t", t);
  log.add("z_def", z);
  log.add("d_c", d);
  try {
    calibrateDamper(log, car);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("drive.csv"), std::string::npos) << message;
    EXPECT_NE(message.find("'zs_ddot'"), std::string::npos) << message;
  }
  std::vector<double> a(100, 0.0);
  a[7] = std::nan("");
  log.add("zs_ddot", a);
  try {
    calibrateDamper(log, car);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("'zs_ddot'"), std::string::npos) << message;
    EXPECT_NE(message.find("row 9"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace lpvfe::ident
