#pragma once
// Plant runs simulated ahead by a campaign's idle workers. A case needs its design before its estimators,
// and a campaign's first cases all wait for the same design (the quick campaign's one design took a third
// of its CPU time): a worker that would wait simulates the plant of the next case no worker has claimed
// instead, and that case takes the run when it starts. A plant run is a pure function of the case's drive
// (sim::simulatePlant), so whether it was simulated ahead changes no result.
#include <atomic>
#include <cstddef>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <vector>

#include "lpvfe/campaign/campaign_file.h"
#include "lpvfe/io/time_series.h"

namespace lpvfe::campaign::detail {

class PlantPrefetch {
 public:
  // `todo`: the case indices in the order the workers claim them; `next`: the workers' counter of claimed
  // slots. At most `capacity` runs are held (a 30 s run is about 3 MB).
  PlantPrefetch(const Campaign& c, const std::vector<std::size_t>& todo, const std::atomic<std::size_t>& next, std::size_t capacity)
      : campaign_(c), todo_(todo), next_(next), capacity_(capacity) {}

  // Simulates the plant of the next unclaimed case; false when there is none or the store is full.
  bool prefetchOne();
  // The run simulated ahead for case `index`, if any (once: the case owns it then).
  std::optional<io::TimeSeries> take(std::size_t index);
  // How many cases ran on a plant run simulated ahead (the summary's plants_ahead).
  std::size_t used() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return used_;
  }

 private:
  const Campaign& campaign_;
  const std::vector<std::size_t>& todo_;
  const std::atomic<std::size_t>& next_;
  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::size_t used_ = 0;
  std::size_t cursor_ = 0;           // the next slot of todo to simulate ahead
  std::size_t in_flight_ = 0;        // runs being simulated now (they count against the capacity)
  std::map<std::size_t, io::TimeSeries> runs_;
  std::set<std::size_t> taken_;      // cases that have started: a run finished after that is dropped
};

}  // namespace lpvfe::campaign::detail
