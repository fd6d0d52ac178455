// The compact ("smooth") schedule the library derives from the gains file's table (estimation/lpv_observer.h,
// docs/embedded.md "The compact schedule"): it fits the table at its grid points and the exact discretisation
// between them, it uses the mirror symmetry only where the table has it, it falls back to the table when the
// table is not smooth, its Phi is as stable as the design claims on a fine rho grid, and the generated code
// runs it bit for bit as the library does.
#include <gtest/gtest.h>

#include "codegen_test_support.h"

namespace lpvfe::codegen::testing {
namespace {

using estimation::LpvObserver;
using estimation::LpvObserverOptions;

LpvObserverOptions tableOptions() {
  LpvObserverOptions o;
  o.smooth_schedule = false;
  return o;
}

// The design of the codegen tests' default gains (paper-appendix-a: the Soben car, banded), with its table
// refined to the export's limit (129 points per segment): the exact discretisation at 16 points between each
// pair of the default table's grid points.
const io::GainsFile& exactTable(const io::GainsFile& coarse) {
  static std::unique_ptr<io::GainsFile> fine;
  if (fine) return *fine;
  const vehicle::VehicleParameters vehicle = io::loadVehicle(coarse.vehicle_file);
  const lpv::AugmentedModel model =
      lpv::buildAugmentedModel(vehicle.corner, lpv::sineRoadModel(coarse.road_parameter));
  const lpv::ObserverDesign design = lpv::synthesizeObserver(model, vehicle::forceRange(vehicle.damper), lpv::SynthesisSettings{});
  EXPECT_TRUE(design.ok());
  lpv::GainsExportOptions options;
  options.vehicle_file = coarse.vehicle_file;
  options.interpolation_tolerance = 0.0;  // refine to the limit
  fine = std::make_unique<io::GainsFile>(lpv::toGainsFile(design, lpv::verifyDesign(design, 11), vehicle, options));
  return *fine;
}

// max over the entries of |a - b| / the column's scale (the largest |entry| of the column in `scale_of`).
double columnRelative(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::VectorXd& scale) {
  double worst = 0.0;
  for (Eigen::Index c = 0; c < a.cols(); ++c) worst = std::max(worst, (a.col(c) - b.col(c)).cwiseAbs().maxCoeff() / scale(c));
  return worst;
}

Eigen::MatrixXd stacked(const LpvObserver& o, double rho, int inputs) {
  LpvObserver::Matrix phi;
  LpvObserver::InputMatrix gamma, ramp;
  o.scheduleAt(rho, phi, gamma, ramp);
  Eigen::MatrixXd m(phi.rows(), phi.cols() + 2 * inputs);
  m << phi, gamma.leftCols(inputs), ramp.leftCols(inputs);
  return m;
}

double radiusOfMovingModes(const Eigen::MatrixXd& phi, Eigen::Index alpha) {
  bool unit = true;
  for (Eigen::Index i = 0; i < phi.rows(); ++i) unit = unit && std::abs(phi(alpha, i) - (i == alpha ? 1.0 : 0.0)) <= 1e-12;
  if (!unit) return phi.eigenvalues().cwiseAbs().maxCoeff();
  Eigen::MatrixXd r(phi.rows() - 1, phi.cols() - 1);
  for (Eigen::Index i = 0, ri = 0; i < phi.rows(); ++i) {
    if (i == alpha) continue;
    for (Eigen::Index j = 0, rj = 0; j < phi.cols(); ++j) {
      if (j != alpha) r(ri, rj++) = phi(i, j);
    }
    ++ri;
  }
  return r.eigenvalues().cwiseAbs().maxCoeff();
}

TEST(CompactSchedule, DefaultDesignIsQuadraticMirroredAndFitsItsTable) {
  const io::GainsFile& g = *logged("paper-appendix-a", 8.0).gains;
  const LpvObserver o(g);
  const estimation::ScheduleReport& r = o.schedule();
  std::printf("[schedule] default design: smooth %d (%s), %d blocks, %d mirrored, per block %d constants + %d quadratics, "
              "degree <= %d, fit error %.3g, mirror error %.3g, radius margin %.3g\n",
              r.smooth, r.reason.c_str(), r.blocks, r.mirrored, r.constant_entries, r.varying_entries, r.max_degree, r.fit_error,
              r.mirror_error, r.radius_margin);
  ASSERT_TRUE(r.smooth) << r.reason;
  EXPECT_EQ(r.blocks, 2) << "the band and the positive segment; the negative one is the mirror image";
  EXPECT_EQ(r.mirrored, 1);
  EXPECT_EQ(r.max_degree, 2);
  EXPECT_LE(r.fit_error, 1e-6);
  EXPECT_LE(r.mirror_error, LpvObserver::kMirrorTolerance);
  EXPECT_LE(r.radius_margin, LpvObserver::kRadiusTolerance);
  // At most the alpha row and column of Phi and the input columns vary: >= 6 x 6 constants of the 7 x 11.
  EXPECT_GE(r.constant_entries, 36);
  EXPECT_EQ(r.constant_entries + r.varying_entries, 7 * 11);
  EXPECT_TRUE(r.shared_constants) << "the constant entries are the same in the band and outside";
  // The library's table path is still there and chosen by the flag.
  const LpvObserver table(g, tableOptions());
  EXPECT_FALSE(table.schedule().smooth);
  EXPECT_EQ(table.kernelDesign().smooth, 0);
  EXPECT_EQ(o.kernelDesign().smooth, 1);
}

// Between the grid points, against the exact discretisation: the compact schedule is closer to it than the
// table's linear interpolation (whose error the design records as interpolation_error).
TEST(CompactSchedule, FitsTheExactDiscretisationBetweenTheGridPoints) {
  const io::GainsFile& g = *logged("paper-appendix-a", 8.0).gains;
  const io::GainsFile& fine = exactTable(g);
  ASSERT_GT(fine.rho_grid.size(), 8 * g.rho_grid.size());
  const LpvObserver compact(g), table(g, tableOptions());
  ASSERT_TRUE(compact.schedule().smooth);
  const int inputs = 2, n = g.states();
  Eigen::VectorXd scale = Eigen::VectorXd::Zero(n + 2 * inputs);
  std::vector<Eigen::MatrixXd> exact;
  for (std::size_t i = 0; i < fine.rho_grid.size(); ++i) {
    Eigen::MatrixXd m(n, n + 2 * inputs);
    m << fine.phi[i], fine.gamma[i].leftCols(inputs), fine.gamma_ramp[i].leftCols(inputs);
    scale = scale.cwiseMax(m.cwiseAbs().colwise().maxCoeff().transpose());
    exact.push_back(m);
  }
  double compact_error = 0.0, table_error = 0.0;
  int checked = 0;
  for (std::size_t i = 0; i < fine.rho_grid.size(); ++i) {
    const double rho = fine.rho_grid[i];
    // the band's end points belong to the outer segments at run time (|rho| < rho_eps is the band)
    const bool band_edge = std::abs(std::abs(rho) - g.rho_eps) < 1e-12 && std::abs(fine.phi[i](g.alpha_index, g.alpha_index) - 1.0) == 0.0 &&
                           fine.phi[i].row(g.alpha_index).cwiseAbs().sum() == 1.0;
    if (band_edge) continue;
    compact_error = std::max(compact_error, columnRelative(stacked(compact, rho, inputs), exact[i], scale));
    table_error = std::max(table_error, columnRelative(stacked(table, rho, inputs), exact[i], scale));
    ++checked;
  }
  std::printf("[schedule] against the exact discretisation at %d rho (%zu per segment): compact %.3g, table %.3g "
              "(max |error| / the column's scale)\n",
              checked, fine.rho_grid.size() / 3, compact_error, table_error);
  EXPECT_GT(checked, 300);
  EXPECT_LE(compact_error, 1e-6);
  EXPECT_LT(compact_error, table_error);
}

// The design's decay claim on what runs: the compact Phi's moving modes have spectral radius <= e^{-beta T}
// (the banded design's guarantee at every frozen rho) on 1001 rho across the design range.
TEST(CompactSchedule, IsAsStableAsTheDesignClaimsOnAFineGrid) {
  const io::GainsFile& g = *logged("paper-appendix-a", 8.0).gains;
  const LpvObserver o(g);
  ASSERT_TRUE(o.schedule().smooth);
  const double bound = std::exp(-g.decay_rate * g.sample_time);
  double worst = 0.0, worst_rho = 0.0;
  for (int k = 0; k <= 1000; ++k) {
    const double rho = -g.rho_max + 2.0 * g.rho_max * k / 1000.0;
    LpvObserver::Matrix phi;
    LpvObserver::InputMatrix gamma, ramp;
    o.scheduleAt(rho, phi, gamma, ramp);
    const double margin = radiusOfMovingModes(phi, g.alpha_index) - bound;
    if (margin > worst || k == 0) {
      worst = margin;
      worst_rho = rho;
    }
  }
  std::printf("[schedule] 1001 rho: max spectral radius of the compact Phi - e^{-beta T} = %.3g (at rho = %.3g N; "
              "e^{-beta T} = %.6f)\n",
              worst, worst_rho, bound);
  EXPECT_LE(worst, LpvObserver::kRadiusTolerance);
}

// A table whose negative segment is not the mirror image (to kMirrorTolerance) is fitted on its own.
TEST(CompactSchedule, UsesTheMirrorOnlyWhereTheTableHasIt) {
  io::GainsFile g = *logged("paper-appendix-a", 8.0).gains;
  g.gamma[2](0, 0) *= 1.0 + 1e-9;  // a point of the negative segment, well within the fit tolerance
  const LpvObserver o(g);
  EXPECT_TRUE(o.schedule().smooth) << o.schedule().reason;
  EXPECT_EQ(o.schedule().mirrored, 0);
  EXPECT_EQ(o.schedule().blocks, 3);
}

// A table that is not smooth: the table runs, unchanged (bit for bit the table path).
TEST(CompactSchedule, FallsBackToTheTableWhenTheTableIsNotSmooth) {
  const Logged& l = logged("paper-appendix-a", 8.0);
  io::GainsFile g = *l.gains;
  g.gamma[22](0, 1) *= 1.01;  // one grid point of the positive segment off its smooth curve
  const LpvObserver o(g);
  std::printf("[schedule] a kinked table: smooth %d (%s)\n", o.schedule().smooth, o.schedule().reason.c_str());
  EXPECT_FALSE(o.schedule().smooth);
  EXPECT_NE(o.schedule().reason.find("differs from the table"), std::string::npos) << o.schedule().reason;
  EXPECT_EQ(o.kernelDesign().smooth, 0);
  LpvObserverOptions off;
  off.smooth_schedule = false;
  LpvObserver a(g), b(g, off);
  const auto& z = l.run.column("z_def");
  const auto& acc = l.run.column("zs_ddot");
  const auto& d = l.run.column("d_c");
  for (std::size_t k = 0; k < z.size(); ++k) {
    estimation::SensorSample s;
    s.z_def = z[k];
    s.zs_ddot = acc[k];
    s.d_c = d[k];
    ASSERT_EQ(a.step(s).alpha_hat, b.step(s).alpha_hat) << k;
  }
}

// The compact schedule against the table on a paper run: alpha_hat moves by rounding-level amounts only.
TEST(CompactSchedule, ChangesTheEstimateOnlySlightly) {
  const Logged& l = logged("paper-appendix-a", 8.0);
  LpvObserver compact(*l.gains), table(*l.gains, tableOptions());
  const auto& z = l.run.column("z_def");
  const auto& acc = l.run.column("zs_ddot");
  const auto& d = l.run.column("d_c");
  double worst = 0.0;
  for (std::size_t k = 0; k < z.size(); ++k) {
    estimation::SensorSample s;
    s.z_def = z[k];
    s.zs_ddot = acc[k];
    s.d_c = d[k];
    worst = std::max(worst, std::abs(compact.step(s).alpha_hat - table.step(s).alpha_hat));
  }
  std::printf("[schedule] paper-appendix-a: max |alpha_hat(compact) - alpha_hat(table)| = %.3g\n", worst);
  EXPECT_LE(worst, 1e-4);
}

// The paper's vertex design (one segment over [-rho_max, rho_max], no mirror symmetry): whichever schedule
// the library picks, the generated double code runs it bit for bit.
TEST(CompactSchedule, PaperVertexDesignMatchesTheGeneratedCodeBitForBit) {
  const Logged& l = logged("paper-appendix-a", 8.0);
  const io::GainsFile& base = *l.gains;
  const vehicle::VehicleParameters vehicle = io::loadVehicle(base.vehicle_file);
  const lpv::AugmentedModel model = lpv::buildAugmentedModel(vehicle.corner, lpv::sineRoadModel(base.road_parameter));
  lpv::SynthesisSettings settings;
  settings.scheduling = lpv::Scheduling::kPaperVertex;
  const lpv::ObserverDesign design = lpv::synthesizeObserver(model, vehicle::forceRange(vehicle.damper), settings);
  ASSERT_TRUE(design.ok());
  lpv::GainsExportOptions options;
  options.vehicle_file = base.vehicle_file;
  io::GainsFile g = lpv::toGainsFile(design, lpv::verifyDesign(design, 11), vehicle, options);
  g.source = "the paper-vertex test design";
  const LpvObserver o(g);
  const estimation::ScheduleReport& r = o.schedule();
  std::printf("[schedule] paper-vertex: smooth %d (%s), %d blocks, %d mirrored, fit error %.3g\n", r.smooth, r.reason.c_str(),
              r.blocks, r.mirrored, r.fit_error);
  EXPECT_EQ(r.mirrored, 0);
  Scratch scratch;
  ASSERT_TRUE(haveTool("gcc", scratch));
  CodegenOptions co;
  ASSERT_TRUE(buildDriver(generateObserver(g, co), scratch, "vertex"));
  const Outputs library = runLibrary(g, l.run, "", false);
  const Outputs generated = runDriver(scratch, "vertex", sensorText(l.run, "", false));
  const Comparison c = compare(library, generated);
  EXPECT_EQ(c.alpha, 0.0);
  EXPECT_EQ(c.rho, 0.0);
  EXPECT_EQ(c.verdict_mismatches, 0);
}

}  // namespace
}  // namespace lpvfe::codegen::testing
