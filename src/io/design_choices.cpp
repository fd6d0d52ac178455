#include "lpvfe/io/design_choices.h"

#include <array>
#include <sstream>
#include <utility>

#include "lpvfe/error.h"

namespace lpvfe::io {
namespace {

// Each enum's names, in declaration order: the one table toName, tryParse and choiceList read.
template <typename E>
struct Names;
template <>
struct Names<Scheduling> {
  static constexpr std::array<std::pair<Scheduling, const char*>, 2> kTable{
      {{Scheduling::kBanded, "banded"}, {Scheduling::kPaperVertex, "paper-vertex"}}};
};
template <>
struct Names<Objective> {
  static constexpr std::array<std::pair<Objective, const char*>, 2> kTable{
      {{Objective::kFixedHinf, "fixed-hinf"}, {Objective::kWeightedSum, "weighted-sum"}}};
};
template <>
struct Names<RoadKind> {
  static constexpr std::array<std::pair<RoadKind, const char*>, 2> kTable{
      {{RoadKind::kSine, "sine"}, {RoadKind::kFirstOrder, "first-order"}}};
};

template <>
struct Names<PerformanceOutput> {
  static constexpr std::array<std::pair<PerformanceOutput, const char*>, 2> kTable{
      {{PerformanceOutput::kAlpha, "alpha"}, {PerformanceOutput::kAllStates, "all-states"}}};
};

template <typename E>
const char* nameOf(E value) {
  for (const auto& [v, name] : Names<E>::kTable) {
    if (v == value) return name;
  }
  return "?";  // unreachable for a valid enumerator
}

template <typename E>
bool parseName(std::string_view name, E& out) {
  for (const auto& [v, n] : Names<E>::kTable) {
    if (name == n) {
      out = v;
      return true;
    }
  }
  return false;
}

template <typename E>
std::string listOf() {
  std::ostringstream text;
  for (std::size_t i = 0; i < Names<E>::kTable.size(); ++i) text << (i > 0 ? ", " : "") << Names<E>::kTable[i].second;
  return text.str();
}

template <typename E>
E parseOrThrow(std::string_view name, const std::string& file, const std::string& key) {
  E value{};
  if (parseName(name, value)) return value;
  // Worded as io/toml_document.h's choice() words it; a stream: GCC 12 warns falsely (-Wrestrict) on
  // "literal" + std::string chains.
  std::ostringstream message;
  message << file << ": '" << key << "' is '" << name << "'; expected one of " << listOf<E>();
  throw InputError(message.str());
}

}  // namespace

const char* toName(Scheduling scheduling) { return nameOf(scheduling); }
const char* toName(Objective objective) { return nameOf(objective); }
const char* toName(RoadKind road) { return nameOf(road); }
const char* toName(PerformanceOutput output) { return nameOf(output); }

bool tryParse(std::string_view name, Scheduling& out) { return parseName(name, out); }
bool tryParse(std::string_view name, Objective& out) { return parseName(name, out); }
bool tryParse(std::string_view name, RoadKind& out) { return parseName(name, out); }
bool tryParse(std::string_view name, PerformanceOutput& out) { return parseName(name, out); }

Scheduling parseScheduling(std::string_view name, const std::string& file, const std::string& key) {
  return parseOrThrow<Scheduling>(name, file, key);
}
Objective parseObjective(std::string_view name, const std::string& file, const std::string& key) {
  return parseOrThrow<Objective>(name, file, key);
}
RoadKind parseRoadKind(std::string_view name, const std::string& file, const std::string& key) {
  return parseOrThrow<RoadKind>(name, file, key);
}
PerformanceOutput parsePerformanceOutput(std::string_view name, const std::string& file, const std::string& key) {
  return parseOrThrow<PerformanceOutput>(name, file, key);
}

std::string choiceList(Scheduling) { return listOf<Scheduling>(); }
std::string choiceList(Objective) { return listOf<Objective>(); }
std::string choiceList(RoadKind) { return listOf<RoadKind>(); }
std::string choiceList(PerformanceOutput) { return listOf<PerformanceOutput>(); }

}  // namespace lpvfe::io
