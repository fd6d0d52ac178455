// Road profiles: analytic sine and bump, the ISO 8608 generator's spectrum against the class line, the file
// road's interpolation and error messages, and the track / corner views.
#include "lpvfe/vehicle/road.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include <unsupported/Eigen/FFT>

#include "lpvfe/error.h"

namespace lpvfe::vehicle {
namespace {

constexpr double kPi = std::numbers::pi;

std::string writeFile(const std::string& name, const std::string& content) {
  const std::string path = (std::filesystem::path(testing::TempDir()) / name).string();
  std::ofstream(path) << content;
  return path;
}

// Expects `f` to throw InputError whose message contains every piece of `parts`.
template <class F>
void expectInputError(F&& f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "no InputError thrown";
  } catch (const InputError& e) {
    for (const auto& part : parts) EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

// ------------------------------------------------------------------------------------------------- sine
TEST(SineRoad, HeightAndVelocityAreAnalytic) {
  const SineRoad road(0.005, 5.0, 0.3);
  for (double t : {0.0, 0.013, 0.2, 1.7, -0.4}) {
    EXPECT_NEAR(road.height(t), 0.005 * std::sin(2 * kPi * 5 * t + 0.3), 1e-15);
    EXPECT_NEAR(road.velocity(t), 0.005 * 2 * kPi * 5 * std::cos(2 * kPi * 5 * t + 0.3), 1e-13);
  }
}

TEST(SineRoad, RejectsNegativeAmplitude) {
  expectInputError([] { SineRoad(-1.0, 5.0); }, {"amplitude", "-1"});
}

// ------------------------------------------------------------------------------------------------- bump
TEST(BumpRoad, PeakAtMiddleZeroOutsideAndContinuous) {
  const double h = 0.02, l = 0.6, v = 3.0, t0 = 1.0;
  const BumpRoad road(h, l, v, t0);
  const double dur = l / v;
  EXPECT_DOUBLE_EQ(road.duration(), dur);
  EXPECT_NEAR(road.height(t0 + dur / 2), h, 1e-15);
  EXPECT_EQ(road.height(t0 - 0.1), 0.0);
  EXPECT_EQ(road.height(t0 + dur + 0.1), 0.0);
  EXPECT_EQ(road.velocity(t0 - 0.1), 0.0);
  EXPECT_EQ(road.velocity(t0 + dur + 1e-9), 0.0);
  EXPECT_NEAR(road.height(t0 + 1e-9), 0.0, 1e-12);  // continuous at both ends
  EXPECT_NEAR(road.height(t0 + dur - 1e-9), 0.0, 1e-12);
  EXPECT_NEAR(road.velocity(t0 + dur / 2), 0.0, 1e-12);  // flat at the top
  // Largest rate at a quarter: h/2 * 2 pi v / l.
  EXPECT_NEAR(road.velocity(t0 + dur / 4), 0.5 * h * 2 * kPi * v / l, 1e-12);
  const double t = t0 + 0.37 * dur, d = 1e-6;
  EXPECT_NEAR(road.velocity(t), (road.height(t + d) - road.height(t - d)) / (2 * d), 1e-7);
}

TEST(BumpRoad, RejectsZeroLengthAndSpeed) {
  expectInputError([] { BumpRoad(0.01, 0.0, 1.0, 0.0); }, {"length", "0"});
  expectInputError([] { BumpRoad(0.01, 0.5, -2.0, 0.0); }, {"speed", "-2"});
}

// -------------------------------------------------------------------------------------------- ISO 8608
TEST(Iso8608Road, ClassReferenceValues) {
  EXPECT_DOUBLE_EQ(Iso8608Road::referencePsd('A'), 16e-6);
  EXPECT_DOUBLE_EQ(Iso8608Road::referencePsd('C'), 256e-6);
  EXPECT_DOUBLE_EQ(Iso8608Road::referencePsd('e'), 4096e-6);
  EXPECT_DOUBLE_EQ(Iso8608Road::referencePsd('H'), 262144e-6);
  EXPECT_DOUBLE_EQ(Iso8608Road::referencePsd('C', 0.2), 64e-6);  // (0.2/0.1)^-2 = 1/4
  expectInputError([] { Iso8608Road::referencePsd('K'); }, {"'K'"});
}

// One-sided spatial PSD (m^3) by Welch's method (Hann window, 50 % overlap) of samples taken through the public
// time interface height(t) at x = j dx, x = speed t: it exercises the spatial grid, the interpolation and the
// speed mapping. Accumulates into `psd` (size nseg/2 + 1) and returns the number of segments added.
int addWelch(const RoadProfile& road, double speed, double dx, std::size_t n_samples, std::size_t nseg,
             std::vector<double>& psd) {
  std::vector<double> z(n_samples);
  for (std::size_t j = 0; j < n_samples; ++j) z[j] = road.height(static_cast<double>(j) * dx / speed);
  std::vector<double> window(nseg);
  double w2 = 0.0;
  for (std::size_t i = 0; i < nseg; ++i) {
    window[i] = 0.5 - 0.5 * std::cos(2 * kPi * static_cast<double>(i) / static_cast<double>(nseg));
    w2 += window[i] * window[i];
  }
  Eigen::FFT<double> fft;
  std::vector<double> segment(nseg);
  std::vector<std::complex<double>> spectrum;
  int count = 0;
  for (std::size_t start = 0; start + nseg <= n_samples; start += nseg / 2) {
    double mean = 0.0;
    for (std::size_t i = 0; i < nseg; ++i) mean += z[start + i];
    mean /= static_cast<double>(nseg);
    for (std::size_t i = 0; i < nseg; ++i) segment[i] = (z[start + i] - mean) * window[i];
    fft.fwd(spectrum, segment);
    for (std::size_t k = 1; k < nseg / 2; ++k) psd[k] += 2.0 * std::norm(spectrum[k]) * dx / w2;
    ++count;
  }
  return count;
}

struct BandCheck {
  double worst_ratio_low = 1e9, worst_ratio_high = 0.0;
};

// Measured vs reference PSD, averaged over the bins of each 1/3-octave band from 0.0625 to ~2.5 cycles/m.
BandCheck compareThirdOctaves(const std::vector<double>& psd, double dn, char iso_class) {
  BandCheck result;
  for (int i = 0; i < 16; ++i) {
    const double lo = 0.0625 * std::pow(2.0, i / 3.0), hi = 0.0625 * std::pow(2.0, (i + 1) / 3.0);
    double measured = 0.0, reference = 0.0;
    for (std::size_t k = 1; k < psd.size(); ++k) {
      const double n = static_cast<double>(k) * dn;
      if (n < lo || n >= hi) continue;
      measured += psd[k];
      reference += Iso8608Road::referencePsd(iso_class, n);
    }
    const double ratio = measured / reference;
    result.worst_ratio_low = std::min(result.worst_ratio_low, ratio);
    result.worst_ratio_high = std::max(result.worst_ratio_high, ratio);
    EXPECT_NEAR(ratio, 1.0, 0.20) << "class " << iso_class << ", band [" << lo << ", " << hi << ") cycles/m";
  }
  return result;
}

TEST(Iso8608Road, WelchPsdMatchesClassLineInThirdOctaveBands) {
  const double dx = 0.05;                  // m: Nyquist 10 cycles/m, above the 2.83 band edge
  const std::size_t nseg = 4096;           // 204.8 m segments: 0.0049 cycles/m resolution
  const std::size_t n_samples = 40000;     // 2 km per seed
  const double dn = 1.0 / (static_cast<double>(nseg) * dx);
  std::uint64_t seed = 11;
  for (char iso_class : {'A', 'C', 'E'}) {
    std::vector<double> psd(nseg / 2 + 1, 0.0);
    int segments = 0;
    for (int s = 0; s < 4; ++s) {
      Iso8608Road::Options options;
      options.iso_class = iso_class;
      options.speed = 20.0;
      options.seed = seed++;
      options.min_length = static_cast<double>(n_samples) * dx;
      const Iso8608Road road(options);
      segments += addWelch(road, options.speed, dx, n_samples, nseg, psd);
    }
    for (double& p : psd) p /= segments;
    const BandCheck check = compareThirdOctaves(psd, dn, iso_class);
    RecordProperty(std::string("class_") + iso_class + "_ratio_range",
                   std::to_string(check.worst_ratio_low) + ".." + std::to_string(check.worst_ratio_high));
    // Above the band (3.5..8 cycles/m) there is no road: only interpolation residue, far below the class line.
    double outside = 0.0, reference = 0.0;
    for (std::size_t k = 1; k < psd.size(); ++k) {
      const double n = static_cast<double>(k) * dn;
      if (n < 3.5 || n > 8.0) continue;
      outside += psd[k];
      reference += Iso8608Road::referencePsd(iso_class, n);
    }
    EXPECT_LT(outside, 1e-3 * reference) << "class " << iso_class;
  }
}

TEST(Iso8608Road, VarianceOverOnePeriodMatchesClassIntegral) {
  Iso8608Road::Options options;
  options.iso_class = 'D';
  options.seed = 5;
  const Iso8608Road road(options);
  const auto n = static_cast<std::size_t>(std::round(road.length() / road.gridStep()));
  double sum = 0.0, sum2 = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    const double z = road.heightAtDistance(static_cast<double>(j) * road.gridStep());
    sum += z;
    sum2 += z * z;
  }
  const double mean = sum / static_cast<double>(n);
  const double variance = sum2 / static_cast<double>(n) - mean * mean;
  EXPECT_NEAR(mean, 0.0, 1e-12);  // no DC line
  // The discrete lines sample G_d(n) dn with dn = n_min / 10: a Riemann sum of n^-2, a few % from the integral.
  EXPECT_NEAR(variance / road.referenceVariance(), 1.0, 0.08);
}

// A geometrically scaled road (a 1/5 car: s = 0.2) is the class's profile with heights x sqrt(s) (PSD x s),
// the same seed drawing the same phases; its class variance scales by s.
TEST(Iso8608Road, GeometricScaleScalesThePsdAndNothingElse) {
  Iso8608Road::Options options;
  options.iso_class = 'C';
  options.seed = 3;
  const Iso8608Road full(options);
  options.geometric_scale = 0.2;
  const Iso8608Road scaled(options);
  EXPECT_NEAR(scaled.referenceVariance() / full.referenceVariance(), 0.2, 1e-12);
  for (const double x : {0.0, 1.7, 12.3, 55.5}) {
    EXPECT_NEAR(scaled.heightAtDistance(x), std::sqrt(0.2) * full.heightAtDistance(x), 1e-15) << x;
  }
  options.geometric_scale = 0.0;
  EXPECT_THROW(Iso8608Road{options}, InputError);
}

TEST(Iso8608Road, SameSeedSameRoadDifferentSeedDifferentRoad) {
  Iso8608Road::Options options;
  options.seed = 42;
  const Iso8608Road a(options), b(options);
  options.seed = 43;
  const Iso8608Road c(options);
  double sab = 0.0, sac = 0.0, saa = 0.0, scc = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const double t = 0.0031 * i;
    EXPECT_EQ(a.height(t), b.height(t));
    EXPECT_EQ(a.velocity(t), b.velocity(t));
    sab += a.height(t) * b.height(t);
    sac += a.height(t) * c.height(t);
    saa += a.height(t) * a.height(t);
    scc += c.height(t) * c.height(t);
  }
  EXPECT_LT(std::abs(sac) / std::sqrt(saa * scc), 0.3);  // independent phases: weakly correlated
  EXPECT_GT(saa, 0.0);
}

TEST(Iso8608Road, VelocityIsTheDerivativeOfHeight) {
  Iso8608Road::Options options;
  options.iso_class = 'C';
  options.speed = 15.0;
  options.n_max = 10.0;  // short waves too: the hardest case for the interpolation
  const Iso8608Road road(options);
  double max_err = 0.0, rms = 0.0;
  const double d = 1e-6;
  for (int i = 0; i < 5000; ++i) {
    const double t = 0.01234 * i - 3.0;  // negative times included (delayed rear wheels)
    const double fd = (road.height(t + d) - road.height(t - d)) / (2 * d);
    max_err = std::max(max_err, std::abs(fd - road.velocity(t)));
    rms += road.velocity(t) * road.velocity(t);
  }
  rms = std::sqrt(rms / 5000);
  EXPECT_LT(max_err, 1e-5 * rms);
}

TEST(Iso8608Road, HermiteInterpolantIsCloseToTheBandLimitedProfile) {
  // The same seed, band and length give the same spectral lines and phases whatever the grid, so a road on a
  // 4x finer grid is a near-exact reference for the interpolant between the default grid's points.
  Iso8608Road::Options options;
  options.seed = 9;
  const Iso8608Road coarse(options);
  options.points_per_wavelength = 32.0;
  const Iso8608Road fine(options);
  ASSERT_EQ(coarse.length(), fine.length());
  ASSERT_LT(fine.gridStep(), coarse.gridStep() / 3.9);
  double dz2 = 0.0, z2 = 0.0, ds2 = 0.0, s2 = 0.0, max_step_jump = 0.0;
  const double h = coarse.gridStep();
  for (int i = 0; i < 20000; ++i) {
    const double x = 0.3711 * h * i;
    dz2 += std::pow(coarse.heightAtDistance(x) - fine.heightAtDistance(x), 2);
    z2 += std::pow(fine.heightAtDistance(x), 2);
    ds2 += std::pow(coarse.slopeAtDistance(x) - fine.slopeAtDistance(x), 2);
    s2 += std::pow(fine.slopeAtDistance(x), 2);
    // C1 across grid points: no jump in height or slope.
    const double xg = (i % 1000) * h;
    max_step_jump = std::max(max_step_jump, std::abs(coarse.slopeAtDistance(xg - 1e-9 * h) -
                                                     coarse.slopeAtDistance(xg + 1e-9 * h)));
  }
  EXPECT_LT(std::sqrt(dz2 / z2), 1e-4);  // most of the height is in long waves, interpolated almost exactly
  EXPECT_LT(std::sqrt(ds2 / s2), 1e-2);  // the slope is dominated by the shortest waves: still within 1 %
  EXPECT_LT(max_step_jump, 1e-6 * std::sqrt(s2 / 20000));
}

TEST(Iso8608Road, PeriodicAndLongEnough) {
  RoadSpec spec;
  spec.kind = RoadSpec::Kind::kIso8608;
  spec.speed = 10.0;
  const auto road = makeRoad(spec, 600.0);
  const auto& iso = dynamic_cast<const Iso8608Road&>(*road);
  EXPECT_GE(iso.length(), 6000.0);
  const double period = iso.length() / spec.speed;
  for (double t : {0.1, 3.7, 250.0}) EXPECT_NEAR(road->height(t + period), road->height(t), 1e-9);
  EXPECT_NEAR(road->height(-1.0), road->height(period - 1.0), 1e-9);
}

TEST(Iso8608Road, RejectsBadOptions) {
  RoadSpec spec;
  spec.kind = RoadSpec::Kind::kIso8608;
  spec.iso_class = 'Z';
  expectInputError([&] { makeRoad(spec); }, {"'Z'"});
  spec.iso_class = 'B';
  spec.speed = 0.0;
  expectInputError([&] { makeRoad(spec); }, {"speed", "0"});
  spec.speed = 10.0;
  spec.iso_n_max = 0.005;
  expectInputError([&] { makeRoad(spec); }, {"n_min < n_max"});
  spec.iso_n_max = 2.83;
  expectInputError([&] { makeRoad(spec, 1e9); }, {"2^24", "time span"});  // 1e10 m of road: a unit mistake
}

// ------------------------------------------------------------------------------------------------- file
TEST(FileRoad, LinearInterpolationHeldOutside) {
  const auto path = writeFile("road_ok.csv", "# comment\nt, z_r ,extra\n0.0,0.0,9\n1.0,0.01,9\n\n3.0,-0.01,9\n");
  RoadSpec spec;
  spec.kind = RoadSpec::Kind::kFile;
  spec.file = path;
  const auto road = makeRoad(spec);
  EXPECT_DOUBLE_EQ(road->height(0.5), 0.005);
  EXPECT_DOUBLE_EQ(road->height(2.0), 0.0);
  EXPECT_DOUBLE_EQ(road->height(1.0), 0.01);
  EXPECT_DOUBLE_EQ(road->height(-1.0), 0.0);
  EXPECT_DOUBLE_EQ(road->height(5.0), -0.01);
  EXPECT_DOUBLE_EQ(road->velocity(0.5), 0.01);
  EXPECT_DOUBLE_EQ(road->velocity(1.0), -0.01);  // a breakpoint takes the slope of the segment it starts
  EXPECT_DOUBLE_EQ(road->velocity(2.9), -0.01);
  EXPECT_EQ(road->velocity(5.0), 0.0);
  EXPECT_EQ(road->velocity(-1.0), 0.0);
}

TEST(FileRoad, ColumnOrderDoesNotMatter) {
  const auto path = writeFile("road_swapped.csv", "z_r,t\n1e-3,0\n+3e-3,2\n");
  const FileRoad road(path);
  EXPECT_DOUBLE_EQ(road.height(1.0), 2e-3);
}

TEST(FileRoad, ErrorsNameFileAndLine) {
  const auto missing = writeFile("road_missing_col.csv", "t,z\n0,0\n");
  expectInputError([&] { FileRoad{missing}; }, {missing, "line 1", "'z_r'"});
  const auto nonmono = writeFile("road_nonmono.csv", "t,z_r\n0,0\n1,0\n0.5,0\n");
  expectInputError([&] { FileRoad{nonmono}; }, {nonmono, "line 4", "t = 0.5"});
  const auto repeated = writeFile("road_repeat.csv", "t,z_r\n0,0\n0,0\n");
  expectInputError([&] { FileRoad{repeated}; }, {repeated, "line 3"});
  const auto nan = writeFile("road_nan.csv", "t,z_r\n0,0\n1,nan\n");
  expectInputError([&] { FileRoad{nan}; }, {nan, "line 3", "z_r", "nan"});
  const auto text = writeFile("road_text.csv", "t,z_r\n0,0\n1,0.1\n2,abc\n");
  expectInputError([&] { FileRoad{text}; }, {text, "line 4", "abc"});
  const auto short_row = writeFile("road_short.csv", "t,z_r\n0,0\n1\n");
  expectInputError([&] { FileRoad{short_row}; }, {short_row, "line 3", "1 fields"});
  const auto no_header = writeFile("road_noheader.csv", "0,0\n1,0\n");
  expectInputError([&] { FileRoad{no_header}; }, {no_header, "line 1", "header"});
  const auto empty = writeFile("road_empty.csv", "t,z_r\n");
  expectInputError([&] { FileRoad{empty}; }, {empty, "no data rows"});
  expectInputError([] { FileRoad{"/nonexistent/road.csv"}; }, {"/nonexistent/road.csv", "Cannot open"});
}

// ------------------------------------------------------------------------------------------------ tracks
TEST(TrackInput, RightTrackAndRearAxleDelays) {
  RoadSpec spec;
  spec.kind = RoadSpec::Kind::kIso8608;
  spec.speed = 12.5;
  spec.right_track_scale = 0.8;
  spec.right_track_delay = 0.01;
  const double wheelbase = 2.5;
  const double span = 10.0 + largestCornerDelay(spec, wheelbase);
  EXPECT_DOUBLE_EQ(largestCornerDelay(spec, wheelbase), 0.2 + 0.01);
  const auto road = makeRoad(spec, span);
  const auto corners = cornerInputs(*road, spec, wheelbase);
  for (double t : {0.0, 0.5, 3.3}) {
    EXPECT_EQ(corners[0].heightAt(t), road->height(t));
    EXPECT_DOUBLE_EQ(corners[1].heightAt(t), 0.8 * road->height(t - 0.01));
    EXPECT_DOUBLE_EQ(corners[2].heightAt(t), road->height(t - 0.2));
    EXPECT_NEAR(corners[3].heightAt(t), 0.8 * road->height(t - 0.21), 1e-12);  // 0.01 + 0.2 != 0.21 exactly
    EXPECT_NEAR(corners[3].velocityAt(t), 0.8 * road->velocity(t - 0.21), 1e-10);
    // The rear wheel meets what the front wheel met wheelbase / speed earlier.
    // (t + 0.2) - 0.2 != t in floating point, hence a tolerance.
    EXPECT_NEAR(corners[2].heightAt(t + 0.2), corners[0].heightAt(t), 1e-12);
  }
  expectInputError([&] { cornerInputs(*road, spec, -1.0); }, {"Wheelbase", "-1"});
}

}  // namespace
}  // namespace lpvfe::vehicle
