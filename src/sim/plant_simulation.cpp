#include "lpvfe/sim/plant_simulation.h"

#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "lpvfe/error.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/vehicle/fault_profile.h"
#include "lpvfe/vehicle/full_vehicle.h"
#include "lpvfe/vehicle/hysteretic_plant.h"
#include "lpvfe/vehicle/pwm.h"
#include "lpvfe/vehicle/quarter_car.h"
#include "lpvfe/vehicle/road.h"
#include "lpvfe/vehicle/sensors.h"
#include "sim/memo_road.h"

namespace lpvfe::sim {
namespace {

// White noise of the bench's force sensor on the F_ER column (SensorSpec::force_noise, N). It has its own
// stream so that enabling it does not shift the z_def / z_s_ddot noise sequences that SensorModel draws
// (channels 0 and 1 of the same seed). The seed is mixed from (seed, corner, channel 2) with splitmix64, as
// SensorModel mixes its channels, so corners and channels stay independent and runs reproducible.
class ForceSensorNoise {
 public:
  ForceSensorNoise(const vehicle::SensorSpec& spec, std::uint64_t corner)
      : sigma_(spec.force_noise), stream_(mix(mix(mix(spec.seed) ^ corner) ^ kChannel)) {
    if (!(spec.force_noise >= 0.0) || !std::isfinite(spec.force_noise)) {
      throw InputError("Sensor force_noise = " + std::to_string(spec.force_noise) +
                       " N must be a finite number >= 0.");
    }
  }
  double measure(double force) { return sigma_ > 0.0 ? force + sigma_ * stream_.next() : force; }

 private:
  static constexpr std::uint64_t kChannel = 2;  // 0: z_def, 1: z_s_ddot (SensorModel)
  static std::uint64_t mix(std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
  }
  double sigma_;
  vehicle::GaussianStream stream_;
};

// The columns of one corner, filled sample by sample.
struct CornerRecord {
  std::vector<double> z_def, zs_ddot, d_c, f_er, f_er_healthy, alpha, z_def_true, z_def_dot_true, zs_ddot_true, z_r;

  // The run's length is known: the columns are sized once and written by index (growing ten columns by
  // doubling cost a third of a short run's plant time, and push_back's capacity checks another 5 %).
  explicit CornerRecord(std::size_t n) {
    for (std::vector<double>* c : {&z_def, &zs_ddot, &d_c, &f_er, &f_er_healthy, &alpha, &z_def_true, &z_def_dot_true, &zs_ddot_true, &z_r}) {
      c->resize(n);
    }
  }

  void set(std::size_t k, const vehicle::CornerOutputs& truth, const vehicle::Measurement& measured, double measured_force,
           double duty, double fault, double road) {
    z_def[k] = measured.z_def;
    zs_ddot[k] = measured.zs_ddot;
    d_c[k] = duty;
    f_er[k] = measured_force;
    f_er_healthy[k] = truth.f_er;
    alpha[k] = fault;
    z_def_true[k] = truth.z_def;
    z_def_dot_true[k] = truth.z_def_dot;
    zs_ddot_true[k] = truth.zs_ddot;
    z_r[k] = road;
  }

  void moveInto(io::TimeSeries& series, const std::string& suffix) {
    series.add("z_def" + suffix, std::move(z_def));
    series.add("zs_ddot" + suffix, std::move(zs_ddot));
    series.add("d_c" + suffix, std::move(d_c));
    series.add("F_ER" + suffix, std::move(f_er));
    series.add("F_ER_healthy" + suffix, std::move(f_er_healthy));
    series.add("alpha" + suffix, std::move(alpha));
    series.add("z_def_true" + suffix, std::move(z_def_true));
    series.add("z_def_dot_true" + suffix, std::move(z_def_dot_true));
    series.add("zs_ddot_true" + suffix, std::move(zs_ddot_true));
    series.add("z_r" + suffix, std::move(z_r));
  }
};

std::size_t sampleCount(const Scenario& scenario) {
  return static_cast<std::size_t>(std::llround(scenario.duration / scenario.dt)) + 1;
}

void reportProgress(const SimulationOptions& options, std::size_t k, double t) {
  if (options.progress && k % 1000 == 0) options.progress(t);
}

// One corner: `Model` is vehicle::QuarterCar or vehicle::HystereticQuarterCar (same interface).
template <class Model>
io::TimeSeries simulateQuarterCar(const Scenario& scenario, const SimulationOptions& options, const Model& model) {
  using State = typename Model::State;
  const auto road = std::make_unique<detail::MemoRoad>(vehicle::makeRoad(scenario.road, scenario.duration));
  const vehicle::DutyCycleSignal pwm(scenario.pwm, scenario.duration);
  const vehicle::FaultProfile fault(scenario.fault);
  vehicle::SensorModel sensors(scenario.sensors);
  ForceSensorNoise force_sensor(scenario.sensors, 0);

  const std::size_t n = sampleCount(scenario);
  std::vector<double> time(n);
  CornerRecord record(n);
  State x = State::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * scenario.dt;
    const vehicle::CornerInputs held{road->height(t), pwm.at(t), fault.alpha(t)};
    const vehicle::CornerOutputs truth = model.outputs(x, held);
    record.set(k, truth, sensors.measure(truth.z_def, truth.zs_ddot), force_sensor.measure(truth.u_f), held.d_c,
               held.alpha, held.z_r);
    time[k] = t;
    auto inputs_at = [&](double tau) { return vehicle::CornerInputs{road->height(tau), held.d_c, held.alpha}; };
    if (k + 1 < n) vehicle::advancePlant(model, x, t, scenario.dt, inputs_at, options.integration);
    reportProgress(options, k, t);
  }
  io::TimeSeries series;
  series.source = scenario.source;
  series.add("t", std::move(time));
  record.moveInto(series, "");
  return series;
}

io::TimeSeries simulateQuarterCar(const Scenario& scenario, const SimulationOptions& options) {
  vehicle::VehicleParameters parameters = io::loadVehicle(scenario.vehicle);
  parameters.damper = plantDamper(parameters.damper, scenario.plant_damper);
  const bool nonlinear = scenario.plant == PlantModel::kQuarterCarNonlinear;
  if (scenario.plant_damper.model == PlantDamperSpec::Model::kBoucWen) {
    const vehicle::HystereticQuarterCar model(parameters, nonlinear, scenario.plant_damper.hysteresis);
    return simulateQuarterCar(scenario, options, model);
  }
  const vehicle::QuarterCar model(parameters, nonlinear);
  return simulateQuarterCar(scenario, options, model);
}

// `Model` is vehicle::FullVehicle or vehicle::HystereticFullVehicle (same interface).
template <class Model>
io::TimeSeries simulateFullVehicle(const Scenario& scenario, const SimulationOptions& options, const Model& model,
                                   double wheelbase) {
  using State = typename Model::State;
  const double span = scenario.duration + vehicle::largestCornerDelay(scenario.road, wheelbase);
  const auto road = std::make_unique<detail::MemoRoad>(vehicle::makeRoad(scenario.road, span));
  const std::array<vehicle::TrackInput, 4> tracks = vehicle::cornerInputs(*road, scenario.road, wheelbase);

  std::vector<vehicle::DutyCycleSignal> pwm;
  std::vector<vehicle::FaultProfile> faults;
  std::vector<vehicle::SensorModel> sensors;
  std::vector<ForceSensorNoise> force_sensors;
  for (std::size_t i = 0; i < vehicle::kCornerCount; ++i) {
    pwm.emplace_back(i < scenario.corner_pwm.size() ? scenario.corner_pwm[i] : scenario.pwm, scenario.duration);
    faults.emplace_back(i < scenario.corner_faults.size() ? scenario.corner_faults[i] : scenario.fault);
    sensors.emplace_back(scenario.sensors, i);  // independent noise per corner
    force_sensors.emplace_back(scenario.sensors, i);
  }

  const std::size_t n = sampleCount(scenario);
  std::vector<double> time(n);
  std::array<CornerRecord, 4> records{CornerRecord(n), CornerRecord(n), CornerRecord(n), CornerRecord(n)};
  State x = State::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * scenario.dt;
    vehicle::FullVehicleInputs held;
    for (std::size_t i = 0; i < vehicle::kCornerCount; ++i) {
      held.z_r[i] = tracks[i].heightAt(t);
      held.d_c[i] = pwm[i].at(t);
      held.alpha[i] = faults[i].alpha(t);
    }
    const auto truth = model.outputs(x, held);
    for (std::size_t i = 0; i < vehicle::kCornerCount; ++i) {
      records[i].set(k, truth[i], sensors[i].measure(truth[i].z_def, truth[i].zs_ddot),
                     force_sensors[i].measure(truth[i].u_f), held.d_c[i], held.alpha[i], held.z_r[i]);
    }
    time[k] = t;
    auto inputs_at = [&](double tau) {
      vehicle::FullVehicleInputs now = held;
      for (std::size_t i = 0; i < vehicle::kCornerCount; ++i) now.z_r[i] = tracks[i].heightAt(tau);
      return now;
    };
    if (k + 1 < n) vehicle::advancePlant(model, x, t, scenario.dt, inputs_at, options.integration);
    reportProgress(options, k, t);
  }
  io::TimeSeries series;
  series.source = scenario.source;
  series.add("t", std::move(time));
  for (std::size_t i = 0; i < vehicle::kCornerCount; ++i) records[i].moveInto(series, kCornerSuffixes[i]);
  return series;
}

io::TimeSeries simulateFullVehicle(const Scenario& scenario, const SimulationOptions& options) {
  vehicle::FullVehicleParameters parameters = io::loadFullVehicle(scenario.vehicle);
  for (vehicle::VehicleParameters& corner : parameters.corners) {
    corner.damper = plantDamper(corner.damper, scenario.plant_damper);
  }
  if (scenario.plant_damper.model == PlantDamperSpec::Model::kBoucWen) {
    const vehicle::HystereticFullVehicle model(parameters, scenario.plant_damper.hysteresis);
    return simulateFullVehicle(scenario, options, model, parameters.wheelbase);
  }
  const vehicle::FullVehicle model(parameters);
  return simulateFullVehicle(scenario, options, model, parameters.wheelbase);
}

}  // namespace

vehicle::DamperParameters plantDamper(const vehicle::DamperParameters& model, const PlantDamperSpec& spec) {
  const std::pair<double, const char*> scales[] = {{spec.k_nom_scale, "k_nom_scale"}, {spec.c_nom_scale, "c_nom_scale"},
                                                   {spec.tau_scale, "tau_scale"},     {spec.beta1_scale, "beta1_scale"},
                                                   {spec.beta2_scale, "beta2_scale"}};
  for (const auto& [scale, name] : scales) {
    if (!(scale > 0.0) || !std::isfinite(scale)) {
      throw InputError(std::string("Plant damper ") + name + " = " + std::to_string(scale) +
                       " must be a finite number > 0.");
    }
  }
  if (spec.force_max && !(*spec.force_max > 0.0)) {
    throw InputError("Plant damper force_max = " + std::to_string(*spec.force_max) + " N must be > 0 (or none).");
  }
  vehicle::DamperParameters plant = model;
  plant.k_nom *= spec.k_nom_scale;
  plant.c_nom *= spec.c_nom_scale;
  plant.tau *= spec.tau_scale;
  plant.beta1 *= spec.beta1_scale;
  plant.beta2 *= spec.beta2_scale;
  if (spec.force_max) plant.force_max = *spec.force_max;
  return plant;
}

io::TimeSeries simulatePlant(const Scenario& scenario, const SimulationOptions& options) {
  if (scenario.plant == PlantModel::kFullVehicle) return simulateFullVehicle(scenario, options);
  return simulateQuarterCar(scenario, options);
}

}  // namespace lpvfe::sim
