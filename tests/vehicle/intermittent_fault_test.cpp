// The intermittent fault: alpha_end during each on period, 1 in between, from t_start on; onset() is
// t_start and lastChangeStart() the last transition at or before the horizon.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "lpvfe/error.h"
#include "lpvfe/vehicle/fault_profile.h"

namespace lpvfe::vehicle {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// t_start = 2 s, on 0.5 s, off 1.5 s (period 2 s), alpha 0.4 while on.
FaultSpec intermittent(double horizon = kInf) {
  FaultSpec spec;
  spec.kind = FaultSpec::Kind::kIntermittent;
  spec.t_start = 2.0;
  spec.alpha_end = 0.4;
  spec.on_time = 0.5;
  spec.off_time = 1.5;
  spec.horizon = horizon;
  return spec;
}

TEST(IntermittentFault, AlphaAtChosenTimes) {
  const FaultProfile f(intermittent());
  EXPECT_EQ(f.alpha(0.0), 1.0);
  EXPECT_EQ(f.alpha(1.999), 1.0);
  EXPECT_EQ(f.alpha(2.0), 0.4);    // on periods are closed at their start
  EXPECT_EQ(f.alpha(2.49), 0.4);
  EXPECT_EQ(f.alpha(2.5), 1.0);    // and open at their end
  EXPECT_EQ(f.alpha(3.99), 1.0);
  EXPECT_EQ(f.alpha(4.0), 0.4);    // k = 1
  EXPECT_EQ(f.alpha(4.25), 0.4);
  EXPECT_EQ(f.alpha(4.6), 1.0);
  EXPECT_EQ(f.alpha(100.1), 0.4);  // k = 49: endless
  EXPECT_EQ(f.alpha(100.6), 1.0);
  // Duty of the fault over many periods: on / (on + off) = 25 %.
  int on = 0, count = 0;
  for (double t = 2.0005; t < 202.0; t += 0.001, ++count) on += f.alpha(t) < 1.0;
  EXPECT_NEAR(static_cast<double>(on) / count, 0.25, 1e-3);
}

TEST(IntermittentFault, OnsetAndLastChangeStart) {
  EXPECT_EQ(FaultProfile(intermittent()).onset(), 2.0);
  EXPECT_TRUE(FaultProfile(intermittent()).faulty());
  // Transitions at 2, 2.5, 4, 4.5, ..., 8, 8.5, 10, 10.5.
  EXPECT_EQ(FaultProfile(intermittent(10.0)).lastChangeStart(), 10.0);  // an on period starts at the horizon
  EXPECT_EQ(FaultProfile(intermittent(9.0)).lastChangeStart(), 8.5);    // inside an off period
  EXPECT_EQ(FaultProfile(intermittent(8.2)).lastChangeStart(), 8.0);    // inside an on period
  EXPECT_EQ(FaultProfile(intermittent(80.0)).lastChangeStart(), 80.0);
  EXPECT_EQ(FaultProfile(intermittent(80.0)).onset(), 2.0);
  EXPECT_EQ(FaultProfile(intermittent(1.0)).lastChangeStart(), 2.0);   // the run ends before the fault
  EXPECT_EQ(FaultProfile(intermittent()).lastChangeStart(), kInf);      // no end: no last change
  // alpha_end = 1 is no fault at all.
  FaultSpec healthy = intermittent(10.0);
  healthy.alpha_end = 1.0;
  const FaultProfile none(healthy);
  EXPECT_FALSE(none.faulty());
  EXPECT_EQ(none.lastChangeStart(), kInf);
  EXPECT_EQ(none.alpha(2.1), 1.0);
}

TEST(IntermittentFault, LastChangeStartIsATransitionOfTheSampledSignal) {
  // Whatever the horizon, alpha changes at lastChangeStart() and not after it up to the horizon.
  for (double horizon = 2.0; horizon < 30.0; horizon += 0.37) {
    const FaultProfile f(intermittent(horizon));
    const double last = f.lastChangeStart();
    ASSERT_LE(last, horizon);
    EXPECT_NE(f.alpha(last), f.alpha(last - 1e-9)) << horizon;
    EXPECT_EQ(f.alpha(last), f.alpha(horizon)) << horizon;
  }
}

TEST(IntermittentFault, RejectsBadTimes) {
  const auto message = [](const FaultSpec& spec) -> std::string {
    try {
      FaultProfile f(spec);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  FaultSpec spec = intermittent();
  spec.on_time = 0.0;
  EXPECT_NE(message(spec).find("on_time 0 s must be a finite number > 0"), std::string::npos) << message(spec);
  spec = intermittent();
  spec.off_time = -1.0;
  EXPECT_NE(message(spec).find("off_time -1 s"), std::string::npos) << message(spec);
  spec = intermittent();
  spec.alpha_end = 1.5;
  EXPECT_NE(message(spec).find("alpha_end 1.5"), std::string::npos) << message(spec);
}

}  // namespace
}  // namespace lpvfe::vehicle
