// The shipped stress campaign (scenarios/stress/stress.toml): the file holds the cases the robustness
// targets name, and each case of its shortened subset (quick = true) meets the per-case targets after
// calibration (stress/stress_targets.h): |bias| <= 0.02 where excited, no false alarm, a loss of 0.2 or
// more detected within 2 s, never "healthy" when not excited. The whole campaign, with the comparison
// against the baselines, is `lpvfe stress` (docs/estimation.md, "Stress campaign").
#include <gtest/gtest.h>

#include <cstdio>
#include <set>

#include "lpvfe/io/stress_campaign_file.h"
#include "lpvfe/io/vehicle_file.h"
#include "lpvfe/stress/stress_case.h"
#include "lpvfe/stress/stress_targets.h"

namespace lpvfe::stress {
namespace {

const io::StressCampaign& campaign() {
  static const io::StressCampaign c = [] {
    io::setDataDirectory(LPVFE_SOURCE_DIR);
    return io::loadStressCampaign(std::string(LPVFE_SOURCE_DIR) + "/scenarios/stress/stress.toml");
  }();
  return c;
}

TEST(StressCampaign, HoldsEveryFactorTheTargetsName) {
  const io::StressCampaign& c = campaign();
  EXPECT_GE(c.cases.size(), 40u);
  std::set<std::string> factors;
  for (const io::StressCaseSpec& spec : c.cases) {
    const sim::PlantDamperSpec& d = spec.drive.plant_damper;
    for (const auto& [name, scale] : {std::pair{"k_nom", d.k_nom_scale}, {"c_nom", d.c_nom_scale}, {"tau", d.tau_scale},
                                      {"beta1", d.beta1_scale}, {"beta2", d.beta2_scale}}) {
      if (scale == 0.85) factors.insert(std::string(name) + "-15");
      if (scale == 1.15) factors.insert(std::string(name) + "+15");
    }
    if (d.force_max) factors.insert(std::isinf(*d.force_max) ? "no limit" : "limit " + std::to_string(static_cast<int>(*d.force_max)));
    if (d.model == sim::PlantDamperSpec::Model::kBoucWen) factors.insert("hysteretic");
    if (spec.drive.pwm.kind == vehicle::PwmSpec::Kind::kRandom) factors.insert("random duty");
    if (spec.drive.road.kind == vehicle::RoadSpec::Kind::kIso8608) factors.insert(std::string("iso ") + spec.drive.road.iso_class);
    if (spec.drive.road.kind == vehicle::RoadSpec::Kind::kSine) factors.insert("sine " + std::to_string(static_cast<int>(spec.drive.road.frequency)));
    if (spec.drive.sensors.zs_ddot_noise >= 3.0 * 0.05 - 1e-12) factors.insert("noise 3x");
    if (spec.drive.fault.kind == vehicle::FaultSpec::Kind::kIntermittent) factors.insert("intermittent");
    if (spec.drive.fault.kind == vehicle::FaultSpec::Kind::kRamp) factors.insert("ramp");
    if (spec.drive.fault.kind == vehicle::FaultSpec::Kind::kStep) factors.insert("step " + std::to_string(spec.drive.fault.alpha_end).substr(0, 3));
    // The calibration drive is the same plant, healthy.
    EXPECT_EQ(spec.calibration.plant_damper.c_nom_scale, d.c_nom_scale) << spec.name;
    EXPECT_EQ(spec.calibration.plant_damper.model, d.model) << spec.name;
    EXPECT_EQ(spec.calibration.fault.kind, vehicle::FaultSpec::Kind::kNone) << spec.name;
  }
  for (const char* needed : {"k_nom-15", "k_nom+15", "c_nom-15", "c_nom+15", "tau-15", "tau+15", "beta1-15", "beta1+15",
                             "beta2-15", "beta2+15", "no limit", "limit 15", "limit 21", "limit 30", "hysteretic",
                             "random duty", "noise 3x", "sine 1", "sine 2", "sine 3", "sine 5", "sine 8", "sine 12",
                             "iso A", "iso B", "iso C", "iso D", "step 0.3", "step 0.5", "step 0.7", "step 0.9", "ramp",
                             "intermittent"}) {
    EXPECT_TRUE(factors.count(needed)) << "no case has " << needed;
  }
}

class QuickStressCase : public ::testing::TestWithParam<std::string> {};

TEST_P(QuickStressCase, MeetsTheTargetsAfterCalibration) {
  const io::StressCampaign& c = campaign();
  const auto spec = std::find_if(c.cases.begin(), c.cases.end(), [&](const auto& s) { return s.name == GetParam(); });
  ASSERT_NE(spec, c.cases.end());
  const StressCaseResult result = runStressCase(*spec, c.estimators);
  ASSERT_TRUE(result.error.empty()) << result.error;
  for (const EstimatorOutcome& o : result.outcomes) {
    std::printf("[stress] %s %s: rmse %.4f bias_end %+.4f settle %.3f detect %.3f false alarms %d verdict %s excitation %.3f\n",
                result.name.c_str(), o.estimator.c_str(), o.metrics.rmse, o.metrics.bias_end, o.metrics.settle_time,
                o.metrics.detect_delay, o.metrics.false_alarms, estimation::toString(o.verdicts.final_verdict),
                o.verdicts.excitation);
  }
  // Per-case targets only: the shares against the baselines are campaign-wide (docs/estimation.md).
  TargetSettings settings;
  settings.smo_share = 0.0;
  settings.ekf_share = 0.0;
  const TargetReport report = evaluateTargets({result}, settings);
  for (const TargetMiss& miss : report.misses) ADD_FAILURE() << miss.target << ": " << miss.detail;
}

// Runs at test discovery: a campaign file that does not load must fail a test, not the discovery.
std::vector<std::string> quickCases() {
  std::vector<std::string> names;
  try {
    for (const io::StressCaseSpec& spec : campaign().cases) {
      if (spec.quick) names.push_back(spec.name);
    }
  } catch (const std::exception&) {
    names = {"campaign-does-not-load"};  // the test then finds no such case; HoldsEveryFactor shows why
  }
  return names;
}

std::string testName(const ::testing::TestParamInfo<std::string>& info) {
  std::string name;
  for (const char ch : info.param) name += std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
  return name;
}

INSTANTIATE_TEST_SUITE_P(Shipped, QuickStressCase, ::testing::ValuesIn(quickCases()), testName);

}  // namespace
}  // namespace lpvfe::stress
