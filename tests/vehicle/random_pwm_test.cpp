// The random PWM staircase: reproducible from its seed with the documented draw order, levels inside
// [min, max], holds inside [hold_min, hold_max], drawn to cover the time span, validated.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "lpvfe/error.h"
#include "lpvfe/vehicle/pwm.h"

namespace lpvfe::vehicle {
namespace {

PwmSpec randomSpec(unsigned seed = 1) {
  PwmSpec spec;
  spec.kind = PwmSpec::Kind::kRandom;
  spec.random_min = 0.05;
  spec.random_max = 0.45;
  spec.hold_min = 0.1;
  spec.hold_max = 0.5;
  spec.seed = seed;
  return spec;
}

TEST(RandomPwm, LevelsAndHoldsStayInTheirRangesAndCoverTheSpan) {
  const double span = 600.0;
  const DutyCycleSignal d(randomSpec(), span);
  const std::vector<double>& times = d.switchTimes();
  ASSERT_GT(times.size(), 1000u);  // 600 s / at most 0.5 s
  EXPECT_EQ(times.front(), 0.0);
  EXPECT_LE(times.back(), span);
  EXPECT_GT(times.back() + 0.5, span);  // the next jump would be past the span
  double lowest = 1.0, highest = 0.0, shortest = 1.0, longest = 0.0;
  for (std::size_t i = 0; i < times.size(); ++i) {
    const double level = d.at(times[i]);
    lowest = std::min(lowest, level);
    highest = std::max(highest, level);
    if (i + 1 < times.size()) {
      const double hold = times[i + 1] - times[i];
      shortest = std::min(shortest, hold);
      longest = std::max(longest, hold);
      // Held over the whole interval, not interpolated.
      EXPECT_EQ(d.at(0.5 * (times[i] + times[i + 1])), level);
      EXPECT_EQ(d.at(std::nextafter(times[i + 1], 0.0)), level);
    }
  }
  EXPECT_GE(lowest, 0.05);
  EXPECT_LE(highest, 0.45);
  EXPECT_GE(shortest, 0.1 - 1e-12);
  EXPECT_LE(longest, 0.5 + 1e-12);
  // Uniform draws: over more than a thousand of them the extremes come close to the bounds.
  EXPECT_LT(lowest, 0.06);
  EXPECT_GT(highest, 0.44);
  EXPECT_LT(shortest, 0.11);
  EXPECT_GT(longest, 0.49);
  // After the span the last level is held.
  EXPECT_EQ(d.at(span + 100.0), d.at(times.back()));
}

TEST(RandomPwm, FollowsTheDocumentedDrawOrderOfMt19937) {
  const DutyCycleSignal d(randomSpec(7), 5.0);
  // L_0, H_0, L_1, H_1, ...: one 32-bit word each, u = w / 2^32.
  std::mt19937 engine(7);
  double t = 0.0;
  for (std::size_t i = 0; i < 6; ++i) {
    const double level = 0.05 + 0.4 * (static_cast<double>(engine()) / 4294967296.0);
    const double hold = 0.1 + 0.4 * (static_cast<double>(engine()) / 4294967296.0);
    ASSERT_LT(i, d.switchTimes().size());
    EXPECT_EQ(d.switchTimes()[i], t) << i;
    EXPECT_EQ(d.at(t), level) << i;
    t += hold;
  }
  // std::mt19937's output is fixed by the standard: seed 1 starts with the word 1791095845, so the first
  // level is 0.05 + 0.4 * 1791095845 / 2^32 on every platform.
  EXPECT_EQ(DutyCycleSignal(randomSpec(1), 1.0).at(0.0), 0.05 + 0.4 * (1791095845.0 / 4294967296.0));
}

TEST(RandomPwm, TheSeedDeterminesTheProfileAndALongerSpanOnlyExtendsIt) {
  const DutyCycleSignal a(randomSpec(3), 20.0), b(randomSpec(3), 20.0), c(randomSpec(4), 20.0);
  EXPECT_EQ(a.switchTimes(), b.switchTimes());
  for (double t = 0.0; t < 20.0; t += 0.01) ASSERT_EQ(a.at(t), b.at(t)) << t;
  EXPECT_NE(a.switchTimes(), c.switchTimes());
  const DutyCycleSignal longer(randomSpec(3), 60.0);
  ASSERT_GT(longer.switchTimes().size(), a.switchTimes().size());
  for (std::size_t i = 0; i < a.switchTimes().size(); ++i) {
    EXPECT_EQ(longer.switchTimes()[i], a.switchTimes()[i]);
    EXPECT_EQ(longer.at(a.switchTimes()[i]), a.at(a.switchTimes()[i]));
  }
}

TEST(RandomPwm, EqualBoundsGiveAConstantAndFixedHolds) {
  PwmSpec spec = randomSpec();
  spec.random_min = spec.random_max = 0.3;
  spec.hold_min = spec.hold_max = 0.25;
  const DutyCycleSignal d(spec, 2.0);
  ASSERT_EQ(d.switchTimes().size(), 9u);  // 0, 0.25, ..., 2.0
  for (std::size_t i = 0; i < d.switchTimes().size(); ++i) {
    EXPECT_DOUBLE_EQ(d.switchTimes()[i], 0.25 * static_cast<double>(i));
    EXPECT_EQ(d.at(d.switchTimes()[i]), 0.3);
  }
}

TEST(RandomPwm, RejectsBadBoundsAndAMissingSpan) {
  const auto throws = [](PwmSpec spec, double span, const std::string& part) {
    try {
      DutyCycleSignal d(spec, span);
      ADD_FAILURE() << "no InputError for " << part;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  PwmSpec spec = randomSpec();
  spec.random_max = 0.01;  // below min
  throws(spec, 1.0, "0 <= min <= max <= 1");
  spec = randomSpec();
  spec.random_max = 45.0;  // a percentage
  throws(spec, 1.0, "max = 45");
  spec = randomSpec();
  spec.hold_min = 0.0;
  throws(spec, 1.0, "0 < hold_min <= hold_max");
  spec = randomSpec();
  spec.hold_max = 0.05;
  throws(spec, 1.0, "hold_max = 0.05");
  throws(randomSpec(), 0.0, "time span");
}

}  // namespace
}  // namespace lpvfe::vehicle
