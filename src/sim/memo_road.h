#pragma once
// A road profile that remembers its last few heights. The plant's RK4 asks the road at t + h/2 twice per
// step (k2 and k3), often again at the next step's start, and a full vehicle asks the same instant for
// both tracks of an axle: on a sine road half of the sin() calls of a simulation were repeats (the sine was
// the largest single cost of a campaign case). A hit returns the very double computed before, so every
// result is bit-identical to asking the road itself. Not thread-safe (one per simulation).
#include <array>
#include <memory>

#include "lpvfe/vehicle/road.h"

namespace lpvfe::sim::detail {

class MemoRoad final : public vehicle::RoadProfile {
 public:
  explicit MemoRoad(std::unique_ptr<vehicle::RoadProfile> road) : road_(std::move(road)) {}
  double height(double t) const override {
    for (const Entry& e : entries_) {
      if (e.t == t && e.valid) return e.height;
    }
    Entry& e = entries_[next_];
    next_ = (next_ + 1) % entries_.size();
    e = Entry{t, road_->height(t), true};
    return e.height;
  }
  double velocity(double t) const override { return road_->velocity(t); }

 private:
  struct Entry {
    double t = 0.0, height = 0.0;
    bool valid = false;
  };
  std::unique_ptr<vehicle::RoadProfile> road_;
  // Four: the two instants of an RK4 stage (a full vehicle's front and rear axles) and those of the stage before.
  mutable std::array<Entry, 4> entries_{};
  mutable std::size_t next_ = 0;
};

}  // namespace lpvfe::sim::detail
