#include "lpvfe/estimation/fault_alarm.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace lpvfe::estimation {

FaultAlarm::FaultAlarm(const AlarmOptions& options, double sample_time) : options_(options) {
  if (!(sample_time > 0.0) || !(options.persistence > 0.0) || !(options.excitation_window > 0.0) ||
      !(options.threshold > 0.0 && options.threshold < 1.0) || !(options.hysteresis >= 0.0 && options.hysteresis < options.threshold) ||
      !(options.min_excited_fraction >= 0.0 && options.min_excited_fraction <= 1.0)) {
    throw std::invalid_argument("fault alarm: need sample_time, persistence, excitation_window > 0, 0 < threshold < 1, "
                                "0 <= hysteresis < threshold and min_excited_fraction in [0, 1] (threshold " +
                                std::to_string(options.threshold) + ", persistence " + std::to_string(options.persistence) + " s)");
  }
  sample_time_ = sample_time;
  gate_design_.window = static_cast<unsigned long>(std::ceil(options.excitation_window / sample_time));
  // The gate opens with a full window and excited >= min_excited_fraction x window samples: for an integer
  // count that is excited >= the ceiling.
  gate_design_.min_excited =
      static_cast<unsigned long>(std::ceil(options.min_excited_fraction * static_cast<double>(gate_design_.window)));
  counters_design_ = countersDesign(options.threshold);
  ring_.assign(lpvfe_gate_ring_bytes(&gate_design_), 0);
  reset();
}

lpvfe_counters_design FaultAlarm::countersDesign(double threshold) const {
  lpvfe_counters_design d{};
  d.persistence = static_cast<unsigned long>(std::ceil(options_.persistence / sample_time_));
  d.threshold = threshold;
  d.clear = threshold - options_.hysteresis;
  return d;
}

void FaultAlarm::reset() {
  lpvfe_gate_reset(&gate_);
  lpvfe_counters_reset(&counters_);
}

AlarmState FaultAlarm::step(double alpha_hat, bool alpha_updating) {
  // counters hold while the gate is closed: a held alpha_hat is no new evidence
  if (lpvfe_gate_step(&gate_design_, &gate_, ring_.data(), alpha_updating ? 1 : 0)) {
    lpvfe_counters_step(&counters_design_, &counters_, 1.0 - alpha_hat);
  }
  AlarmState state;
  state.active = counters_.active != 0;
  state.verdict_available = gate_.available != 0;
  state.severity = counters_.severity;
  return state;
}

}  // namespace lpvfe::estimation
