// Scenario files: parsing and validation of the DESIGN.md section 4 schema. See scenario_file.h.
#include "lpvfe/io/scenario_file.h"

#include <algorithm>
#include <filesystem>
#include <string_view>
#include <vector>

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
  if (!fs::is_regular_file(path)) {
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
      table.rejectUnknownKeys(with(common, {"class", "seed", "n_min", "n_max"}));
      if (const auto road_class = table.optionalString("class")) {
        if (road_class->size() != 1 || (*road_class)[0] < 'A' || (*road_class)[0] > 'H') {
          table.fail("class", "must be one of the ISO 8608 classes A, B, C, D, E, F, G, H, got '" + *road_class + "'");
        }
        road.iso_class = (*road_class)[0];
      }
      road.seed = table.unsignedInteger("seed", road.seed);
      road.iso_n_min = table.number("n_min", road.iso_n_min, NumberRule::kPositive);
      road.iso_n_max = table.number("n_max", road.iso_n_max, NumberRule::kPositive);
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

vehicle::PwmSpec readPwm(const TomlTable& table) {
  using Kind = vehicle::PwmSpec::Kind;
  table.rejectUnknownKeys({"constant", "steps", "file"});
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
  switch (table.choice("kind", {"none", "step", "ramp", "first-order", "file"})) {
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
    default:
      fault.kind = Kind::kFile;
      table.rejectUnknownKeys({"kind", "file"});
      fault.file = resolveDataFile(table, "file");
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
  if (!names) return sim::Scenario{}.estimators;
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

// Per-corner overrides: each a complete [fault] / [pwm] table; the others keep the global one.
void readCorners(const TomlTable& table, sim::Scenario& scenario) {
  if (scenario.plant != sim::PlantModel::kFullVehicle) {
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

}  // namespace

sim::Scenario loadScenario(const std::string& path) {
  const TomlTable root = TomlTable::parseFile(path);
  root.rejectUnknownKeys({"duration", "dt", "vehicle", "plant", "road", "pwm", "fault", "corners", "sensors",
                          "observer", "estimators", "metrics"});
  sim::Scenario scenario;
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
  plant->rejectUnknownKeys({"model"});
  const sim::PlantModel models[] = {sim::PlantModel::kQuarterCarLinear, sim::PlantModel::kQuarterCarNonlinear,
                                    sim::PlantModel::kFullVehicle};
  scenario.plant = models[plant->choice("model", {"quarter-car-linear", "quarter-car-nonlinear", "full-vehicle"})];

  const auto road = root.optionalTable("road");
  if (!road) root.failFile("missing required key 'road.kind'");
  scenario.road = readRoad(*road);

  if (const auto pwm = root.optionalTable("pwm")) scenario.pwm = readPwm(*pwm);
  if (const auto fault = root.optionalTable("fault")) scenario.fault = readFault(*fault);
  if (const auto corners = root.optionalTable("corners")) readCorners(*corners, scenario);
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
  const auto metrics = root.optionalTable("metrics");
  scenario.metrics_window = metrics ? readMetricsWindow(*metrics, scenario.duration)
                                    : std::array<double, 2>{std::min(5.0, scenario.duration / 4.0), scenario.duration};
  return scenario;
}

}  // namespace lpvfe::io
