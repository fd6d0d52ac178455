// Gains files: the ZOH table against an independent matrix exponential, the interpolation error bound,
// and the round trip through the TOML file (what the run-time observer will read).
#include "lpvfe/lpv/gains_export.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <unsupported/Eigen/MatrixFunctions>

#include "lpvfe/error.h"
#include "lpvfe/io/gains_file.h"

namespace lpvfe::lpv {
namespace {

struct Fixture {
  ObserverDesign design;
  VerificationReport report;
  io::GainsFile gains;
};

const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture x;
    const vehicle::VehicleParameters vehicle;
    x.design = synthesizeObserver(buildAugmentedModel(vehicle.corner, sineRoadModel(2 * M_PI * 6.9)), 21.0, SynthesisSettings{});
    x.report = verifyDesign(x.design, 201);
    x.gains = toGainsFile(x.design, x.report, vehicle, GainsExportOptions{0.001, 1e-6, "soben-car"});
    return x;
  }();
  return f;
}

TEST(GainsExport, TableEntriesAreTheExactFirstOrderHold) {
  const Fixture& f = fixture();
  ASSERT_TRUE(f.design.ok());
  const double Ts = f.gains.sample_time;
  for (std::size_t k = 0; k < f.gains.rho_grid.size(); k += 5) {
    const double rho = f.gains.rho_grid[k];
    const Eigen::MatrixXd L = f.design.gain(rho);
    const Eigen::MatrixXd M = f.design.model.A(rho) - L * f.design.model.C(rho);
    // Independent: Eigen's Pade matrix exponential of the augmented block, not SLICOT or lti::.
    const auto& m = f.design.model;
    Eigen::MatrixXd B(M.rows(), 3);
    B << L, m.A1.col(4) - L * m.C1.col(4);
    // Independent of the export's block exponential: Phi = e^{MT}, Gamma = int_0^T e^{Ms} ds B and
    // GammaRamp = int_0^T e^{M(T-s)} (s/T) ds B by composite Simpson quadrature of the exponential.
    const Eigen::MatrixXd phi = (M * Ts).exp();
    EXPECT_LT((phi - f.gains.phi[k]).cwiseAbs().maxCoeff(), 1e-10) << rho;
    const int steps = 200;
    Eigen::MatrixXd gamma = Eigen::MatrixXd::Zero(M.rows(), 3), ramp = gamma;
    for (int i = 0; i <= steps; ++i) {
      const double s_i = Ts * i / steps;
      const double weight = (i == 0 || i == steps) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
      const Eigen::MatrixXd e = (M * (Ts - s_i)).exp() * B;
      gamma += weight * e;
      ramp += weight * (s_i / Ts) * e;
    }
    gamma *= Ts / (3.0 * steps);
    ramp *= Ts / (3.0 * steps);
    EXPECT_LT((gamma - f.gains.gamma[k]).cwiseAbs().maxCoeff(), 1e-9 * gamma.cwiseAbs().maxCoeff()) << rho;
    EXPECT_LT((ramp - f.gains.gamma_ramp[k]).cwiseAbs().maxCoeff(), 1e-9 * ramp.cwiseAbs().maxCoeff()) << rho;
  }
}

TEST(GainsExport, LinearInterpolationMeetsTheRecordedErrorOffTheGrid) {
  const Fixture& f = fixture();
  EXPECT_LE(f.gains.interpolation_error, 1e-6);
  // Random rho values in the upper active segment, interpolated the way the run-time observer will.
  std::mt19937 random(3);
  std::uniform_real_distribution<double> uniform(f.gains.rho_eps, f.gains.rho_max);
  for (int trial = 0; trial < 20; ++trial) {
    const double rho = uniform(random);
    std::size_t i = 0;
    while (!(f.gains.rho_grid[i] <= rho && rho <= f.gains.rho_grid[i + 1] && f.gains.rho_grid[i] >= f.gains.rho_eps)) ++i;
    const double w = (rho - f.gains.rho_grid[i]) / (f.gains.rho_grid[i + 1] - f.gains.rho_grid[i]);
    const Eigen::MatrixXd phi = (1 - w) * f.gains.phi[i] + w * f.gains.phi[i + 1];
    const Eigen::MatrixXd L = f.design.gain(rho);
    const Eigen::MatrixXd exact = ((f.design.model.A(rho) - L * f.design.model.C(rho)) * f.gains.sample_time).exp();
    // The midpoint error bounds the error anywhere in the interval (it is quadratic, largest at the middle).
    EXPECT_LE((phi - exact).cwiseAbs().maxCoeff() / exact.cwiseAbs().maxCoeff(), f.gains.interpolation_error * 1.01) << rho;
  }
}

TEST(GainsFile, RoundTripsExactlyAndAnalyzeSeesTheSameDesign) {
  const Fixture& f = fixture();
  const auto path = std::filesystem::temp_directory_path() / "lpvfe-gains-roundtrip.toml";
  io::writeGainsFile(f.gains, path.string());
  const io::GainsFile back = io::readGainsFile(path.string());
  std::filesystem::remove(path);
  EXPECT_EQ(back.A0, f.gains.A0);
  EXPECT_EQ(back.vertex_gain[0], f.gains.vertex_gain[0]);
  EXPECT_EQ(back.phi.back(), f.gains.phi.back());
  EXPECT_EQ(back.gamma_ramp.front(), f.gains.gamma_ramp.front());
  EXPECT_EQ(back.rho_grid, f.gains.rho_grid);
  EXPECT_EQ(back.vehicle.damper.c_nom, 59.97);
  EXPECT_EQ(back.guarantee, f.gains.guarantee);
  const ObserverDesign rebuilt = designFromGainsFile(back);
  for (double rho : {-15.0, -1.0, 0.0, 2.1, 18.0}) EXPECT_EQ(rebuilt.gain(rho), f.design.gain(rho)) << rho;
  const VerificationReport again = verifyDesign(rebuilt, 201);
  EXPECT_EQ(again.failures_in_scope, 0);
  EXPECT_DOUBLE_EQ(again.worst_hinf_in_scope, f.report.worst_hinf_in_scope);
}

// The in-memory form a campaign's MPI ranks pass a design in: the file's text, byte for byte, and read back
// to the same numbers (every entry compared bit for bit, not within a tolerance).
TEST(GainsFile, TextInMemoryIsTheFileAndReadsBackBitForBit) {
  const Fixture& f = fixture();
  const auto path = std::filesystem::temp_directory_path() / "lpvfe-gains-text.toml";
  io::writeGainsFile(f.gains, path.string());
  std::ifstream in(path, std::ios::binary);
  const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::filesystem::remove(path);
  const std::string text = io::gainsFileText(f.gains);
  EXPECT_EQ(text, file);
  const io::GainsFile back = io::parseGainsText(text, "a design from rank 1");
  EXPECT_EQ(back.source, "a design from rank 1");
  EXPECT_TRUE(back.load_warnings.empty());
  EXPECT_EQ(io::gainsFileText(back), text);
  ASSERT_EQ(back.phi.size(), f.gains.phi.size());
  for (std::size_t k = 0; k < back.phi.size(); ++k) {
    EXPECT_EQ(back.phi[k], f.gains.phi[k]) << k;
    EXPECT_EQ(back.gamma[k], f.gains.gamma[k]) << k;
    EXPECT_EQ(back.gamma_ramp[k], f.gains.gamma_ramp[k]) << k;
  }
  for (std::size_t v = 0; v < back.vertex_gain.size(); ++v) EXPECT_EQ(back.vertex_gain[v], f.gains.vertex_gain[v]);
  EXPECT_EQ(back.certified_hinf, f.gains.certified_hinf);
  // A damaged text is refused as a file is, naming the label.
  std::string damaged = text;
  damaged.replace(damaged.find("format = \"lpvfe-gains\""), 22, "format = \"other-thing\"");
  try {
    io::parseGainsText(damaged, "a design from rank 1");
    ADD_FAILURE() << "a damaged text was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("a design from rank 1"), std::string::npos) << e.what();
  }
}

// design.performance_output is written only for an all-states design (a default design's file is as before)
// and comes back through the file, the digest check included.
TEST(GainsFile, KeepsThePerformanceOutputOfAnAllStatesDesign) {
  const Fixture& f = fixture();
  const auto dir = std::filesystem::temp_directory_path();
  const auto default_path = dir / "lpvfe-gains-alpha-output.toml";
  io::writeGainsFile(f.gains, default_path.string());
  std::ifstream default_file(default_path);
  const std::string default_text((std::istreambuf_iterator<char>(default_file)), std::istreambuf_iterator<char>());
  EXPECT_EQ(default_text.find("performance_output"), std::string::npos);
  EXPECT_EQ(io::readGainsFile(default_path.string()).performance_output, io::PerformanceOutput::kAlpha);
  std::filesystem::remove(default_path);

  const vehicle::VehicleParameters vehicle;
  SynthesisSettings settings;
  settings.performance_output = io::PerformanceOutput::kAllStates;
  const ObserverDesign design =
      synthesizeObserver(buildAugmentedModel(vehicle.corner, sineRoadModel(2 * M_PI * 6.9)), 21.0, settings);
  ASSERT_TRUE(design.ok()) << design.failure;
  const io::GainsFile gains = toGainsFile(design, verifyDesign(design, 51), vehicle, GainsExportOptions{0.001, 1e-6, "soben-car"});
  const auto path = dir / "lpvfe-gains-all-states-output.toml";
  io::writeGainsFile(gains, path.string());
  const io::GainsFile back = io::readGainsFile(path.string());
  EXPECT_EQ(back.performance_output, io::PerformanceOutput::kAllStates);
  // The digest covers the key: a file whose all-states is edited to alpha is refused as edited.
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  const std::string from = "performance_output = \"all-states\"";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "performance_output = \"alpha\"");
  std::ofstream(path) << text;
  EXPECT_THROW((void)io::readGainsFile(path.string()), InputError);
  std::filesystem::remove(path);
  EXPECT_EQ(designFromGainsFile(back).settings.performance_output, io::PerformanceOutput::kAllStates);
  EXPECT_EQ(back.trace_n, gains.trace_n);
}

TEST(GainsFile, RefusesFilesWithMissingFieldsOrMadeForAnotherModel) {
  const Fixture& f = fixture();
  const auto path = std::filesystem::temp_directory_path() / "lpvfe-gains-bad.toml";
  io::writeGainsFile(f.gains, path.string());
  std::string text;
  {
    std::ifstream in(path);
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  auto expectRefused = [&](const std::string& edited, const std::string& key) {
    std::ofstream(path) << edited;
    try {
      io::readGainsFile(path.string());
      ADD_FAILURE() << "accepted a gains file without/with a bad '" << key << "'";
    } catch (const InputError& error) {
      EXPECT_NE(std::string(error.what()).find(key), std::string::npos) << error.what();
      EXPECT_NE(std::string(error.what()).find(path.string()), std::string::npos) << error.what();
    }
  };
  auto without = [&](const std::string& line_start) {
    std::string edited = text;
    const auto at = edited.find("\n" + line_start);
    edited.erase(at + 1, edited.find('\n', at + 1) - at);
    return edited;
  };
  expectRefused(without("tau = "), "damper.tau");
  expectRefused(without("sample_time = "), "discrete.sample_time");
  std::string other_model = text;
  other_model.replace(other_model.find("states = 7"), 10, "states = 9");
  expectRefused(other_model, "model.states");
  std::string not_gains = text;
  not_gains.replace(not_gains.find("lpvfe-gains"), 11, "lpvfe-other");
  expectRefused(not_gains, "format");
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace lpvfe::lpv
