// Scenario files: parsing and validation of the docs/interfaces.md schema. See scenario_file.h.
#include "lpvfe/io/scenario_file.h"

#include <algorithm>
#include <filesystem>
#include <limits>
#include <string_view>
#include <vector>

#include "io/scenario_parse.h"
#include "io/toml_document.h"
#include "lpvfe/error.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/vehicle/full_vehicle_parameters.h"

namespace lpvfe::io {
namespace {

namespace fs = std::filesystem;
using detail::formatNumber;
using detail::NumberRule;
using detail::TomlTable;

// The largest sample time accepted. The wheel-hop mode of the Soben-car is about 37 Hz
// (sqrt((k_s + k_t) / m_us) / 2 pi) and a full-size car's is 10-15 Hz; at 100 Hz the estimator already
// has fewer than three samples per wheel-hop period, below which the discretised observer is meaningless.
constexpr double kMaxSampleTime = 0.01;

std::vector<std::string_view> with(std::vector<std::string_view> base, std::vector<std::string_view> extra) {
  base.insert(base.end(), extra.begin(), extra.end());
  return base;
}

// A data file named in the scenario, relative to the scenario file's directory; it must exist now, so the
// message can name the scenario key rather than fail later in the CSV reader.
std::string resolveDataFile(const TomlTable& table, std::string_view key) {
  const std::string name = table.string(key);
  if (name.empty()) table.fail(key, "must name a file, got an empty string");
  fs::path path(name);
  if (path.is_relative()) path = fs::path(table.file()).parent_path() / path;
  path = path.lexically_normal();
  std::error_code error;  // not the throwing overload: a name too long for the OS does not exist either
  if (!fs::is_regular_file(path, error)) {
    table.fail(key, "names the file '" + name + "', which does not exist (looked for '" + path.string() + "')");
  }
  return path.string();
}

vehicle::RoadSpec readRoad(const TomlTable& table) {
  using Kind = vehicle::RoadSpec::Kind;
  vehicle::RoadSpec road;
  const std::vector<std::string_view> common = {"kind", "speed", "right_track_scale", "right_track_delay"};
  switch (table.choice("kind", {"sine", "iso8608", "bump", "file"})) {
    case 0:
      road.kind = Kind::kSine;
      table.rejectUnknownKeys(with(common, {"amplitude", "frequency", "phase"}));
      road.amplitude = table.number("amplitude", road.amplitude, NumberRule::kNonNegative);
      road.frequency = table.number("frequency", road.frequency, NumberRule::kPositive);
      road.phase = table.number("phase", road.phase, NumberRule::kAny);
      break;
    case 1: {
      road.kind = Kind::kIso8608;
      table.rejectUnknownKeys(with(common, {"class", "seed", "n_min", "n_max", "geometric_scale"}));
      if (const auto road_class = table.optionalString("class")) {
        if (road_class->size() != 1 || (*road_class)[0] < 'A' || (*road_class)[0] > 'H') {
          table.fail("class", "must be one of the ISO 8608 classes A, B, C, D, E, F, G, H, got '" + *road_class + "'");
        }
        road.iso_class = (*road_class)[0];
      }
      road.seed = table.unsignedInteger("seed", road.seed);
      road.iso_n_min = table.number("n_min", road.iso_n_min, NumberRule::kPositive);
      road.iso_n_max = table.number("n_max", road.iso_n_max, NumberRule::kPositive);
      road.iso_geometric_scale = table.number("geometric_scale", road.iso_geometric_scale, NumberRule::kPositive);
      if (road.iso_geometric_scale > 1.0) {
        table.fail("geometric_scale", "must lie in (0, 1] (0.2 for a 1/5-scale car), got " + formatNumber(road.iso_geometric_scale));
      }
      if (road.iso_n_max <= road.iso_n_min) {
        table.fail("n_max", "must be greater than n_min (" + formatNumber(road.iso_n_min) + " cycles/m), got " +
                                formatNumber(road.iso_n_max));
      }
      break;
    }
    case 2:
      road.kind = Kind::kBump;
      table.rejectUnknownKeys(with(common, {"height", "length", "time"}));
      road.bump_height = table.number("height", road.bump_height, NumberRule::kAny);  // < 0: a pothole
      road.bump_length = table.number("length", road.bump_length, NumberRule::kPositive);
      road.bump_time = table.number("time", road.bump_time, NumberRule::kNonNegative);
      break;
    default:
      road.kind = Kind::kFile;
      table.rejectUnknownKeys(with(common, {"file"}));
      road.file = resolveDataFile(table, "file");
      break;
  }
  road.speed = table.number("speed", road.speed, NumberRule::kPositive);
  road.right_track_scale = table.number("right_track_scale", road.right_track_scale, NumberRule::kAny);
  road.right_track_delay = table.number("right_track_delay", road.right_track_delay, NumberRule::kNonNegative);
  return road;
}

// [pwm] kind = "random": a random staircase (vehicle/pwm.h). min, max, hold_min, hold_max are required (a
// random profile whose range is a silent default would hide what the run tested); seed defaults to 1.
vehicle::PwmSpec readRandomPwm(const TomlTable& table) {
  table.rejectUnknownKeys({"kind", "min", "max", "hold_min", "hold_max", "seed"});
  vehicle::PwmSpec pwm;
  pwm.kind = vehicle::PwmSpec::Kind::kRandom;
  pwm.random_min = table.number("min", NumberRule::kFraction);
  pwm.random_max = table.number("max", NumberRule::kFraction);
  if (pwm.random_max < pwm.random_min) {
    table.fail("max", "must not be below min (" + formatNumber(pwm.random_min) + "), got " +
                          formatNumber(pwm.random_max));
  }
  pwm.hold_min = table.number("hold_min", NumberRule::kPositive);
  pwm.hold_max = table.number("hold_max", NumberRule::kPositive);
  if (pwm.hold_max < pwm.hold_min) {
    table.fail("hold_max", "must not be below hold_min (" + formatNumber(pwm.hold_min) + " s), got " +
                               formatNumber(pwm.hold_max));
  }
  pwm.seed = table.unsignedInteger("seed", pwm.seed);
  return pwm;
}

vehicle::PwmSpec readPwm(const TomlTable& table) {
  using Kind = vehicle::PwmSpec::Kind;
  // `kind` is optional for the three original forms (the key present says which); "random" needs it.
  if (table.contains("kind")) {
    const std::size_t kind = table.choice("kind", {"constant", "steps", "file", "random"});
    if (kind == 3) return readRandomPwm(table);
    const std::string_view names[] = {"constant", "steps", "file"};
    if (!table.contains(names[kind])) {
      table.fail("kind", "is \"" + std::string(names[kind]) + "\" but the key '" + table.keyPath(names[kind]) +
                             "' is missing");
    }
  }
  table.rejectUnknownKeys({"kind", "constant", "steps", "file"});
  const int given = int(table.contains("constant")) + int(table.contains("steps")) + int(table.contains("file"));
  if (given != 1) {
    table.failFile("[" + table.path() + "] must give exactly one of 'constant', 'steps' or 'file', got " +
                   std::to_string(given));
  }
  vehicle::PwmSpec pwm;
  if (table.contains("constant")) {
    pwm.kind = Kind::kConstant;
    pwm.constant = table.number("constant", NumberRule::kFraction);
  } else if (table.contains("file")) {
    pwm.kind = Kind::kFile;
    pwm.file = resolveDataFile(table, "file");
  } else {
    pwm.kind = Kind::kSteps;
    const std::vector<std::vector<double>> rows = *table.optionalNumberRows("steps");
    if (rows.empty()) table.fail("steps", "must hold at least one [time, duty] pair, got an empty array");
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const std::string entry = "entry " + std::to_string(i + 1);
      if (rows[i].size() != 2) {
        table.fail("steps", entry + " must be a [time, duty] pair, got " + std::to_string(rows[i].size()) +
                                " numbers");
      }
      const double time = rows[i][0];
      const double duty = rows[i][1];
      if (time < 0.0) table.fail("steps", entry + " has a negative time " + formatNumber(time));
      if (duty < 0.0 || duty > 1.0) {
        table.fail("steps", entry + " has duty cycle " + formatNumber(duty) +
                                "; duty cycles are fractions in [0, 1], not percentages");
      }
      if (i > 0 && time <= rows[i - 1][0]) {
        table.fail("steps", "must be sorted by strictly increasing time, but " + entry + " (t = " +
                                formatNumber(time) + ") does not come after t = " + formatNumber(rows[i - 1][0]));
      }
      pwm.steps.emplace_back(time, duty);
    }
  }
  return pwm;
}

vehicle::FaultSpec readFault(const TomlTable& table) {
  using Kind = vehicle::FaultSpec::Kind;
  vehicle::FaultSpec fault;
  switch (table.choice("kind", {"none", "step", "ramp", "first-order", "file", "intermittent"})) {
    case 0:
      fault.kind = Kind::kNone;
      table.rejectUnknownKeys({"kind"});
      break;
    case 1:
      fault.kind = Kind::kStep;
      table.rejectUnknownKeys({"kind", "t_start", "alpha_end"});
      fault.t_start = table.number("t_start", NumberRule::kNonNegative);
      fault.alpha_end = table.number("alpha_end", NumberRule::kFraction);
      break;
    case 2:
      fault.kind = Kind::kRamp;
      table.rejectUnknownKeys({"kind", "t_start", "t_end", "alpha_end"});
      fault.t_start = table.number("t_start", NumberRule::kNonNegative);
      fault.t_end = table.number("t_end", NumberRule::kNonNegative);
      fault.alpha_end = table.number("alpha_end", NumberRule::kFraction);
      if (fault.t_end <= fault.t_start) {
        table.fail("t_end", "must be greater than t_start (" + formatNumber(fault.t_start) + "), got " +
                                formatNumber(fault.t_end));
      }
      break;
    case 3:
      fault.kind = Kind::kFirstOrder;
      table.rejectUnknownKeys({"kind", "t_start", "alpha_end", "time_constant"});
      fault.t_start = table.number("t_start", NumberRule::kNonNegative);
      fault.alpha_end = table.number("alpha_end", NumberRule::kFraction);
      fault.time_constant = table.number("time_constant", NumberRule::kPositive);
      break;
    case 4:
      fault.kind = Kind::kFile;
      table.rejectUnknownKeys({"kind", "file"});
      fault.file = resolveDataFile(table, "file");
      break;
    default:
      fault.kind = Kind::kIntermittent;
      table.rejectUnknownKeys({"kind", "t_start", "alpha_end", "on_time", "off_time"});
      fault.t_start = table.number("t_start", NumberRule::kNonNegative);
      fault.alpha_end = table.number("alpha_end", NumberRule::kFraction);
      fault.on_time = table.number("on_time", NumberRule::kPositive);
      fault.off_time = table.number("off_time", NumberRule::kPositive);
      break;
  }
  return fault;
}

vehicle::SensorSpec readSensors(const TomlTable& table) {
  table.rejectUnknownKeys(
      {"z_def_noise", "zs_ddot_noise", "z_def_quantum", "zs_ddot_quantum", "force_noise", "seed"});
  vehicle::SensorSpec sensors;
  sensors.z_def_noise = table.number("z_def_noise", sensors.z_def_noise, NumberRule::kNonNegative);
  sensors.zs_ddot_noise = table.number("zs_ddot_noise", sensors.zs_ddot_noise, NumberRule::kNonNegative);
  sensors.z_def_quantum = table.number("z_def_quantum", sensors.z_def_quantum, NumberRule::kNonNegative);
  sensors.zs_ddot_quantum = table.number("zs_ddot_quantum", sensors.zs_ddot_quantum, NumberRule::kNonNegative);
  sensors.force_noise = table.number("force_noise", sensors.force_noise, NumberRule::kNonNegative);
  sensors.seed = table.unsignedInteger("seed", sensors.seed);
  return sensors;
}

std::vector<std::string> readEstimators(const TomlTable& table) {
  table.rejectUnknownKeys({"run"});
  const std::vector<std::string_view> known = {"lpv", "smo", "ekf", "lti"};
  const auto names = table.optionalStringArray("run");
  if (!names) return io::Scenario{}.estimators;
  for (std::size_t i = 0; i < names->size(); ++i) {
    const std::string& name = (*names)[i];
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      table.fail("run", "names the unknown estimator '" + name + "'; known estimators: lpv, smo, ekf, lti");
    }
    if (std::find(names->begin(), names->begin() + static_cast<std::ptrdiff_t>(i), name) !=
        names->begin() + static_cast<std::ptrdiff_t>(i)) {
      table.fail("run", "names the estimator '" + name + "' twice");
    }
  }
  return *names;
}

std::array<double, 2> readMetricsWindow(const TomlTable& table, double duration) {
  table.rejectUnknownKeys({"window"});
  const auto window = table.optionalNumberArray("window");
  if (!window) return {std::min(5.0, duration / 4.0), duration};
  if (window->size() != 2) {
    table.fail("window", "must be a [start, end] pair, got " + std::to_string(window->size()) + " numbers");
  }
  const double start = (*window)[0];
  const double end = (*window)[1];
  if (start < 0.0 || end > duration || start >= end) {
    table.fail("window", "must satisfy 0 <= start < end <= duration (" + formatNumber(duration) + "), got [" +
                             formatNumber(start) + ", " + formatNumber(end) + "]");
  }
  return {start, end};
}

// [plant] damper_model, [plant.damper], [plant.hysteresis]: how the plant's dampers differ from the vehicle
// file's (io::PlantDamperSpec).
io::PlantDamperSpec readPlantDamper(const TomlTable& plant) {
  using Model = io::PlantDamperSpec::Model;
  io::PlantDamperSpec spec;
  if (plant.contains("damper_model")) {
    spec.model = plant.choice("damper_model", {"er", "bouc-wen"}) == 0 ? Model::kEr : Model::kBoucWen;
  }
  if (const auto damper = plant.optionalTable("damper")) {
    damper->rejectUnknownKeys({"k_nom_scale", "c_nom_scale", "tau_scale", "beta1_scale", "beta2_scale", "force_max"});
    spec.k_nom_scale = damper->number("k_nom_scale", spec.k_nom_scale, NumberRule::kPositive);
    spec.c_nom_scale = damper->number("c_nom_scale", spec.c_nom_scale, NumberRule::kPositive);
    spec.tau_scale = damper->number("tau_scale", spec.tau_scale, NumberRule::kPositive);
    spec.beta1_scale = damper->number("beta1_scale", spec.beta1_scale, NumberRule::kPositive);
    spec.beta2_scale = damper->number("beta2_scale", spec.beta2_scale, NumberRule::kPositive);
    if (damper->contains("force_max")) {
      spec.force_max = damper->limitOrNone("force_max", std::numeric_limits<double>::infinity());
    }
  }
  if (const auto hysteresis = plant.optionalTable("hysteresis")) {
    if (spec.model != Model::kBoucWen) {
      plant.fail("hysteresis", "is only meaningful with plant.damper_model = \"bouc-wen\" (the ER model has no "
                               "hysteresis)");
    }
    vehicle::HysteresisParameters& h = spec.hysteresis;
    hysteresis->rejectUnknownKeys({"x0", "n", "beta", "gamma"});
    h.x0 = hysteresis->number("x0", h.x0, NumberRule::kPositive);
    h.n = hysteresis->number("n", h.n, NumberRule::kPositive);
    if (h.n < 1.0) hysteresis->fail("n", "must be at least 1, got " + formatNumber(h.n));
    h.beta = hysteresis->number("beta", h.beta, NumberRule::kPositive);
    h.gamma = hysteresis->number("gamma", h.gamma, NumberRule::kAny);
    if (!(h.gamma > -h.beta && h.gamma <= h.beta)) {
      hysteresis->fail("gamma", "must satisfy -beta < gamma <= beta (beta = " + formatNumber(h.beta) + "), got " +
                                    formatNumber(h.gamma));
    }
  }
  return spec;
}

// Per-corner overrides: each a complete [fault] / [pwm] table; the others keep the global one.
void readCorners(const TomlTable& table, io::Scenario& scenario) {
  if (scenario.plant != io::PlantModel::kFullVehicle) {
    table.failFile("[corners] is only meaningful for plant.model = \"full-vehicle\"; a quarter-car has one "
                   "corner: use [fault] and [pwm]");
  }
  table.rejectUnknownKeys(std::vector<std::string_view>(vehicle::kCornerNames.begin(), vehicle::kCornerNames.end()));
  std::vector<vehicle::FaultSpec> faults(vehicle::kCornerCount, scenario.fault);
  std::vector<vehicle::PwmSpec> pwms(vehicle::kCornerCount, scenario.pwm);
  bool any_fault = false;
  bool any_pwm = false;
  for (int i = 0; i < vehicle::kCornerCount; ++i) {
    const auto corner = table.optionalTable(vehicle::kCornerNames[i]);
    if (!corner) continue;
    corner->rejectUnknownKeys({"fault", "pwm"});
    if (const auto fault = corner->optionalTable("fault")) {
      faults[i] = readFault(*fault);
      any_fault = true;
    }
    if (const auto pwm = corner->optionalTable("pwm")) {
      pwms[i] = readPwm(*pwm);
      any_pwm = true;
    }
  }
  if (any_fault) scenario.corner_faults = std::move(faults);
  if (any_pwm) scenario.corner_pwm = std::move(pwms);
}

// [control] (docs/control.md): every key optional; the defaults are io::ControlSpec's.
io::ControlSpec readControl(const TomlTable& table) {
  table.rejectUnknownKeys({"law", "soft_duty", "hard_duty", "c_sky", "c_ground", "hybrid_sigma", "crossover_hz",
                           "velocity_leak_time", "rate_cutoff_hz", "fault_tolerant", "alpha_floor", "travel_limit"});
  io::ControlSpec c;
  if (table.contains("law")) {
    const io::ControlLaw laws[] = {io::ControlLaw::kPassiveSoft, io::ControlLaw::kPassiveHard,
                                    io::ControlLaw::kSkyhook,     io::ControlLaw::kGroundhook,
                                    io::ControlLaw::kHybrid,      io::ControlLaw::kSkyhookAdd};
    c.law = laws[table.choice("law", {"passive_soft", "passive_hard", "skyhook", "groundhook", "hybrid", "sh_add"})];
  }
  c.soft_duty = table.number("soft_duty", c.soft_duty, NumberRule::kFraction);
  c.hard_duty = table.number("hard_duty", c.hard_duty, NumberRule::kFraction);
  if (c.hard_duty < c.soft_duty) {
    table.fail("hard_duty", "must not be below soft_duty (" + formatNumber(c.soft_duty) + "), got " + formatNumber(c.hard_duty));
  }
  c.c_sky = table.number("c_sky", c.c_sky, NumberRule::kNonNegative);
  c.c_ground = table.number("c_ground", c.c_ground, NumberRule::kNonNegative);
  c.hybrid_sigma = table.number("hybrid_sigma", c.hybrid_sigma, NumberRule::kFraction);
  c.crossover_hz = table.number("crossover_hz", c.crossover_hz, NumberRule::kPositive);
  c.velocity_leak_time = table.number("velocity_leak_time", c.velocity_leak_time, NumberRule::kPositive);
  c.rate_cutoff_hz = table.number("rate_cutoff_hz", c.rate_cutoff_hz, NumberRule::kPositive);
  c.fault_tolerant = table.boolean("fault_tolerant", c.fault_tolerant);
  c.alpha_floor = table.number("alpha_floor", c.alpha_floor, NumberRule::kFraction);
  if (c.alpha_floor == 0.0) table.fail("alpha_floor", "must be > 0 (the tolerant mapping divides by it), got 0");
  c.travel_limit = table.number("travel_limit", c.travel_limit, NumberRule::kPositive);
  return c;
}

}  // namespace

io::Scenario loadScenario(const std::string& path) { return detail::parseScenario(TomlTable::parseFile(path)); }

io::Scenario detail::parseScenario(const TomlTable& root) {
  const std::string& path = root.file();
  root.rejectUnknownKeys({"duration", "dt", "vehicle", "plant", "road", "pwm", "fault", "corners", "sensors",
                          "observer", "estimators", "metrics", "control"});
  io::Scenario scenario;
  scenario.source = path;

  scenario.duration = root.number("duration", NumberRule::kPositive);
  scenario.dt = root.number("dt", NumberRule::kPositive);
  if (scenario.dt > scenario.duration) {
    root.fail("dt", "must not exceed duration (" + formatNumber(scenario.duration) + "), got " +
                        formatNumber(scenario.dt));
  }
  if (scenario.dt > kMaxSampleTime) {
    root.fail("dt", "must be at most 0.01 s so the wheel-hop mode (about 37 Hz for the Soben-car) is sampled "
                    "at least a few times per period, got " + formatNumber(scenario.dt));
  }

  const std::string vehicle_name = root.optionalString("vehicle").value_or(scenario.vehicle);
  try {
    scenario.vehicle = resolveVehicle(vehicle_name, path);
  } catch (const InputError& error) {
    root.fail("vehicle", std::string("cannot be resolved: ") + error.what());
  }

  const auto plant = root.optionalTable("plant");
  if (!plant) root.failFile("missing required key 'plant.model'");
  plant->rejectUnknownKeys({"model", "damper_model", "damper", "hysteresis"});
  const io::PlantModel models[] = {io::PlantModel::kQuarterCarLinear, io::PlantModel::kQuarterCarNonlinear,
                                    io::PlantModel::kFullVehicle};
  scenario.plant = models[plant->choice("model", {"quarter-car-linear", "quarter-car-nonlinear", "full-vehicle"})];
  scenario.plant_damper = readPlantDamper(*plant);

  const auto road = root.optionalTable("road");
  if (!road) root.failFile("missing required key 'road.kind'");
  scenario.road = readRoad(*road);

  if (const auto pwm = root.optionalTable("pwm")) scenario.pwm = readPwm(*pwm);
  if (const auto fault = root.optionalTable("fault")) scenario.fault = readFault(*fault);
  if (const auto corners = root.optionalTable("corners")) readCorners(*corners, scenario);
  // An intermittent fault's last change is the last transition of the run (fault_profile.h).
  scenario.fault.horizon = scenario.duration;
  for (vehicle::FaultSpec& fault : scenario.corner_faults) fault.horizon = scenario.duration;
  if (const auto sensors = root.optionalTable("sensors")) scenario.sensors = readSensors(*sensors);
  if (const auto observer = root.optionalTable("observer")) {
    observer->rejectUnknownKeys({"road_frequency_error"});
    scenario.road_frequency_error =
        observer->number("road_frequency_error", scenario.road_frequency_error, NumberRule::kAny);
    if (scenario.road_frequency_error <= -1.0) {
      observer->fail("road_frequency_error", "must be greater than -1 (the observer's road frequency is "
                                             "f (1 + error) and must stay positive), got " +
                                                 formatNumber(scenario.road_frequency_error));
    }
  }
  if (const auto estimators = root.optionalTable("estimators")) scenario.estimators = readEstimators(*estimators);
  if (const auto control = root.optionalTable("control")) scenario.control = readControl(*control);
  const auto metrics = root.optionalTable("metrics");
  scenario.metrics_window = metrics ? readMetricsWindow(*metrics, scenario.duration)
                                    : std::array<double, 2>{std::min(5.0, scenario.duration / 4.0), scenario.duration};
  return scenario;
}

}  // namespace lpvfe::io
