// Plants that differ from the model: the scenario's plant damper overrides scale exactly the vehicle
// file's parameters, the recorded damper force follows the scaled law, force_max = none removes the
// saturation, an override reaches all four corners of a full vehicle, and a Bouc-Wen plant's controlled
// force rebuilds continuously after each reversal instead of flipping.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "lpvfe/error.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/sim/plant_simulation.h"
#include "lpvfe/vehicle/parameters.h"

namespace lpvfe::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A quarter-car on the paper's 6 Hz, 5 mm sine road, noise-free, healthy.
Scenario quarterCar(PlantModel plant = PlantModel::kQuarterCarLinear) {
  io::setDataDirectory(LPVFE_SOURCE_DIR);
  Scenario s;
  s.source = "test";
  s.duration = 2.0;
  s.dt = 0.001;
  s.vehicle = io::resolveVehicle("soben-car", "");
  s.plant = plant;
  s.road.amplitude = 0.005;
  s.road.frequency = 6.0;
  s.pwm.constant = 0.3;
  s.sensors.z_def_noise = 0.0;
  s.sensors.zs_ddot_noise = 0.0;
  return s;
}

double largestMagnitude(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

// Samples k where the suspension moves (|z_def_dot| > 20 mm/s) with one sign over [k - 3, k + 3]: away from
// reversals and from the stuck phases where the rate chatters about 0 between samples; 3 ms after a jump of
// the sign term a lag of tau = 0.2 ms has forgotten it (exp(-15)).
bool moving(const std::vector<double>& rate, std::size_t k) {
  if (k < 3 || k + 3 >= rate.size()) return false;
  for (std::size_t j = k - 3; j <= k + 3; ++j) {
    if ((rate[j] > 0.0) != (rate[k] > 0.0) || std::abs(rate[j]) < 0.02) return false;
  }
  return true;
}

// The static force the damper's lag tau F' + F = F_static follows, recovered from the recorded F_ER_healthy
// with a centred difference: F_k + tau (F_{k+1} - F_{k-1}) / (2 dt) (first and last samples: F itself).
std::vector<double> staticForce(const io::TimeSeries& run, const std::string& suffix, double tau) {
  const auto& force = run.column("F_ER_healthy" + suffix);
  const double dt = run.column("t")[1] - run.column("t")[0];
  std::vector<double> result(force);
  for (std::size_t k = 1; k + 1 < force.size(); ++k) result[k] += tau * (force[k + 1] - force[k - 1]) / (2.0 * dt);
  return result;
}

// Largest |F_static - (k z_def + c z_def_dot + f_c sign(z_def_dot))| over the moving samples after 0.1 s,
// and how many samples that was.
struct LawError {
  double worst = 0.0;
  std::size_t samples = 0;
};
LawError lawError(const io::TimeSeries& run, const std::string& suffix, double tau, double k_nom, double c_nom,
                  double f_c) {
  const auto& z = run.column("z_def_true" + suffix);
  const auto& v = run.column("z_def_dot_true" + suffix);
  const std::vector<double> force = staticForce(run, suffix, tau);
  LawError error;
  for (std::size_t k = 100; k < run.rows(); ++k) {
    if (!moving(v, k)) continue;
    ++error.samples;
    const double law = k_nom * z[k] + c_nom * v[k] + f_c * (v[k] > 0.0 ? 1.0 : -1.0);
    error.worst = std::max(error.worst, std::abs(force[k] - law));
  }
  return error;
}

TEST(PlantDamper, OverridesScaleTheVehicleFilesParametersExactly) {
  const vehicle::DamperParameters model;
  PlantDamperSpec spec;
  EXPECT_EQ(plantDamper(model, spec).c_nom, model.c_nom);  // the defaults change nothing
  EXPECT_EQ(plantDamper(model, spec).force_max, model.force_max);
  spec.k_nom_scale = 1.1;
  spec.c_nom_scale = 0.85;
  spec.tau_scale = 2.0;
  spec.beta1_scale = 1.15;
  spec.beta2_scale = 0.5;
  spec.force_max = kInf;
  const vehicle::DamperParameters plant = plantDamper(model, spec);
  EXPECT_EQ(plant.k_nom, model.k_nom * 1.1);
  EXPECT_EQ(plant.c_nom, model.c_nom * 0.85);
  EXPECT_EQ(plant.tau, model.tau * 2.0);
  EXPECT_EQ(plant.beta1, model.beta1 * 1.15);
  EXPECT_EQ(plant.beta2, model.beta2 * 0.5);
  EXPECT_EQ(plant.force_max, kInf);
  EXPECT_EQ(plant.smooth_sign_velocity, model.smooth_sign_velocity);
  spec.c_nom_scale = 0.0;
  EXPECT_THROW(plantDamper(model, spec), InputError);
  spec.c_nom_scale = 1.0;
  spec.force_max = -3.0;
  EXPECT_THROW(plantDamper(model, spec), InputError);
}

TEST(PlantDamper, TheRecordedForceFollowsTheScaledLaw) {
  // tau_scale = 0.01 (0.2 ms): F_ER_healthy is the static force of the recorded true deflection and rate,
  // up to tau dF/dt, so the plant's law can be read off the run: the scaled one, not the vehicle file's.
  for (const PlantModel plant : {PlantModel::kQuarterCarLinear, PlantModel::kFullVehicle}) {
    Scenario scenario = quarterCar(plant);
    if (plant == PlantModel::kFullVehicle) {
      scenario.vehicle = io::resolveVehicle("soben-car-full", "");
      scenario.road.speed = 14.9;
    }
    scenario.plant_damper.k_nom_scale = 1.5;
    scenario.plant_damper.c_nom_scale = 0.5;
    scenario.plant_damper.tau_scale = 0.01;
    scenario.plant_damper.beta1_scale = 1.2;
    scenario.plant_damper.beta2_scale = 2.0;
    scenario.plant_damper.force_max = kInf;
    const io::TimeSeries run = simulatePlant(scenario);
    const vehicle::DamperParameters p = io::loadVehicle(io::resolveVehicle("soben-car", "")).damper;
    const bool full = plant == PlantModel::kFullVehicle;
    for (const std::string& suffix : full ? std::vector<std::string>(kCornerSuffixes.begin(), kCornerSuffixes.end())
                                         : std::vector<std::string>{""}) {
      SCOPED_TRACE(full ? "full vehicle, corner " + suffix : "quarter-car");
      const double tau = 0.01 * p.tau;
      const LawError scaled =
          lawError(run, suffix, tau, 1.5 * p.k_nom, 0.5 * p.c_nom, 1.2 * p.beta1 * std::pow(0.3, 2.0 * p.beta2));
      const LawError nominal = lawError(run, suffix, tau, p.k_nom, p.c_nom, p.beta1 * std::pow(0.3, p.beta2));
      const double scale = largestMagnitude(run.column("F_ER_healthy" + suffix));
      EXPECT_GT(scaled.samples, run.rows() / 2);
      EXPECT_LT(scaled.worst, 5e-4 * scale) << "force scale " << scale << " N";
      EXPECT_GT(nominal.worst, 0.2 * scale);
    }
  }
}

TEST(PlantDamper, ViscousScaleHalvesTheForceOfAPurelyViscousDamper) {
  // d_c = 0 (no controlled force), a small lag: on the same road the plant with c_nom_scale = 0.5 delivers
  // half the viscous force of its own deflection rate, while the nominal plant delivers the full one.
  Scenario scenario = quarterCar();
  scenario.pwm.constant = 0.0;
  scenario.plant_damper.tau_scale = 0.01;
  scenario.plant_damper.k_nom_scale = 1e-9;  // (the scales must be > 0) practically no spring term
  const io::TimeSeries nominal = simulatePlant(scenario);
  scenario.plant_damper.c_nom_scale = 0.5;
  const io::TimeSeries halved = simulatePlant(scenario);
  const double c = io::loadVehicle(scenario.vehicle).damper.c_nom;
  double worst_nominal = 0.0, worst_halved = 0.0;
  for (std::size_t k = 100; k < nominal.rows(); ++k) {
    worst_nominal = std::max(worst_nominal, std::abs(nominal.column("F_ER_healthy")[k] - c * nominal.column("z_def_dot_true")[k]));
    worst_halved =
        std::max(worst_halved, std::abs(halved.column("F_ER_healthy")[k] - 0.5 * c * halved.column("z_def_dot_true")[k]));
  }
  EXPECT_LT(worst_nominal, 0.01 * largestMagnitude(nominal.column("F_ER_healthy")));
  EXPECT_LT(worst_halved, 0.01 * largestMagnitude(halved.column("F_ER_healthy")));
}

TEST(PlantDamper, ForceMaxNoneLetsThePlantForceExceedTheVehicles21N) {
  Scenario scenario = quarterCar(PlantModel::kQuarterCarNonlinear);
  scenario.road.amplitude = 0.01;
  scenario.pwm.constant = 0.45;
  const double nominal = largestMagnitude(simulatePlant(scenario).column("F_ER_healthy"));
  EXPECT_LE(nominal, 21.0 + 1e-9);
  EXPECT_GT(nominal, 20.0);
  scenario.plant_damper.force_max = kInf;
  const double unlimited = largestMagnitude(simulatePlant(scenario).column("F_ER_healthy"));
  EXPECT_GT(unlimited, 25.0);
  scenario.plant_damper.force_max = 12.0;
  const double lower = largestMagnitude(simulatePlant(scenario).column("F_ER_healthy"));
  EXPECT_LE(lower, 12.0 + 1e-9);
  EXPECT_GT(lower, 11.5);
}

// The controlled part of the static force, divided by beta1 d_c^beta2: sign(z_def_dot) for the ER plant,
// the Bouc-Wen state z for the hysteretic one (no saturation).
std::vector<double> controlledFraction(const io::TimeSeries& run, const vehicle::DamperParameters& p, double d_c,
                                       const std::string& suffix = "") {
  const auto& z = run.column("z_def_true" + suffix);
  const auto& v = run.column("z_def_dot_true" + suffix);
  const std::vector<double> force = staticForce(run, suffix, p.tau);
  std::vector<double> fraction;
  for (std::size_t k = 0; k < run.rows(); ++k) {
    fraction.push_back((force[k] - p.k_nom * z[k] - p.c_nom * v[k]) / (p.beta1 * std::pow(d_c, p.beta2)));
  }
  return fraction;
}

// The Bouc-Wen state along a recorded deflection path, integrated in the deflection (z depends on the
// path only): dz/dz_def = (A - beta sgn(dz_def) |z|^(n-1) z - gamma |z|^n) / x0, RK4 over each sample step.
std::vector<double> boucWenAlong(const std::vector<double>& z_def, const vehicle::HysteresisParameters& h) {
  std::vector<double> z(z_def.size(), 0.0);
  for (std::size_t k = 1; k < z_def.size(); ++k) {
    const double step = z_def[k] - z_def[k - 1];
    const double direction = step > 0.0 ? 1.0 : -1.0;
    const auto slope = [&](double s) {
      const double power = std::pow(std::abs(s), h.n - 1.0);
      return (h.a() - h.beta * direction * power * s - h.gamma * power * std::abs(s)) / h.x0;
    };
    const double s = z[k - 1];
    const double k1 = slope(s), k2 = slope(s + 0.5 * step * k1), k3 = slope(s + 0.5 * step * k2), k4 = slope(s + step * k3);
    z[k] = s + step * (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0;
  }
  return z;
}

TEST(PlantDamper, ABoucWenPlantRebuildsItsControlledForceAfterEachReversal) {
  Scenario scenario = quarterCar(PlantModel::kQuarterCarNonlinear);
  scenario.plant_damper.tau_scale = 0.01;
  scenario.plant_damper.force_max = kInf;
  const vehicle::DamperParameters p = plantDamper(io::loadVehicle(scenario.vehicle).damper, scenario.plant_damper);
  const io::TimeSeries er_run = simulatePlant(scenario);
  const std::vector<double> er = controlledFraction(er_run, p, 0.3);
  scenario.plant_damper.model = PlantDamperSpec::Model::kBoucWen;
  scenario.plant_damper.hysteresis.x0 = 1e-3;
  const io::TimeSeries run = simulatePlant(scenario);
  const std::vector<double> bouc_wen = controlledFraction(run, p, 0.3);
  const std::vector<double> expected = boucWenAlong(run.column("z_def_true"), scenario.plant_damper.hysteresis);
  const auto& er_rate = er_run.column("z_def_dot_true");
  const auto& rate = run.column("z_def_dot_true");
  std::size_t er_moving = 0, er_between = 0, moving_samples = 0, between = 0;
  double largest = 0.0, worst = 0.0;
  for (std::size_t k = 100; k < run.rows(); ++k) {
    if (moving(er_rate, k)) {
      ++er_moving;
      er_between += std::abs(er[k]) < 0.98;
    }
    if (!moving(rate, k)) continue;
    ++moving_samples;
    between += std::abs(bouc_wen[k]) < 0.9;
    largest = std::max(largest, std::abs(bouc_wen[k]));
    worst = std::max(worst, std::abs(bouc_wen[k] - expected[k]));
  }
  // ER: the controlled force is +-beta1 d_c^beta2 whenever the suspension moves: it flips at each reversal.
  EXPECT_GT(er_moving, run.rows() / 2);
  EXPECT_EQ(er_between, 0u);
  // Bouc-Wen: z stays in [-1, 1], is the Bouc-Wen state of the deflection path, and after each reversal
  // it takes a deflection of about 2 x0 = 2 mm to swing from one bound to the other.
  EXPECT_GT(moving_samples, run.rows() / 2);
  EXPECT_LE(largest, 1.0 + 1e-3);
  EXPECT_GT(largest, 0.99);
  EXPECT_LT(worst, 5e-3);
  EXPECT_GT(between, moving_samples / 5);
}

TEST(PlantDamper, TheErDefaultRunIsUnchangedByAnExplicitDefaultSpec) {
  // An explicit spec with every scale 1 and damper_model = "er" is the vehicle file's plant, bit for bit.
  Scenario scenario = quarterCar(PlantModel::kQuarterCarNonlinear);
  const io::TimeSeries base = simulatePlant(scenario);
  scenario.plant_damper = PlantDamperSpec{};
  scenario.plant_damper.force_max = io::loadVehicle(scenario.vehicle).damper.force_max;
  const io::TimeSeries again = simulatePlant(scenario);
  EXPECT_EQ(base.column("F_ER_healthy"), again.column("F_ER_healthy"));
  EXPECT_EQ(base.column("z_def"), again.column("z_def"));
}

}  // namespace
}  // namespace lpvfe::sim
