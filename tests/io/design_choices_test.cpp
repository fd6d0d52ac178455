// The design choices (io/design_choices.h): every name round-trips, an unknown name is an InputError naming
// the file and the key as the readers word it, and designs/default.toml is the built-in defaults written
// out, key by key (so the documented file cannot drift from the code).
#include "lpvfe/io/design_choices.h"

#include <gtest/gtest.h>

#include <regex>
#include <string>
#include <tuple>
#include <vector>

#include "io_test_support.h"
#include "lpvfe/io/design_config.h"
#include "lpvfe/io/gains_file.h"

namespace lpvfe::io {
namespace {

using testing::inputErrorMessage;

template <typename E>
void expectRoundTrip(const std::vector<std::pair<E, std::string>>& all) {
  for (const auto& [value, name] : all) {
    EXPECT_EQ(toName(value), name);
    E parsed{};
    ASSERT_TRUE(tryParse(name, parsed)) << name;
    EXPECT_EQ(parsed, value) << name;
  }
}

TEST(DesignChoices, EveryValueRoundTripsUnderItsContractName) {
  // The names are a user contract (gains files, JSON, generated C): spelled out here, not taken from the code.
  expectRoundTrip<Scheduling>({{Scheduling::kBanded, "banded"}, {Scheduling::kPaperVertex, "paper-vertex"}});
  expectRoundTrip<Objective>({{Objective::kFixedHinf, "fixed-hinf"}, {Objective::kWeightedSum, "weighted-sum"}});
  expectRoundTrip<RoadKind>({{RoadKind::kSine, "sine"}, {RoadKind::kFirstOrder, "first-order"}});
  expectRoundTrip<PerformanceOutput>({{PerformanceOutput::kAlpha, "alpha"}, {PerformanceOutput::kAllStates, "all-states"}});
  EXPECT_EQ(choiceList(PerformanceOutput{}), "alpha, all-states");
  EXPECT_EQ(parseScheduling("paper-vertex", "f.toml", "synthesis.scheduling"), Scheduling::kPaperVertex);
  EXPECT_EQ(parseObjective("weighted-sum", "f.toml", "synthesis.objective"), Objective::kWeightedSum);
  EXPECT_EQ(parseRoadKind("first-order", "f.toml", "road_model.kind"), RoadKind::kFirstOrder);
  EXPECT_EQ(choiceList(Scheduling{}), "banded, paper-vertex");
  EXPECT_EQ(choiceList(Objective{}), "fixed-hinf, weighted-sum");
  EXPECT_EQ(choiceList(RoadKind{}), "sine, first-order");
}

TEST(DesignChoices, AnUnknownNameIsAnInputErrorNamingFileAndKey) {
  EXPECT_EQ(inputErrorMessage([] { parseScheduling("bandit", "my.toml", "synthesis.scheduling"); }),
            "my.toml: 'synthesis.scheduling' is 'bandit'; expected one of banded, paper-vertex");
  EXPECT_EQ(inputErrorMessage([] { parseObjective("Fixed-Hinf", "g.toml", "design.objective"); }),
            "g.toml: 'design.objective' is 'Fixed-Hinf'; expected one of fixed-hinf, weighted-sum");
  EXPECT_EQ(inputErrorMessage([] { parseRoadKind("", "d.toml", "road_model.kind"); }),
            "d.toml: 'road_model.kind' is ''; expected one of sine, first-order");
  Scheduling untouched = Scheduling::kPaperVertex;
  EXPECT_FALSE(tryParse("banded ", untouched));  // exact names only
  EXPECT_EQ(untouched, Scheduling::kPaperVertex);
}

TEST(DesignChoices, TheConfigReaderParsesEveryChoiceAndWordsAnUnknownOneTheSameWay) {
  testing::TemporaryDirectory dir;
  const std::string good = testing::writeText(dir.file("good.toml"),
                                              "[road_model]\nkind = \"first-order\"\n[synthesis]\nscheduling = \"paper-vertex\"\n"
                                              "objective = \"weighted-sum\"\nperformance_output = \"all-states\"\n");
  const DesignConfig c = loadDesignConfig(good);
  EXPECT_EQ(c.performance_output, PerformanceOutput::kAllStates);
  EXPECT_EQ(c.road_kind, RoadKind::kFirstOrder);
  EXPECT_EQ(c.scheduling, Scheduling::kPaperVertex);
  EXPECT_EQ(c.objective, Objective::kWeightedSum);
  const std::string bad = testing::writeText(dir.file("bad.toml"), "[road_model]\nkind = \"cosine\"\n");
  EXPECT_EQ(inputErrorMessage([&] { loadDesignConfig(bad); }),
            bad + ": 'road_model.kind' is 'cosine'; expected one of sine, first-order");
  const std::string bad_objective = testing::writeText(dir.file("bad-objective.toml"), "[synthesis]\nobjective = \"hinf\"\n");
  EXPECT_EQ(inputErrorMessage([&] { loadDesignConfig(bad_objective); }),
            bad_objective + ": 'synthesis.objective' is 'hinf'; expected one of fixed-hinf, weighted-sum");
  const std::string bad_output = testing::writeText(dir.file("bad-output.toml"), "[synthesis]\nperformance_output = \"all\"\n");
  EXPECT_EQ(inputErrorMessage([&] { loadDesignConfig(bad_output); }),
            bad_output + ": 'synthesis.performance_output' is 'all'; expected one of alpha, all-states");
}

TEST(DesignChoices, AGainsFileWithAnUnknownNameIsRefusedNamingTheFileAndKey) {
  // The fuzzing seed is a real default design's gains file; edited, it is read as --allow-edited-gains reads it.
  const std::string original = testing::readText(std::string(LPVFE_SOURCE_DIR) + "/fuzz/corpus/gains/default.toml");
  ASSERT_NE(original.find("scheduling = \"banded\""), std::string::npos);
  testing::TemporaryDirectory dir;
  GainsReadOptions edited;
  edited.allow_edited = true;
  const GainsFile g = readGainsFile(testing::writeText(dir.file("good.toml"), original), edited);
  EXPECT_EQ(g.road_model, RoadKind::kSine);
  EXPECT_EQ(g.scheduling, Scheduling::kBanded);
  EXPECT_EQ(g.objective, Objective::kFixedHinf);
  for (const auto& [from, to, key] : {std::tuple<std::string, std::string, std::string>{"scheduling = \"banded\"", "scheduling = \"vertex\"", "design.scheduling"},
                                      {"objective = \"fixed-hinf\"", "objective = \"hinf\"", "design.objective"},
                                      {"kind = \"sine\"", "kind = \"cosine\"", "road_model.kind"}}) {
    SCOPED_TRACE(key);
    std::string text = original;
    text.replace(text.find(from), from.size(), to);
    const std::string path = testing::writeText(dir.file("bad.toml"), text);
    const std::string message = inputErrorMessage([&] { readGainsFile(path, edited); });
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find("'" + key + "'"), std::string::npos) << message;
  }
}

TEST(DesignChoices, DesignsDefaultTomlEqualsTheBuiltInDefaults) {
  const std::string path = std::string(LPVFE_SOURCE_DIR) + "/designs/default.toml";
  const DesignConfig from_file = loadDesignConfig(path);
  EXPECT_EQ(from_file.source, path);
  EXPECT_TRUE(static_cast<const DesignDefaults&>(from_file) == kDesignDefaults);  // every field
  // ... and it writes every key out, so that equal is not merely "absent, hence the default". The one
  // exception is road_model.corner, meaningful only for kind = "first-order" (the comment on `kind` names
  // it); `lpvfe reproduce` copies the file into its inputs, so adding a key would change those outputs.
  const std::string text = testing::readText(path);
  const std::vector<std::string> keys = {"kind", "frequency", "z_def", "zs_ddot", "road", "damper_force", "scheduling",
                                         "objective", "gamma_inf", "gamma_inf_factor", "theta", "rho_max", "rho_eps",
                                         "decay_rate", "max_pole_magnitude", "pole_disk_center", "min_damping_ratio",
                                         "performance_output",
                                         "margin", "sample_time", "points"};
  for (const std::string& key : keys) {
    std::string pattern = "(^|\n)";  // appended, not "lit" + key: GCC 12 warns falsely (-Wrestrict)
    pattern += key;
    pattern += " *=";
    EXPECT_TRUE(std::regex_search(text, std::regex(pattern)))
        << "designs/default.toml does not list '" << key << "'";
  }
}

}  // namespace
}  // namespace lpvfe::io
