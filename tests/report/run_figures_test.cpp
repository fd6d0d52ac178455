// report/run_figures.h: which figures a run gets, from which columns, in which units.
#include "lpvfe/report/run_figures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "lpvfe/error.h"

namespace lpvfe::testing {
namespace {

io::TimeSeries quarterCarRun(bool with_estimators) {
  io::TimeSeries run;
  run.source = "run.csv";
  const std::size_t n = 200;
  std::vector<double> t(n), z(n), a(n), dc(n, 0.25), f(n), fh(n), alpha(n), zt(n), rho(n), upd(n), hat(n), alarm(n);
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = 0.001 * static_cast<double>(i);
    z[i] = 0.004 * std::sin(40.0 * t[i]);
    a[i] = std::cos(40.0 * t[i]);
    fh[i] = 20.0 * std::sin(40.0 * t[i]);
    alpha[i] = i < 100 ? 1.0 : 0.5;
    f[i] = alpha[i] * fh[i];
    zt[i] = 0.16 * std::cos(40.0 * t[i]);
    rho[i] = fh[i];
    upd[i] = std::abs(rho[i]) >= 2.1 ? 1.0 : 0.0;
    hat[i] = 1.0;
    alarm[i] = i > 150 ? 1.0 : 0.0;
  }
  run.add("t", t);
  run.add("z_def", z);
  run.add("zs_ddot", a);
  run.add("d_c", dc);
  run.add("F_ER", f);
  run.add("F_ER_healthy", fh);
  run.add("alpha", alpha);
  run.add("z_def_dot_true", zt);
  if (with_estimators) {
    run.add("alpha_hat_lpv", hat);
    run.add("alarm_lpv", alarm);
    run.add("rho_lpv", rho);
    run.add("updating_lpv", upd);
    run.add("alpha_hat_smo", hat);
    run.add("alarm_smo", alarm);
  }
  return run;
}

TEST(RunFigures, AQuarterCarRunGetsTheFiveStandardFigures) {
  const report::RunFigureSet set = report::standardRunFigures(quarterCarRun(true));
  std::vector<std::string> names;
  for (const auto& job : set.jobs) names.push_back(job.figure.name);
  EXPECT_EQ(names, (std::vector<std::string>{"alpha", "forces", "outputs", "rho", "alarms"}));
  EXPECT_TRUE(set.skipped.empty());
  const report::PlotJob& alpha = set.jobs[0];
  ASSERT_EQ(alpha.figure.panels.size(), 1u);
  ASSERT_EQ(alpha.figure.panels[0].curves.size(), 3u);  // truth + two estimators
  EXPECT_EQ(alpha.figure.panels[0].curves[0].style, report::Curve::Style::kTruth);
  // The LPV observer last, drawn on top of the baseline.
  EXPECT_EQ(alpha.figure.panels[0].curves[2].column, "alpha_hat_lpv");
  EXPECT_EQ(alpha.data.names, (std::vector<std::string>{"t", "alpha", "alpha_hat_lpv", "alpha_hat_smo"}));
  // The metrics are in the description: alpha_hat = 1 against alpha = 0.5 over the second half gives rmse 0.5.
  EXPECT_NE(alpha.description.find("lpv: rmse 0.5000"), std::string::npos) << alpha.description;
  EXPECT_EQ(alpha.description.find("WARNING"), std::string::npos);
  // Units: the outputs figure draws millimetres.
  const report::PlotJob& outputs = set.jobs[2];
  EXPECT_DOUBLE_EQ(outputs.data.column("z_def_mm")[10], 1e3 * quarterCarRun(true).column("z_def")[10]);
  // The rho figure draws the frozen band read off the run, and both panels.
  const report::PlotJob& rho = set.jobs[3];
  ASSERT_EQ(rho.figure.panels.size(), 2u);
  ASSERT_EQ(rho.figure.panels[0].bands.size(), 1u);  // no gains file: no design range
  // The smallest sampled |rho| at or above the band edge: within one sample's change (20 N x 40 rad/s x 1 ms).
  const report::Band& frozen = rho.figure.panels[0].bands[0];
  EXPECT_GE(frozen.high, 2.1);
  EXPECT_LE(frozen.high, 2.1 + 0.8);
  EXPECT_DOUBLE_EQ(frozen.low, -frozen.high);
  EXPECT_NE(rho.description.find("not drawn: the run does not record it"), std::string::npos) << rho.description;
  EXPECT_EQ(set.jobs[4].figure.panels.size(), 2u);  // one alarm panel per estimator
  // The updated share per 0.5 s window (the whole 0.2 s run here): a direct count of the flag.
  const auto& share = rho.data.column("updated_share_lpv");
  const io::TimeSeries run = quarterCarRun(true);  // owned here: column() returns a reference into it
  const auto& flag = run.column("updating_lpv");
  double ones = 0.0;
  for (const double f : flag) ones += f;
  EXPECT_NEAR(share.back(), ones / static_cast<double>(flag.size()), 1e-12);
  EXPECT_NE(frozen.title.find("read off the run"), std::string::npos);
}

TEST(RunFigures, IdenticalRhoColumnsAreDrawnOnceAndAnImplausibleEstimateIsFlagged) {
  io::TimeSeries run = quarterCarRun(true);
  run.add("rho_smo", run.column("rho_lpv"));
  run.add("updating_smo", run.column("updating_lpv"));
  std::vector<double> wild = run.column("alpha_hat_smo");
  wild[120] = 3.6;
  run.columns[static_cast<std::size_t>(std::find(run.names.begin(), run.names.end(), "alpha_hat_smo") - run.names.begin())] = wild;
  const report::RunFigureSet set = report::standardRunFigures(run, 2.1);
  const report::PlotJob& rho = set.jobs[3];
  ASSERT_EQ(rho.figure.panels[0].curves.size(), 1u);
  EXPECT_NE(rho.figure.panels[0].curves[0].title.find("rho lpv = smo"), std::string::npos);
  EXPECT_NE(rho.figure.panels[0].bands[0].title.find("gains file"), std::string::npos);
  const std::string& description = set.jobs[0].description;
  EXPECT_NE(description.find("WARNING: alpha_hat smo leaves [0.0, 1.2]"), std::string::npos) << description;
  EXPECT_EQ(description.find("WARNING: alpha_hat lpv"), std::string::npos) << description;
}

// rho = 20 sin(40 t) N: with rho_max = 15 N the share of samples beyond the range is the share of the period with
// |sin| > 0.75, 1 - (2/pi) asin(0.75) = 0.46 for whole periods; counted here on the run's own samples.
TEST(RunFigures, TheDesignRangeIsShadedAndTheShareBeyondItReported) {
  const io::TimeSeries run = quarterCarRun(true);
  const report::RunFigureSet set = report::standardRunFigures(run, 2.1, 15.0);
  const report::PlotJob& rho = set.jobs[3];
  const report::Panel& panel = rho.figure.panels[0];
  ASSERT_EQ(panel.bands.size(), 3u);
  EXPECT_DOUBLE_EQ(panel.bands[1].low, 15.0);
  EXPECT_TRUE(std::isinf(panel.bands[1].high));
  EXPECT_DOUBLE_EQ(panel.bands[2].high, -15.0);
  EXPECT_TRUE(std::isinf(panel.bands[2].low));
  // The y range shows the largest sampled |rho| (about 20 N) with a 10 % margin.
  const auto& values = run.column("rho_lpv");
  double largest = 0.0;
  for (const double v : values) largest = std::max(largest, std::abs(v));
  ASSERT_TRUE(panel.y_range.has_value());
  EXPECT_NEAR(panel.y_range->second, 1.1 * largest, 1e-12);
  EXPECT_NEAR(panel.y_range->first, -1.1 * largest, 1e-12);
  double beyond = 0.0, inside = 0.0;
  for (const double v : values) beyond += std::abs(v) > 15.0, inside += std::abs(v) < 2.1;
  std::ostringstream expected_beyond, expected_inside;
  expected_beyond.setf(std::ios::fixed);
  expected_inside.setf(std::ios::fixed);
  expected_beyond.precision(1);
  expected_inside.precision(1);
  expected_beyond << "beyond the design range in " << 100.0 * beyond / static_cast<double>(values.size()) << " %";
  expected_inside << "in the frozen band in " << 100.0 * inside / static_cast<double>(values.size()) << " %";
  EXPECT_NE(rho.description.find(expected_beyond.str()), std::string::npos) << rho.description;
  EXPECT_NE(rho.description.find(expected_inside.str()), std::string::npos) << rho.description;
  EXPECT_NE(rho.description.find("more than 5 %"), std::string::npos) << rho.description;
  // A range the run never leaves: nothing beyond it, and no warning.
  const report::RunFigureSet wide_set = report::standardRunFigures(run, 2.1, 30.0);  // owned: jobs[3] is read below
  const report::PlotJob& wide = wide_set.jobs[3];
  EXPECT_NE(wide.description.find("beyond the design range in 0.0 %"), std::string::npos) << wide.description;
  EXPECT_EQ(wide.description.find("more than 5 %"), std::string::npos);
  EXPECT_NEAR(wide.figure.panels[0].y_range->second, 33.0, 1e-9);  // +-rho_max shown although never reached
}

TEST(RunFigures, ALogWithoutForcesGetsADutyFigureNamedForWhatItDraws) {
  io::TimeSeries log;
  log.source = "log.csv";
  const io::TimeSeries run = quarterCarRun(true);
  for (const char* c : {"t", "z_def", "zs_ddot", "d_c", "alpha_hat_lpv"}) log.add(c, run.column(c));
  const report::RunFigureSet set = report::standardRunFigures(log);
  const auto forces = std::find_if(set.jobs.begin(), set.jobs.end(), [](const auto& j) { return j.figure.name == "forces"; });
  ASSERT_NE(forces, set.jobs.end());
  EXPECT_EQ(forces->figure.title, "PWM duty cycle");
  EXPECT_EQ(forces->description.find("damper force a fault-free"), std::string::npos);
}

TEST(RunFigures, AGivenBandWinsAndARunWithoutEstimatorsSkipsTheirFigures) {
  const report::RunFigureSet given = report::standardRunFigures(quarterCarRun(true), 3.0);
  EXPECT_DOUBLE_EQ(given.jobs[3].figure.panels[0].bands[0].high, 3.0);
  const report::RunFigureSet plain = report::standardRunFigures(quarterCarRun(false));
  std::vector<std::string> names;
  for (const auto& job : plain.jobs) names.push_back(job.figure.name);
  EXPECT_EQ(names, (std::vector<std::string>{"forces", "outputs"}));
  EXPECT_EQ(plain.skipped.size(), 3u);
}

TEST(RunFigures, AFullVehicleRunGetsOneSetPerCorner) {
  const io::TimeSeries quarter = quarterCarRun(true);
  io::TimeSeries full;
  full.source = "full.csv";
  full.add("t", quarter.column("t"));
  for (const char* corner : {"_fl", "_rr"}) {
    for (std::size_t c = 1; c < quarter.names.size(); ++c) full.add(quarter.names[c] + corner, quarter.columns[c]);
  }
  EXPECT_EQ(report::runCorners(full), (std::vector<std::string>{"_fl", "_rr"}));
  EXPECT_EQ(report::runEstimators(full, "_fl"), (std::vector<std::string>{"lpv", "smo"}));
  const report::RunFigureSet set = report::standardRunFigures(full);
  ASSERT_EQ(set.jobs.size(), 10u);
  EXPECT_EQ(set.jobs[0].figure.name, "alpha-fl");
  EXPECT_EQ(set.jobs[5].figure.name, "alpha-rr");
  EXPECT_NE(set.jobs[5].figure.title.find("corner rr"), std::string::npos);
}

TEST(RunFigures, ANonRunIsBadInput) {
  io::TimeSeries other;
  other.source = "other.csv";
  other.add("t", {0.0, 1.0});
  other.add("x", {0.0, 1.0});
  EXPECT_THROW(report::standardRunFigures(other), InputError);
}

}  // namespace
}  // namespace lpvfe::testing
