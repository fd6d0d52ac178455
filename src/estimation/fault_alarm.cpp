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
  excited_.assign(static_cast<std::size_t>(std::ceil(options.excitation_window / sample_time)), 0);
  persistence_samples_ = static_cast<int>(std::ceil(options.persistence / sample_time));
  reset();
}

void FaultAlarm::reset() {
  std::fill(excited_.begin(), excited_.end(), 0);
  next_ = filled_ = excited_count_ = 0;
  above_ = below_ = 0;
  loss_sum_ = 0.0;
  state_ = AlarmState{};
}

AlarmState FaultAlarm::step(double alpha_hat, bool alpha_updating) {
  if (filled_ == excited_.size()) {
    excited_count_ -= excited_[next_];
  } else {
    ++filled_;
  }
  excited_[next_] = alpha_updating ? 1 : 0;
  excited_count_ += excited_[next_];
  next_ = (next_ + 1) % excited_.size();
  state_.verdict_available = filled_ == excited_.size() &&
                             static_cast<double>(excited_count_) >= options_.min_excited_fraction * static_cast<double>(filled_);
  if (!state_.verdict_available) return state_;  // counters hold: a held alpha_hat is no new evidence

  const double loss = 1.0 - alpha_hat;
  if (loss > options_.threshold) {
    loss_sum_ = above_ == 0 ? loss : loss_sum_ + loss;
    ++above_;
  } else {
    above_ = 0;
  }
  below_ = loss < options_.threshold - options_.hysteresis ? below_ + 1 : 0;
  if (!state_.active && above_ >= persistence_samples_) {
    state_.active = true;
    state_.severity = loss_sum_ / above_;
  } else if (state_.active && below_ >= persistence_samples_) {
    state_.active = false;
    state_.severity = 0.0;
  } else if (state_.active && above_ > 0) {
    state_.severity = loss_sum_ / above_;
  }
  return state_;
}

}  // namespace lpvfe::estimation
