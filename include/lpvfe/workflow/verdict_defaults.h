#pragma once
// The alarm and verdict settings every run uses unless told otherwise (estimation/fault_alarm.h defaults):
// simulate, estimate, the stress runner and reproduce all judge a run the same way.
#include "lpvfe/estimation/fault_alarm.h"
#include "lpvfe/estimation/fault_verdict.h"

namespace lpvfe::workflow {

inline estimation::AlarmOptions defaultAlarm() { return estimation::AlarmOptions{}; }

inline estimation::VerdictOptions defaultVerdict() {
  estimation::VerdictOptions options;
  options.alarm = defaultAlarm();
  return options;
}

}  // namespace lpvfe::workflow
