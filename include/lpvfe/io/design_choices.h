#pragma once
// The design choices and the built-in design defaults, in one place (issue 16).
//
// The enums name the choices a design config (io/design_config.h) and a gains file (io/gains_file.h) make;
// lpv/observer_synthesis.h uses them as its own (lpv::Scheduling is io::Scheduling). They live in io, the
// lowest module that reads them, so that io needs nothing from lpv (lpv depends on io, never the reverse).
// The names are a user contract: they are written to gains files, JSON summaries and the generated C code
// byte for byte as toName() gives them, and parse*() accepts exactly these.
//
// kDesignDefaults is the single source of every default of `lpvfe design`: io::DesignConfig's members and
// lpv::SynthesisSettings's initialise from it, lpv::kDefaultVerificationPoints is its verification_points,
// and designs/default.toml writes it out for users to copy (tests/io/design_choices_test.cpp checks that the
// file and these values agree, key by key).
#include <string>
#include <string_view>

namespace lpvfe::io {

enum class Scheduling { kBanded, kPaperVertex };  // "banded", "paper-vertex"
enum class Objective { kFixedHinf, kWeightedSum };  // "fixed-hinf", "weighted-sum"
enum class RoadKind { kSine, kFirstOrder };         // "sine", "first-order" (the observer's road model)
// What the H2 and H-inf LMIs weigh (the paper's Remark 5.2): the alpha error only (E = [0 0 0 0 1 0..]) or
// every estimated state's error (E = I in the synthesis's scaled coordinates, docs/synthesis.md).
enum class PerformanceOutput { kAlpha, kAllStates };  // "alpha", "all-states"

// The name written to files and JSON.
const char* toName(Scheduling scheduling);
const char* toName(Objective objective);
const char* toName(RoadKind road);
const char* toName(PerformanceOutput output);

// The value a name stands for; false (and `out` untouched) for an unknown name.
bool tryParse(std::string_view name, Scheduling& out);
bool tryParse(std::string_view name, Objective& out);
bool tryParse(std::string_view name, RoadKind& out);
bool tryParse(std::string_view name, PerformanceOutput& out);

// The value a name read from `file`, key `key` (a dotted path such as "synthesis.scheduling") stands for.
// An unknown name is an InputError worded as the config readers word it:
//   "<file>: '<key>' is '<name>'; expected one of banded, paper-vertex"
Scheduling parseScheduling(std::string_view name, const std::string& file, const std::string& key);
Objective parseObjective(std::string_view name, const std::string& file, const std::string& key);
RoadKind parseRoadKind(std::string_view name, const std::string& file, const std::string& key);
PerformanceOutput parsePerformanceOutput(std::string_view name, const std::string& file, const std::string& key);

// "banded, paper-vertex": every name of the enum, in declaration order (for messages).
std::string choiceList(Scheduling);
std::string choiceList(Objective);
std::string choiceList(RoadKind);
std::string choiceList(PerformanceOutput);

// The built-in defaults of a design (designs/default.toml gives each its reason).
struct DesignDefaults {
  RoadKind road_kind = RoadKind::kSine;
  // The paper-sim scenario's road is 6 Hz; the observer's model is 15 % off (Sec 5.1): 6.9 Hz.
  double road_frequency = 6.9;         // Hz (sine)
  double road_corner = 1.0;            // rad/s (first-order)
  double noise_z_def = 1e-4;           // m
  double noise_zs_ddot = 0.05;         // m/s^2
  double noise_road = 1e-4;            // process noise weight on each road-model state
  double noise_force = 0.0;            // N: damper model error weight (lpv/augmented_model.h)
  Scheduling scheduling = Scheduling::kBanded;
  Objective objective = Objective::kFixedHinf;
  double gamma_inf = 0.0;              // 1/m; 0: automatic (lpv/observer_synthesis.h)
  double gamma_inf_factor = 2.0;       // > 1
  double theta = 0.5;                  // weight of trace(N) in the weighted sum (kWeightedSum only)
  double rho_max = 0.0;                // N; 0: the damper's force_max
  double rho_eps = 0.0;                // N; 0: rho_max / 10
  double decay_rate = 2.0;             // 1/s
  double max_pole_magnitude = 1500.0;  // rad/s; 0: no constraint
  double margin = 1e-6;                // strictness margin of the decay LMI
  double pole_disk_center = 0.0;       // 1/s
  double min_damping_ratio = 0.0;      // 0: off
  PerformanceOutput performance_output = PerformanceOutput::kAlpha;
  double sample_time = 0.001;          // s
  int verification_points = 1001;      // frozen rho values of the independent check

  bool operator==(const DesignDefaults&) const = default;  // every field (tests compare configs by it)
};
inline constexpr DesignDefaults kDesignDefaults{};

}  // namespace lpvfe::io
