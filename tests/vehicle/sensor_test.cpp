// Sensor model: noise statistics, reproducibility, independence of channels and corners, quantisation.
#include "lpvfe/vehicle/sensors.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "lpvfe/error.h"

namespace lpvfe::vehicle {
namespace {

struct Stats {
  double mean = 0.0, std = 0.0;
};
Stats stats(const std::vector<double>& v) {
  Stats s;
  for (double x : v) s.mean += x;
  s.mean /= static_cast<double>(v.size());
  for (double x : v) s.std += (x - s.mean) * (x - s.mean);
  s.std = std::sqrt(s.std / static_cast<double>(v.size() - 1));
  return s;
}

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const Stats sa = stats(a), sb = stats(b);
  double c = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) c += (a[i] - sa.mean) * (b[i] - sb.mean);
  return c / (static_cast<double>(a.size() - 1) * sa.std * sb.std);
}

constexpr int kSamples = 100000;

TEST(SensorModel, NoiseStdAndMeanMatchTheSpec) {
  SensorSpec spec;
  spec.z_def_noise = 1e-4;
  spec.zs_ddot_noise = 0.05;
  SensorModel sensors(spec);
  std::vector<double> e_def, e_acc;
  for (int i = 0; i < kSamples; ++i) {
    const Measurement m = sensors.measure(0.002, -9.0);
    e_def.push_back(m.z_def - 0.002);
    e_acc.push_back(m.zs_ddot + 9.0);
  }
  const Stats sd = stats(e_def), sa = stats(e_acc);
  // std error of a sample std over 1e5 samples is 0.22 %; of the mean, sigma / 316.
  EXPECT_NEAR(sd.std / 1e-4, 1.0, 0.02);
  EXPECT_NEAR(sa.std / 0.05, 1.0, 0.02);
  EXPECT_LT(std::abs(sd.mean), 5 * 1e-4 / std::sqrt(kSamples));
  EXPECT_LT(std::abs(sa.mean), 5 * 0.05 / std::sqrt(kSamples));
  EXPECT_LT(std::abs(correlation(e_def, e_acc)), 0.015);  // independent channels
  // White: lag-1 autocorrelation ~ 0.
  std::vector<double> lag0(e_acc.begin(), e_acc.end() - 1), lag1(e_acc.begin() + 1, e_acc.end());
  EXPECT_LT(std::abs(correlation(lag0, lag1)), 0.015);
  // Gaussian: about 4.55 % beyond 2 sigma, 0.27 % beyond 3 sigma.
  int beyond2 = 0, beyond3 = 0;
  for (double e : e_acc) {
    beyond2 += std::abs(e) > 2 * 0.05;
    beyond3 += std::abs(e) > 3 * 0.05;
  }
  EXPECT_NEAR(beyond2 / double(kSamples), 0.0455, 0.003);
  EXPECT_NEAR(beyond3 / double(kSamples), 0.0027, 0.0007);
}

TEST(SensorModel, ReproducibleWithTheSameSeedAndResettable) {
  SensorSpec spec;
  SensorModel a(spec), b(spec);
  std::vector<Measurement> first;
  for (int i = 0; i < 1000; ++i) {
    const Measurement ma = a.measure(0.0, 0.0), mb = b.measure(0.0, 0.0);
    EXPECT_EQ(ma.z_def, mb.z_def);
    EXPECT_EQ(ma.zs_ddot, mb.zs_ddot);
    first.push_back(ma);
  }
  a.reset();
  for (int i = 0; i < 1000; ++i) EXPECT_EQ(a.measure(0.0, 0.0).zs_ddot, first[i].zs_ddot);
}

TEST(SensorModel, SeedsAndCornerOffsetsGiveIndependentStreams) {
  SensorSpec spec;
  SensorSpec other = spec;
  other.seed = 2;
  SensorModel base(spec), corner1(spec, 1), reseeded(other);
  std::vector<double> a, b, c;
  for (int i = 0; i < 20000; ++i) {
    a.push_back(base.measure(0, 0).zs_ddot);
    b.push_back(corner1.measure(0, 0).zs_ddot);
    c.push_back(reseeded.measure(0, 0).zs_ddot);
  }
  EXPECT_NE(a, b);
  EXPECT_NE(a, c);
  EXPECT_LT(std::abs(correlation(a, b)), 0.03);
  EXPECT_LT(std::abs(correlation(a, c)), 0.03);
}

TEST(SensorModel, QuantisationStepRespected) {
  SensorSpec spec;
  spec.z_def_quantum = 1e-5;
  spec.zs_ddot_quantum = 0.01;
  SensorModel sensors(spec);
  for (int i = 0; i < 5000; ++i) {
    const double truth = 0.001 * std::sin(0.01 * i);
    const Measurement m = sensors.measure(truth, 10 * truth);
    const double k_def = m.z_def / 1e-5, k_acc = m.zs_ddot / 0.01;
    EXPECT_NEAR(k_def, std::round(k_def), 1e-6);
    EXPECT_NEAR(k_acc, std::round(k_acc), 1e-6);
  }
  // Without noise, quantisation alone is a mid-tread rounding: error at most half a step.
  spec.z_def_noise = 0.0;
  spec.zs_ddot_noise = 0.0;
  SensorModel exact(spec);
  EXPECT_EQ(exact.measure(0.0, 0.0).z_def, 0.0);
  EXPECT_NEAR(exact.measure(0.0000123, 0.0).z_def, 1e-5, 1e-18);
  EXPECT_NEAR(exact.measure(0.0000151, 0.0).z_def, 2e-5, 1e-18);
  EXPECT_NEAR(exact.measure(0.0, 0.456).zs_ddot, 0.46, 1e-15);
}

TEST(SensorModel, ZeroNoisePassesTruthThrough) {
  SensorSpec spec;
  spec.z_def_noise = 0.0;
  spec.zs_ddot_noise = 0.0;
  SensorModel sensors(spec);
  const Measurement m = sensors.measure(0.0123, -4.5);
  EXPECT_EQ(m.z_def, 0.0123);
  EXPECT_EQ(m.zs_ddot, -4.5);
}

TEST(SensorModel, RejectsNegativeNoise) {
  SensorSpec spec;
  spec.zs_ddot_noise = -0.1;
  try {
    SensorModel s(spec);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("zs_ddot_noise = -0.1"), std::string::npos) << e.what();
  }
}

TEST(GaussianStream, MomentsOfAStandardNormal) {
  GaussianStream g(123);
  double m1 = 0, m2 = 0, m4 = 0;
  for (int i = 0; i < kSamples; ++i) {
    const double x = g.next();
    m1 += x;
    m2 += x * x;
    m4 += x * x * x * x;
  }
  EXPECT_NEAR(m1 / kSamples, 0.0, 0.015);
  EXPECT_NEAR(m2 / kSamples, 1.0, 0.02);
  EXPECT_NEAR(m4 / kSamples, 3.0, 0.1);  // kurtosis of a normal
}

}  // namespace
}  // namespace lpvfe::vehicle
