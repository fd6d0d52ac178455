// The gains file digest (io/gains_digest.h): the CRC is CRC-64/XZ (its published check value), the
// canonical content covers every value and ignores the spelling of numbers, so any changed value changes
// the digest.
#include "lpvfe/io/gains_digest.h"

#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <set>
#include <vector>

namespace lpvfe::io {
namespace {

GainsFile smallGains() {
  GainsFile g;
  g.software_version = "0.1.0";
  g.created = "2026-12-17T00:00:00Z";
  g.vehicle_file = "vehicles/soben-car.toml";
  g.road_model = RoadKind::kSine;
  g.road_parameter = 43.35;
  g.scheduling = Scheduling::kBanded;
  g.objective = Objective::kFixedHinf;
  g.rho_max = 21.0;
  g.rho_eps = 2.1;
  g.A0 = Eigen::MatrixXd::Identity(7, 7);
  g.A1 = Eigen::MatrixXd::Zero(7, 7);
  g.C0 = Eigen::MatrixXd::Ones(2, 7);
  g.C1 = Eigen::MatrixXd::Zero(2, 7);
  g.B_w = Eigen::MatrixXd::Ones(7, 1);
  g.B_nu = Eigen::MatrixXd::Zero(7, 5);
  g.D_nu = Eigen::MatrixXd::Zero(2, 5);
  g.vertex_rho = {2.1, 21.0};
  g.vertex_gain = {Eigen::MatrixXd::Ones(7, 2), Eigen::MatrixXd::Ones(7, 2)};
  g.sample_time = 0.001;
  g.rho_grid = {-21.0, 0.0, 21.0};
  g.phi.assign(3, 0.5 * Eigen::MatrixXd::Identity(7, 7));
  g.gamma.assign(3, Eigen::MatrixXd::Zero(7, 3));
  g.gamma_ramp.assign(3, Eigen::MatrixXd::Zero(7, 3));
  return g;
}

TEST(GainsDigest, IsCrc64XzWithItsPublishedCheckValue) {
  EXPECT_EQ(crc64("123456789"), 0x995DC9BBDF1939FAULL);
  EXPECT_EQ(crc64(""), 0ULL);
  const std::string digest = gainsDigest(smallGains());
  EXPECT_EQ(digest.size(), 6u + 16u);
  EXPECT_EQ(digest.rfind("crc64:", 0), 0u);
  EXPECT_EQ(digest.find_first_not_of("0123456789abcdef", 6), std::string::npos) << digest;
}

TEST(GainsDigest, AnyChangedValueChangesItButNotTheSourceOrTheSignOfZero) {
  const GainsFile base = smallGains();
  std::set<std::string> seen = {gainsDigest(base)};
  const std::vector<std::function<void(GainsFile&)>> edits = {
      [](GainsFile& g) { g.vehicle.corner.m_s *= 1.0 + 1e-15; },
      [](GainsFile& g) { g.vehicle.damper.tau = 1e-300; },
      [](GainsFile& g) { g.vehicle.name = "another car"; },
      [](GainsFile& g) { g.phi[1](3, 4) = 1e308; },
      [](GainsFile& g) { g.phi[2] *= 100.0; },
      [](GainsFile& g) { g.vertex_rho = {0.0, 0.0}; },
      [](GainsFile& g) { g.rho_grid[1] = 1.0; },
      [](GainsFile& g) { g.gamma_ramp[0](6, 2) = -1.0; },
      [](GainsFile& g) { g.guarantee = "none"; },
      [](GainsFile& g) { g.verification_failures_in_scope = 1; },
      [](GainsFile& g) { g.noise_force = 0.5; },
      [](GainsFile& g) { g.vehicle.damper.force_max = std::numeric_limits<double>::infinity(); },
      [](GainsFile& g) { g.certified_h2 = 0.0857; },
      [](GainsFile& g) { g.certified_hinf = 8.86e-4; },
      // The same numbers in another shape, or a string that imitates the next key, are other content.
      [](GainsFile& g) { g.B_w = Eigen::MatrixXd::Ones(1, 7); },
      [](GainsFile& g) { g.software_version = "0.1.0\ncreated=2026-12-17T00:00:00Z"; },
  };
  for (std::size_t i = 0; i < edits.size(); ++i) {
    GainsFile edited = base;
    edits[i](edited);
    EXPECT_TRUE(seen.insert(gainsDigest(edited)).second) << "edit " << i << " left the digest unchanged";
  }
  GainsFile same = base;
  same.source = "elsewhere.toml";
  same.digest = "crc64:0000000000000000";
  same.load_warnings = {"x"};
  same.A1(0, 4) = -0.0;  // TOML reads "-0" back as the integer 0
  EXPECT_EQ(gainsDigest(same), gainsDigest(base));
}

// A file written before the certified bounds were stored has no such keys; it reads them as not certified
// (+inf) and its digest, which covers them only when certified, still matches: it loads without a warning.
TEST(GainsDigest, AFileFromBeforeTheCertifiedBoundsStillMatchesItsDigest) {
  const std::string older = std::string(LPVFE_SOURCE_DIR) + "/fuzz/corpus/gains/default.toml";
  const GainsFile g = readGainsFile(older);
  EXPECT_TRUE(g.load_warnings.empty());
  EXPECT_EQ(g.certified_h2, std::numeric_limits<double>::infinity());
  EXPECT_EQ(g.certified_hinf, std::numeric_limits<double>::infinity());
  EXPECT_EQ(gainsDigest(g), g.digest);
}

}  // namespace
}  // namespace lpvfe::io
