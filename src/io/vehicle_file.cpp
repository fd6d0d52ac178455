// Vehicle files: parsing, per-corner overrides, validation and name resolution. See vehicle_file.h.
#include "lpvfe/io/vehicle_file.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <optional>
#include <string_view>

#include "io/toml_document.h"
#include "lpvfe/error.h"
#include "lpvfe/io/data_directory.h"

namespace lpvfe::io {
namespace {

namespace fs = std::filesystem;
using detail::NumberRule;
using detail::TomlTable;

const std::vector<std::string_view> kCornerKeys = {"m_s", "m_us", "k_s", "k_t"};
const std::vector<std::string_view> kDamperKeys = {"k_nom", "c_nom",     "tau",
                                                   "beta1", "beta2",     "force_max",
                                                   "smooth_sign_velocity"};
const std::vector<std::string_view> kSpringKeys = {"k_s3", "bump_stop_gap", "bump_stop_k"};
const std::vector<std::string_view> kTyreKeys = {"lift_off"};
const std::vector<std::string_view> kGeometryKeys = {"wheelbase",   "cg_to_front",   "track_front",
                                                     "track_rear",  "inertia_pitch", "inertia_roll"};

// `required`: the base tables must give every value (a missing k_t must not silently become the
// Soben-car's); an override table gives only what differs, the rest keeps the current value.
void readCorner(const TomlTable& table, vehicle::CornerParameters& corner, bool required) {
  const auto read = [&](std::string_view key, double& field) {
    field = required ? table.number(key, NumberRule::kPositive) : table.number(key, field, NumberRule::kPositive);
  };
  read("m_s", corner.m_s);
  read("m_us", corner.m_us);
  read("k_s", corner.k_s);
  read("k_t", corner.k_t);
}

void readDamper(const TomlTable& table, vehicle::DamperParameters& damper, bool required) {
  table.rejectUnknownKeys(kDamperKeys);
  const auto read = [&](std::string_view key, double& field, NumberRule rule) {
    field = required ? table.number(key, rule) : table.number(key, field, rule);
  };
  read("k_nom", damper.k_nom, NumberRule::kNonNegative);
  read("c_nom", damper.c_nom, NumberRule::kNonNegative);
  read("tau", damper.tau, NumberRule::kPositive);
  read("beta1", damper.beta1, NumberRule::kNonNegative);
  read("beta2", damper.beta2, NumberRule::kPositive);
  // The physical force limit is a property of the damper (docs/vehicle-models.md): absent or "none" in
  // the base table means the damper does not saturate; an override keeps the base value when absent.
  damper.force_max = table.limitOrNone("force_max", required ? std::numeric_limits<double>::infinity() : damper.force_max);
  // Optional everywhere: 0 (the exact sign of eq 12) is the paper's model.
  damper.smooth_sign_velocity =
      table.number("smooth_sign_velocity", damper.smooth_sign_velocity, NumberRule::kNonNegative);
}

void readSpring(const TomlTable& table, vehicle::SpringNonlinearity& spring) {
  table.rejectUnknownKeys(kSpringKeys);
  // k_s3 >= 0: a softening cubic spring loses stiffness at large deflection and lets the model diverge.
  spring.k_s3 = table.number("k_s3", spring.k_s3, NumberRule::kNonNegative);
  spring.bump_stop_gap = table.number("bump_stop_gap", spring.bump_stop_gap, NumberRule::kNonNegative);
  spring.bump_stop_k = table.number("bump_stop_k", spring.bump_stop_k, NumberRule::kNonNegative);
}

void readTyre(const TomlTable& table, bool& lift_off) {
  table.rejectUnknownKeys(kTyreKeys);
  lift_off = table.boolean("lift_off", lift_off);
}

void readGeometry(const TomlTable& table, vehicle::FullVehicleParameters& full) {
  table.rejectUnknownKeys(kGeometryKeys);
  full.wheelbase = table.number("wheelbase", NumberRule::kPositive);
  full.cg_to_front = table.number("cg_to_front", NumberRule::kPositive);
  full.track_front = table.number("track_front", NumberRule::kPositive);
  full.track_rear = table.number("track_rear", NumberRule::kPositive);
  full.inertia_pitch = table.number("inertia_pitch", NumberRule::kPositive);
  full.inertia_roll = table.number("inertia_roll", NumberRule::kPositive);
  // b = wheelbase - a must be positive too, or the rear axle sits in front of the centre of gravity.
  if (full.cg_to_front >= full.wheelbase) {
    table.fail("cg_to_front", "must be less than wheelbase (" + detail::formatNumber(full.wheelbase) +
                                  "), got " + detail::formatNumber(full.cg_to_front));
  }
}

void applyCornerOverrides(const TomlTable& table, vehicle::VehicleParameters& corner) {
  std::vector<std::string_view> known = kCornerKeys;
  known.insert(known.end(), {"vehicle", "damper", "spring", "tyre"});
  table.rejectUnknownKeys(known);
  readCorner(table, corner.corner, false);
  if (const auto vehicle_table = table.optionalTable("vehicle")) {
    vehicle_table->rejectUnknownKeys(kCornerKeys);
    for (const std::string_view key : kCornerKeys) {
      if (table.contains(key) && vehicle_table->contains(key)) {
        table.fail(key, "is given twice (also as '" + vehicle_table->keyPath(key) + "')");
      }
    }
    readCorner(*vehicle_table, corner.corner, false);
  }
  if (const auto damper = table.optionalTable("damper")) readDamper(*damper, corner.damper, false);
  if (const auto spring = table.optionalTable("spring")) readSpring(*spring, corner.spring);
  if (const auto tyre = table.optionalTable("tyre")) readTyre(*tyre, corner.tyre_lift_off);
}

struct VehicleFile {
  vehicle::VehicleParameters base;
  vehicle::FullVehicleParameters full;
};

VehicleFile parseVehicleFile(const std::string& path) {
  const TomlTable root = TomlTable::parseFile(path);
  root.rejectUnknownKeys({"vehicle", "damper", "spring", "tyre", "full_vehicle", "corners"});

  VehicleFile file;
  vehicle::VehicleParameters& base = file.base;
  const TomlTable vehicle_table = root.table("vehicle");
  std::vector<std::string_view> vehicle_keys = {"name"};
  vehicle_keys.insert(vehicle_keys.end(), kCornerKeys.begin(), kCornerKeys.end());
  vehicle_table.rejectUnknownKeys(vehicle_keys);
  base.name = vehicle_table.optionalString("name").value_or(fs::path(path).stem().string());
  readCorner(vehicle_table, base.corner, true);
  readDamper(root.table("damper"), base.damper, true);
  if (const auto spring = root.optionalTable("spring")) readSpring(*spring, base.spring);
  if (const auto tyre = root.optionalTable("tyre")) readTyre(*tyre, base.tyre_lift_off);

  vehicle::FullVehicleParameters& full = file.full;
  full.name = base.name;
  if (const auto geometry = root.optionalTable("full_vehicle")) readGeometry(*geometry, full);
  full.corners.fill(base);
  if (const auto corners = root.optionalTable("corners")) {
    corners->rejectUnknownKeys(std::vector<std::string_view>(vehicle::kCornerNames.begin(),
                                                             vehicle::kCornerNames.end()));
    for (int i = 0; i < vehicle::kCornerCount; ++i) {
      if (const auto overrides = corners->optionalTable(vehicle::kCornerNames[i])) {
        applyCornerOverrides(*overrides, full.corners[i]);
      }
    }
  }
  return file;
}

std::string joinedWithCommas(const std::vector<std::string>& words) {
  std::string text;
  for (const auto& word : words) text += (text.empty() ? "" : ", ") + word;
  return text;
}

}  // namespace

vehicle::VehicleParameters loadVehicle(const std::string& path) { return parseVehicleFile(path).base; }

vehicle::FullVehicleParameters loadFullVehicle(const std::string& path) { return parseVehicleFile(path).full; }

std::string resolveVehicle(const std::string& name_or_path, const std::string& relative_to) {
  if (name_or_path.empty()) throw InputError("the vehicle name is empty; give a built-in name or a path");
  const bool is_path = name_or_path.find('/') != std::string::npos || name_or_path.ends_with(".toml");
  if (is_path) {
    fs::path path(name_or_path);
    if (path.is_relative() && !relative_to.empty()) path = fs::path(relative_to).parent_path() / path;
    path = path.lexically_normal();
    std::error_code error;  // not the throwing overload: a name too long for the OS is "not found" too
    if (!fs::is_regular_file(path, error)) {
      std::string message = "vehicle file '" + name_or_path + "' not found";
      if (path.string() != name_or_path) {
        message += " (looked for '" + path.string() + "', relative to the directory of '" + relative_to + "')";
      }
      throw InputError(message);
    }
    return path.string();
  }

  const std::vector<std::string> directories = dataDirectories();
  std::vector<std::string> available;
  for (const std::string& directory : directories) {
    const fs::path candidate = fs::path(directory) / "vehicles" / (name_or_path + ".toml");
    std::error_code error;  // not the throwing overload (found by the scenario fuzzer: a name too long for the OS)
    if (fs::is_regular_file(candidate, error)) return candidate.lexically_normal().string();
    for (const auto& entry : fs::directory_iterator(fs::path(directory) / "vehicles", error)) {
      if (entry.path().extension() == ".toml") available.push_back(entry.path().stem().string());
    }
  }
  std::sort(available.begin(), available.end());
  available.erase(std::unique(available.begin(), available.end()), available.end());
  std::string message = "unknown vehicle '" + name_or_path + "': ";
  if (directories.empty()) {
    message += std::string("no data directory was found (") + dataDirectorySearchText() + ")";
  } else {
    message += "no vehicles/" + name_or_path + ".toml in " + joinedWithCommas(directories);
  }
  if (!available.empty()) message += "; built-in vehicles: " + joinedWithCommas(available);
  message += "; or give the path of a vehicle file";
  throw InputError(message);
}

}  // namespace lpvfe::io
