#include "lpvfe/vehicle/fault_profile.h"

#include <cmath>
#include <sstream>
#include <string>
#include <utility>

#include "lpvfe/error.h"
#include "lpvfe/number_text.h"
#include "vehicle/signal_table.h"

namespace lpvfe::vehicle {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void checkAlpha(double alpha, const std::string& what) {
  if (!(alpha >= 0.0 && alpha <= 1.0)) {
    throw InputError("Fault " + what + " " + numberText(alpha) + " is outside [0, 1] (alpha is the remaining fraction "
                     "of the damper force: 1 healthy, 0 none).");
  }
}

void checkTime(double t, const std::string& what) {
  if (!std::isfinite(t)) throw InputError("Fault " + what + " " + numberText(t) + " s must be finite.");
}

// Intermittent: the last of the transitions t0 + k P (to alpha_end) and t0 + k P + on (back to 1) that is
// at or before the horizon; t0 when the horizon comes first, +infinity for an endless run.
double lastIntermittentTransition(const FaultSpec& spec) {
  if (spec.horizon == kInf) return kInf;
  if (spec.horizon <= spec.t_start) return spec.t_start;
  const double period = spec.on_time + spec.off_time;
  const double on_start = spec.t_start + std::floor((spec.horizon - spec.t_start) / period) * period;
  if (on_start > spec.horizon) return on_start - period + spec.on_time;  // rounding put it past the horizon
  const double off_start = on_start + spec.on_time;
  return off_start <= spec.horizon ? off_start : on_start;
}

}  // namespace

struct FaultProfile::Table {
  detail::SignalTable data;
};

FaultProfile::FaultProfile(const FaultSpec& spec) : spec_(spec) {
  switch (spec.kind) {
    case FaultSpec::Kind::kNone:
      return;
    case FaultSpec::Kind::kStep:
    case FaultSpec::Kind::kRamp:
    case FaultSpec::Kind::kFirstOrder:
      checkAlpha(spec.alpha_end, "alpha_end");
      checkTime(spec.t_start, "t_start");
      if (spec.kind == FaultSpec::Kind::kRamp) {
        checkTime(spec.t_end, "t_end");
        if (spec.t_end < spec.t_start) {
          throw InputError("Fault ramp t_end = " + numberText(spec.t_end) + " s comes before t_start = " +
                           numberText(spec.t_start) + " s.");
        }
      }
      if (spec.kind == FaultSpec::Kind::kFirstOrder &&
          (!(spec.time_constant > 0.0) || !std::isfinite(spec.time_constant))) {
        throw InputError("Fault time_constant " + numberText(spec.time_constant) + " s must be a finite number > 0.");
      }
      if (spec.alpha_end != 1.0) onset_ = last_change_ = spec.t_start;
      return;
    case FaultSpec::Kind::kIntermittent: {
      checkAlpha(spec.alpha_end, "alpha_end");
      checkTime(spec.t_start, "t_start");
      for (const auto& [value, name] : {std::pair{spec.on_time, "on_time"}, std::pair{spec.off_time, "off_time"}}) {
        if (!(value > 0.0) || !std::isfinite(value)) {
          throw InputError(std::string("Fault ") + name + " " + numberText(value) + " s must be a finite number > 0.");
        }
      }
      if (std::isnan(spec.horizon)) throw InputError("Fault horizon must not be NaN.");
      if (spec.alpha_end == 1.0) return;
      onset_ = spec.t_start;
      last_change_ = lastIntermittentTransition(spec);
      return;
    }
    case FaultSpec::Kind::kFile: {
      if (spec.file.empty()) throw InputError("Fault kind \"file\" needs a file name (fault.file).");
      table_ = std::make_unique<Table>(Table{detail::readSignalTable(spec.file, "alpha", "fault file")});
      const auto& d = table_->data;
      for (std::size_t i = 0; i < d.t.size(); ++i) {
        checkAlpha(d.value[i], "alpha at t = " + numberText(d.t[i]) + " s in fault file '" + spec.file + "', line " +
                                   std::to_string(d.line[i]) + ",");
      }
      if (d.value.front() < 1.0) onset_ = d.t.front();
      bool changing = false;  // inside a run of segments on which alpha changes
      for (std::size_t i = 0; i + 1 < d.t.size(); ++i) {
        if (d.value[i + 1] != d.value[i]) {
          if (!changing) last_change_ = d.t[i];
          changing = true;
          if (onset_ == kInf && d.value[i + 1] < 1.0) onset_ = d.t[i];
        } else {
          changing = false;
        }
      }
      return;
    }
  }
  throw InputError("Unknown fault kind.");
}

FaultProfile::~FaultProfile() = default;
FaultProfile::FaultProfile(FaultProfile&&) noexcept = default;
FaultProfile& FaultProfile::operator=(FaultProfile&&) noexcept = default;
FaultProfile::FaultProfile(const FaultProfile& other)
    : spec_(other.spec_),
      table_(other.table_ ? std::make_unique<Table>(*other.table_) : nullptr),
      onset_(other.onset_),
      last_change_(other.last_change_) {}
FaultProfile& FaultProfile::operator=(const FaultProfile& other) {
  if (this != &other) *this = FaultProfile(other);
  return *this;
}

double FaultProfile::alpha(double t) const {
  const double a = spec_.alpha_end;
  switch (spec_.kind) {
    case FaultSpec::Kind::kNone:
      return 1.0;
    case FaultSpec::Kind::kStep:
      return t < spec_.t_start ? 1.0 : a;
    case FaultSpec::Kind::kRamp: {
      if (t <= spec_.t_start) return t < spec_.t_start ? 1.0 : (spec_.t_end > spec_.t_start ? 1.0 : a);
      if (t >= spec_.t_end) return a;
      return 1.0 + (a - 1.0) * (t - spec_.t_start) / (spec_.t_end - spec_.t_start);
    }
    case FaultSpec::Kind::kFirstOrder:
      if (t <= spec_.t_start) return 1.0;
      return a + (1.0 - a) * std::exp(-(t - spec_.t_start) / spec_.time_constant);
    case FaultSpec::Kind::kFile:
      return table_->data.linear(t);
    case FaultSpec::Kind::kIntermittent: {
      if (t < spec_.t_start) return 1.0;
      // fmod is exact: the phase inside the current period.
      const double phase = std::fmod(t - spec_.t_start, spec_.on_time + spec_.off_time);
      return phase < spec_.on_time ? a : 1.0;
    }
  }
  return 1.0;
}

double FaultProfile::onset() const { return onset_; }
double FaultProfile::lastChangeStart() const { return last_change_; }

}  // namespace lpvfe::vehicle
