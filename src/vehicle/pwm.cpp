#include "lpvfe/vehicle/pwm.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include "lpvfe/error.h"
#include "lpvfe/number_text.h"
#include "vehicle/signal_table.h"

namespace lpvfe::vehicle {
namespace {

void checkDuty(double d_c, const std::string& where) {
  if (!(d_c >= 0.0 && d_c <= 1.0)) {
    throw InputError("PWM duty cycle " + numberText(d_c) + " " + where +
                     " is outside [0, 1] (duty cycles are fractions, not percentages).");
  }
}

// One uniform number in [0, 1) from one 32-bit word of the engine (pwm.h: platform-independent).
double uniform(std::mt19937& engine) {
  constexpr double kScale = 1.0 / 4294967296.0;  // 2^-32
  return static_cast<double>(engine()) * kScale;
}

void checkRandom(const PwmSpec& spec, double time_span) {
  const bool finite = std::isfinite(spec.random_min) && std::isfinite(spec.random_max) &&
                      std::isfinite(spec.hold_min) && std::isfinite(spec.hold_max);
  if (!finite || !(spec.random_min >= 0.0) || !(spec.random_min <= spec.random_max) || !(spec.random_max <= 1.0)) {
    throw InputError("PWM kind \"random\" needs 0 <= min <= max <= 1 (duty cycles are fractions), got min = " +
                     numberText(spec.random_min) + ", max = " + numberText(spec.random_max) + ".");
  }
  if (!(spec.hold_min > 0.0) || !(spec.hold_min <= spec.hold_max)) {
    throw InputError("PWM kind \"random\" needs 0 < hold_min <= hold_max, got hold_min = " + numberText(spec.hold_min) +
                     " s, hold_max = " + numberText(spec.hold_max) + " s.");
  }
  if (!(time_span > 0.0) || !std::isfinite(time_span)) {
    throw InputError("PWM kind \"random\" needs the finite time span (> 0 s) it is drawn over, got " +
                     numberText(time_span) + " s.");
  }
}

}  // namespace

DutyCycleSignal DutyCycleSignal::constant(double d_c) {
  checkDuty(d_c, "(constant)");
  DutyCycleSignal signal;
  signal.values_ = {d_c};
  return signal;
}

DutyCycleSignal::DutyCycleSignal(const PwmSpec& spec, double time_span) {
  switch (spec.kind) {
    case PwmSpec::Kind::kConstant:
      *this = constant(spec.constant);
      return;
    case PwmSpec::Kind::kSteps: {
      if (spec.steps.empty()) throw InputError("PWM kind \"steps\" needs at least one [time, duty] step.");
      for (std::size_t i = 0; i < spec.steps.size(); ++i) {
        const auto [t, d_c] = spec.steps[i];
        const std::string where = "at t = " + numberText(t) + " s (step " + std::to_string(i + 1) + ")";
        if (!std::isfinite(t)) throw InputError("PWM step " + std::to_string(i + 1) + " has a non-finite time.");
        checkDuty(d_c, where);
        if (i > 0 && !(t > spec.steps[i - 1].first)) {
          throw InputError("PWM step " + std::to_string(i + 1) + " at t = " + numberText(t) +
                           " s does not come after the previous step at t = " + numberText(spec.steps[i - 1].first) +
                           " s; step times must increase strictly.");
        }
        times_.push_back(t);
        values_.push_back(d_c);
      }
      return;
    }
    case PwmSpec::Kind::kFile: {
      if (spec.file.empty()) throw InputError("PWM kind \"file\" needs a file name (pwm.file).");
      const auto table = detail::readSignalTable(spec.file, "d_c", "PWM file");
      for (std::size_t i = 0; i < table.t.size(); ++i) {
        checkDuty(table.value[i], "at t = " + numberText(table.t[i]) + " s in PWM file '" + spec.file + "', line " +
                                      std::to_string(table.line[i]) + ",");
      }
      times_ = table.t;
      values_ = table.value;
      return;
    }
    case PwmSpec::Kind::kRandom: {
      checkRandom(spec, time_span);
      std::mt19937 engine(spec.seed);
      double t = 0.0;
      while (t <= time_span) {  // hold_min > 0: terminates after at most time_span / hold_min + 1 levels
        times_.push_back(t);
        // min(): rounding must not carry a level or a hold an ulp past its upper bound.
        values_.push_back(std::min(spec.random_max, spec.random_min + (spec.random_max - spec.random_min) * uniform(engine)));
        t += std::min(spec.hold_max, spec.hold_min + (spec.hold_max - spec.hold_min) * uniform(engine));
      }
      return;
    }
  }
  throw InputError("Unknown PWM kind.");
}

double DutyCycleSignal::at(double t) const {
  if (times_.empty() || t < times_.front()) return values_.front();
  // The last time <= t: a step takes effect at its own instant.
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  return values_[static_cast<std::size_t>(it - times_.begin()) - 1];
}

}  // namespace lpvfe::vehicle
