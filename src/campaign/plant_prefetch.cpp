#include "campaign/plant_prefetch.h"

#include <algorithm>

#include "lpvfe/sim/plant_simulation.h"

namespace lpvfe::campaign::detail {

bool PlantPrefetch::prefetchOne() {
  std::size_t index = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // The first slot no worker has claimed (a worker may claim it meanwhile: its run is then dropped).
    const std::size_t slot = std::max(cursor_, next_.load());
    if (slot >= todo_.size() || runs_.size() + in_flight_ >= capacity_) return false;
    cursor_ = slot + 1;
    index = todo_[slot];
    if (taken_.count(index)) return true;
    ++in_flight_;
  }
  std::optional<io::TimeSeries> run;
  try {
    run = sim::simulatePlant(campaign_.cases[index].spec.drive);
  } catch (const std::exception&) {
    // The case simulates again when it runs and records the error there.
  }
  std::lock_guard<std::mutex> lock(mutex_);
  --in_flight_;
  if (run && !taken_.count(index)) runs_.emplace(index, std::move(*run));
  return true;
}

std::optional<io::TimeSeries> PlantPrefetch::take(std::size_t index) {
  std::lock_guard<std::mutex> lock(mutex_);
  taken_.insert(index);
  const auto it = runs_.find(index);
  if (it == runs_.end()) return std::nullopt;
  io::TimeSeries run = std::move(it->second);
  runs_.erase(it);
  ++used_;
  return run;
}

}  // namespace lpvfe::campaign::detail
