#include "lpvfe/io/stress_campaign_file.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <set>

#include "io/scenario_parse.h"
#include "io/toml_document.h"
#include "lpvfe/error.h"

namespace lpvfe::io {
namespace {

namespace fs = std::filesystem;
using detail::TomlTable;

std::string relativeTo(const TomlTable& table, std::string_view key) {
  const std::string name = table.string(key);
  fs::path path(name);
  if (path.is_relative()) path = fs::path(table.file()).parent_path() / path;
  path = path.lexically_normal();
  std::error_code error;  // not the throwing overload: a name too long for the OS does not exist either
  if (!fs::is_regular_file(path, error)) table.fail(key, "names '" + name + "', which does not exist (looked for '" + path.string() + "')");
  return path.string();
}

bool validName(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '+' || c == '-';
  });
}

// The keys of `table` listed in `keys`, as a table of their own (to lay over the calibration drive).
TomlTable pick(const TomlTable& table, const std::vector<std::string_view>& keys, const std::string& source) {
  TomlTable picked = TomlTable::parseText("", source);
  for (const std::string_view key : keys) {
    if (!table.contains(key)) continue;
    picked = picked.overlaid(table.only(key, source), source);
  }
  return picked;
}

}  // namespace

StressCampaign loadStressCampaign(const std::string& path) {
  const TomlTable root = TomlTable::parseFile(path);
  root.rejectUnknownKeys({"calibration", "estimators", "decay_rate", "case"});
  const std::optional<double> campaign_decay = root.optionalNumber("decay_rate", detail::NumberRule::kPositive);
  StressCampaign campaign;
  campaign.source = path;
  const std::string calibration_path = relativeTo(root, "calibration");
  const TomlTable calibration_base = TomlTable::parseFile(calibration_path);
  campaign.estimators = root.optionalStringArray("estimators").value_or(std::vector<std::string>{"lpv"});
  const std::vector<TomlTable> cases = root.tableArray("case");
  if (cases.empty()) root.failFile("has no [[case]]");
  std::set<std::string> names;
  for (const TomlTable& entry : cases) {
    entry.rejectUnknownKeys({"name", "scenario", "calibration", "decay_rate", "quick", "set"});
    StressCaseSpec spec;
    spec.name = entry.string("name");
    if (!validName(spec.name)) entry.fail("name", "must be letters, digits and _ . + - only, got '" + spec.name + "'");
    if (!names.insert(spec.name).second) entry.fail("name", "'" + spec.name + "' is used by another case");
    spec.quick = entry.boolean("quick", false);
    spec.decay_rate = entry.optionalNumber("decay_rate", detail::NumberRule::kPositive);
    if (!spec.decay_rate) spec.decay_rate = campaign_decay;
    const std::string scenario_path = relativeTo(entry, "scenario");
    const TomlTable base = TomlTable::parseFile(scenario_path);
    const auto set = entry.optionalTable("set");
    // Messages name the case and the base scenario; relative paths resolve against the base scenario.
    const std::string own_path = entry.contains("calibration") ? relativeTo(entry, "calibration") : calibration_path;
    try {
      spec.drive = detail::parseScenario(set ? base.overlaid(*set, scenario_path) : base);
      TomlTable calibration = entry.contains("calibration") ? TomlTable::parseFile(own_path) : calibration_base;
      if (set) calibration = calibration.overlaid(pick(*set, {"vehicle", "dt", "plant", "sensors"}, own_path), own_path);
      spec.calibration = detail::parseScenario(calibration);
    } catch (const InputError& error) {
      throw InputError(path + ": " + entry.path() + " '" + spec.name + "': " + error.what());
    }
    spec.drive.source = path + " case '" + spec.name + "' (" + scenario_path + ")";
    spec.calibration.fault = vehicle::FaultSpec{};
    spec.calibration.corner_faults.clear();
    spec.calibration.source = path + " case '" + spec.name + "' calibration (" + own_path + ")";
    campaign.cases.push_back(std::move(spec));
  }
  return campaign;
}

}  // namespace lpvfe::io
