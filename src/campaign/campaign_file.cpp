#include "lpvfe/campaign/campaign_file.h"

#include <algorithm>
#include <iomanip>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "io/scenario_parse.h"
#include "io/toml_document.h"
#include "lpvfe/campaign/sampling.h"
#include "lpvfe/error.h"
#include "lpvfe/estimation/fault_alarm.h"
#include "lpvfe/io/scenario_file.h"
#include "lpvfe/sim/scenario.h"
#include "lpvfe/vehicle/pwm.h"
#include "lpvfe/vehicle/road.h"

namespace lpvfe::campaign {
namespace {

namespace fs = std::filesystem;
using io::detail::NumberRule;
using io::detail::TomlTable;

// kFinite: any finite number (an offset); kPath: a file, relative to the campaign file (grid only, like kText).
enum class Rule { kPositive, kNonNegative, kFraction, kText, kFinite, kPath };

struct FactorInfo {
  std::string_view group, key;
  Rule rule;
  std::vector<std::string_view> choices;  // kText: the values allowed
};

// The order is the order of application (road.class before road.speed, fault.kind before fault.size) and
// fixes each factor's stream of draws (its index + 1): adding a factor at the end changes no other draw.
const std::vector<FactorInfo>& factorTable() {
  static const std::vector<FactorInfo> table = {
      {"damper", "k_nom_scale", Rule::kPositive, {}},
      {"damper", "c_nom_scale", Rule::kPositive, {}},
      {"damper", "tau_scale", Rule::kPositive, {}},
      {"damper", "beta1_scale", Rule::kPositive, {}},
      {"damper", "beta2_scale", Rule::kPositive, {}},
      {"damper", "force_max", Rule::kPositive, {}},
      {"damper", "model", Rule::kText, {"er", "bouc-wen"}},
      {"road", "class", Rule::kText, {"A", "B", "C", "D", "E", "F", "G", "H"}},
      {"road", "speed", Rule::kPositive, {}},
      {"road", "frequency", Rule::kPositive, {}},
      {"road", "amplitude", Rule::kPositive, {}},
      {"fault", "kind", Rule::kText, {"none", "step", "ramp", "intermittent"}},
      {"fault", "size", Rule::kFraction, {}},
      {"fault", "onset", Rule::kNonNegative, {}},
      {"sensors", "noise_scale", Rule::kPositive, {}},
      // Added after the first campaigns: at the end, so that no earlier factor's stream of draws moves.
      {"sensors", "z_def_offset", Rule::kFinite, {}},       // m, added to every z_def sample
      {"sensors", "zs_ddot_offset", Rule::kFinite, {}},     // m/s^2, added to every z_s'' sample
      {"sensors", "sample_rate_scale", Rule::kPositive, {}},  // a factor on the base's sample rate 1/dt
      {"road", "file", Rule::kPath, {}},                    // a road file (t, z_r): a file road
      {"duty", "constant", Rule::kFraction, {}},            // a constant duty cycle
      {"duty", "file", Rule::kPath, {}},                    // a duty profile file (t, d_c)
  };
  return table;
}

// Streams of the scenario seeds drawn with vary_seeds (beyond the factors' streams).
constexpr std::uint64_t kRoadSeedStream = 1000, kSensorSeedStream = 1001, kPwmSeedStream = 1002;

std::string fullName(const FactorInfo& f) { return std::string(f.group) + "." + std::string(f.key); }

std::string relativeTo(const TomlTable& table, const std::string& name, std::string_view key) {
  fs::path path(name);
  if (path.is_relative()) path = fs::path(table.file()).parent_path() / path;
  path = path.lexically_normal();
  std::error_code error;  // not the throwing overload: a name too long for the OS does not exist either
  if (!fs::is_regular_file(path, error)) table.fail(key, "names '" + name + "', which does not exist (looked for '" + path.string() + "')");
  return path.string();
}

void checkNumber(const TomlTable& table, std::string_view key, Rule rule, double value, const std::string& what) {
  const bool ok = !std::isfinite(value)        ? false
                  : rule == Rule::kPositive    ? value > 0.0
                  : rule == Rule::kNonNegative ? value >= 0.0
                  : rule == Rule::kFinite      ? true
                                               : value >= 0.0 && value <= 1.0;
  if (!ok) {
    const char* need = rule == Rule::kPositive ? "> 0" : rule == Rule::kNonNegative ? ">= 0" : rule == Rule::kFinite ? "finite" : "in [0, 1]";
    table.fail(key, what + " must be " + std::string(need) + ", got " + io::detail::formatNumber(value));
  }
}

// A road or duty file of the grid, read once now: a bad file stops the campaign before any case runs.
void checkSignalFile(const TomlTable& table, const FactorInfo& f, const std::string& path) {
  try {
    if (f.group == "road") {
      vehicle::RoadSpec road;
      road.kind = vehicle::RoadSpec::Kind::kFile;
      road.file = path;
      vehicle::makeRoad(road);
    } else {
      vehicle::PwmSpec pwm;
      pwm.kind = vehicle::PwmSpec::Kind::kFile;
      pwm.file = path;
      const vehicle::DutyCycleSignal check(pwm, 1.0);
    }
  } catch (const InputError& e) {
    table.fail(f.key, "names a file that cannot be used: " + std::string(e.what()));
  }
}

// Every group table's keys must be factors of that group: a typo must not be a silently ignored factor.
void rejectUnknownFactors(const TomlTable& section) {
  std::vector<std::string_view> groups;
  for (const FactorInfo& f : factorTable()) {
    if (std::find(groups.begin(), groups.end(), f.group) == groups.end()) groups.push_back(f.group);
  }
  section.rejectUnknownKeys(groups);
  for (const std::string_view group : groups) {
    const auto table = section.optionalTable(group);
    if (!table) continue;
    std::vector<std::string_view> keys;
    for (const FactorInfo& f : factorTable()) {
      if (f.group == group) keys.push_back(f.key);
    }
    table->rejectUnknownKeys(keys);
  }
}

std::vector<GridFactor> readGrid(const TomlTable& grid) {
  rejectUnknownFactors(grid);
  std::vector<GridFactor> factors;
  for (const FactorInfo& f : factorTable()) {
    const auto group = grid.optionalTable(f.group);
    if (!group || !group->contains(f.key)) continue;
    GridFactor factor;
    factor.name = fullName(f);
    if (f.rule == Rule::kPath) {
      const std::vector<std::string> paths = *group->optionalStringArray(f.key);
      for (const std::string& text : paths) {
        checkSignalFile(*group, f, relativeTo(*group, text, f.key));  // readable now, before any case runs
        if (text.find_first_of(",\"\n\r") != std::string::npos) group->fail(f.key, "has '" + text + "': a file name for the tables may not hold a comma, a quote or a line break");
        factor.values.push_back(FactorValue{true, 0.0, text});
      }
    } else if (f.rule == Rule::kText) {
      const std::vector<std::string> texts = *group->optionalStringArray(f.key);
      for (const std::string& text : texts) {
        if (std::find(f.choices.begin(), f.choices.end(), text) == f.choices.end()) {
          std::string known;
          for (const std::string_view c : f.choices) {
            if (!known.empty()) known.append(", ");
            known.append(c);
          }
          group->fail(f.key, "has '" + text + "'; expected one of " + known);
        }
        factor.values.push_back(FactorValue{true, 0.0, text});
      }
    } else {
      const std::vector<double> numbers = *group->optionalNumberArray(f.key);
      for (const double value : numbers) {
        checkNumber(*group, f.key, f.rule, value, "every value");
        factor.values.push_back(FactorValue{false, value, {}});
      }
    }
    if (factor.values.empty()) group->fail(f.key, "is an empty range: give at least one value");
    for (std::size_t i = 0; i < factor.values.size(); ++i) {
      for (std::size_t j = 0; j < i; ++j) {
        if (factor.values[i].toString() == factor.values[j].toString()) {
          group->fail(f.key, "lists " + factor.values[i].toString() + " twice: a grid has every combination once");
        }
      }
    }
    factors.push_back(std::move(factor));
  }
  return factors;
}

std::vector<RandomFactor> readRandom(const TomlTable& random) {
  rejectUnknownFactors(random);
  std::vector<RandomFactor> factors;
  for (std::size_t index = 0; index < factorTable().size(); ++index) {
    const FactorInfo& f = factorTable()[index];
    const auto group = random.optionalTable(f.group);
    if (!group || !group->contains(f.key)) continue;
    if (f.rule == Rule::kText || f.rule == Rule::kPath) group->fail(f.key, "takes a list of values: give it in [grid], not [random]");
    const TomlTable spec = group->table(f.key);
    spec.rejectUnknownKeys({"distribution", "min", "max", "mean", "sd", "median", "sigma", "per_corner"});
    if (spec.boolean("per_corner", false)) {
      spec.fail("per_corner", "is not supported yet: the campaign runs quarter-car plants (one corner, stress/stress_case.h), so there is no other corner to draw for");
    }
    RandomFactor factor;
    factor.name = fullName(f);
    factor.stream = index + 1;
    const std::size_t kind = spec.choice("distribution", {"uniform", "normal", "lognormal"});
    if (kind == 0) {
      spec.rejectUnknownKeys({"distribution", "min", "max", "per_corner"});
      factor.distribution = Distribution::kUniform;
      factor.a = spec.number("min");
      factor.b = spec.number("max");
      if (!(factor.b > factor.a)) {
        spec.fail("max", "must be above min (" + io::detail::formatNumber(factor.a) + "): the range [min, max] is empty");
      }
      checkNumber(spec, "min", f.rule, factor.a, "the range's lower end");
      checkNumber(spec, "max", f.rule, factor.b, "the range's upper end");
    } else if (kind == 1) {
      spec.rejectUnknownKeys({"distribution", "mean", "sd", "per_corner"});
      factor.distribution = Distribution::kNormal;
      factor.a = spec.number("mean");
      factor.b = spec.number("sd");
      if (factor.b < 0.0) spec.fail("sd", "is a spread and must be >= 0, got " + io::detail::formatNumber(factor.b));
      checkNumber(spec, "mean", f.rule, factor.a, "the mean");
    } else {
      spec.rejectUnknownKeys({"distribution", "median", "sigma", "per_corner"});
      factor.distribution = Distribution::kLogNormal;
      factor.a = spec.number("median");
      factor.b = spec.number("sigma");
      if (!(factor.a > 0.0)) spec.fail("median", "must be > 0 (a log-normal value is positive), got " + io::detail::formatNumber(factor.a));
      if (factor.b < 0.0) spec.fail("sigma", "is a spread and must be >= 0, got " + io::detail::formatNumber(factor.b));
      checkNumber(spec, "median", f.rule, factor.a, "the median");
    }
    factors.push_back(factor);
  }
  return factors;
}

// Lays one factor's value over a case's drive.
// `dir`: the campaign file's directory, which file factors are relative to.
void applyFactor(sim::Scenario& s, const std::string& name, const FactorValue& v, double ramp_length, const fs::path& dir) {
  sim::PlantDamperSpec& d = s.plant_damper;
  if (name == "damper.k_nom_scale") d.k_nom_scale = v.number;
  else if (name == "damper.c_nom_scale") d.c_nom_scale = v.number;
  else if (name == "damper.tau_scale") d.tau_scale = v.number;
  else if (name == "damper.beta1_scale") d.beta1_scale = v.number;
  else if (name == "damper.beta2_scale") d.beta2_scale = v.number;
  else if (name == "damper.force_max") d.force_max = v.number;
  else if (name == "damper.model") d.model = v.text == "er" ? sim::PlantDamperSpec::Model::kEr : sim::PlantDamperSpec::Model::kBoucWen;
  else if (name == "road.class") {
    s.road.kind = vehicle::RoadSpec::Kind::kIso8608;
    s.road.iso_class = v.text.at(0);
  } else if (name == "road.speed") s.road.speed = v.number;
  else if (name == "road.frequency") {
    s.road.kind = vehicle::RoadSpec::Kind::kSine;
    s.road.frequency = v.number;
  } else if (name == "road.amplitude") s.road.amplitude = v.number;
  else if (name == "fault.kind") {
    using K = vehicle::FaultSpec::Kind;
    s.fault.kind = v.text == "none" ? K::kNone : v.text == "step" ? K::kStep : v.text == "ramp" ? K::kRamp : K::kIntermittent;
    if (s.fault.kind != K::kNone && s.fault.alpha_end >= 1.0) s.fault.alpha_end = 0.7;  // a fault must lose something
  } else if (name == "fault.size") {
    s.fault.alpha_end = 1.0 - v.number;
    if (v.number == 0.0) s.fault.kind = vehicle::FaultSpec::Kind::kNone;
    else if (s.fault.kind == vehicle::FaultSpec::Kind::kNone) s.fault.kind = vehicle::FaultSpec::Kind::kStep;
  } else if (name == "fault.onset") s.fault.t_start = v.number;
  else if (name == "sensors.noise_scale") {
    s.sensors.z_def_noise *= v.number;
    s.sensors.zs_ddot_noise *= v.number;
  } else if (name == "sensors.z_def_offset") s.sensors.z_def_offset = v.number;
  else if (name == "sensors.zs_ddot_offset") s.sensors.zs_ddot_offset = v.number;
  else if (name == "sensors.sample_rate_scale") s.dt /= v.number;
  else if (name == "road.file") {
    s.road.kind = vehicle::RoadSpec::Kind::kFile;
    s.road.file = (dir / v.text).lexically_normal().string();
  } else if (name == "duty.constant") {
    s.pwm.kind = vehicle::PwmSpec::Kind::kConstant;
    s.pwm.constant = v.number;
  } else if (name == "duty.file") {
    s.pwm.kind = vehicle::PwmSpec::Kind::kFile;
    s.pwm.file = (dir / v.text).lexically_normal().string();
  }
  if (s.fault.kind == vehicle::FaultSpec::Kind::kRamp) s.fault.t_end = s.fault.t_start + ramp_length;
}

std::string fileText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

const std::vector<std::string>& factorNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const FactorInfo& f : factorTable()) n.push_back(fullName(f));
    return n;
  }();
  return names;
}

std::string FactorValue::toString() const {
  if (is_text) return text;
  // The shortest text that reads back as the same double ("0.2", not "0.20000000000000001"; "10", not
  // "1e+01"), the same on every machine: tables written by different runs compare equal as text.
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, number);
  return std::string(buffer, result.ptr);
}

double drawFactor(const RandomFactor& factor, std::uint64_t seed, std::uint64_t case_index) {
  switch (factor.distribution) {
    case Distribution::kUniform:
      return factor.a + (factor.b - factor.a) * drawUniform01(seed, case_index, factor.stream);
    case Distribution::kNormal:
      return factor.a + factor.b * drawStandardNormal(seed, case_index, factor.stream);
    case Distribution::kLogNormal:
      return factor.a * std::exp(factor.b * drawStandardNormal(seed, case_index, factor.stream));
  }
  return factor.a;
}

Campaign loadCampaign(const std::string& path, std::size_t max_cases) {
  max_cases = std::min(max_cases, kMaxCampaignCases);
  const TomlTable root = TomlTable::parseFile(path);
  root.rejectUnknownKeys({"seed", "scenarios", "estimators", "samples", "duration", "vary_seeds", "calibrate", "calibration",
                          "decay_rate", "detection_window", "roc_thresholds", "stress", "grid", "random"});
  Campaign c;
  c.source = path;
  c.fingerprint = std::to_string(mix64(std::hash<std::string>{}(fileText(path))));
  c.seed = root.unsignedInteger("seed", 1);
  c.estimators = root.optionalStringArray("estimators").value_or(std::vector<std::string>{"lpv"});
  if (c.estimators.empty()) root.fail("estimators", "is empty: name at least one estimator");
  for (const std::string& e : c.estimators) {
    if (e != "lpv" && e != "smo" && e != "ekf" && e != "lti") root.fail("estimators", "has '" + e + "'; expected lpv, smo, ekf or lti");
  }
  const unsigned samples = root.unsignedInteger("samples", 1);
  if (samples == 0) root.fail("samples", "must be at least 1");
  const std::optional<double> duration = root.optionalNumber("duration", NumberRule::kPositive);
  const bool vary_seeds = root.boolean("vary_seeds", true);
  c.calibrate = root.boolean("calibrate", false);
  const std::optional<double> decay_rate = root.optionalNumber("decay_rate", NumberRule::kPositive);
  c.detection_window = root.number("detection_window", 2.0, NumberRule::kPositive);
  const estimation::AlarmOptions alarm;
  if (const auto thresholds = root.optionalNumberArray("roc_thresholds")) {
    if (thresholds->empty()) root.fail("roc_thresholds", "is empty: give at least one threshold");
    for (const double t : *thresholds) {
      if (!(t > alarm.hysteresis && t < 1.0)) {
        root.fail("roc_thresholds", "has " + io::detail::formatNumber(t) + "; a threshold (a loss) must be in (" +
                                        io::detail::formatNumber(alarm.hysteresis) + ", 1), above the alarm's hysteresis");
      }
    }
    c.roc_thresholds = *thresholds;
  } else {
    for (int k = 4; k <= 50; ++k) c.roc_thresholds.push_back(k / 100.0);
  }
  if (const auto grid = root.optionalTable("grid")) c.grid = readGrid(*grid);
  if (const auto random = root.optionalTable("random")) c.random = readRandom(*random);
  for (const RandomFactor& r : c.random) {
    for (const GridFactor& g : c.grid) {
      if (g.name == r.name) root.fail("random", "and [grid] both vary '" + r.name + "': give each factor once");
    }
  }
  for (const GridFactor& g : c.grid) c.factor_names.push_back(g.name);
  for (const RandomFactor& r : c.random) c.factor_names.push_back(r.name);
  const auto has = [&](const std::string& n) { return std::find(c.factor_names.begin(), c.factor_names.end(), n) != c.factor_names.end(); };
  if (has("road.class") && has("road.frequency")) {
    root.failFile("varies both road.class (an ISO 8608 road) and road.frequency (a sine road): a road is one or the other");
  }
  if (has("road.file") && (has("road.class") || has("road.frequency"))) {
    root.failFile("varies road.file together with road.class or road.frequency: a road file is a road of its own");
  }
  if (has("duty.file") && has("duty.constant")) {
    root.failFile("varies both duty.file and duty.constant: a duty profile is one or the other");
  }

  std::optional<sim::Scenario> calibration;
  if (c.calibrate && root.contains("scenarios")) {
    if (!root.contains("calibration")) root.fail("calibration", "is needed with calibrate = true: the healthy drive to calibrate on");
    calibration = io::loadScenario(relativeTo(root, root.string("calibration"), "calibration"));
  }

  // Bases, parsed now: a bad scenario stops the campaign before any case runs.
  std::vector<std::pair<std::string, sim::Scenario>> bases;
  for (const std::string& name : root.optionalStringArray("scenarios").value_or(std::vector<std::string>{})) {
    const std::string scenario_path = relativeTo(root, name, "scenarios");
    sim::Scenario s = io::loadScenario(scenario_path);
    if (s.plant == sim::PlantModel::kFullVehicle) {
      root.fail("scenarios", "names '" + name + "', a full-vehicle scenario: the campaign runs quarter-car plants (stress/stress_case.h)");
    }
    bases.emplace_back(scenario_path, std::move(s));
  }
  std::optional<io::StressCampaign> stress;
  bool stress_quick = false;
  if (const auto table = root.optionalTable("stress")) {
    table->rejectUnknownKeys({"file", "quick"});
    stress = io::loadStressCampaign(relativeTo(*table, table->string("file"), "file"));
    stress_quick = table->boolean("quick", false);
  }
  if (bases.empty() && !stress) root.failFile("has no case: give scenarios = [...] or a [stress] case set");
  if (bases.empty() && (!c.grid.empty() || !c.random.empty())) root.failFile("varies factors but names no base scenario (scenarios = [...])");

  // Counted in floating point (an exact count until far beyond the limit, and no overflow) before any case
  // is built: found by the campaign fuzzer, samples = 10^8 took the reader minutes towards terabytes.
  double case_count = static_cast<double>(bases.size()) * static_cast<double>(samples);
  for (const GridFactor& g : c.grid) case_count *= static_cast<double>(g.values.size());
  if (case_count > static_cast<double>(max_cases)) {
    std::ostringstream what;
    what << "gives " << std::setprecision(15) << case_count << " cases (" << bases.size() << " scenarios x "
         << samples << " samples x the grid's points); a campaign file holds at most " << max_cases
         << ": split the study into several files";
    root.fail("samples", what.str());
  }
  std::size_t grid_points = 1;
  for (const GridFactor& g : c.grid) grid_points *= g.values.size();
  for (const auto& [base_path, base] : bases) {
    double ramp_length = 2.0;  // s: a ramp's length when the base has none
    if (base.fault.kind == vehicle::FaultSpec::Kind::kRamp) ramp_length = base.fault.t_end - base.fault.t_start;
    for (std::size_t g = 0; g < grid_points; ++g) {
      for (unsigned sample = 0; sample < samples; ++sample) {
        CampaignCase k;
        k.index = c.cases.size();
        k.name = std::to_string(k.index);
        k.name.insert(0, 1, 'c');
        k.base = base_path;
        sim::Scenario drive = base;
        if (duration) {
          drive.duration = *duration;
          drive.metrics_window[1] = std::min(drive.metrics_window[1], *duration);
          drive.metrics_window[0] = std::min(drive.metrics_window[0], drive.metrics_window[1]);
        }
        drive.fault.horizon = drive.duration;
        if (vary_seeds) {
          drive.road.seed = drawSeed(c.seed, k.index, kRoadSeedStream);
          drive.sensors.seed = drawSeed(c.seed, k.index, kSensorSeedStream);
          drive.pwm.seed = drawSeed(c.seed, k.index, kPwmSeedStream);
        }
        // The grid point's values (last factor fastest), then the draws.
        std::map<std::string, FactorValue> values;
        std::size_t rest = g;
        for (std::size_t f = c.grid.size(); f-- > 0;) {
          values[c.grid[f].name] = c.grid[f].values[rest % c.grid[f].values.size()];
          rest /= c.grid[f].values.size();
        }
        for (const RandomFactor& r : c.random) values[r.name] = FactorValue{false, drawFactor(r, c.seed, k.index), {}};
        for (const std::string& name : factorNames()) {
          const auto it = values.find(name);
          if (it != values.end()) applyFactor(drive, name, it->second, ramp_length, fs::path(path).parent_path());
        }
        for (const std::string& name : c.factor_names) k.factors.emplace_back(name, values.at(name));
        if (drive.fault.kind != vehicle::FaultSpec::Kind::kNone && !(drive.fault.t_start < drive.duration)) {
          // A fault after the end would count as a missed detection without ever being there to detect.
          throw InputError(path + ": case " + std::to_string(k.index) + " (" + base_path + ") has its fault's onset at " +
                           io::detail::formatNumber(drive.fault.t_start) + " s, not before the end of its drive (" +
                           io::detail::formatNumber(drive.duration) + " s): check fault.onset and duration");
        }
        k.spec.name = k.name;
        k.spec.decay_rate = decay_rate;
        k.spec.drive = drive;
        k.spec.drive.source = path + " case " + std::to_string(k.index) + " (" + base_path + ")";
        if (calibration) {
          // The same car, damper and sensors on the calibration road, healthy.
          sim::Scenario cal = *calibration;
          cal.vehicle = drive.vehicle;
          cal.dt = drive.dt;
          cal.plant = drive.plant;
          cal.plant_damper = drive.plant_damper;
          cal.sensors = drive.sensors;
          cal.fault = vehicle::FaultSpec{};
          cal.source = path + " case " + std::to_string(k.index) + " calibration";
          k.spec.calibration = cal;
        }
        c.cases.push_back(std::move(k));
      }
    }
  }
  if (stress) {
    for (const io::StressCaseSpec& spec : stress->cases) {
      if (stress_quick && !spec.quick) continue;
      CampaignCase k;
      k.index = c.cases.size();
      k.name = spec.name;
      k.base = stress->source;
      k.spec = spec;
      if (!k.spec.decay_rate) k.spec.decay_rate = decay_rate;
      for (const std::string& name : c.factor_names) k.factors.emplace_back(name, FactorValue{true, 0.0, ""});
      c.cases.push_back(std::move(k));
    }
  }
  return c;
}

}  // namespace lpvfe::campaign
